//! Object-trajectory tracking for firmware loops: from a desired object pose, twist and
//! acceleration build the commanded pseudo-acceleration `τ_p` (object part: PD on the pose error,
//! orientation error from the rotation logarithm, never Euler angles; null-space part: damping of
//! the null-space velocity), and `τ_f` from a desired `ε` with optional integral action on a
//! measured one. The integrator lives in the caller-owned [`TrackingState`].

use super::arm_set::{ArmAt, ArmSet, ArmVisitor};
use super::arm_state::ArmState;
use super::bounds::all_finite;
use super::flat::{Flat, sub_mut};
use super::linalg::{log_so3, mat3, restrict_vec};
use super::state::State;
use super::status::Status;
use super::{ClosedChain, Pair};
use crate::arm::Arm;
use nalgebra::{SVector, Vector3, Vector6};

/// Desired object CM trajectory sample (world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectReference<const M: usize> {
    /// Desired CM position (m); planar pairs use x, y.
    pub p: [f64; 3],
    /// Desired orientation (world ← object, row-major); planar pairs use its rotation about z.
    pub rot: [[f64; 3]; 3],
    /// Desired twist `[v; ω]` (task coordinates).
    pub twist: SVector<f64, M>,
    /// Desired acceleration `[v̇; ω̇]` (task coordinates, feed-forward).
    pub accel: SVector<f64, M>,
}

/// Gains of the tracking wrapper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<const M: usize> {
    /// Pose-error gains per task axis.
    pub kp: SVector<f64, M>,
    /// Twist-error gains per task axis.
    pub kd: SVector<f64, M>,
    /// Damping of the null-space velocity: `τ_p,null = −k_null · (W q̇)`.
    pub k_null: f64,
    /// Integral gains on `ε_d − ε_measured` per task axis, the same for every block of `ε` (one
    /// block per arm after the first; 0 disables).
    pub ki_eps: SVector<f64, M>,
    /// Anti-windup: each integrator entry is clamped to `±eps_integral_limit` (infinite: no clamp;
    /// NaN counts as a non-finite input).
    pub eps_integral_limit: f64,
}

/// Caller-owned tracking state (integrator of the internal-wrench error; `E` is the pair's
/// [`Pair::Eps`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState<E> {
    /// `∫ (ε_d − ε_measured) dt`, clamped.
    pub eps_integral: E,
}

impl<E: Flat> Default for TrackingState<E> {
    fn default() -> Self {
        TrackingState {
            eps_integral: E::ZERO,
        }
    }
}

/// `τ_p`'s null-space entries: `−k_null W_i q̇_i` for every redundant arm.
struct NullDamping<'a> {
    k_null: f64,
    out: &'a mut [f64],
}

impl<const M: usize> ArmVisitor<M> for NullDamping<'_> {
    #[inline(always)]
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let wq = s.w * s.qd_vec();
        for (i, out) in sub_mut(self.out, at.null, K).iter_mut().enumerate() {
            *out = wq[i] * -self.k_null;
        }
    }
}

/// The object's pose and twist, wherever they were computed (full [`State`] or the tick's lean
/// state).
pub(crate) struct ObjectAt<'a, const M: usize> {
    pub p_o: &'a Vector3<f64>,
    pub rot_o: &'a nalgebra::Matrix3<f64>,
    pub nu_obj: &'a SVector<f64, M>,
}

/// `[p_d − p; log(R_d R_oᵀ)]` restricted to the task coordinates.
pub(crate) fn pose_error_at<const M: usize>(
    p_o: &Vector3<f64>,
    rot_o: &nalgebra::Matrix3<f64>,
    reference: &ObjectReference<M>,
) -> SVector<f64, M> {
    let pd = Vector3::new(reference.p[0], reference.p[1], reference.p[2]);
    let ep = pd - p_o;
    let er = log_so3(&(mat3(&reference.rot) * rot_o.transpose()));
    restrict_vec::<M>(&Vector6::new(ep[0], ep[1], ep[2], er[0], er[1], er[2]))
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// Object pose error `[p_d − p; log(R_d R_oᵀ)]` (world, task coordinates).
    pub fn pose_error(s: &State<P, M, NA>, reference: &ObjectReference<M>) -> SVector<f64, M> {
        pose_error_at::<M>(&s.p_o, &s.rot_o, reference)
    }

    /// Build `(τ_p, τ_f)`: `ẍ = a_d + K_d (ẋ_d − ẋ_c) + K_p e`, null-space entries `−k_null W_i q̇_i`;
    /// `τ_f = ε_d + K_i ∫(ε_d − ε_measured)`, the integral advanced by `dt` only when `eps_measured`
    /// is given. Non-finite inputs give `NON_FINITE_INPUT | FATAL` and zero commands (the
    /// integrator is left unchanged).
    #[allow(clippy::too_many_arguments)]
    pub fn tracking_command(
        s: &State<P, M, NA>,
        reference: &ObjectReference<M>,
        eps_desired: &P::Eps,
        eps_measured: Option<&P::Eps>,
        gains: &Gains<M>,
        dt: f64,
        ts: &mut TrackingState<P::Eps>,
    ) -> (P::Nu, P::Eps, Status) {
        let object = ObjectAt {
            p_o: &s.p_o,
            rot_o: &s.rot_o,
            nu_obj: &s.nu_obj,
        };
        Self::tracking_core(
            &object,
            &s.tick.arms,
            reference,
            eps_desired,
            eps_measured,
            gains,
            dt,
            ts,
        )
    }

    /// [`Self::tracking_command`] from the object's pose and twist and the arms' states.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn tracking_core(
        object: &ObjectAt<'_, M>,
        arms: &<P::Arms as ArmSet<M, NA>>::States,
        reference: &ObjectReference<M>,
        eps_desired: &P::Eps,
        eps_measured: Option<&P::Eps>,
        gains: &Gains<M>,
        dt: f64,
        ts: &mut TrackingState<P::Eps>,
    ) -> (P::Nu, P::Eps, Status) {
        let () = Self::CHECK;
        let finite = inputs_finite(reference, eps_desired, eps_measured, gains, dt);
        if !finite {
            return (
                P::Nu::ZERO,
                P::Eps::ZERO,
                Status::NON_FINITE_INPUT | Status::FATAL,
            );
        }
        let e = pose_error_at::<M>(object.p_o, object.rot_o, reference);
        let xdd = reference.accel
            + gains.kd.component_mul(&(reference.twist - object.nu_obj))
            + gains.kp.component_mul(&e);
        let mut tau_p = Self::stack_nu(&xdd, &[]);
        let null = tau_p.as_flat_mut().get_mut(M..).unwrap_or(&mut []);
        <P::Arms as ArmSet<M, NA>>::for_each(
            arms,
            &mut NullDamping {
                k_null: gains.k_null,
                out: null,
            },
        );
        if let Some(em) = eps_measured {
            let lim = gains.eps_integral_limit.abs();
            let integral = ts.eps_integral.as_flat_mut();
            for ((x, d), m) in integral
                .iter_mut()
                .zip(eps_desired.as_flat())
                .zip(em.as_flat())
            {
                *x = (*x + (d - m) * dt).clamp(-lim, lim);
            }
        }
        let integral = ts.eps_integral.as_flat();
        let tau_f = P::Eps::from_fn(|r| {
            eps_desired.at(r) + gains.ki_eps[r % M] * integral.get(r).copied().unwrap_or(0.0)
        });
        (tau_p, tau_f, Status::OK)
    }
}

/// Every entry of a reference is finite.
pub(crate) fn reference_finite<const M: usize>(reference: &ObjectReference<M>) -> bool {
    let [r0, r1, r2] = &reference.rot;
    all_finite(&[
        &reference.p,
        r0,
        r1,
        r2,
        reference.twist.as_slice(),
        reference.accel.as_slice(),
    ])
}

/// All tracking inputs (reference, desired and measured `ε`, gains, `dt`) are finite; the
/// anti-windup limit may be infinite (no clamp) but not NaN (`clamp` needs ordered bounds).
pub(crate) fn inputs_finite<E: Flat, const M: usize>(
    reference: &ObjectReference<M>,
    eps_desired: &E,
    eps_measured: Option<&E>,
    gains: &Gains<M>,
    dt: f64,
) -> bool {
    let measured = eps_measured.map_or(&[][..], |e| e.as_flat());
    !gains.eps_integral_limit.is_nan()
        && reference_finite(reference)
        && all_finite(&[
            eps_desired.as_flat(),
            measured,
            gains.kp.as_slice(),
            gains.kd.as_slice(),
            gains.ki_eps.as_slice(),
            &[gains.k_null, dt],
        ])
}
