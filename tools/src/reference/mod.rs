//! Generic numeric reference implementation (`std` feature).
//!
//! This module interprets an [`ArmModel`](coopdyn_runtime::model::ArmModel) / [`PairModel`]
//! numerically on nalgebra's dynamic types. It is written straight from the textbooks
//! (Craig, *Introduction to Robotics*, ch. 5–6; Featherstone, *Rigid Body Dynamics Algorithms*,
//! ch. 5–6; Siciliano et al., *Robotics*, ch. 3 and 7), from Unseren's report for the object
//! and the load distribution, and from De Pascali et al. (2019) for the internal wrenches
//! ([`de_pascali`], in that paper's own conventions). It is deliberately unoptimised: every
//! generated kernel is tested against it, so clarity beats speed.
//!
//! The pair-level functions take any number N ≥ 2 of arms (`PairModel::arms`, pair.toml order);
//! stacked vectors hold arm 1's entries, then arm 2's, …, then arm N's (SPEC.md §5). For N = 2
//! they compute what the two-arm formulas of SPEC.md §2–3 give.
//!
//! Conventions are those of SPEC.md §1: twists `[v; ω]` (linear first) world-aligned at the tip
//! origin, wrenches `[f; n]` about the tip origin, `C` = Coriolis + centrifugal + gravity,
//! `J̇q̇` = classical acceleration of the tip origin at `q̈ = 0`.
//!
//! Pairs on a moving base (SPEC.md §6, a `[base]` table) have their own module,
//! [`moving_base`]: the base + arms tree with the base body as floating root (Featherstone's
//! spatial RNEA and CRBA), the tips' kinematics on the moving base, momentum, and the closed
//! chain's forward dynamics and inverse-dynamics control (fixed, free-floating, free-flying) as
//! single square systems built from the tree, the object and the acceleration-level closure. It
//! is independent of the runtime's moving-base layer, which is tested against it.
//!
//! Every function checks the lengths of its inputs and returns a [`ReferenceError`] instead of
//! panicking.

pub mod closure;
pub mod crba;
pub mod de_pascali;
pub mod distribution;
pub mod jacobian;
pub mod kinematics;
pub mod kkt;
pub mod moving_base;
pub mod rnea;
pub mod util;

pub use closure::{
    ArmClosureError, ClosedState, SampleOptions, XorShift64, closure_error, closure_residual,
    random_closed_state, solve_closure,
};
pub use crba::crba;
pub use de_pascali::{
    DePascaliGeometry, end_effector_inertia, interaction_wrenches, internal_wrenches,
    object_inertia_matrix,
};
pub use distribution::{
    DistributionMatrices, distribution_matrices, grasp_vectors, l_block, pair_distribution,
};
pub use jacobian::{jacobian, jacobian_dot_qd, task_jacobian, task_jacobian_dot_qd};
pub use kinematics::{ArmFrames, forward_kinematics, object_pose, tip_pose};
pub use kkt::{KktLayout, KktSolution, kkt_forward_dynamics, kkt_system, object_inertia_world};
pub use rnea::{bias, gravity_torque, kinetic_energy, potential_energy, rnea};

use coopdyn_runtime::model::PairModel;
use std::fmt;
use std::vec::Vec;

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
    /// The closure (inverse kinematics of the arms k ≥ 2) did not converge.
    ClosureFailed {
        /// Remaining closure error norm when the solver gave up.
        residual: f64,
    },
    /// A model parameter is unusable (e.g. a weighted distribution whose weights do not sum to 1,
    /// or a pair with fewer than two arms).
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

/// Joint offsets of the arms in a stacked joint vector: `[0, N_1, N_1 + N_2, …, N_tot]`
/// (N + 1 entries). Errors with [`ReferenceError::BadModel`] when the pair has fewer than two arms.
pub fn arm_offsets(pair: &PairModel) -> Result<Vec<usize>, ReferenceError> {
    if pair.arms.len() < 2 {
        return Err(ReferenceError::BadModel {
            what: "a pair needs at least two arms",
        });
    }
    let mut offs = Vec::with_capacity(pair.arms.len() + 1);
    let mut o = 0;
    offs.push(o);
    for arm in pair.arms {
        o += arm.dof();
        offs.push(o);
    }
    Ok(offs)
}

/// Check a stacked vector (length `N_tot`, finite) and split it into the arms' slices.
pub(crate) fn split_arms<'a>(
    pair: &PairModel,
    what: &'static str,
    v: &'a [f64],
) -> Result<Vec<&'a [f64]>, ReferenceError> {
    let offs = arm_offsets(pair)?;
    check_vec(what, v, offs[offs.len() - 1])?;
    Ok(offs.windows(2).map(|w| &v[w[0]..w[1]]).collect())
}
