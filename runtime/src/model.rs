//! Plain-data description of a resolved arm chain, as the generator emits it (`MODEL` constants).
//!
//! This is the *frozen* model after URDF reading, path extraction and inertia lumping (SPEC.md §1):
//! the generated kernels have these numbers baked in as literals; the generic reference
//! implementation (`reference`, `std` feature) interprets them numerically.

/// A rigid transform `parent <- child`: `p_parent = rot * p_child + xyz`. `rot` is row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub rot: [[f64; 3]; 3],
    pub xyz: [f64; 3],
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        xyz: [0.0; 3],
    };
}

/// Mass properties of a rigid body: mass, centre of mass and rotational inertia about the centre of
/// mass, both expressed in the body's own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    pub mass: f64,
    pub com: [f64; 3],
    /// Symmetric 3x3, row-major, about `com`, axes of the body frame.
    pub inertia: [[f64; 3]; 3],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation by `q` (rad) about `axis` (URDF `revolute` and `continuous`).
    Revolute,
    /// Translation by `q` (m) along `axis`.
    Prismatic,
}

/// One actuated joint on the path `base_link -> tip_link`, with the lumped body it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointModel {
    /// The URDF joint name.
    pub name: &'static str,
    pub kind: JointKind,
    /// Previous joint frame (or `base_link` for the first joint) `<-` this joint's frame at `q = 0`.
    /// Fixed joints between two actuated joints are folded in.
    pub origin: Pose,
    /// Unit joint axis in this joint's frame.
    pub axis: [f64; 3],
    /// Position limits `(lower, upper)`; `None` for continuous joints.
    pub limits: Option<(f64, f64)>,
    /// Effort limit (N or N·m) from the URDF `<limit effort>`; `None` when absent.
    pub effort: Option<f64>,
    /// Velocity limit from the URDF `<limit velocity>`; `None` when absent.
    pub velocity: Option<f64>,
    /// Lumped mass properties of everything rigidly attached to this joint's child link, in this
    /// joint's frame (the child link frame).
    pub body: Inertia,
}

/// A resolved serial chain from a fixed base to the contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmModel {
    /// The URDF base link and tip link names.
    pub base_link: &'static str,
    pub tip_link: &'static str,
    /// World `<-` base_link; on a moving base ([`PairModel::base`]) base body `<-` base_link.
    pub base_pose: Pose,
    /// Actuated joints, root to tip.
    pub joints: &'static [JointModel],
    /// Last joint frame `<-` tip frame (fixed joints after the last actuated joint folded in).
    pub tip: Pose,
    /// Tip frame `<-` object CM frame (pair.toml `grasp`).
    pub grasp: Pose,
}

impl ArmModel {
    /// Number of actuated joints.
    pub const fn dof(&self) -> usize {
        self.joints.len()
    }
}

/// How the object wrench is split between the arms (pair.toml `[distribution]`, SPEC.md §2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distribution {
    MasterSlave,
    /// `c_i` ≥ 0, one per arm, `Σ c_i = 1`.
    Weighted {
        c: &'static [f64],
    },
    Orthogonal,
    NoSqueeze,
}

/// How the platform the arms are mounted on moves (pair.toml `[base] kind`, SPEC.md §6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseKind {
    /// Welded to the world (a pair.toml `kind = "fixed"` is folded into the arms' mounts; the
    /// moving-base layer also runs a moving pair with its base held still).
    Fixed,
    /// Free, no applied wrench (`f_b = 0`): its motion follows from the arms'.
    FreeFloating,
    /// Free, driven by an applied wrench `f_b` (thrusters), an input of the dynamics and an
    /// output of the controller.
    FreeFlying,
}

impl BaseKind {
    /// The pair.toml spelling (`"free_floating"`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            BaseKind::Fixed => "fixed",
            BaseKind::FreeFloating => "free_floating",
            BaseKind::FreeFlying => "free_flying",
        }
    }
}

/// The moving platform of a pair with a pair.toml `[base]` of kind `free_floating` or
/// `free_flying` (SPEC.md §6). The base body frame has its origin at the `[base]` body's CM; the
/// arms' `base_pose` are `base body <- base_link`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseModel {
    pub kind: BaseKind,
    /// The `[base]` body as given: mass and inertia about its CM (`com` is zero), base frame.
    pub body: Inertia,
    /// What moves rigidly with the base: the `[base]` body plus every arm's links above its first
    /// path joint (its base_link and what is fixed to it), lumped, in the base frame (`com` is
    /// then generally off the origin).
    pub lumped: Inertia,
    /// World `<-` base at `home` (pair.toml `[base] pose`): where the simulator starts.
    pub pose: Pose,
}

/// The whole set of arms holding one object: the arms (N ≥ 2, in pair.toml order), the object,
/// gravity, and for a moving platform its base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairModel {
    pub name: &'static str,
    pub gravity: [f64; 3],
    /// Task space `[v_x, v_y, ω_z]` instead of the spatial `[v; ω]` (SPEC.md §4).
    pub planar: bool,
    pub arms: &'static [ArmModel],
    /// Object mass properties in the object CM frame (`com` is zero).
    pub object: Inertia,
    pub distribution: Distribution,
    /// Joint positions (arm 1's, then arm 2's, …) where the chain closes, if pair.toml gives one.
    pub home: Option<&'static [f64]>,
    /// The moving base (`None`: the arms are mounted on the world, `ArmModel::base_pose` is
    /// `world <- base_link`; `Some`: it is `base body <- base_link`).
    pub base: Option<BaseModel>,
}
