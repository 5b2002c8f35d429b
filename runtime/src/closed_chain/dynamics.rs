//! Forward dynamics (U eq. 48–50), the reduced-order model (eq. 64–65) and the paper form of the
//! decoupled control law (eq. 66–67), on the dense [`Matrices`] of one state.

use super::bounds::all_finite;
use super::matrices::Matrices;
use super::status::Status;
use nalgebra::SVector;

impl<const NT: usize, const NR: usize, const NE: usize> Matrices<NT, NR, NE> {
    /// Forward dynamics (U eq. 48–50): given joint torques `tau`, solve
    /// `[[D, Aᵀ], [A, 0]] [q̈; ε] = [τ − C − H_m q̇ − H_v; −Ȧ q̇]` by Cholesky factorisations of `D`
    /// and `A D⁻¹ Aᵀ`. Returns `(q̈, ε, status)`; on `MODEL_SINGULAR` / non-finite results the
    /// outputs are zero and the status is fatal.
    pub fn forward_dynamics(
        &self,
        tau: &SVector<f64, NT>,
    ) -> (SVector<f64, NT>, SVector<f64, NE>, Status) {
        let fail = |s: Status| (SVector::zeros(), SVector::zeros(), s | Status::FATAL);
        if !all_finite(&[tau.as_slice()]) {
            return fail(Status::NON_FINITE_INPUT);
        }
        let Some(dch) = self.d.cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let dinv_at = dch.solve(&self.a.transpose());
        let Some(sch) = (self.a * dinv_at).cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let h = tau - self.c - self.hm_qd - self.hv;
        let eps = sch.solve(&(dinv_at.transpose() * h + self.adot_qd));
        let qdd = dch.solve(&(h - self.a.transpose() * eps));
        if !all_finite(&[qdd.as_slice(), eps.as_slice()]) {
            return fail(Status::NON_FINITE_OUTPUT);
        }
        (qdd, eps, Status::OK)
    }

    /// Reduced-order model (U eq. 64–65): `ΓᵀDΓ ν̇ = Γᵀ{τ − C − H_v + (D[ΥȦ + ΓḂ] − H_m)Γν}`,
    /// `AD⁻¹Aᵀ ε = AD⁻¹{τ − C − H_v − H_m Γν} + ȦΓν`, evaluated with `Γν = q̇` (closure-consistent
    /// states). Returns `(ν̇, ε, status)`.
    pub fn reduced_order(
        &self,
        tau: &SVector<f64, NT>,
    ) -> (SVector<f64, NR>, SVector<f64, NE>, Status) {
        let fail = |s: Status| (SVector::zeros(), SVector::zeros(), s | Status::FATAL);
        let corr = self.d * (self.upsilon * self.adot_qd + self.gamma * self.bdot_qd) - self.hm_qd;
        let rhs = self.gamma.transpose() * (tau - self.c - self.hv + corr);
        let Some(gch) = (self.gamma.transpose() * self.d * self.gamma).cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let Some(dch) = self.d.cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let dinv_at = dch.solve(&self.a.transpose());
        let Some(sch) = (self.a * dinv_at).cholesky() else {
            return fail(Status::MODEL_SINGULAR);
        };
        let nu_dot = gch.solve(&rhs);
        let eps = sch
            .solve(&(dinv_at.transpose() * (tau - self.c - self.hv - self.hm_qd) + self.adot_qd));
        if !all_finite(&[nu_dot.as_slice(), eps.as_slice()]) {
            return fail(Status::NON_FINITE_OUTPUT);
        }
        (nu_dot, eps, Status::OK)
    }

    /// The control law in the paper's form (U eq. 66–67):
    /// `τ = −(D[ΥȦ + ΓḂ] − H_m)Γν + C + H_v + Aᵀτ_f + DΓτ_p`, with `Γν = q̇` (closure-consistent
    /// states). Gives `ν̇ = τ_p` and `ε = τ_f` (eq. 68–69).
    pub fn control_paper(
        &self,
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, NE>,
    ) -> SVector<f64, NT> {
        -(self.d * (self.upsilon * self.adot_qd + self.gamma * self.bdot_qd))
            + self.hm_qd
            + self.c
            + self.hv
            + self.a.transpose() * tau_f
            + self.d * (self.gamma * tau_p)
    }
}
