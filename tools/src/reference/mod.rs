//! Generic numeric reference implementation (`std` feature).
//!
//! This module interprets an [`ArmModel`](crate::model::ArmModel) / [`PairModel`](crate::model::PairModel)
//! numerically on nalgebra's dynamic types. It is written straight from the textbooks
//! (Craig, *Introduction to Robotics*, ch. 5–6; Featherstone, *Rigid Body Dynamics Algorithms*,
//! ch. 5–6; Siciliano et al., *Robotics*, ch. 3 and 7) and from Unseren's report for the object
//! and the load distribution. It is deliberately unoptimised: every generated kernel is tested
//! against it, so clarity beats speed.
//!
//! Conventions are those of SPEC.md §1: twists `[v; ω]` (linear first) world-aligned at the tip
//! origin, wrenches `[f; n]` about the tip origin, `C` = Coriolis + centrifugal + gravity,
//! `J̇q̇` = classical acceleration of the tip origin at `q̈ = 0`.
//!
//! Every function checks the lengths of its inputs and returns a [`ReferenceError`] instead of
//! panicking.

pub mod closure;
pub mod crba;
pub mod distribution;
pub mod jacobian;
pub mod kinematics;
pub mod kkt;
pub mod rnea;
pub mod util;

pub use closure::{
    ClosedState, SampleOptions, XorShift64, closure_error, random_closed_state, solve_closure,
};
pub use crba::crba;
pub use distribution::{
    DistributionMatrices, distribution_matrices, grasp_vectors, l_block, pair_distribution,
};
pub use jacobian::{jacobian, jacobian_dot_qd, task_jacobian, task_jacobian_dot_qd};
pub use kinematics::{ArmFrames, forward_kinematics, object_pose, tip_pose};
pub use kkt::{KktSolution, kkt_forward_dynamics, object_inertia_world};
pub use rnea::{bias, gravity_torque, kinetic_energy, potential_energy, rnea};

use std::fmt;

/// Failure of a reference computation. Nothing in this module panics on bad input.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferenceError {
    /// An input vector has the wrong length.
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// An input (or the model) holds NaN or infinity.
    NonFinite {
        /// Which argument.
        what: &'static str,
    },
    /// A linear system that must be solved is singular (or numerically so).
    Singular {
        /// Which system.
        what: &'static str,
    },
    /// The closure (inverse kinematics of arm 2) did not converge.
    ClosureFailed {
        /// Remaining closure error norm when the solver gave up.
        residual: f64,
    },
    /// A model parameter is unusable (e.g. a weighted distribution whose weights do not sum to 1).
    BadModel {
        /// What is wrong.
        what: &'static str,
    },
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReferenceError::Dimension {
                what,
                expected,
                got,
            } => write!(f, "`{what}` has length {got}, expected {expected}"),
            ReferenceError::NonFinite { what } => write!(f, "`{what}` is not finite"),
            ReferenceError::Singular { what } => write!(f, "{what} is singular"),
            ReferenceError::ClosureFailed { residual } => {
                write!(f, "closure did not converge (remaining error {residual:e})")
            }
            ReferenceError::BadModel { what } => write!(f, "bad model: {what}"),
        }
    }
}

impl std::error::Error for ReferenceError {}

/// Check the length and finiteness of an input slice.
pub(crate) fn check_vec(what: &'static str, v: &[f64], n: usize) -> Result<(), ReferenceError> {
    if v.len() != n {
        return Err(ReferenceError::Dimension {
            what,
            expected: n,
            got: v.len(),
        });
    }
    if v.iter().any(|x| !x.is_finite()) {
        return Err(ReferenceError::NonFinite { what });
    }
    Ok(())
}
