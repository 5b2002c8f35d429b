//! Independent reference for pairs on a moving base (SPEC.md §6): the base + arms tree
//! (Featherstone, *Rigid Body Dynamics Algorithms*: spatial vectors, §2; RNEA with a floating
//! root, §5.3 and §9.3; CRBA, §6.2), tip kinematics on the moving base, momentum, and the closed
//! chain's forward dynamics and inverse-dynamics control, each as ONE square linear system built
//! from the tree's equations of motion, the object's Newton–Euler and the rigid-grasp constraints
//! at acceleration level — deliberately without any of the closed-form or recursive tricks a
//! runtime would use, so that the runtime's moving-base layer can be tested against it.
//!
//! # Model
//! `PairModel::base` must be `Some` for the dynamics functions (they need the base's mass). Every
//! arm's `ArmModel::base_pose` is read as `base body <- base_link`, the base body frame having its
//! origin at the `[base]` body's CM; `BaseModel::lumped` is everything that moves rigidly with the
//! base (mass, CM, inertia about the CM, base frame); the arms' moving links are
//! `ArmModel::joints[k].body`. Gravity `PairModel::gravity` acts on the base, the links and the
//! object.
//!
//! # Coordinates and conventions
//! - Base state [`BaseState`]: `p_b` (world), `R_b` (world <- base), twist `v_b = [v; ω]`,
//!   world-aligned, `v` the velocity of the base frame origin (the `[base]` CM).
//! - Generalised velocity `ζ = [v_b; q̇_1; …; q̇_N]` (6 + N_tot). Its time derivative, the
//!   generalised acceleration, is `[v̇_b; q̈]` with the **classical** base acceleration
//!   `v̇_b = [d/dt v (world); ω̇]`. (The spatial acceleration of the base, at the point coinciding
//!   with the base CM, is `[v̇ − ω × v; ω̇]`.)
//! - Equations of motion (S eq. 4, SPEC.md §6):
//!   `[f_b; τ] = H [v̇_b; q̈] + c + Σ_i [X_iᵀ; J_iᵀ (arm i's rows)] f_ci`, with `f_b = [f; n]`
//!   the wrench applied to the base (moment about the base CM, world axes), `f_ci` the wrench
//!   by arm i **on the object** about tip i's origin (SPEC.md §1). `H` is the kinetic-energy
//!   matrix (`T = ½ ζᵀ H ζ`); `c` = [`tree_bias`] is the inverse dynamics at zero *classical*
//!   accelerations, gravity included. Because the coordinate is the classical acceleration, `c`
//!   contains the `ω × v` term: with `c_s` the bias for a zero *spatial* base acceleration,
//!   `c = c_s − H[:, 0..3] (ω × v)`.
//! - Tip twist `t_i = X_i v_b + J_i q̇_i`, `X_i = [[I, −S(p_i − p_b)], [0, I]]`; tip classical
//!   acceleration `ṫ_i = X_i v̇_b + J_i q̈_i + b_i`, with `b_i` ([`TipOnBase::jdqd`]) the tip's
//!   classical acceleration at `q̈ = 0`, `v̇_b = 0` (base twist and joint rates held constant).
//! - Planar pairs (`PairModel::planar`): everything is computed spatially and restricted to the
//!   task entries `(0, 1, 5)`: base twist/acceleration/wrench `[x, y, θ_z]`, `H` of size
//!   `3 + N_tot`, `X_i` 3×3. The base state must lie in the plane (`R_b = Rz(θ)`, twist entries
//!   2, 3, 4 zero, to 1e-12). Tip kinematics ([`tip_on_base`]) and momenta are always spatial.
//!
//! Files: [`spatial`] (spatial algebra), [`tree`] (the base + arms tree: kinematics, inverse
//! dynamics, CRBA, momentum, tips), [`closed`] (forward dynamics and control of the closed chain),
//! [`state`] (closure-consistent random states on a moving base).

pub mod closed;
pub mod spatial;
pub mod state;
pub mod tree;

pub use closed::{
    ControlCommand, MovingControl, MovingSolution, moving_control, moving_forward_dynamics,
};
pub use state::{MovingSampleOptions, MovingState, random_moving_state};
pub use tree::{
    Momentum, TipOnBase, tip_on_base, total_momentum, tree_bias, tree_inverse_dynamics,
    tree_mass_matrix, tree_momentum,
};

use super::ReferenceError;
use super::util::{PLANAR_ROWS, make_pose, pose_rot, pose_xyz};
use coopdyn_runtime::model::{ArmModel, BaseModel, PairModel, Pose};
use nalgebra::{DVector, Matrix3, Vector3, Vector6};
use std::vec::Vec;

/// State of the base: position and orientation in the world and twist `[v; ω]` (world-aligned,
/// `v` the velocity of the base frame origin = the `[base]` CM).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseState {
    /// `p_b`: the base frame origin in the world.
    pub p: [f64; 3],
    /// `R_b`: world <- base, row-major (as [`Pose::rot`]).
    pub rot: [[f64; 3]; 3],
    /// `v_b = [v; ω]`, always six entries (for planar pairs entries 2, 3, 4 must be zero).
    pub twist: [f64; 6],
}

impl BaseState {
    /// A base at `pose`, at rest.
    pub fn at_rest(pose: &Pose) -> Self {
        BaseState {
            p: pose.xyz,
            rot: pose.rot,
            twist: [0.0; 6],
        }
    }

    /// A base at `pose` with twist `twist`.
    pub fn new(pose: &Pose, twist: [f64; 6]) -> Self {
        BaseState {
            p: pose.xyz,
            rot: pose.rot,
            twist,
        }
    }

    /// A planar base: `p_b = [x, y, 0]`, `R_b = Rz(θ)`, twist `[v_x, v_y, 0, 0, 0, ω_z]` from
    /// `[v_x, v_y, ω_z]`.
    pub fn planar(x: f64, y: f64, theta: f64, twist: [f64; 3]) -> Self {
        let (s, c) = theta.sin_cos();
        BaseState {
            p: [x, y, 0.0],
            rot: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            twist: [twist[0], twist[1], 0.0, 0.0, 0.0, twist[2]],
        }
    }

    /// The base pose as a [`Pose`] (world <- base).
    pub fn pose(&self) -> Pose {
        Pose {
            rot: self.rot,
            xyz: self.p,
        }
    }

    /// The same pose with the twist set to zero.
    pub fn at_rest_here(&self) -> Self {
        BaseState {
            twist: [0.0; 6],
            ..*self
        }
    }

    /// `R_b` as a matrix.
    pub fn rot_matrix(&self) -> Matrix3<f64> {
        pose_rot(&self.pose())
    }

    /// `p_b` as a vector.
    pub fn position(&self) -> Vector3<f64> {
        pose_xyz(&self.pose())
    }

    /// `(v, ω)`.
    pub fn velocity(&self) -> (Vector3<f64>, Vector3<f64>) {
        let t = &self.twist;
        (
            Vector3::new(t[0], t[1], t[2]),
            Vector3::new(t[3], t[4], t[5]),
        )
    }
}

/// Task dimension k: 6, or 3 for planar pairs.
pub(crate) fn task_dim(pair: &PairModel) -> usize {
    if pair.planar { 3 } else { 6 }
}

/// The task entries of a spatial 6-vector: `0..6`, or [`PLANAR_ROWS`].
pub(crate) fn task_entries(planar: bool) -> &'static [usize] {
    if planar {
        &PLANAR_ROWS
    } else {
        &[0, 1, 2, 3, 4, 5]
    }
}

/// Indices of the task-space generalised coordinates among the spatial ones (`6 + N_tot`):
/// the base's task entries, then every joint.
pub(crate) fn generalised_entries(planar: bool, n_tot: usize) -> Vec<usize> {
    let mut out: Vec<usize> = task_entries(planar).to_vec();
    out.extend(6..6 + n_tot);
    out
}

/// Expand a task-space base vector (k entries) to the spatial 6 (zeros out of the plane).
pub(crate) fn spatial_of(planar: bool, x: &[f64]) -> Vector6<f64> {
    let mut out = Vector6::zeros();
    for (t, &row) in task_entries(planar).iter().enumerate() {
        out[row] = x[t];
    }
    out
}

/// Restrict a spatial 6-vector to the task entries.
pub(crate) fn task_of(planar: bool, v: &Vector6<f64>) -> DVector<f64> {
    let rows = task_entries(planar);
    DVector::from_fn(rows.len(), |i, _| v[rows[i]])
}

/// The pair's base model, or [`ReferenceError::BadModel`] when it has none.
pub(crate) fn require_base(pair: &PairModel) -> Result<&BaseModel, ReferenceError> {
    pair.base.as_ref().ok_or(ReferenceError::BadModel {
        what: "the moving-base reference needs PairModel::base (a [base] table)",
    })
}

/// Check a base state: finite, `R_b` orthonormal with determinant +1 (to 1e-9), and for planar
/// pairs in the plane (`R_b = Rz(θ)`, twist entries 2, 3, 4 zero, to 1e-12).
pub(crate) fn check_base_state(planar: bool, base: &BaseState) -> Result<(), ReferenceError> {
    let finite = base.p.iter().all(|x| x.is_finite())
        && base.rot.iter().flatten().all(|x| x.is_finite())
        && base.twist.iter().all(|x| x.is_finite());
    if !finite {
        return Err(ReferenceError::NonFinite { what: "base" });
    }
    let r = base.rot_matrix();
    let orth = (r.transpose() * r - Matrix3::identity()).amax();
    if orth > 1e-9 || (r.determinant() - 1.0).abs() > 1e-9 {
        return Err(ReferenceError::BadModel {
            what: "base.rot is not a rotation matrix",
        });
    }
    if planar {
        let off = [r[(0, 2)], r[(1, 2)], r[(2, 0)], r[(2, 1)], r[(2, 2)] - 1.0];
        let tw = &base.twist;
        if off.iter().any(|x| x.abs() > 1e-12)
            || [tw[2], tw[3], tw[4]].iter().any(|x| x.abs() > 1e-12)
        {
            return Err(ReferenceError::BadModel {
                what: "planar pair: the base state must lie in the plane (R_b = Rz(θ), twist [v_x, v_y, 0, 0, 0, ω_z])",
            });
        }
    }
    Ok(())
}

/// The arm as mounted in the world at the current base pose: `base_pose` replaced by
/// `world <- base_link = (world <- base) ∘ (base <- base_link)`, so that the fixed-base reference
/// functions ([`forward_kinematics`](super::forward_kinematics), [`jacobian`](super::jacobian()),
/// [`rnea`](super::rnea()), …) give world quantities for the arm on the base at `base` (the base
/// twist is ignored).
pub fn world_arm(arm: &ArmModel, base: &BaseState) -> ArmModel {
    let rb = base.rot_matrix();
    let pb = base.position();
    let r = rb * pose_rot(&arm.base_pose);
    let p = pb + rb * pose_xyz(&arm.base_pose);
    ArmModel {
        base_pose: make_pose(&r, &p),
        ..*arm
    }
}
