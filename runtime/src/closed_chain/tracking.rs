//! Object-trajectory tracking for firmware loops: from a desired object pose, twist and
//! acceleration build the commanded pseudo-acceleration `τ_p` (object part: PD on the pose error,
//! orientation error from the rotation logarithm, never Euler angles; null-space part: damping of
//! the null-space velocity), and `τ_f` from a desired `ε` with optional integral action on a
//! measured one. The integrator lives in the caller-owned [`TrackingState`].

use super::arm_state::ArmState;
use super::bounds::all_finite;
use super::linalg::{log_so3, mat3, restrict_vec};
use super::state::State;
use super::status::Status;
use super::{ClosedChain, PairConsts};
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
    /// Integral gains on `ε_d − ε_measured` per entry (0 disables).
    pub ki_eps: SVector<f64, M>,
    /// Anti-windup: each integrator entry is clamped to `±eps_integral_limit`.
    pub eps_integral_limit: f64,
}

/// Caller-owned tracking state (integrator of the internal-wrench error).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState<const M: usize> {
    /// `∫ (ε_d − ε_measured) dt`, clamped.
    pub eps_integral: SVector<f64, M>,
}

impl<const M: usize> Default for TrackingState<M> {
    fn default() -> Self {
        TrackingState {
            eps_integral: SVector::zeros(),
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
fn pose_error_at<const M: usize>(
    p_o: &Vector3<f64>,
    rot_o: &nalgebra::Matrix3<f64>,
    reference: &ObjectReference<M>,
) -> SVector<f64, M> {
    let pd = Vector3::new(reference.p[0], reference.p[1], reference.p[2]);
    let ep = pd - p_o;
    let er = log_so3(&(mat3(&reference.rot) * rot_o.transpose()));
    restrict_vec::<M>(&Vector6::new(ep[0], ep[1], ep[2], er[0], er[1], er[2]))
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
    /// Object pose error `[p_d − p; log(R_d R_oᵀ)]` (world, task coordinates).
    pub fn pose_error(
        s: &State<N1, N2, N12, M, NR, K1, K2>,
        reference: &ObjectReference<M>,
    ) -> SVector<f64, M> {
        pose_error_at::<M>(&s.p_o, &s.rot_o, reference)
    }

    /// Build `(τ_p, τ_f)`: `ẍ = a_d + K_d (ẋ_d − ẋ_c) + K_p e`, null-space entries `−k_null W_i q̇_i`;
    /// `τ_f = ε_d + K_i ∫(ε_d − ε_measured)`, the integral advanced by `dt` only when `eps_measured`
    /// is given. Non-finite inputs give `NON_FINITE_INPUT | FATAL` and zero commands (the
    /// integrator is left unchanged).
    #[allow(clippy::too_many_arguments)]
    pub fn tracking_command(
        s: &State<N1, N2, N12, M, NR, K1, K2>,
        reference: &ObjectReference<M>,
        eps_desired: &SVector<f64, M>,
        eps_measured: Option<&SVector<f64, M>>,
        gains: &Gains<M>,
        dt: f64,
        ts: &mut TrackingState<M>,
    ) -> (SVector<f64, NR>, SVector<f64, M>, Status) {
        let object = ObjectAt {
            p_o: &s.p_o,
            rot_o: &s.rot_o,
            nu_obj: &s.nu_obj,
        };
        Self::tracking_core(
            &object,
            &s.arm1,
            &s.arm2,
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
        arm1: &ArmState<N1, M, K1>,
        arm2: &ArmState<N2, M, K2>,
        reference: &ObjectReference<M>,
        eps_desired: &SVector<f64, M>,
        eps_measured: Option<&SVector<f64, M>>,
        gains: &Gains<M>,
        dt: f64,
        ts: &mut TrackingState<M>,
    ) -> (SVector<f64, NR>, SVector<f64, M>, Status) {
        let () = Self::CHECK;
        let finite = inputs_finite(reference, eps_desired, eps_measured, gains, dt);
        if !finite {
            return (
                SVector::zeros(),
                SVector::zeros(),
                Status::NON_FINITE_INPUT | Status::FATAL,
            );
        }
        let e = pose_error_at::<M>(object.p_o, object.rot_o, reference);
        let xdd = reference.accel
            + gains.kd.component_mul(&(reference.twist - object.nu_obj))
            + gains.kp.component_mul(&e);
        let wq1 = arm1.w * arm1.qd_vec();
        let wq2 = arm2.w * arm2.qd_vec();
        let tau_p = Self::stack_nu(&xdd, &(wq1 * -gains.k_null), &(wq2 * -gains.k_null));
        if let Some(em) = eps_measured {
            let lim = gains.eps_integral_limit.abs();
            ts.eps_integral =
                (ts.eps_integral + (eps_desired - em) * dt).map(|x| x.clamp(-lim, lim));
        }
        let tau_f = eps_desired + gains.ki_eps.component_mul(&ts.eps_integral);
        (tau_p, tau_f, Status::OK)
    }
}

/// All tracking inputs (reference, desired and measured `ε`, gains, `dt`) are finite.
pub(crate) fn inputs_finite<const M: usize>(
    reference: &ObjectReference<M>,
    eps_desired: &SVector<f64, M>,
    eps_measured: Option<&SVector<f64, M>>,
    gains: &Gains<M>,
    dt: f64,
) -> bool {
    let [r0, r1, r2] = &reference.rot;
    let measured = eps_measured.map_or(&[][..], |e| e.as_slice());
    all_finite(&[
        &reference.p,
        r0,
        r1,
        r2,
        reference.twist.as_slice(),
        reference.accel.as_slice(),
        eps_desired.as_slice(),
        measured,
        gains.kp.as_slice(),
        gains.kd.as_slice(),
        gains.ki_eps.as_slice(),
        &[gains.k_null, dt],
    ])
}
