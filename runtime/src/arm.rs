//! The typed, fixed-size interface of one generated arm: what generic fixed-size code (the
//! closed-chain layer, the simulator) is written against. Every generated `armN::Kernels`
//! implements [`Arm<N>`] by calling its straight-line kernels.

use crate::model::ArmModel;

pub mod jacobian_rate;

/// Tip pose, Jacobian and bias acceleration at one state (the quantities a tick needs together).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipKinematics<const N: usize> {
    /// Tip origin, world frame (m).
    pub p: [f64; 3],
    /// World `<-` tip rotation.
    pub rot: [[f64; 3]; 3],
    /// `J` (6×N), rows `[v; ω]`, world-aligned, at the tip origin.
    pub jacobian: [[f64; N]; 6],
    /// `J̇ q̇` (classical, `[a; α]`).
    pub jacobian_dot_qd: [f64; 6],
}

/// `sin q_k`, `cos q_k` of every joint, computed once per tick and shared by the `_trig` kernels
/// (prismatic entries are 0 and 1 and unused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig<const N: usize> {
    pub sin: [f64; N],
    pub cos: [f64; N],
}

/// Per-arm kernels at fixed size `N` (SPEC.md §1). Pure functions of their arguments: they never
/// fail; non-finite inputs give non-finite outputs, which callers (the tick) check.
pub trait Arm<const N: usize> {
    /// The resolved chain.
    const MODEL: ArmModel;
    /// Tip position and rotation (world <- tip).
    fn tip_pose(q: &[f64; N]) -> ([f64; 3], [[f64; 3]; 3]);
    /// `J` (6×N).
    fn jacobian(q: &[f64; N]) -> [[f64; N]; 6];
    /// `J̇` (6×N), the time derivative of `J` along `q̇`.
    fn jacobian_dot(q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; 6];
    /// `J̇ q̇` (6).
    fn jacobian_dot_qd(q: &[f64; N], qd: &[f64; N]) -> [f64; 6];
    /// `D(q)` (N×N).
    fn mass_matrix(q: &[f64; N]) -> [[f64; N]; N];
    /// `C(q, q̇)` (N): Coriolis, centrifugal and gravity.
    fn bias(q: &[f64; N], qd: &[f64; N]) -> [f64; N];
    /// `τ = D q̈ + C`.
    fn inverse_dynamics(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N];
    /// Tip pose, `J` and `J̇ q̇` together, sharing the forward kinematics.
    fn tip_kinematics(q: &[f64; N], qd: &[f64; N]) -> TipKinematics<N>;

    /// `(sin q_k, cos q_k)` for the `_trig` kernels.
    fn trig(q: &[f64; N]) -> Trig<N> {
        Trig {
            sin: q.map(libm::sin),
            cos: q.map(libm::cos),
        }
    }
    /// [`Arm::tip_kinematics`] with the joints' trigonometry given.
    fn tip_kinematics_trig(q: &[f64; N], _t: &Trig<N>, qd: &[f64; N]) -> TipKinematics<N> {
        Self::tip_kinematics(q, qd)
    }
    /// [`Arm::mass_matrix`] with the joints' trigonometry given.
    fn mass_matrix_trig(q: &[f64; N], _t: &Trig<N>) -> [[f64; N]; N] {
        Self::mass_matrix(q)
    }
    /// [`Arm::bias`] with the joints' trigonometry given.
    fn bias_trig(q: &[f64; N], _t: &Trig<N>, qd: &[f64; N]) -> [f64; N] {
        Self::bias(q, qd)
    }
    /// [`Arm::inverse_dynamics`] with the joints' trigonometry given.
    fn inverse_dynamics_trig(
        q: &[f64; N],
        _t: &Trig<N>,
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> [f64; N] {
        Self::inverse_dynamics(q, qd, qdd)
    }

    /// Identity of the base-frame kernels this arm's kernels are built on (generated arms: a hash
    /// of their chain module's text; 0: none). Two arms with the same nonzero value differ only in
    /// their mounts, so [`Arm::tip_kinematics_x2`] and [`Arm::inverse_dynamics_x2`] run them in
    /// the two lanes of one kernel ([`crate::lanes`]).
    const CHAIN: u64 = 0;
    /// Identity of the inverse dynamics from the first joint on that this arm shares with arms of
    /// other chains (generated arms alone in their chain on a fixed base, when another arm's
    /// chain differs from theirs only in the first joint's origin on the base link: a hash of the
    /// shared `dynamicsK` kernel's text; 0: none). Two arms with the same nonzero value run their
    /// inverse dynamics in the two lanes of that kernel ([`Arm::inverse_dynamics_x2`]).
    const DYNAMICS: u64 = 0;
    /// The root acceleration those shared dynamics take for this arm: gravity's opposite in the
    /// axes of the first joint's origin (m/s²).
    const ROOT_ACCELERATION: [f64; 3] = [0.0; 3];
    /// Takes tip kinematics from the chain's base frame to this arm's world frame, in place: the
    /// mount step [`Arm::tip_kinematics_trig`] applies after the chain's kernel (the identity for
    /// an arm without a chain, `CHAIN = 0`).
    fn mount_tip_kinematics(_kin: &mut TipKinematics<N>) {}
    /// [`Arm::trig`] and [`Arm::tip_kinematics_trig`] of this arm at `(q[0], q̇[0])` and of arm `B`
    /// at `(q[1], q̇[1])`. Generated arms run both in the two lanes of their chain's
    /// `tip_kinematics_trig_x2` when `B` shares the chain (the joints' sines and cosines from
    /// [`crate::lanes::trig::sincos`], libm's to rounding; the kinematics bit for bit the scalar
    /// kernels' on them); by default the two calls one after the other
    /// ([`crate::lanes::tip_kinematics_one_by_one`]).
    fn tip_kinematics_x2<B: Arm<N>>(
        q: [&[f64; N]; 2],
        qd: [&[f64; N]; 2],
    ) -> [(Trig<N>, TipKinematics<N>); 2]
    where
        Self: Sized,
    {
        crate::lanes::tip_kinematics_one_by_one::<Self, B, N>(q, qd)
    }
    /// [`Arm::inverse_dynamics_trig`] of this arm (entry 0 of every argument) and of arm `B`
    /// (entry 1): in the lanes of the chain's `inverse_dynamics_trig_x2` when `B` shares it, as
    /// [`Arm::tip_kinematics_x2`] (bit for bit), or of the shared `dynamicsK` kernel when `B` has
    /// this arm's [`Arm::DYNAMICS`] (to rounding).
    fn inverse_dynamics_x2<B: Arm<N>>(
        q: [&[f64; N]; 2],
        t: [&Trig<N>; 2],
        qd: [&[f64; N]; 2],
        qdd: [&[f64; N]; 2],
    ) -> [[f64; N]; 2]
    where
        Self: Sized,
    {
        crate::lanes::inverse_dynamics_one_by_one::<Self, B, N>(q, t, qd, qdd)
    }
}

/// The motion of a moving base in its own frame (SPEC.md §6), what [`FloatingArm`]'s kernels take:
/// base axes, at the base origin (its CM).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseMotion {
    /// Angular velocity.
    pub w: [f64; 3],
    /// Angular acceleration.
    pub wd: [f64; 3],
    /// Classical acceleration of the base origin minus gravity, `v̇ − g`.
    pub a: [f64; 3],
}

/// An arm's coupling with its moving base ([`FloatingArm::base_coupling_trig`]), base axes, about
/// the base origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseCoupling<const N: usize> {
    /// `H_bq` (6×N): column `k` is the momentum `[p; L]` of the bodies `k..N` per unit `q̇_k`.
    pub momentum: [[f64; N]; 6],
    /// First moment `h = m c` of all the arm's moving bodies (mass [`FloatingArm::MOVING_MASS`]).
    pub first_moment: [f64; 3],
    /// Their rotational inertia about the base origin.
    pub inertia: [[f64; 3]; 3],
    /// The arm's joint-space inertia `D(q)` (N×N, the joint block `H_qq`; equal to
    /// [`Arm::mass_matrix`] to rounding, computed from the same composites as `momentum`).
    pub mass_matrix: [[f64; N]; N],
}

/// The kernels of an arm on a moving base (generated for pairs with a moving `[base]`): the
/// arm's [`Arm`] kernels are then in the base body frame, and these add the base's motion.
pub trait FloatingArm<const N: usize>: Arm<N> {
    /// Mass of the moving bodies (everything beyond the first joint).
    const MOVING_MASS: f64;
    /// Joint torques and the wrench `[f; n]` the base applies to the moving bodies (base axes,
    /// about the base origin), for the base motion `base` and `(q, q̇, q̈)`; no contact wrench.
    fn floating_inverse_dynamics_trig(
        q: &[f64; N],
        t: &Trig<N>,
        qd: &[f64; N],
        qdd: &[f64; N],
        base: &BaseMotion,
    ) -> ([f64; N], [f64; 6]);
    /// The momentum columns `H_bq`, the composite inertia of the moving bodies and `D(q)`.
    fn base_coupling_trig(q: &[f64; N], t: &Trig<N>) -> BaseCoupling<N>;
}
