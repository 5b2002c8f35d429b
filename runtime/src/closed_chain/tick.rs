//! The tick's own, lean state and control law: only what the inverse-dynamics form of SPEC.md §3
//! needs (both arms' tip kinematics and Jacobian factors, the object's pose and twist from
//! [`PairConsts::object_kinematics`], the closure residuals), none of the closed-chain matrices or
//! dense distribution blocks of [`State`](super::State). Generated pairs supply the object side
//! as straight-line kernels; `tick` and `track_tick` run on this path, and agree with
//! `tick_with_state` / `control_id` on the full state to rounding (tested).

use super::arm_state::ArmState;
use super::bounds::all_finite;
use super::object::{ObjectKinematics, TipStates};
use super::state::{ClosureErrors, assess};
use super::status::{Config, Status};
use super::tracking::{Gains, ObjectAt, ObjectReference, TrackingState, inputs_finite};
use super::{ClosedChain, PairConsts};
use crate::arm::Arm;
use nalgebra::{Matrix3, SVector, Vector3};

/// What one tick computes from `(q, q̇)`.
#[derive(Clone, Copy, Debug)]
pub struct TickState<
    const N1: usize,
    const N2: usize,
    const M: usize,
    const K1: usize,
    const K2: usize,
> {
    pub arm1: ArmState<N1, M, K1>,
    pub arm2: ArmState<N2, M, K2>,
    pub object: ObjectKinematics<M>,
    pub closure: ClosureErrors,
    pub status: Status,
}

impl<const N1: usize, const N2: usize, const M: usize, const K1: usize, const K2: usize>
    TickState<N1, N2, M, K1, K2>
{
    /// Nothing computed yet (filled by `ClosedChain::tick_state_in`).
    pub const EMPTY: Self = TickState {
        arm1: ArmState::EMPTY,
        arm2: ArmState::EMPTY,
        object: ObjectKinematics::ZERO,
        closure: ClosureErrors {
            position: 0.0,
            rotation: 0.0,
            velocity: 0.0,
        },
        status: Status::OK,
    };
}

impl<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
> ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>
where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    /// The tick's state at `(q, q̇)` (arm 1 then arm 2), with the same status rules as
    /// [`Self::state`].
    #[inline(always)]
    pub fn tick_state(
        q: &[f64; N12],
        qd: &[f64; N12],
        cfg: &Config,
    ) -> TickState<N1, N2, M, K1, K2> {
        let mut ts = TickState::EMPTY;
        Self::tick_state_in(q, qd, cfg, &mut ts);
        ts
    }

    /// [`Self::tick_state`] into `ts` (every field overwritten; no kilobyte-sized moves).
    #[inline(always)]
    pub fn tick_state_in(
        q: &[f64; N12],
        qd: &[f64; N12],
        cfg: &Config,
        ts: &mut TickState<N1, N2, M, K1, K2>,
    ) {
        let () = Self::CHECK;
        let mut status = Status::OK;
        if !all_finite(&[q, qd]) {
            status |= Status::NON_FINITE_INPUT;
        }
        let (q1, q2) = Self::split(q);
        let (qd1, qd2) = Self::split(qd);
        if Self::BOUNDS.beyond_limits(q) {
            status |= Status::JOINT_LIMIT;
        }
        // The null-space rates last (see `ArmState::update_factors`).
        ts.arm1.update_factors::<A1>(&q1, &qd1, cfg);
        ts.arm2.update_factors::<A2>(&q2, &qd2, cfg);
        let (arm1, arm2) = (&ts.arm1, &ts.arm2);
        let object = P::object_kinematics(&TipStates {
            p: [&arm1.p, &arm2.p],
            rot: [&arm1.rot, &arm2.rot],
            twist: [&arm1.twist, &arm2.twist],
        });
        let (dp, dr) = (object.closure_dp, object.closure_rot);
        let sin_angle = |v: f64| libm::asin(v.min(1.0));
        let closure = if P::MODEL.planar {
            ClosureErrors {
                position: libm::hypot(dp[0], dp[1]),
                rotation: sin_angle(dr[2].abs()),
                velocity: object.a_qd.amax(),
            }
        } else {
            ClosureErrors {
                position: libm::sqrt(dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]),
                rotation: sin_angle(libm::sqrt(dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2])),
                velocity: object.a_qd.amax(),
            }
        };
        ts.status = assess(status, arm1, arm2, &closure, cfg);
        ts.arm1.update_null_rate();
        ts.arm2.update_null_rate();
        ts.object = object;
        ts.closure = closure;
    }

    /// The inverse-dynamics control law on the tick's state (as [`Self::control_id`]):
    /// `J_i q̈_i = acc_i` solved with the arm's LU factors (plus `Z_i(τ_p,null − Ẇ_i q̇_i)` for
    /// redundant arms), `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci`, with `acc_i`, `f_ci` from
    /// [`PairConsts::object_wrenches`].
    pub fn control_tick(
        ts: &TickState<N1, N2, M, K1, K2>,
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, M>,
    ) -> SVector<f64, N12> {
        let xdd = SVector::<f64, M>::from_fn(|i, _| tau_p[i]);
        let w = P::object_wrenches(&ts.object, &xdd, tau_f, [&ts.arm1.jdqd, &ts.arm2.jdqd]);
        Self::joint_torques(&ts.arm1, &ts.arm2, &w.acc, &w.f, tau_p)
    }

    /// The joint side of the inverse-dynamics form, shared by [`Self::control_tick`] and
    /// [`Self::control_id`]: `J_i q̈_i = acc_i` (+ `Z_i(τ_p,null,i − Ẇ_i q̇_i)` for redundant arms),
    /// `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci`.
    pub(crate) fn joint_torques(
        arm1: &ArmState<N1, M, K1>,
        arm2: &ArmState<N2, M, K2>,
        acc: &[SVector<f64, M>; 2],
        f: &[SVector<f64, M>; 2],
        tau_p: &SVector<f64, NR>,
    ) -> SVector<f64, N12> {
        // Null-space motion Z_i ξ_i, ξ_i = τ_p,null,i − Ẇ_i q̇_i (nothing for K_i = 0).
        let xi1 = SVector::<f64, K1>::from_fn(|i, _| tau_p[M + i] - arm1.wdot_qd[i]);
        let xi2 = SVector::<f64, K2>::from_fn(|i, _| tau_p[M + K1 + i] - arm2.wdot_qd[i]);
        let qdd1 = arm1.task_and_null_accel(&acc[0], &xi1);
        let qdd2 = arm2.task_and_null_accel(&acc[1], &xi2);
        let id1 = A1::inverse_dynamics_trig(
            &arm1.q,
            &arm1.trig,
            &arm1.qd,
            &core::array::from_fn(|i| qdd1[i]),
        );
        let id2 = A2::inverse_dynamics_trig(
            &arm2.q,
            &arm2.trig,
            &arm2.qd,
            &core::array::from_fn(|i| qdd2[i]),
        );
        let t1 = arm1.j.transpose() * f[0];
        let t2 = arm2.j.transpose() * f[1];
        SVector::from_fn(|r, _| {
            if r < N1 {
                id1[r] + t1[r]
            } else {
                id2[r - N1] + t2[r - N1]
            }
        })
    }

    /// THE tick: [`Self::tick_state`] then [`Self::control_tick`]. Writes the torque into `tau`
    /// (arm 1 then arm 2) and returns the status. On a fatal status (non-finite input, singular
    /// or ill-conditioned Jacobian without the damped fallback, closure violated when
    /// `cfg.closure_fatal`, non-finite output) `tau` holds the safe value of `cfg.safe_output`.
    pub fn tick(
        q: &[f64; N12],
        qd: &[f64; N12],
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, M>,
        cfg: &Config,
        tau: &mut [f64; N12],
    ) -> Status {
        let mut ts = TickState::EMPTY;
        Self::tick_state_in(q, qd, cfg, &mut ts);
        let status = ts.status | Self::command_status(tau_p, tau_f);
        Self::output(status, cfg, tau, || Self::control_tick(&ts, tau_p, tau_f))
    }

    /// Firmware-loop tick with tracking: [`Self::tick_state`], the tracking law of
    /// [`Self::tracking_command`], then [`Self::control_tick`]; the torque goes to `tau` (safe value
    /// on a fatal status).
    #[allow(clippy::too_many_arguments)]
    pub fn track_tick(
        q: &[f64; N12],
        qd: &[f64; N12],
        reference: &ObjectReference<M>,
        eps_desired: &SVector<f64, M>,
        eps_measured: Option<&SVector<f64, M>>,
        gains: &Gains<M>,
        dt: f64,
        tracking: &mut TrackingState<M>,
        cfg: &Config,
        tau: &mut [f64; N12],
    ) -> Status {
        let mut ts = TickState::EMPTY;
        Self::tick_state_in(q, qd, cfg, &mut ts);
        if ts.status.is_fatal() {
            Self::write_safe(cfg, tau);
            // The tracking inputs are not used (the integrator is left alone), but a non-finite
            // one is still reported.
            if !inputs_finite(reference, eps_desired, eps_measured, gains, dt) {
                return ts.status | Status::NON_FINITE_INPUT;
            }
            return ts.status;
        }
        let p_o = Vector3::from(ts.object.p_o);
        let rot_o = Matrix3::from_fn(|i, j| ts.object.rot_o[i][j]);
        let object = ObjectAt {
            p_o: &p_o,
            rot_o: &rot_o,
            nu_obj: &ts.object.nu_obj,
        };
        let (tau_p, tau_f, st) = Self::tracking_core(
            &object,
            &ts.arm1,
            &ts.arm2,
            reference,
            eps_desired,
            eps_measured,
            gains,
            dt,
            tracking,
        );
        Self::output(ts.status | st, cfg, tau, || {
            Self::control_tick(&ts, &tau_p, &tau_f)
        })
    }
}
