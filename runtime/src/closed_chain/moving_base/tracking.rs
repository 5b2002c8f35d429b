//! The firmware-loop tick on a moving base: the object's tracking law of the fixed layer
//! ([`ClosedChain::track_tick`]: PD on the object's pose and twist, null-space damping, the
//! internal-wrench command), for a free-flying base also a PD law on the base's pose
//! (`v̇_b,d = a_d + K_d(v_d − v_b) + K_p e_b`, S eq. 60: object and base commanded together),
//! then the moving-base control law ([`MovingChain::control_tick`]).

use super::frames::BaseState;
use super::{BaseKind, MovingChain, MovingPair, MovingTickState};
use crate::closed_chain::bounds::all_finite;
use crate::closed_chain::status::{Config, Status};
use crate::closed_chain::tracking::{
    Gains, ObjectAt, ObjectReference, TrackingState, inputs_finite, pose_error_at,
};
use crate::closed_chain::{ClosedChain, Flat};
use nalgebra::{Matrix3, SVector, Vector3};

/// What the base does under [`MovingChain::track_tick`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseCommand<const M: usize> {
    /// The base's desired pose, twist and acceleration (free-flying only).
    pub reference: ObjectReference<M>,
    /// Its gains (`k_null` unused).
    pub gains: Gains<M>,
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingChain<P, M, NA> {
    /// Firmware-loop tick with tracking on a moving base: [`Self::tick_state`], the object's
    /// tracking law, the base's (free-flying), [`Self::control_tick`]. Torques to `tau`, the base
    /// wrench to `f_b` (the thrust for a free-flying base, zero otherwise); the safe value and zero
    /// on a fatal status.
    #[allow(clippy::too_many_arguments)]
    pub fn track_tick(
        q: &P::Joints,
        qd: &P::Joints,
        base: &BaseState<M>,
        kind: BaseKind,
        reference: &ObjectReference<M>,
        base_command: &BaseCommand<M>,
        eps_desired: &P::Eps,
        gains: &Gains<M>,
        dt: f64,
        tracking: &mut TrackingState<P::Eps>,
        cfg: &Config,
        tau: &mut P::Joints,
        f_b: &mut SVector<f64, M>,
    ) -> Status {
        let mut ts = MovingTickState::EMPTY;
        Self::track_tick_in(
            q,
            qd,
            base,
            kind,
            reference,
            base_command,
            eps_desired,
            gains,
            dt,
            tracking,
            cfg,
            tau,
            f_b,
            &mut ts,
        )
    }

    /// [`Self::track_tick`] with the tick's state in `ts`, the caller's memory kept from tick to
    /// tick (as [`ClosedChain::tick_in`]): every field is overwritten, nothing of the previous
    /// tick is read.
    #[allow(clippy::too_many_arguments)]
    pub fn track_tick_in(
        q: &P::Joints,
        qd: &P::Joints,
        base: &BaseState<M>,
        kind: BaseKind,
        reference: &ObjectReference<M>,
        base_command: &BaseCommand<M>,
        eps_desired: &P::Eps,
        gains: &Gains<M>,
        dt: f64,
        tracking: &mut TrackingState<P::Eps>,
        cfg: &Config,
        tau: &mut P::Joints,
        f_b: &mut SVector<f64, M>,
        ts: &mut MovingTickState<P, M, NA>,
    ) -> Status {
        type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
        Self::tick_state_in(q, qd, base, kind, cfg, ts);
        let ts = &*ts;
        *f_b = SVector::zeros();
        let base_finite = kind != BaseKind::FreeFlying
            || inputs_finite(
                &base_command.reference,
                eps_desired,
                None,
                &base_command.gains,
                dt,
            );
        let mut status = ts.tick.status;
        if !base_finite {
            status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
        if status.is_fatal() {
            Cc::<P, M, NA>::write_safe(cfg, tau);
            return status;
        }
        let p_o = Vector3::from(ts.tick.object.p_o);
        let rot_o = Matrix3::from_fn(|i, j| ts.tick.object.rot_o[i][j]);
        let object = ObjectAt {
            p_o: &p_o,
            rot_o: &rot_o,
            nu_obj: &ts.tick.object.nu_obj,
        };
        let (tau_p, tau_f, st) = Cc::<P, M, NA>::tracking_core(
            &object,
            &ts.tick.arms,
            reference,
            eps_desired,
            None,
            gains,
            dt,
            tracking,
        );
        status |= st;
        let base_acc = if kind == BaseKind::FreeFlying {
            let r = &base_command.reference;
            let g = &base_command.gains;
            let e = pose_error_at::<M>(&ts.base.p, &ts.base.rot, r);
            r.accel + g.kd.component_mul(&(r.twist - base.twist)) + g.kp.component_mul(&e)
        } else {
            SVector::zeros()
        };
        let mut out = None;
        let status = Cc::<P, M, NA>::output(status, cfg, tau, || {
            let (c, st) = Self::control_tick(ts, &tau_p, &tau_f, &base_acc);
            out = Some((c.f_b, st));
            if st.is_fatal() {
                P::Joints::from_fn(|_| f64::NAN)
            } else {
                c.tau
            }
        });
        match out {
            Some((fb, st)) if !status.is_fatal() && all_finite(&[fb.as_slice()]) => {
                if kind == BaseKind::FreeFlying {
                    *f_b = fb;
                }
                status | st
            }
            Some((_, st)) if !status.is_fatal() => {
                Cc::<P, M, NA>::write_safe(cfg, tau);
                status | st | Status::NON_FINITE_OUTPUT | Status::FATAL
            }
            Some((_, st)) => status | st,
            None => status,
        }
    }
}
