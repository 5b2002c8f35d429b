//! The closed-chain joint-space model (U eq. 36–47, 52–62; SPEC.md §3), assembled blockwise
//! from the per-arm quantities of a [`State`].

use super::linalg::mat_from;
use super::state::State;
use super::{ClosedChain, PairConsts};
use crate::arm::Arm;
use nalgebra::{SMatrix, SVector};

/// Closed-chain matrices of one state (N12 = N1 + N2 joints, M task coordinates, NR = N12 − M
/// pseudovelocities).
#[derive(Clone, Copy, Debug)]
pub struct Matrices<const N12: usize, const M: usize, const NR: usize> {
    /// `A = ΨᵀJ = [Ψ1ᵀJ1, Ψ2ᵀJ2]` (M×N12): velocity constraint `A q̇ = 0` (U eq. 38).
    pub a: SMatrix<f64, M, N12>,
    /// `B` (NR×N12): rows `Φᵀ J` (object twist), then `W_1` (arm 1 null-space coordinates, in
    /// arm 1's columns), then `W_2`.
    pub b: SMatrix<f64, NR, N12>,
    /// `Γ` (N12×NR): `[J⁺Lᵀ | Z_1 | Z_2]` (per arm `J_i⁺ L_iᵀ` stacked; null bases in their arm's
    /// rows). `[A; B]⁻¹ = [Υ, Γ]`, `q̇ = Γ ν` on closure-consistent states.
    pub gamma: SMatrix<f64, N12, NR>,
    /// `Υ = J⁺ Mᵀ` (N12×M), per arm `J_i⁺ M_iᵀ`.
    pub upsilon: SMatrix<f64, N12, M>,
    /// Closed-chain inertia `D = blkdiag(D1, D2) + JᵀΦΛΦᵀJ` (U eq. 43).
    pub d: SMatrix<f64, N12, N12>,
    /// `C = [C1; C2]` (Coriolis, centrifugal, gravity; U eq. 44).
    pub c: SVector<f64, N12>,
    /// `H_m q̇ = JᵀΦΛ(ΦᵀJ̇ + Φ̇ᵀJ) q̇` (U eq. 45).
    pub hm_qd: SVector<f64, N12>,
    /// `H_v = JᵀΦ[−m g; ω × K_c ω]` (U eq. 46).
    pub hv: SVector<f64, N12>,
    /// `Ȧ q̇ = Ψ̇ᵀJ q̇ + ΨᵀJ̇ q̇`.
    pub adot_qd: SVector<f64, M>,
    /// `Ḃ q̇`: `Φ̇ᵀJ q̇ + ΦᵀJ̇ q̇`, then `Ẇ_i q̇_i`.
    pub bdot_qd: SVector<f64, NR>,
    /// Pseudovelocities `ν = B q̇`.
    pub nu: SVector<f64, NR>,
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
    /// Assemble the closed-chain [`Matrices`] of a state (calls the arms' mass matrix and bias
    /// kernels).
    pub fn matrices(s: &State<N1, N2, N12, M, NR, K1, K2>) -> Matrices<N12, M, NR> {
        let () = Self::CHECK;
        let dd = &s.dist;
        let (a1, a2) = (&s.arm1, &s.arm2);
        let pa1 = dd.psi[0].transpose() * a1.j;
        let pa2 = dd.psi[1].transpose() * a2.j;
        let pb1 = dd.phi[0].transpose() * a1.j;
        let pb2 = dd.phi[1].transpose() * a2.j;
        let a = SMatrix::<f64, M, N12>::from_fn(|r, c| {
            if c < N1 {
                pa1[(r, c)]
            } else {
                pa2[(r, c - N1)]
            }
        });
        let g = SMatrix::<f64, M, N12>::from_fn(|r, c| {
            if c < N1 {
                pb1[(r, c)]
            } else {
                pb2[(r, c - N1)]
            }
        });
        let b = SMatrix::<f64, NR, N12>::from_fn(|r, c| {
            if r < M {
                g[(r, c)]
            } else if r < M + K1 {
                if c < N1 { a1.w[(r - M, c)] } else { 0.0 }
            } else if c >= N1 {
                a2.w[(r - M - K1, c - N1)]
            } else {
                0.0
            }
        });
        let (jp1, jp2) = (a1.jpinv(), a2.jpinv());
        let gm1 = jp1 * dd.l[0].transpose();
        let gm2 = jp2 * dd.l[1].transpose();
        let gamma = SMatrix::<f64, N12, NR>::from_fn(|r, c| {
            if c < M {
                if r < N1 {
                    gm1[(r, c)]
                } else {
                    gm2[(r - N1, c)]
                }
            } else if c < M + K1 {
                if r < N1 { a1.z[(r, c - M)] } else { 0.0 }
            } else if r >= N1 {
                a2.z[(r - N1, c - M - K1)]
            } else {
                0.0
            }
        });
        let u1 = jp1 * dd.m[0].transpose();
        let u2 = jp2 * dd.m[1].transpose();
        let upsilon =
            SMatrix::<f64, N12, M>::from_fn(
                |r, c| if r < N1 { u1[(r, c)] } else { u2[(r - N1, c)] },
            );

        let d1: SMatrix<f64, N1, N1> = mat_from(&A1::mass_matrix_trig(&a1.q, &a1.trig));
        let d2: SMatrix<f64, N2, N2> = mat_from(&A2::mass_matrix_trig(&a2.q, &a2.trig));
        let gl = g.transpose() * s.lambda;
        let mut d = gl * g;
        for r in 0..N12 {
            for c in 0..N12 {
                if r < N1 && c < N1 {
                    d[(r, c)] += d1[(r, c)];
                } else if r >= N1 && c >= N1 {
                    d[(r, c)] += d2[(r - N1, c - N1)];
                }
            }
        }
        let c1 = A1::bias_trig(&a1.q, &a1.trig, &a1.qd);
        let c2 = A2::bias_trig(&a2.q, &a2.trig, &a2.qd);
        let c = SVector::<f64, N12>::from_fn(|r, _| if r < N1 { c1[r] } else { c2[r - N1] });
        let x = dd.phi[0].transpose() * a1.jdqd
            + dd.phi[1].transpose() * a2.jdqd
            + dd.phi_dot[0].transpose() * a1.twist
            + dd.phi_dot[1].transpose() * a2.twist;
        let hm_qd = gl * x;
        let hv = g.transpose() * s.y_bias;
        let adot_qd = dd.psi_dot[0].transpose() * a1.twist
            + dd.psi_dot[1].transpose() * a2.twist
            + dd.psi[0].transpose() * a1.jdqd
            + dd.psi[1].transpose() * a2.jdqd;
        let wq1 = a1.w * a1.qd_vec();
        let wq2 = a2.w * a2.qd_vec();
        let bdot_qd = Self::stack_nu(&x, &a1.wdot_qd, &a2.wdot_qd);
        let nu = Self::stack_nu(&s.nu_obj, &wq1, &wq2);
        Matrices {
            a,
            b,
            gamma,
            upsilon,
            d,
            c,
            hm_qd,
            hv,
            adot_qd,
            bdot_qd,
            nu,
        }
    }
}
