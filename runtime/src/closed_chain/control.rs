//! The decoupled control law's inverse-dynamics form (SPEC.md §3, with N arms §5): the joint side
//! every tick form shares ([`joint_torques`]), the form on the full state ([`ClosedChain::control_id`],
//! checked against the paper form), and the output step (status of the commands, safe output,
//! effort limits).

use super::arm_set::{ArmAt, ArmSet, ArmVisitor};
use super::arm_state::ArmState;
use super::bounds::all_finite;
use super::flat::{Flat, sub_mut, task_vec};
use super::linalg::restrict_vec;
use super::state::State;
use super::status::{Config, SafeOutput, Status};
use super::{ClosedChain, Pair};
use crate::arm::Arm;
use nalgebra::{SVector, Vector3, Vector6};

/// `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci` with `J_i q̈_i = acc_i` (+ `Z_i ξ_i` for redundant arms).
struct JointTorques<'a, const M: usize, const NA: usize> {
    acc: &'a [SVector<f64, M>; NA],
    f: &'a [SVector<f64, M>; NA],
    /// `τ_p`'s null-space entries (after the `M` object ones), all arms stacked.
    null_accel: &'a [f64],
    out: &'a mut [f64],
}

impl<const M: usize, const NA: usize> JointTorques<'_, M, NA> {
    /// Arm `at`'s `q̈`: `J q̈ = acc` plus the null-space motion `Z ξ`, `ξ = τ_p,null − Ẇ q̇`
    /// (nothing for `K = 0`).
    #[inline(always)]
    fn joint_accel<const N: usize, const K: usize>(
        &self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) -> [f64; N] {
        let zero = SVector::zeros();
        let acc = self.acc.get(at.index).unwrap_or(&zero);
        let xi = SVector::<f64, K>::from_fn(|i, _| {
            self.null_accel.get(at.null + i).copied().unwrap_or(0.0) - s.wdot_qd[i]
        });
        let qdd = s.task_and_null_accel(acc, &xi);
        core::array::from_fn(|i| qdd[i])
    }

    /// `τ = id + Jᵀ f` into arm `at`'s entries of the output.
    #[inline(always)]
    fn write<const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
        id: &[f64; N],
    ) {
        let zero = SVector::zeros();
        let f = self.f.get(at.index).unwrap_or(&zero);
        let t = s.j.transpose() * f;
        for (i, out) in sub_mut(self.out, at.joints, N).iter_mut().enumerate() {
            *out = id[i] + t[i];
        }
    }
}

impl<const M: usize, const NA: usize> ArmVisitor<M> for JointTorques<'_, M, NA> {
    #[inline(always)]
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let qdd = self.joint_accel(at, s);
        let id = A::inverse_dynamics_trig(&s.q, &s.trig, &s.qd, &qdd);
        self.write(at, s, &id);
    }

    /// Both arms' inverse dynamics in lanes ([`Arm::inverse_dynamics_x2`]).
    #[inline(always)]
    fn arm_pair<A: Arm<N>, B: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: [ArmAt; 2],
        a: &ArmState<N, M, K>,
        b: &ArmState<N, M, K>,
    ) {
        let qdd = [self.joint_accel(at[0], a), self.joint_accel(at[1], b)];
        let [ia, ib] = A::inverse_dynamics_x2::<B>(
            [&a.q, &b.q],
            [&a.trig, &b.trig],
            [&a.qd, &b.qd],
            [&qdd[0], &qdd[1]],
        );
        self.write(at[0], a, &ia);
        self.write(at[1], b, &ib);
    }
}

/// The joint side of the inverse-dynamics form, shared by [`ClosedChain::control_tick`] and
/// [`ClosedChain::control_id`]: `J_i q̈_i = acc_i` (+ `Z_i(τ_p,null,i − Ẇ_i q̇_i)` for redundant
/// arms), `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci`.
pub(crate) fn joint_torques<P: Pair<M, NA>, const M: usize, const NA: usize>(
    arms: &<P::Arms as ArmSet<M, NA>>::States,
    acc: &[SVector<f64, M>; NA],
    f: &[SVector<f64, M>; NA],
    tau_p: &P::Nu,
) -> P::Joints {
    let mut tau = P::Joints::ZERO;
    let null_accel = tau_p.as_flat().get(M..).unwrap_or(&[]);
    P::for_each_arm(
        arms,
        &mut JointTorques {
            acc,
            f,
            null_accel,
            out: tau.as_flat_mut(),
        },
    );
    tau
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// The cheap inverse-dynamics form of the control law (SPEC.md §3), equal to
    /// [`Self::control_paper`] on closure-consistent states: with `ẍ = τ_p[..M]`,
    /// `q̈_i = J_i⁺(L_iᵀẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i) + Z_i(τ_p,null,i − Ẇ_i q̇_i)`,
    /// `Y = Λẍ + [−m g; ω × K_c ω]`, `f_c = Φ Y + Ψ τ_f`,
    /// `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci`. `τ_p[M..]` holds the null-space pseudo-accelerations
    /// of the redundant arms, arm by arm (`N_i − M` each).
    pub fn control_id(s: &State<P, M, NA>, tau_p: &P::Nu, tau_f: &P::Eps) -> P::Joints {
        let () = Self::CHECK;
        let xdd = Self::nu_object(tau_p);
        let w = s.omega;
        let centripetal = |r: &Vector3<f64>| -> SVector<f64, M> {
            let a = w.cross(r).cross(&w);
            restrict_vec::<M>(&Vector6::new(a[0], a[1], a[2], 0.0, 0.0, 0.0))
        };
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&s.tick.arms);
        let dd = &s.dist;
        let acc = core::array::from_fn(|i| {
            dd.l[i].transpose() * xdd + centripetal(&s.r[i]) - tips[i].jdqd
        });
        let f = Self::contact_wrenches(s, &xdd, tau_f);
        joint_torques::<P, M, NA>(&s.tick.arms, &acc, &f, tau_p)
    }

    /// Contact wrenches `f_ci = Φ_i Y + Σ_k Ψ_ik ε_k` for an object acceleration `xdd` and
    /// internal wrench parameters `eps` (what the tick commands).
    pub fn contact_wrenches(
        s: &State<P, M, NA>,
        xdd: &SVector<f64, M>,
        eps: &P::Eps,
    ) -> [SVector<f64, M>; NA] {
        let y = s.lambda * xdd + s.y_bias;
        let e: [SVector<f64, M>; NA] =
            core::array::from_fn(|k| task_vec::<M>(eps.as_flat(), M * k.saturating_sub(1)));
        core::array::from_fn(|i| {
            let mut f = s.dist.phi[i] * y;
            for k in 1..NA {
                f += s.dist.psi[i][k] * e[k];
            }
            f
        })
    }

    /// [`Self::tick`] on an already computed state. Torques beyond the URDF effort limits raise
    /// [`Status::EFFORT_LIMIT`] (and are clamped when [`Config::saturate_effort`]).
    pub fn tick_with_state(
        s: &State<P, M, NA>,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        cfg: &Config,
        tau: &mut P::Joints,
    ) -> Status {
        let status = s.tick.status | Self::command_status(tau_p, tau_f);
        Self::output(status, cfg, tau, || Self::control_id(s, tau_p, tau_f))
    }

    /// `NON_FINITE_INPUT | FATAL` when a command is not finite.
    pub(crate) fn command_status(tau_p: &P::Nu, tau_f: &P::Eps) -> Status {
        if all_finite(&[tau_p.as_flat(), tau_f.as_flat()]) {
            Status::OK
        } else {
            Status::NON_FINITE_INPUT | Status::FATAL
        }
    }

    /// The output step every tick form ends with: on a fatal `status` the safe value, otherwise
    /// the torque of `law` through [`Self::finish`].
    pub(crate) fn output(
        status: Status,
        cfg: &Config,
        tau: &mut P::Joints,
        law: impl FnOnce() -> P::Joints,
    ) -> Status {
        if status.is_fatal() {
            Self::write_safe(cfg, tau);
            return status;
        }
        Self::finish(status, &law(), cfg, tau)
    }

    /// Write a computed torque `t` to `tau`: non-finite → `NON_FINITE_OUTPUT | FATAL` and the safe
    /// value; beyond a URDF effort limit → `EFFORT_LIMIT` (clamped when `cfg.saturate_effort`).
    pub fn finish(mut status: Status, t: &P::Joints, cfg: &Config, tau: &mut P::Joints) -> Status {
        if !all_finite(&[t.as_flat()]) {
            Self::write_safe(cfg, tau);
            return status | Status::NON_FINITE_OUTPUT | Status::FATAL;
        }
        if <P::Arms as ArmSet<M, NA>>::apply_effort(
            t.as_flat(),
            cfg.saturate_effort,
            tau.as_flat_mut(),
        ) {
            status |= Status::EFFORT_LIMIT;
        }
        status
    }

    /// Write the configured safe output.
    pub fn write_safe(cfg: &Config, tau: &mut P::Joints) {
        let tau = tau.as_flat_mut();
        match cfg.safe_output {
            SafeOutput::Zero => tau.iter_mut().for_each(|t| *t = 0.0),
            SafeOutput::HoldLast => {
                if !all_finite(&[tau]) {
                    tau.iter_mut().for_each(|t| *t = 0.0);
                }
            }
        }
    }
}
