//! Load distribution `L`, `Ψ`, `M`, `Φ` for N arms (SPEC.md §2, §5; Unseren 1997 eq. 7–8, 12–14,
//! Examples 1–3; Swain–Morris eq. 23) and the time derivatives `Ψ̇`, `Φ̇`, in closed form.
//!
//! All blocks are first built as spatial 6×6 matrices from the grasp vectors `r_i` (tip i → object
//! CM, world frame) and then restricted to the task coordinates. Notation: `N(r)` is the 6×6
//! matrix with lower-left block `E = −S(r)` and zeros elsewhere, so `L_i = I + N(r_i)`,
//! `L_i⁻¹ = I − N(r_i)` (`N(a) N(b) = 0`), `L̇_i = N(ṙ_i)`, `ṙ_i = ω × r_i`.
//!
//! Block layout (arm `i`, constraint block `k` = 1 … N − 1 pairing arm `k + 1` with arm 1, both
//! 0-based in the arrays): `Φ = [Φ_0; …; Φ_{N−1}]`; `Ψ` has block `psi[i][k]` in block row `i`,
//! column block `k − 1` (`psi[i][0]` is unused and zero); `M` has block `m[k][i]` in block row
//! `k − 1`, column block `i` (`m[0]` unused). Every kind with N > 2, and every kind but
//! master–slave with N = 2, uses `Ψ`'s column block `k − 1` = `−L_1⁻¹` in block row 1, `L_k⁻¹` in
//! block row k; then `[Φ Ψ]⁻¹ = [L; M]` gives `M_ki = δ_ki L_k − L_k Φ_k L_i` (so
//! `ε_k = L_k (f_ck − Φ_k Y)`: arm k's share beyond `Φ_k Y`, resolved at the CM). For N = 2 the
//! table of SPEC.md §2 stands, with the closed forms of U Ex. 1–3.
//!
//! Planar pairs (SPEC.md §4) use `r` with its z component dropped and `ω = (0, 0, ω_z)`: then the
//! spatial matrices decouple into the in-plane coordinates `{v_x, v_y, ω_z}` and the out-of-plane
//! ones, for every kind (including the pseudo-inverse of the orthogonal kind), so the restriction
//! to rows/columns 0, 1, 5 *is* the planar distribution, `L_i = [[1, 0, 0], [0, 1, 0], [r_y, −r_x, 1]]`
//! (moment of the tip force about the CM; SPEC.md §4 prints `[−r_y, r_x, 1]`, i.e. `r` from the
//! CM to the tip).

use super::linalg::{restrict, skew};
use crate::model::Distribution;
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3};

/// `N(r)`: lower-left block `−S(r)`.
fn nmat(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut n = Matrix6::zeros();
    n.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-skew(r)));
    n
}

/// The weight of arm `i` in a weighted-type distribution (`Φ_i = c_i L_i⁻¹`).
pub(crate) fn weight(kind: &Distribution, i: usize, arms: usize) -> f64 {
    match kind {
        Distribution::Weighted { c } => c.get(i).copied().unwrap_or(0.0),
        Distribution::NoSqueeze => 1.0 / arms as f64,
        Distribution::MasterSlave => f64::from(u8::from(i == 0)),
        Distribution::Orthogonal => 0.0,
    }
}

/// Spatial distribution blocks (6×6 each) for `NA` arms, in the layout of the module docs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dist6<const NA: usize> {
    pub l: [Matrix6<f64>; NA],
    pub phi: [Matrix6<f64>; NA],
    pub psi: [[Matrix6<f64>; NA]; NA],
    pub m: [[Matrix6<f64>; NA]; NA],
    /// `(LLᵀ)⁻¹` (orthogonal kind only, else zero), kept for `Φ̇`.
    x: Matrix6<f64>,
}

/// The two-arm master–slave kind (U Ex. 1): `Ψ = [−L1⁻¹L2; I]` (no common form with N > 2).
fn two_arm_master_slave<const NA: usize>(kind: &Distribution) -> bool {
    NA == 2 && matches!(kind, Distribution::MasterSlave)
}

/// Build the spatial blocks for `kind` from the grasp vectors.
pub(crate) fn dist6<const NA: usize>(kind: &Distribution, r: &[Vector3<f64>; NA]) -> Dist6<NA> {
    let eye = Matrix6::<f64>::identity();
    let z = Matrix6::<f64>::zeros();
    let n: [Matrix6<f64>; NA] = core::array::from_fn(|i| nmat(&r[i]));
    let l: [Matrix6<f64>; NA] = core::array::from_fn(|i| eye + n[i]);
    let linv: [Matrix6<f64>; NA] = core::array::from_fn(|i| eye - n[i]);
    let mut d = Dist6 {
        l,
        phi: [z; NA],
        psi: [[z; NA]; NA],
        m: [[z; NA]; NA],
        x: z,
    };
    if two_arm_master_slave::<NA>(kind) {
        // Ψ = [−L1⁻¹L2; I], L1⁻¹L2 = I + N(r2 − r1); M = [0, I]; Φ = [L1⁻¹; 0] (U eq. 21, 22, 24).
        d.psi[0][1] = -(eye + nmat(&(r[1] - r[0])));
        d.psi[1][1] = eye;
        d.m[1][1] = eye;
        d.phi[0] = linv[0];
        return d;
    }
    for k in 1..NA {
        d.psi[0][k] = -linv[0];
        d.psi[k][k] = linv[k];
    }
    match kind {
        Distribution::Orthogonal => {
            // U eq. 29–30: Φ = Lᵀ(LLᵀ)⁻¹ with (LLᵀ)⁻¹ in closed form.
            d.x = ll_inverse(r);
            for i in 0..NA {
                d.phi[i] = l[i].transpose() * d.x;
            }
        }
        _ => {
            // U eq. 13, 26, 28; Swain–Morris eq. 23 (equal shares); master–slave for N > 2.
            for i in 0..NA {
                d.phi[i] = linv[i] * weight(kind, i, NA);
            }
        }
    }
    if NA == 2 {
        // U Ex. 2–3 in closed form: M = [−c2 L1, c1 L2]; orthogonal M = (ΨᵀΨ)⁻¹Ψᵀ.
        match kind {
            Distribution::Orthogonal => {
                let y = psi_gram_inverse_two(r);
                d.m[1][0] = -(y * linv[0].transpose());
                d.m[1][1] = y * linv[1].transpose();
            }
            _ => {
                d.m[1][0] = l[0] * -weight(kind, 1, NA);
                d.m[1][1] = l[1] * weight(kind, 0, NA);
            }
        }
        return d;
    }
    // [Φ Ψ]⁻¹ = [L; M] with M_ki = δ_ki L_k − L_k Φ_k L_i (module docs).
    for k in 1..NA {
        let lphi = l[k] * d.phi[k];
        for i in 0..NA {
            d.m[k][i] = -(lphi * l[i]);
        }
        d.m[k][k] += l[k];
    }
    d
}

/// `(LLᵀ)⁻¹ = Σ_i L_i L_iᵀ` inverted in closed form through its Schur complement.
///
/// With `E_i = −S(r_i)`, `Ē = Σ E_i`: `LLᵀ = [[N I, Ēᵀ], [Ē, N I + Σ E_iE_iᵀ]]`, whose Schur
/// complement is `N I + Σ S(d_i)S(d_i)ᵀ` with `d_i = r_i − r̄` (parallel axes), inverse `K`; so
/// `(LLᵀ)⁻¹ = [[I/N + ĒᵀKĒ/N², −ĒᵀK/N], [−KĒ/N, K]]`. For two arms
/// `K = (2I + ½ddᵀ)/(4 + |d|²)`, `d = r1 − r2`.
pub(crate) fn ll_inverse<const NA: usize>(r: &[Vector3<f64>; NA]) -> Matrix6<f64> {
    let e = -skew(&r.iter().fold(Vector3::zeros(), |s, ri| s + ri));
    let k = schur_inverse(r);
    let inv_n = 1.0 / NA as f64;
    let i3 = Matrix3::<f64>::identity();
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(i3 * inv_n + e.transpose() * k * e * (inv_n * inv_n)));
    x.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-(e.transpose() * k) * inv_n));
    x.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(-(k * e) * inv_n));
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(&k);
    x
}

/// `K = (N I + Σ S(d_i)S(d_i)ᵀ)⁻¹`, `d_i = r_i − r̄` (see [`ll_inverse`]): closed form for two
/// arms, a 3×3 Cholesky solve otherwise (the matrix is ≥ N I, so positive definite).
fn schur_inverse<const NA: usize>(r: &[Vector3<f64>; NA]) -> Matrix3<f64> {
    if NA == 2 {
        let d = r[0] - r[1];
        return (Matrix3::identity() * 2.0 + d * d.transpose() * 0.5) / (4.0 + d.dot(&d));
    }
    let mean = r.iter().fold(Vector3::zeros(), |s, ri| s + ri) / NA as f64;
    let mut s = Matrix3::identity() * NA as f64;
    for ri in r {
        let d = ri - mean;
        s += Matrix3::identity() * d.dot(&d) - d * d.transpose();
    }
    match s.cholesky() {
        Some(ch) => ch.inverse(),
        None => Matrix3::from_element(f64::NAN),
    }
}

/// `(ΨᵀΨ)⁻¹` for two arms, `Ψ = [−L1⁻¹; L2⁻¹]`: with `Ē = E1 + E2` and `K` of [`ll_inverse`],
/// `ΨᵀΨ = [[2I + E1ᵀE1 + E2ᵀE2, −Ēᵀ], [−Ē, 2I]]` (same Schur complement) gives
/// `(ΨᵀΨ)⁻¹ = [[K, ½KĒᵀ], [½ĒK, ½I + ¼ĒKĒᵀ]]`.
fn psi_gram_inverse_two<const NA: usize>(r: &[Vector3<f64>; NA]) -> Matrix6<f64> {
    let e = -skew(&r.iter().fold(Vector3::zeros(), |s, ri| s + ri));
    let k = schur_inverse(r);
    let i3 = Matrix3::<f64>::identity();
    let mut y = Matrix6::zeros();
    y.fixed_view_mut::<3, 3>(0, 0).copy_from(&k);
    y.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(k * e.transpose() * 0.5));
    y.fixed_view_mut::<3, 3>(3, 0).copy_from(&(e * k * 0.5));
    y.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(i3 * 0.5 + e * k * e.transpose() * 0.25));
    y
}

/// `(Ψ̇, Φ̇)` blocks for grasp-vector rates `rd` (`ṙ_i = ω × r_i`), in the layout of [`Dist6`].
#[allow(clippy::type_complexity)]
pub(crate) fn dist6_dot<const NA: usize>(
    kind: &Distribution,
    d: &Dist6<NA>,
    rd: &[Vector3<f64>; NA],
) -> ([[Matrix6<f64>; NA]; NA], [Matrix6<f64>; NA]) {
    let z = Matrix6::zeros();
    let nd: [Matrix6<f64>; NA] = core::array::from_fn(|i| nmat(&rd[i]));
    let mut psi_dot = [[z; NA]; NA];
    let mut phi_dot = [z; NA];
    if two_arm_master_slave::<NA>(kind) {
        psi_dot[0][1] = -nmat(&(rd[1] - rd[0]));
        phi_dot[0] = -nd[0];
        return (psi_dot, phi_dot);
    }
    for k in 1..NA {
        psi_dot[0][k] = nd[0];
        psi_dot[k][k] = -nd[k];
    }
    match kind {
        Distribution::Orthogonal => {
            // Φ_i = L_iᵀ X, Ẋ = −X (L̇Lᵀ + LL̇ᵀ) X, L̇_i = N(ṙ_i).
            let mut lld = Matrix6::zeros();
            for i in 0..NA {
                lld += nd[i] * d.l[i].transpose();
            }
            let xd = -(d.x * (lld + lld.transpose()) * d.x);
            for i in 0..NA {
                phi_dot[i] = nd[i].transpose() * d.x + d.l[i].transpose() * xd;
            }
        }
        _ => {
            for i in 0..NA {
                phi_dot[i] = nd[i] * -weight(kind, i, NA);
            }
        }
    }
    (psi_dot, phi_dot)
}

/// The distribution at one state, in task coordinates (M×M blocks, layout of the module docs).
///
/// Dense forms: `L = [l[0] … l[N−1]]` (M×MN), `Φ = [phi[0]; …]` (MN×M), `Ψ` (MN×M(N−1)) with
/// block `psi[i][k]` in block row `i`, column block `k − 1`, `M` (M(N−1)×MN) with block `m[k][i]`
/// in block row `k − 1`, column block `i`. Contact wrenches `f_ci = phi[i] Y + Σ_k psi[i][k] ε_k`
/// (by arm i on the object, about tip i's origin, world frame); `ε_k = Σ_i m[k][i] f_ci`.
#[derive(Clone, Copy, Debug)]
pub struct DistributionBlocks<const M: usize, const NA: usize> {
    /// `L_i`: tip-i wrench → resultant about the object CM.
    pub l: [SMatrix<f64, M, M>; NA],
    /// `Ψ` blocks (a basis of null(L)); `psi[i][0]` unused.
    pub psi: [[SMatrix<f64, M, M>; NA]; NA],
    /// `M` blocks (`ε = M f_c`); `m[0]` unused.
    pub m: [[SMatrix<f64, M, M>; NA]; NA],
    /// `Φ_i` (`f_c = Φ Y + Ψ ε`).
    pub phi: [SMatrix<f64, M, M>; NA],
    /// `Ψ̇` blocks (from `ṙ_i = ω × r_i`).
    pub psi_dot: [[SMatrix<f64, M, M>; NA]; NA],
    /// `Φ̇_i`.
    pub phi_dot: [SMatrix<f64, M, M>; NA],
}

/// Grasp vectors as used by the distribution: `r_z` dropped for planar pairs.
pub(crate) fn effective_r<const NA: usize>(
    r: &[Vector3<f64>; NA],
    planar: bool,
) -> [Vector3<f64>; NA] {
    if planar {
        r.map(|ri| Vector3::new(ri[0], ri[1], 0.0))
    } else {
        *r
    }
}

fn rs<const M: usize, const NA: usize>(a: &[Matrix6<f64>; NA]) -> [SMatrix<f64, M, M>; NA] {
    a.map(|b| restrict::<M>(&b))
}

fn rs2<const M: usize, const NA: usize>(
    a: &[[Matrix6<f64>; NA]; NA],
) -> [[SMatrix<f64, M, M>; NA]; NA] {
    a.map(|row| rs::<M, NA>(&row))
}

/// Task-space blocks `L, Ψ, M, Φ` and their rates for the object angular velocity `omega`
/// (world; planar: only `ω_z` is used). `r` must come from [`effective_r`].
pub(crate) fn distribution<const M: usize, const NA: usize>(
    kind: &Distribution,
    r: &[Vector3<f64>; NA],
    omega: &Vector3<f64>,
    planar: bool,
) -> DistributionBlocks<M, NA> {
    let d = dist6(kind, r);
    let w = if planar {
        Vector3::new(0.0, 0.0, omega[2])
    } else {
        *omega
    };
    let rd: [Vector3<f64>; NA] = core::array::from_fn(|i| w.cross(&r[i]));
    let (psi_dot, phi_dot) = dist6_dot(kind, &d, &rd);
    DistributionBlocks {
        l: rs(&d.l),
        psi: rs2(&d.psi),
        m: rs2(&d.m),
        phi: rs(&d.phi),
        psi_dot: rs2(&psi_dot),
        phi_dot: rs(&phi_dot),
    }
}
