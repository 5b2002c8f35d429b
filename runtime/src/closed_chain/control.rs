//! Forward dynamics (U eq. 48–50), the reduced-order model (eq. 64–65) and the decoupled control
//! law (eq. 66–67) in the paper's matrix form and in the cheap inverse-dynamics form of SPEC.md §3
//! (the tick).

use super::bounds::all_finite;
use super::linalg::restrict_vec;
use super::model::Matrices;
use super::state::State;
use super::status::{Config, SafeOutput, Status};
use super::{ClosedChain, PairConsts};
use crate::arm::Arm;
use nalgebra::{SVector, Vector3, Vector6};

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
    /// Forward dynamics (U eq. 48–50): given joint torques `tau`, solve
    /// `[[D, Aᵀ], [A, 0]] [q̈; ε] = [τ − C − H_m q̇ − H_v; −Ȧ q̇]` by Cholesky factorisations of `D`
    /// and `A D⁻¹ Aᵀ`. Returns `(q̈, ε, status)`; on `MODEL_SINGULAR` / non-finite results the
    /// outputs are zero and the status is fatal.
    pub fn forward_dynamics(
        mats: &Matrices<N12, M, NR>,
        tau: &SVector<f64, N12>,
    ) -> (SVector<f64, N12>, SVector<f64, M>, Status) {
        let () = Self::CHECK;
        let fail = |s: Status| (SVector::zeros(), SVector::zeros(), s | Status::FATAL);
        if !all_finite(&[tau.as_slice()]) {
            return fail(Status::NON_FINITE_INPUT);
        }
        let Some(dch) = mats.d.cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let dinv_at = dch.solve(&mats.a.transpose());
        let Some(sch) = (mats.a * dinv_at).cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let h = tau - mats.c - mats.hm_qd - mats.hv;
        let eps = sch.solve(&(dinv_at.transpose() * h + mats.adot_qd));
        let qdd = dch.solve(&(h - mats.a.transpose() * eps));
        if !all_finite(&[qdd.as_slice(), eps.as_slice()]) {
            return fail(Status::NON_FINITE_OUTPUT);
        }
        (qdd, eps, Status::OK)
    }

    /// Reduced-order model (U eq. 64–65): `ΓᵀDΓ ν̇ = Γᵀ{τ − C − H_v + (D[ΥȦ + ΓḂ] − H_m)Γν}`,
    /// `AD⁻¹Aᵀ ε = AD⁻¹{τ − C − H_v − H_m Γν} + ȦΓν`, evaluated with `Γν = q̇` (closure-consistent
    /// states). Returns `(ν̇, ε, status)`.
    pub fn reduced_order(
        mats: &Matrices<N12, M, NR>,
        tau: &SVector<f64, N12>,
    ) -> (SVector<f64, NR>, SVector<f64, M>, Status) {
        let () = Self::CHECK;
        let fail = |s: Status| (SVector::zeros(), SVector::zeros(), s | Status::FATAL);
        let corr = mats.d * (mats.upsilon * mats.adot_qd + mats.gamma * mats.bdot_qd) - mats.hm_qd;
        let rhs = mats.gamma.transpose() * (tau - mats.c - mats.hv + corr);
        let Some(gch) = (mats.gamma.transpose() * mats.d * mats.gamma).cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let Some(dch) = mats.d.cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let dinv_at = dch.solve(&mats.a.transpose());
        let Some(sch) = (mats.a * dinv_at).cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let nu_dot = gch.solve(&rhs);
        let eps = sch
            .solve(&(dinv_at.transpose() * (tau - mats.c - mats.hv - mats.hm_qd) + mats.adot_qd));
        if !all_finite(&[nu_dot.as_slice(), eps.as_slice()]) {
            return fail(Status::NON_FINITE_OUTPUT);
        }
        (nu_dot, eps, Status::OK)
    }

    /// The control law in the paper's form (U eq. 66–67):
    /// `τ = −(D[ΥȦ + ΓḂ] − H_m)Γν + C + H_v + Aᵀτ_f + DΓτ_p`, with `Γν = q̇` (closure-consistent
    /// states). Gives `ν̇ = τ_p` and `ε = τ_f` (eq. 68–69).
    pub fn control_paper(
        mats: &Matrices<N12, M, NR>,
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, M>,
    ) -> SVector<f64, N12> {
        let () = Self::CHECK;
        -(mats.d * (mats.upsilon * mats.adot_qd + mats.gamma * mats.bdot_qd))
            + mats.hm_qd
            + mats.c
            + mats.hv
            + mats.a.transpose() * tau_f
            + mats.d * (mats.gamma * tau_p)
    }

    /// The cheap inverse-dynamics form of the control law (SPEC.md §3), equal to
    /// [`Self::control_paper`] on closure-consistent states: with `ẍ = τ_p[..M]`,
    /// `q̈_i = J_i⁺(L_iᵀẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i) + Z_i(τ_p,null,i − Ẇ_i q̇_i)`,
    /// `Y = Λẍ + [−m g; ω × K_c ω]`, `f_c = Φ Y + Ψ τ_f`,
    /// `τ_i = ID_i(q_i, q̇_i, q̈_i) + J_iᵀ f_ci`. `τ_p[M..]` holds the null-space pseudo-accelerations
    /// of arm 1 (`N1 − M`) then arm 2 (`N2 − M`).
    pub fn control_id(
        s: &State<N1, N2, N12, M, NR, K1, K2>,
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, M>,
    ) -> SVector<f64, N12> {
        let () = Self::CHECK;
        let xdd = SVector::<f64, M>::from_fn(|i, _| tau_p[i]);
        let w = s.omega;
        let centripetal = |r: &Vector3<f64>| -> SVector<f64, M> {
            let a = w.cross(r).cross(&w);
            restrict_vec::<M>(&Vector6::new(a[0], a[1], a[2], 0.0, 0.0, 0.0))
        };
        let y = s.lambda * xdd + s.y_bias;
        let dd = &s.dist;
        let acc = [
            dd.l[0].transpose() * xdd + centripetal(&s.r[0]) - s.arm1.jdqd,
            dd.l[1].transpose() * xdd + centripetal(&s.r[1]) - s.arm2.jdqd,
        ];
        let f = [
            dd.phi[0] * y + dd.psi[0] * tau_f,
            dd.phi[1] * y + dd.psi[1] * tau_f,
        ];
        Self::joint_torques(&s.arm1, &s.arm2, &acc, &f, tau_p)
    }

    /// Contact wrenches `f_ci = Φ_i Y + Ψ_i ε` for an object acceleration `xdd` and internal
    /// wrench parameter `eps` (what the tick commands).
    pub fn contact_wrenches(
        s: &State<N1, N2, N12, M, NR, K1, K2>,
        xdd: &SVector<f64, M>,
        eps: &SVector<f64, M>,
    ) -> [SVector<f64, M>; 2] {
        let y = s.lambda * xdd + s.y_bias;
        [
            s.dist.phi[0] * y + s.dist.psi[0] * eps,
            s.dist.phi[1] * y + s.dist.psi[1] * eps,
        ]
    }

    /// [`Self::tick`] on an already computed state. Torques beyond the URDF effort limits raise
    /// [`Status::EFFORT_LIMIT`] (and are clamped when [`Config::saturate_effort`]).
    pub fn tick_with_state(
        s: &State<N1, N2, N12, M, NR, K1, K2>,
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, M>,
        cfg: &Config,
        tau: &mut [f64; N12],
    ) -> Status {
        let status = s.status | Self::command_status(tau_p, tau_f);
        Self::output(status, cfg, tau, || Self::control_id(s, tau_p, tau_f))
    }

    /// `NON_FINITE_INPUT | FATAL` when a command is not finite.
    pub(crate) fn command_status(tau_p: &SVector<f64, NR>, tau_f: &SVector<f64, M>) -> Status {
        if all_finite(&[tau_p.as_slice(), tau_f.as_slice()]) {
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
        tau: &mut [f64; N12],
        law: impl FnOnce() -> SVector<f64, N12>,
    ) -> Status {
        if status.is_fatal() {
            Self::write_safe(cfg, tau);
            return status;
        }
        Self::finish(status, &law(), cfg, tau)
    }

    /// Write a computed torque `t` to `tau`: non-finite → `NON_FINITE_OUTPUT | FATAL` and the safe
    /// value; beyond a URDF effort limit → `EFFORT_LIMIT` (clamped when `cfg.saturate_effort`).
    pub(crate) fn finish(
        mut status: Status,
        t: &SVector<f64, N12>,
        cfg: &Config,
        tau: &mut [f64; N12],
    ) -> Status {
        if !all_finite(&[t.as_slice()]) {
            Self::write_safe(cfg, tau);
            return status | Status::NON_FINITE_OUTPUT | Status::FATAL;
        }
        let t: &[f64; N12] = &t.data.0[0];
        if Self::BOUNDS.apply_effort(t, cfg.saturate_effort, tau) {
            status |= Status::EFFORT_LIMIT;
        }
        status
    }

    /// Write the configured safe output.
    pub(crate) fn write_safe(cfg: &Config, tau: &mut [f64; N12]) {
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
