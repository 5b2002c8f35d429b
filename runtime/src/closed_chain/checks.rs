//! Reusable numerical checks of any [`ClosedChain`] instantiation against the identities of
//! SPEC.md §2–3 and the independent reference implementation (`std` feature). The tests of this
//! crate run them on hand-written fixtures; the generated pairs are checked with the same code.
//!
//! Relative errors are `|a − b|∞ / max(1, |b|∞)`.

use super::state::State;
use super::{ClosedChain, Config, PairConsts};
use crate::arm::Arm;
use crate::reference::{self, ReferenceError, SampleOptions};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use std::vec::Vec;

/// `|a − b|∞ / max(1, |b|∞)`.
pub fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// Max-abs residuals of the identities (all should be at rounding level).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IdentityResiduals {
    /// `LΦ − I`.
    pub l_phi: f64,
    /// `LΨ`.
    pub l_psi: f64,
    /// `MΦ`.
    pub m_phi: f64,
    /// `MΨ − I`.
    pub m_psi: f64,
    /// `ΦL + ΨM − I` (blockwise).
    pub phi_l_psi_m: f64,
    /// `AΓ`.
    pub a_gamma: f64,
    /// `BΓ − I`.
    pub b_gamma: f64,
    /// `BΥ`.
    pub b_upsilon: f64,
    /// `AΥ − I`.
    pub a_upsilon: f64,
    /// `ΥA + ΓB − I`.
    pub u_complete: f64,
    /// `Γν − q̇` (closure-consistent states only).
    pub gamma_nu: f64,
}

impl IdentityResiduals {
    /// Largest residual.
    pub fn max(&self) -> f64 {
        [
            self.l_phi,
            self.l_psi,
            self.m_phi,
            self.m_psi,
            self.phi_l_psi_m,
            self.a_gamma,
            self.b_gamma,
            self.b_upsilon,
            self.a_upsilon,
            self.u_complete,
            self.gamma_nu,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

/// Result of [`ClosedChain::check_closed_loop`] (relative errors).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosedLoopReport {
    /// Inverse-dynamics form vs paper form of the control law.
    pub forms: f64,
    /// KKT `ν̇` (object acceleration from the KKT system, null-space part `W q̈ + Ẇ q̇`) vs `τ_p`.
    pub nu_dot: f64,
    /// KKT `ε = M f_c` (reference `M`) vs `τ_f`.
    pub eps: f64,
    /// Closed-chain forward dynamics `q̈` vs KKT.
    pub fd_qdd: f64,
    /// Closed-chain forward dynamics `ε` vs KKT.
    pub fd_eps: f64,
    /// Reduced-order model (`ν̇`, `ε`) vs `(τ_p, τ_f)`.
    pub reduced: f64,
    /// `L`, `Ψ`, `M`, `Φ` vs the reference distribution matrices.
    pub distribution: f64,
}

impl ClosedLoopReport {
    /// Largest error.
    pub fn max(&self) -> f64 {
        [
            self.forms,
            self.nu_dot,
            self.eps,
            self.fd_qdd,
            self.fd_eps,
            self.reduced,
            self.distribution,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

fn dvec<const N: usize>(v: &SVector<f64, N>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

fn rel_d(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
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
    /// A closure-consistent random state of the pair from the reference generator, inside the
    /// URDF joint limits: revolute joints outside them are shifted by ±2π when that brings them
    /// inside (the same pose), other draws are rejected (up to 64 draws).
    pub fn random_state(
        rng: &mut reference::XorShift64,
        opts: &SampleOptions,
    ) -> Result<([f64; N12], [f64; N12]), ReferenceError> {
        let model = P::MODEL;
        let joints = || model.arms[0].joints.iter().chain(model.arms[1].joints);
        let mut last = None;
        for _ in 0..64 {
            let st = reference::random_closed_state(&model, &mut || rng.next_f64(), opts)?;
            let mut q: [f64; N12] = core::array::from_fn(|i| st.q[i]);
            let mut inside = true;
            for (x, j) in q.iter_mut().zip(joints()) {
                let Some((lo, hi)) = j.limits else { continue };
                if j.kind == crate::model::JointKind::Revolute {
                    let tau = 2.0 * core::f64::consts::PI;
                    if *x < lo && *x + tau <= hi {
                        *x += tau;
                    } else if *x > hi && *x - tau >= lo {
                        *x -= tau;
                    }
                }
                inside &= lo <= *x && *x <= hi;
            }
            let qd = core::array::from_fn(|i| st.qd[i]);
            if inside {
                return Ok((q, qd));
            }
            last = Some((q, qd));
        }
        // Every draw left the limits: return the last one (the tick flags JOINT_LIMIT).
        last.ok_or(ReferenceError::ClosureFailed { residual: f64::NAN })
    }

    /// Residuals of U eq. 12 and eq. 55 at a state.
    pub fn check_identities(s: &State<N1, N2, N12, M, NR, K1, K2>) -> IdentityResiduals {
        let mats = Self::matrices(s);
        let d = &s.dist;
        let eye = SMatrix::<f64, M, M>::identity();
        let z = SMatrix::<f64, M, M>::zeros();
        let lphi = d.l[0] * d.phi[0] + d.l[1] * d.phi[1];
        let lpsi = d.l[0] * d.psi[0] + d.l[1] * d.psi[1];
        let mphi = d.m[0] * d.phi[0] + d.m[1] * d.phi[1];
        let mpsi = d.m[0] * d.psi[0] + d.m[1] * d.psi[1];
        let mut plpm = 0.0f64;
        for i in 0..2 {
            for j in 0..2 {
                let blk = d.phi[i] * d.l[j] + d.psi[i] * d.m[j];
                let target = if i == j { eye } else { z };
                plpm = plpm.max((blk - target).amax());
            }
        }
        let a_g = mats.a * mats.gamma;
        let b_g = mats.b * mats.gamma;
        let b_u = mats.b * mats.upsilon;
        let a_u = mats.a * mats.upsilon;
        let full = mats.upsilon * mats.a + mats.gamma * mats.b;
        let qd = SVector::<f64, N12>::from_fn(|i, _| {
            if i < N1 {
                s.arm1.qd[i]
            } else {
                s.arm2.qd[i - N1]
            }
        });
        IdentityResiduals {
            l_phi: (lphi - eye).amax(),
            l_psi: lpsi.amax(),
            m_phi: mphi.amax(),
            m_psi: (mpsi - eye).amax(),
            phi_l_psi_m: plpm,
            a_gamma: a_g.amax(),
            b_gamma: (b_g - SMatrix::<f64, NR, NR>::identity()).amax(),
            b_upsilon: b_u.amax(),
            a_upsilon: (a_u - eye).amax(),
            u_complete: (full - SMatrix::<f64, N12, N12>::identity()).amax(),
            gamma_nu: (mats.gamma * mats.nu - qd).amax() / qd.amax().max(1.0),
        }
    }

    /// Compare the distribution blocks with the reference's dense matrices.
    pub fn check_distribution(
        s: &State<N1, N2, N12, M, NR, K1, K2>,
    ) -> Result<f64, ReferenceError> {
        let model = P::MODEL;
        let rd = reference::distribution_matrices(&model.distribution, &s.r, model.planar)?;
        let d = &s.dist;
        let dense_h = |a: &[SMatrix<f64, M, M>; 2]| {
            DMatrix::from_fn(M, 2 * M, |r, c| {
                if c < M {
                    a[0][(r, c)]
                } else {
                    a[1][(r, c - M)]
                }
            })
        };
        let dense_v = |a: &[SMatrix<f64, M, M>; 2]| {
            DMatrix::from_fn(2 * M, M, |r, c| {
                if r < M {
                    a[0][(r, c)]
                } else {
                    a[1][(r - M, c)]
                }
            })
        };
        let e = |a: DMatrix<f64>, b: &DMatrix<f64>| (a - b).amax() / b.amax().max(1.0);
        Ok([
            e(dense_h(&d.l), &rd.l),
            e(dense_v(&d.psi), &rd.psi),
            e(dense_h(&d.m), &rd.m),
            e(dense_v(&d.phi), &rd.phi),
        ]
        .into_iter()
        .fold(0.0, f64::max))
    }

    /// The closed-loop check of issue 3: apply the tick's control torque (inverse-dynamics form)
    /// for commands `(tau_p, tau_f)` to the reference KKT forward dynamics (no `Ψ/Φ/Γ` inside) and
    /// compare `ν̇` with `τ_p` and `ε` with `τ_f`; also compare the two control-law forms, this
    /// layer's forward dynamics and reduced-order model with the KKT solution, and the
    /// distribution blocks with the reference. `(q, qd)` must be closure-consistent.
    pub fn check_closed_loop(
        q: &[f64; N12],
        qd: &[f64; N12],
        tau_p: &SVector<f64, NR>,
        tau_f: &SVector<f64, M>,
        cfg: &Config,
    ) -> Result<ClosedLoopReport, ReferenceError> {
        let model = P::MODEL;
        let s = Self::state(q, qd, cfg);
        let mats = Self::matrices(&s);
        let tau_id = Self::control_id(&s, tau_p, tau_f);
        let tau_paper = Self::control_paper(&mats, tau_p, tau_f);
        let kkt = reference::kkt_forward_dynamics(&model, q, qd, tau_id.as_slice())?;
        let rd = reference::distribution_matrices(&model.distribution, &s.r, model.planar)?;
        let eps_kkt = kkt.eps(&rd);
        // ν̇: object part from the KKT unknowns, null-space part W q̈ + Ẇ q̇.
        let qdd1 = SVector::<f64, N1>::from_fn(|i, _| kkt.qdd[i]);
        let qdd2 = SVector::<f64, N2>::from_fn(|i, _| kkt.qdd[N1 + i]);
        let n1 = s.arm1.w * qdd1 + s.arm1.wdot_qd;
        let n2 = s.arm2.w * qdd2 + s.arm2.wdot_qd;
        let xdd_c = SVector::<f64, M>::from_fn(|i, _| kkt.xdd_c[i]);
        let nu_dot: Vec<f64> = Self::stack_nu(&xdd_c, &n1, &n2).iter().copied().collect();
        let (fd_qdd, fd_eps, _) = Self::forward_dynamics(&mats, &tau_id);
        let (ro_nu, ro_eps, _) = Self::reduced_order(&mats, &tau_id);
        Ok(ClosedLoopReport {
            forms: rel(&tau_id, &tau_paper),
            nu_dot: rel_d(&DVector::from_vec(nu_dot), &dvec(tau_p)),
            eps: rel_d(&eps_kkt, &dvec(tau_f)),
            fd_qdd: rel_d(&dvec(&fd_qdd), &kkt.qdd),
            fd_eps: rel_d(&dvec(&fd_eps), &eps_kkt),
            reduced: rel(&ro_nu, tau_p).max(rel(&ro_eps, tau_f)),
            distribution: Self::check_distribution(&s)?,
        })
    }
}

/// Rows of a fixed-size matrix (for JSON output: lists of rows).
pub fn matrix_rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|r| (0..C).map(|c| m[(r, c)]).collect())
        .collect()
}

/// Dense `L` (M×2M), `Ψ` (2M×M), `M` (M×2M), `Φ` (2M×M) of a state, as lists of rows, and `r`
/// (2×3): the inspection CLI's `"L"`, `"Psi"`, `"M"`, `"Phi"`, `"r"`.
pub struct DenseDistribution {
    /// `[r_1; r_2]`.
    pub r: Vec<Vec<f64>>,
    /// `L = [L1, L2]`.
    pub l: Vec<Vec<f64>>,
    /// `Ψ = [Ψ1; Ψ2]`.
    pub psi: Vec<Vec<f64>>,
    /// `M = [M1, M2]`.
    pub m: Vec<Vec<f64>>,
    /// `Φ = [Φ1; Φ2]`.
    pub phi: Vec<Vec<f64>>,
}

impl<const M: usize> super::DistributionBlocks<M> {
    /// Dense forms of the blocks (see [`DenseDistribution`]); `r` as given.
    pub fn dense(&self, r: &[nalgebra::Vector3<f64>; 2]) -> DenseDistribution {
        let h = |a: &[SMatrix<f64, M, M>; 2]| -> Vec<Vec<f64>> {
            (0..M)
                .map(|i| {
                    (0..2 * M)
                        .map(|c| {
                            if c < M {
                                a[0][(i, c)]
                            } else {
                                a[1][(i, c - M)]
                            }
                        })
                        .collect()
                })
                .collect()
        };
        let v = |a: &[SMatrix<f64, M, M>; 2]| -> Vec<Vec<f64>> {
            (0..2 * M)
                .map(|i| {
                    (0..M)
                        .map(|c| {
                            if i < M {
                                a[0][(i, c)]
                            } else {
                                a[1][(i - M, c)]
                            }
                        })
                        .collect()
                })
                .collect()
        };
        DenseDistribution {
            r: r.iter().map(|x| std::vec![x[0], x[1], x[2]]).collect(),
            l: h(&self.l),
            psi: v(&self.psi),
            m: h(&self.m),
            phi: v(&self.phi),
        }
    }
}
