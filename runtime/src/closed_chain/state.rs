//! The full state of the paper form: the tick's state ([`TickState`]: the arms, the object's pose
//! and twist, the closure errors, the status) plus the dense distribution blocks and their rates,
//! `K_c`, `Λ` and `[−m g; ω × K_c ω]`.

use super::arm_set::{ArmAt, ArmSet, ArmVisitor};
use super::arm_state::ArmState;
use super::distribution::{DistributionBlocks, distribution, effective_r};
use super::linalg::{expand_vec, mat3};
use super::status::{Config, Status};
use super::tick::TickState;
use super::{ClosedChain, Pair};
use crate::arm::Arm;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// How far the state is from closing the chain: the worst arm against arm 1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosureErrors {
    /// `|p_ok − p_o1|` (m): object CM position predicted by arm k minus arm 1's (planar: x, y).
    pub position: f64,
    /// Angle of `R_ok R_o1ᵀ` (rad), `asin` of its skew part (exact up to π/2, saturating beyond;
    /// planar: the z component).
    pub rotation: f64,
    /// `|A q̇|∞`: velocity closure.
    pub velocity: f64,
}

/// Everything computed once per state for the paper form. See the module docs of
/// [`closed_chain`](super) for frames.
pub struct State<P: Pair<M, NA>, const M: usize, const NA: usize> {
    /// The tick's state: arms, object kinematics, closure errors, status.
    pub tick: TickState<P, M, NA>,
    /// `r_i = R_tip,i · grasp_i.xyz` (tip i → object CM, world).
    pub r: [Vector3<f64>; NA],
    /// Object CM position, from arm 1 (`p_tip,1 + r_1`).
    pub p_o: Vector3<f64>,
    /// Object orientation `R_o = R_tip,1 · grasp_1.rot` (world ← object).
    pub rot_o: Matrix3<f64>,
    /// Object inertia about its CM in world axes `K_c = R_o K R_oᵀ`.
    pub k_c: Matrix3<f64>,
    /// Object twist `ẋ_c = Φᵀ J q̇` (task coordinates, U eq. 36).
    pub nu_obj: SVector<f64, M>,
    /// Object angular velocity (world; `(0, 0, ω_z)` for planar pairs).
    pub omega: Vector3<f64>,
    /// `L`, `Ψ`, `M`, `Φ`, `Ψ̇`, `Φ̇`.
    pub dist: DistributionBlocks<M, NA>,
    /// `Λ = blkdiag(m I, K_c)` restricted to the task coordinates.
    pub lambda: SMatrix<f64, M, M>,
    /// `[−m g; ω × K_c ω]` (task coordinates): `Y = Λ ẍ_c + y_bias`.
    pub y_bias: SVector<f64, M>,
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Clone for State<P, M, NA> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Copy for State<P, M, NA> {}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> core::fmt::Debug for State<P, M, NA> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("State")
            .field("tick", &self.tick)
            .field("r", &self.r)
            .field("dist", &self.dist)
            .field("lambda", &self.lambda)
            .field("y_bias", &self.y_bias)
            .finish()
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> State<P, M, NA> {
    /// The flags raised while computing the state.
    pub fn status(&self) -> Status {
        self.tick.status
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// Compute the [`State`] at joint positions `q` and velocities `qd` (the arms' joints stacked
    /// in pair.toml order): the tick's state ([`Self::tick_state`]) plus the dense distribution
    /// blocks and their rates, `K_c`, `Λ` and `[−m g; ω × K_c ω]`.
    pub fn state(q: &P::Joints, qd: &P::Joints, cfg: &Config) -> State<P, M, NA> {
        Self::state_of(Self::tick_state(q, qd, cfg))
    }

    /// The [`State`] around an already computed tick state (the moving-base layer's, whose tips
    /// are on the moving base).
    pub fn state_of(tick: TickState<P, M, NA>) -> State<P, M, NA> {
        let model = &P::MODEL;
        let planar = model.planar;
        let r = tick.object.r.map(Vector3::from);
        let p_o = Vector3::from(tick.object.p_o);
        let rot_o = Matrix3::from_fn(|i, j| tick.object.rot_o[i][j]);
        let k_c = rot_o * mat3(&model.object.inertia) * rot_o.transpose();
        let nu_obj = tick.object.nu_obj;
        let w6 = expand_vec(&nu_obj);
        let omega = Vector3::new(w6[3], w6[4], w6[5]);
        let dist = distribution::<M, NA>(
            &model.distribution,
            &effective_r(&r, planar),
            &omega,
            planar,
        );

        let m = model.object.mass;
        let mut lam6 = nalgebra::Matrix6::<f64>::zeros();
        lam6.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        lam6.fixed_view_mut::<3, 3>(3, 3).copy_from(&k_c);
        let lambda = super::linalg::restrict::<M>(&lam6);
        let gyro = omega.cross(&(k_c * omega));
        let grav = model.gravity;
        let yb6 = Vector6::new(
            -m * grav[0],
            -m * grav[1],
            -m * grav[2],
            gyro[0],
            gyro[1],
            gyro[2],
        );
        let y_bias = super::linalg::restrict_vec::<M>(&yb6);
        State {
            tick,
            r,
            p_o,
            rot_o,
            k_c,
            nu_obj,
            omega,
            dist,
            lambda,
            y_bias,
        }
    }
}

/// The per-arm conditioning flags, and which make the state unusable.
struct Assess {
    status: Status,
    fatal: bool,
}

impl<const M: usize> ArmVisitor<M> for Assess {
    #[inline(always)]
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        state: &ArmState<N, M, K>,
    ) {
        if state.singular {
            self.status |= Status::arm_singular(at.index);
        }
        if state.ill_conditioned {
            self.status |= Status::arm_ill_conditioned(at.index);
        }
        if state.damped() {
            self.status |= Status::DAMPED;
        } else {
            self.fatal |= state.singular || state.ill_conditioned;
        }
    }
}

/// The tick's status from the per-arm conditioning, the closure errors and what `status` already
/// holds (non-finite input, joint limits): singular or ill-conditioned arms without the damped
/// fallback, non-finite input, and (with `cfg.closure_fatal`) a violated closure are fatal.
pub(super) fn assess<P: Pair<M, NA>, const M: usize, const NA: usize>(
    status: Status,
    arms: &<P::Arms as ArmSet<M, NA>>::States,
    closure: &ClosureErrors,
    cfg: &Config,
) -> Status {
    let mut a = Assess {
        fatal: status.contains(Status::NON_FINITE_INPUT),
        status,
    };
    <P::Arms as ArmSet<M, NA>>::for_each(arms, &mut a);
    let mut status = a.status;
    let pos_bad =
        !(closure.position <= cfg.closure_pos_tol && closure.rotation <= cfg.closure_rot_tol);
    let vel_bad = !(closure.velocity <= cfg.closure_vel_tol);
    if pos_bad {
        status |= Status::CLOSURE_POSITION;
    }
    if vel_bad {
        status |= Status::CLOSURE_VELOCITY;
    }
    if a.fatal || (cfg.closure_fatal && (pos_bad || vel_bad)) {
        status |= Status::FATAL;
    }
    status
}
