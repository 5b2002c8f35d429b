//! The frozen model: what the frontend (config + URDF) hands to the algorithms.
//!
//! Owned counterpart of `coopdyn_runtime::model` (which is the `&'static` form the emitter writes
//! out). Everything here is already resolved: the path `base_link -> tip_link`, fixed joints folded
//! into origins, off-path subtrees lumped into the path link they hang from, axes normalised.

use std::path::PathBuf;

pub use coopdyn_runtime::model::{BaseKind, Inertia, JointKind, Pose};

/// How the object wrench is split between the arms (pair.toml `[distribution]`, SPEC.md §2, §5);
/// the owned counterpart of `coopdyn_runtime::model::Distribution`.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    MasterSlave,
    /// One weight per arm, `c_i ≥ 0`, `Σ c_i = 1`.
    Weighted {
        c: Vec<f64>,
    },
    Orthogonal,
    NoSqueeze,
}

/// One actuated joint on an arm's path.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// Previous joint frame (or base_link) `<-` this joint frame at q = 0.
    pub origin: Pose,
    /// Unit axis, in this joint's frame.
    pub axis: [f64; 3],
    /// `(lower, upper)`; `None` for continuous joints.
    pub limits: Option<(f64, f64)>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    /// Lumped mass properties of the body this joint moves, in this joint's frame.
    pub body: Inertia,
}

/// One arm of the pair.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// The URDF this arm was read from (as given in pair.toml, resolved against its folder).
    pub urdf: PathBuf,
    pub base_link: String,
    pub tip_link: String,
    /// World `<-` base_link (base `<-` base_link on a moving base, [`Pair::base`]).
    pub base_pose: Pose,
    pub joints: Vec<Joint>,
    /// Last joint frame `<-` tip frame.
    pub tip: Pose,
    /// Tip frame `<-` object CM frame.
    pub grasp: Pose,
}

/// A moving base (pair.toml `[base]` of kind `free_floating` or `free_flying`, SPEC.md §6).
#[derive(Clone, Debug, PartialEq)]
pub struct Base {
    pub kind: BaseKind,
    /// The `[base]` body: mass, inertia about its CM (the base frame's origin), base frame.
    pub body: Inertia,
    /// The body plus every arm's links fixed to its base_link, lumped, base frame.
    pub lumped: Inertia,
    /// World `<-` base at `home`.
    pub pose: Pose,
}

/// A pair as read from `robots/<pair>/pair.toml`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    /// `[a-z0-9_]+`: the module and feature name.
    pub name: String,
    pub gravity: [f64; 3],
    pub planar: bool,
    /// N ≥ 2 arms, in pair.toml order (SPEC.md §5); the per-arm algorithms and emitters iterate
    /// over this, the object kernels take every arm's grasp.
    pub arms: Vec<Arm>,
    /// Object mass properties in the object CM frame (`com` = 0).
    pub object: Inertia,
    pub distribution: Distribution,
    /// Σ N_i joint positions (arm 1's, then arm 2's, …) where the chain closes.
    pub home: Option<Vec<f64>>,
    /// The moving base; with one, every arm's `base_pose` is `base <- base_link`.
    pub base: Option<Base>,
    /// The pair.toml path.
    pub config_path: PathBuf,
    /// Every file the model was built from (pair.toml first, then the distinct URDFs), for
    /// `rerun-if-changed` and the input hash stamped into the generated code.
    pub inputs: Vec<PathBuf>,
}

impl Pair {
    /// Task-space dimension: 6, or 3 when planar.
    pub fn task_dim(&self) -> usize {
        if self.planar { 3 } else { 6 }
    }
}
