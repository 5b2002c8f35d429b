//! The tick's own, lean state and control law: only what the inverse-dynamics form of SPEC.md §3
//! needs (every arm's tip kinematics and Jacobian factors, the object's pose and twist from
//! [`Pair::object_kinematics`], the closure residuals), none of the closed-chain matrices or
//! dense distribution blocks of [`State`](super::State). Generated pairs supply the object side
//! as straight-line kernels; `tick` and `track_tick` run on this path, and agree with
//! `tick_with_state` / `control_id` on the full state to rounding (tested).

use super::arm_set::{ArmAt, ArmSet, ArmVisitorMut};
use super::arm_state::{ArmState, TipState};
use super::bounds::all_finite;
use super::control::joint_torques;
use super::flat::{Flat, segment};
use super::object::ObjectKinematics;
use super::state::{ClosureErrors, assess};
use super::status::{Config, Status};
use super::tracking::{Gains, ObjectAt, ObjectReference, TrackingState, inputs_finite};
use super::{ClosedChain, Pair};
use crate::arm::{Arm, TipKinematics, Trig};
use nalgebra::{Matrix3, Vector3};

/// What one tick computes from `(q, q̇)`.
pub struct TickState<P: Pair<M, NA>, const M: usize, const NA: usize> {
    /// Every arm's state (a tuple, pair.toml order).
    pub arms: <P::Arms as ArmSet<M, NA>>::States,
    /// The object's pose and twist, the closure residuals.
    pub object: ObjectKinematics<M, NA>,
    /// How far the state is from closing the chain.
    pub closure: ClosureErrors,
    /// Flags raised while computing the state.
    pub status: Status,
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Clone for TickState<P, M, NA> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Copy for TickState<P, M, NA> {}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> core::fmt::Debug for TickState<P, M, NA> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("TickState")
            .field("arms", &self.arms)
            .field("object", &self.object)
            .field("closure", &self.closure)
            .field("status", &self.status)
            .finish()
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> TickState<P, M, NA> {
    /// Nothing computed yet (filled by `ClosedChain::tick_state_in`).
    pub const EMPTY: Self = TickState {
        arms: <P::Arms as ArmSet<M, NA>>::EMPTY,
        object: ObjectKinematics::ZERO,
        closure: ClosureErrors {
            position: 0.0,
            rotation: 0.0,
            velocity: 0.0,
        },
        status: Status::OK,
    };
}

/// Where the tick puts each arm's tip: nothing to do on a fixed base (`()`); on a moving one the
/// base's pose and twist (`moving_base::BaseFrame`).
pub(crate) trait Placement {
    /// Rewrite an arm's tip kinematics into the world frame before anything reads them.
    #[inline(always)]
    fn place<const N: usize>(&self, _kin: &mut TipKinematics<N>, _qd: &[f64; N]) {}
    /// Complete the tip's state after the factorisation (the base's share of the twist).
    #[inline(always)]
    fn finish<const M: usize>(&self, _tip: &mut TipState<M>) {}
}

impl Placement for () {}

/// Every arm's tip kinematics (two arms of one chain in lanes), placed by `placement`, and its
/// factorisation ([`ArmState::update_factors_from`]).
struct UpdateFactors<'a, Pl> {
    q: &'a [f64],
    qd: &'a [f64],
    cfg: &'a Config,
    placement: &'a Pl,
}

impl<Pl: Placement> UpdateFactors<'_, Pl> {
    #[inline(always)]
    fn factor<const N: usize, const M: usize, const K: usize>(
        &self,
        state: &mut ArmState<N, M, K>,
        (q, qd): (&[f64; N], &[f64; N]),
        trig: Trig<N>,
        kin: TipKinematics<N>,
    ) {
        let placement = self.placement;
        state.update_factors_from(q, qd, trig, kin, self.cfg, |k| placement.place(k, qd));
        placement.finish(&mut state.tip);
    }
}

impl<const M: usize, Pl: Placement> ArmVisitorMut<M> for UpdateFactors<'_, Pl> {
    #[inline(always)]
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        state: &mut ArmState<N, M, K>,
    ) {
        let q = segment::<N>(self.q, at.joints);
        let qd = segment::<N>(self.qd, at.joints);
        // The joints' sines and cosines in lanes, two at a time (libm's to rounding).
        let trig = crate::lanes::joint_trig_one::<A, N>(&q);
        let kin = A::tip_kinematics_trig(&q, &trig, &qd);
        self.factor(state, (&q, &qd), trig, kin);
    }

    /// Both arms' tip kinematics in lanes ([`Arm::tip_kinematics_x2`]; arms of two chains: only
    /// their trigonometry), then each arm's factors.
    #[inline(always)]
    fn arm_pair<A: Arm<N>, B: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: [ArmAt; 2],
        a: &mut ArmState<N, M, K>,
        b: &mut ArmState<N, M, K>,
    ) {
        let q = at.map(|at| segment::<N>(self.q, at.joints));
        let qd = at.map(|at| segment::<N>(self.qd, at.joints));
        if !crate::lanes::same_chain::<A, B, N>() {
            // Arms of different chains that share their dynamics: the trigonometry in lanes, the
            // kinematics one by one, each straight into its state.
            let [ta, tb] = crate::lanes::joint_trig_x2::<A, B, N>([&q[0], &q[1]]);
            let ka = A::tip_kinematics_trig(&q[0], &ta, &qd[0]);
            self.factor(a, (&q[0], &qd[0]), ta, ka);
            let kb = B::tip_kinematics_trig(&q[1], &tb, &qd[1]);
            self.factor(b, (&q[1], &qd[1]), tb, kb);
            return;
        }
        let [(ta, ka), (tb, kb)] = A::tip_kinematics_x2::<B>([&q[0], &q[1]], [&qd[0], &qd[1]]);
        self.factor(a, (&q[0], &qd[0]), ta, ka);
        self.factor(b, (&q[1], &qd[1]), tb, kb);
    }
}

/// Every arm's null-space rate ([`ArmState::update_null_rate`]).
struct UpdateNullRate;

impl<const M: usize> ArmVisitorMut<M> for UpdateNullRate {
    #[inline(always)]
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        _at: ArmAt,
        state: &mut ArmState<N, M, K>,
    ) {
        state.update_null_rate();
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// The tick's state at `(q, q̇)` (the arms' joints stacked in pair.toml order), with the same
    /// status rules as [`Self::state`].
    #[inline(always)]
    pub fn tick_state(q: &P::Joints, qd: &P::Joints, cfg: &Config) -> TickState<P, M, NA> {
        let mut ts = TickState::EMPTY;
        Self::tick_state_in(q, qd, cfg, &mut ts);
        ts
    }

    /// [`Self::tick_state`] into `ts` (every field overwritten; no kilobyte-sized moves).
    #[inline(always)]
    pub fn tick_state_in(
        q: &P::Joints,
        qd: &P::Joints,
        cfg: &Config,
        ts: &mut TickState<P, M, NA>,
    ) {
        Self::tick_state_with(q, qd, cfg, ts, &());
    }

    /// [`Self::tick_state_in`] with every arm's tip placed by `placement`: the moving-base layer
    /// places the tips on the moving base.
    #[inline(always)]
    pub(crate) fn tick_state_with<Pl: Placement>(
        q: &P::Joints,
        qd: &P::Joints,
        cfg: &Config,
        ts: &mut TickState<P, M, NA>,
        placement: &Pl,
    ) {
        let () = Self::CHECK;
        let (q, qd) = (q.as_flat(), qd.as_flat());
        let mut status = Status::OK;
        if !all_finite(&[q, qd]) {
            status |= Status::NON_FINITE_INPUT;
        }
        if <P::Arms as ArmSet<M, NA>>::beyond_limits(q) {
            status |= Status::JOINT_LIMIT;
        }
        // The null-space rates last (see `ArmState::update_factors`).
        P::for_each_arm_mut(
            &mut ts.arms,
            &mut UpdateFactors {
                q,
                qd,
                cfg,
                placement,
            },
        );
        let object = P::object_kinematics(&<P::Arms as ArmSet<M, NA>>::tips(&ts.arms));
        let closure = ClosureErrors::of::<M, NA>(&object, P::MODEL.planar);
        ts.status = assess::<P, M, NA>(status, &ts.arms, &closure, cfg);
        <P::Arms as ArmSet<M, NA>>::for_each_mut(&mut ts.arms, &mut UpdateNullRate);
        ts.object = object;
        ts.closure = closure;
    }

    /// The inverse-dynamics control law on the tick's state (as [`Self::control_id`]):
    /// `J_i q̈_i = acc_i` solved with the arm's LU factors (plus `Z_i(τ_p,null − Ẇ_i q̇_i)` for
    /// redundant arms), `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci`, with `acc_i`, `f_ci` from
    /// [`Pair::object_wrenches`].
    pub fn control_tick(ts: &TickState<P, M, NA>, tau_p: &P::Nu, tau_f: &P::Eps) -> P::Joints {
        let xdd = Self::nu_object(tau_p);
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&ts.arms);
        let w = P::object_wrenches(&ts.object, &xdd, tau_f.as_flat(), tips.map(|t| &t.jdqd));
        joint_torques::<P, M, NA>(&ts.arms, &w.acc, &w.f, tau_p)
    }

    /// THE tick: [`Self::tick_state`] then [`Self::control_tick`]. Writes the torque into `tau`
    /// (arms in pair.toml order) and returns the status. On a fatal status (non-finite input,
    /// singular or ill-conditioned Jacobian without the damped fallback, closure violated when
    /// `cfg.closure_fatal`, non-finite output) `tau` holds the safe value of `cfg.safe_output`.
    pub fn tick(
        q: &P::Joints,
        qd: &P::Joints,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        cfg: &Config,
        tau: &mut P::Joints,
    ) -> Status {
        let mut ts = TickState::EMPTY;
        Self::tick_in(q, qd, tau_p, tau_f, cfg, tau, &mut ts)
    }

    /// [`Self::tick`] with the tick's state in `ts`, the caller's memory kept from tick to tick
    /// (as Pinocchio's `Data`): every field is overwritten, so nothing of the previous tick is
    /// read, and the tick does not first fill kilobytes of placeholders. Afterwards `ts` holds
    /// this tick's state (arms, object, closure, status).
    pub fn tick_in(
        q: &P::Joints,
        qd: &P::Joints,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        cfg: &Config,
        tau: &mut P::Joints,
        ts: &mut TickState<P, M, NA>,
    ) -> Status {
        Self::tick_state_in(q, qd, cfg, ts);
        let status = ts.status | Self::command_status(tau_p, tau_f);
        Self::output(status, cfg, tau, || Self::control_tick(ts, tau_p, tau_f))
    }

    /// Firmware-loop tick with tracking: [`Self::tick_state`], the tracking law of
    /// [`Self::tracking_command`], then [`Self::control_tick`]; the torque goes to `tau` (safe value
    /// on a fatal status).
    #[allow(clippy::too_many_arguments)]
    pub fn track_tick(
        q: &P::Joints,
        qd: &P::Joints,
        reference: &ObjectReference<M>,
        eps_desired: &P::Eps,
        eps_measured: Option<&P::Eps>,
        gains: &Gains<M>,
        dt: f64,
        tracking: &mut TrackingState<P::Eps>,
        cfg: &Config,
        tau: &mut P::Joints,
    ) -> Status {
        let mut ts = TickState::EMPTY;
        Self::track_tick_in(
            q,
            qd,
            reference,
            eps_desired,
            eps_measured,
            gains,
            dt,
            tracking,
            cfg,
            tau,
            &mut ts,
        )
    }

    /// [`Self::track_tick`] with the tick's state in `ts`, kept by the caller from tick to tick
    /// (see [`Self::tick_in`]).
    #[allow(clippy::too_many_arguments)]
    pub fn track_tick_in(
        q: &P::Joints,
        qd: &P::Joints,
        reference: &ObjectReference<M>,
        eps_desired: &P::Eps,
        eps_measured: Option<&P::Eps>,
        gains: &Gains<M>,
        dt: f64,
        tracking: &mut TrackingState<P::Eps>,
        cfg: &Config,
        tau: &mut P::Joints,
        ts: &mut TickState<P, M, NA>,
    ) -> Status {
        Self::tick_state_in(q, qd, cfg, ts);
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
            &ts.arms,
            reference,
            eps_desired,
            eps_measured,
            gains,
            dt,
            tracking,
        );
        Self::output(ts.status | st, cfg, tau, || {
            Self::control_tick(ts, &tau_p, &tau_f)
        })
    }
}

impl ClosureErrors {
    /// The closure errors of every arm against arm 1, the worst of each kind.
    #[inline(always)]
    pub fn of<const M: usize, const NA: usize>(
        object: &ObjectKinematics<M, NA>,
        planar: bool,
    ) -> ClosureErrors {
        let sin_angle = |v: f64| libm::asin(v.min(1.0));
        let mut out = ClosureErrors::default();
        for k in 1..NA {
            let (dp, dr) = (object.closure_dp[k], object.closure_rot[k]);
            let (position, rotation) = if planar {
                (libm::hypot(dp[0], dp[1]), sin_angle(dr[2].abs()))
            } else {
                (
                    libm::sqrt(dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2]),
                    sin_angle(libm::sqrt(dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2])),
                )
            };
            // NaN propagates: `max` would drop it.
            out.position = if position > out.position || position.is_nan() {
                position
            } else {
                out.position
            };
            out.rotation = if rotation > out.rotation || rotation.is_nan() {
                rotation
            } else {
                out.rotation
            };
            let v = object.a_qd[k].amax();
            out.velocity = if v > out.velocity || v.is_nan() {
                v
            } else {
                out.velocity
            };
        }
        out
    }
}
