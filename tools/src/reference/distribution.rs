//! Load distribution matrices `L`, `Ψ`, `M`, `Φ` of SPEC.md §2 and §5 (Unseren 1997 §2.3, §3,
//! Examples 1–3; Swain–Morris eq. 23), numerically, from the grasp vectors `r_i`, for N ≥ 2 arms.
//!
//! Spatial: `E_i = −S(r_i)`, `L_i = [[I, 0], [E_i, I]]` (6×6), `L = [L_1 … L_N]` (6×6N).
//! Planar (SPEC.md §4): `L_i` is the restriction of the spatial `L_i` to the task coordinates
//! `[x, y, θ_z]` (rows and columns 0, 1, 5), i.e. `[[1, 0, 0], [0, 1, 0], [r_y, −r_x, 1]]` with
//! `r_i` pointing from tip i to the object CM (SPEC.md §1). (SPEC.md §4 prints the last row as
//! `[−r_y, r_x, 1]`, which is this matrix with `r` pointing from the CM to the tip.)
//!
//! `Φ` and `Ψ` are built per kind from their definitions; `M` is *not* taken from a closed form:
//! it is the last k(N−1) rows of the numerical inverse of `[Φ Ψ]` (SPEC.md §5), so that the
//! closed forms the runtime uses can be tested against it. The inverse is refined to about one
//! rounding per entry, so that structural zeros and ones (master_slave's `M = [0, I]`) come out
//! as exact as a closed form would give them.

use super::kinematics::tip_pose;
use super::util::{PLANAR_ROWS, accurate_inverse, pose_xyz, skew};
use super::{ReferenceError, check_vec, split_arms};
use coopdyn_runtime::model::{Distribution, PairModel};
use nalgebra::{DMatrix, Vector3};
use std::vec::Vec;

/// Grasp vectors `r_i = R_tip,i · grasp_i.xyz` (tip i → object CM, world frame) of every arm at
/// `q` (arm 1's joints, then arm 2's, …): N vectors, pair.toml order.
pub fn grasp_vectors(pair: &PairModel, q: &[f64]) -> Result<Vec<Vector3<f64>>, ReferenceError> {
    let qs = split_arms(pair, "q", q)?;
    let mut r = Vec::with_capacity(qs.len());
    for (arm, qi) in pair.arms.iter().zip(qs) {
        let (_, rot) = tip_pose(arm, qi)?;
        r.push(rot * pose_xyz(&arm.grasp));
    }
    Ok(r)
}

/// Restrict a spatial 6×6 (or 6×k / k×6) matrix to the planar coordinates 0, 1, 5.
fn planar_square(m: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(3, 3, |i, j| m[(PLANAR_ROWS[i], PLANAR_ROWS[j])])
}

/// `L_i` for grasp vector `r` (6×6, or 3×3 when `planar`); with `inverse`, `L_i⁻¹` in closed form
/// (`E_i → −E_i`).
pub fn l_block(r: &Vector3<f64>, planar: bool, inverse: bool) -> DMatrix<f64> {
    let e = if inverse { skew(r) } else { -skew(r) };
    let mut l = DMatrix::identity(6, 6);
    l.view_mut((3, 0), (3, 3)).copy_from(&e);
    if planar { planar_square(&l) } else { l }
}

/// The four distribution matrices of one state (k = 6 spatial, 3 planar; N arms).
#[derive(Clone, Debug)]
pub struct DistributionMatrices {
    /// Task dimension k.
    pub dim: usize,
    /// `L_1 … L_N` (k×k each).
    pub l_blocks: Vec<DMatrix<f64>>,
    /// `L = [L_1 … L_N]` (k×kN): `Σ L_i f_ci` = resultant wrench on the object about its CM.
    pub l: DMatrix<f64>,
    /// `Ψ` (kN×k(N−1)): basis of null(L), internal wrenches `Ψ ε`.
    pub psi: DMatrix<f64>,
    /// `M` (k(N−1)×kN): `ε = M f_c`; the last k(N−1) rows of `[Φ Ψ]⁻¹`.
    pub m: DMatrix<f64>,
    /// `Φ` (kN×k): `f_c = Φ Y + Ψ ε`.
    pub phi: DMatrix<f64>,
}

/// Weights of the weighted distribution, checked: N entries, finite, `c_i ≥ 0`, `Σ c_i = 1`
/// (to 1e-9).
fn checked_weights(c: &[f64], n: usize) -> Result<&[f64], ReferenceError> {
    if c.len() != n {
        return Err(ReferenceError::BadModel {
            what: "weighted distribution needs one weight c_i per arm",
        });
    }
    if c.iter().any(|ci| !ci.is_finite() || *ci < 0.0) {
        return Err(ReferenceError::BadModel {
            what: "weighted distribution needs finite weights c_i ≥ 0",
        });
    }
    if (c.iter().sum::<f64>() - 1.0).abs() > 1e-9 {
        return Err(ReferenceError::BadModel {
            what: "weighted distribution needs weights summing to 1",
        });
    }
    Ok(c)
}

/// `L`, `Ψ`, `M`, `Φ` for `kind` from the grasp vectors `r` (one per arm, N ≥ 2).
///
/// `Φ` (SPEC.md §5, for every N; for N = 2 the table of §2):
/// - orthogonal: `Φ = Lᵀ(LLᵀ)⁻¹` (U Ex. 3);
/// - weighted `c = [c_1 … c_N]` (`c_i ≥ 0`, `Σ c_i = 1`): `Φ = [c_1 L_1⁻¹; …; c_N L_N⁻¹]` (U Ex. 2);
/// - master_slave: `Φ = [L_1⁻¹; 0; …; 0]` (U Ex. 1);
/// - no_squeeze: weighted with `c_i = 1/N` (S eq. 23).
///
/// `Ψ` (kN×k(N−1)): for N > 2, every kind, column block k−1 (k = 2…N) holds `−L_1⁻¹` in block
/// row 1 and `L_k⁻¹` in block row k (so `ε_k` is the internal wrench between arms 1 and k, at the
/// CM). For N = 2: `[−L_1⁻¹; L_2⁻¹]`, except master_slave `[−L_1⁻¹L_2; I]` (so that `ε = f_c2`).
///
/// `M`: `[Φ Ψ]⁻¹ = [L; M]`, computed numerically ([`accurate_inverse`]: full-pivoting LU and
/// iterative refinement with a compensated residual); for N = 2 it equals the
/// closed forms of SPEC.md §2 (master_slave `[0, I]`, weighted `[−c_2 L_1, c_1 L_2]`,
/// orthogonal `(ΨᵀΨ)⁻¹Ψᵀ`) to rounding.
pub fn distribution_matrices(
    kind: &Distribution,
    r: &[Vector3<f64>],
    planar: bool,
) -> Result<DistributionMatrices, ReferenceError> {
    let n = r.len();
    if n < 2 {
        return Err(ReferenceError::BadModel {
            what: "a distribution needs at least two arms (grasp vectors r)",
        });
    }
    for ri in r {
        check_vec("r", ri.as_slice(), 3)?;
    }
    let k = if planar { 3 } else { 6 };
    let ls: Vec<DMatrix<f64>> = r.iter().map(|ri| l_block(ri, planar, false)).collect();
    let lis: Vec<DMatrix<f64>> = r.iter().map(|ri| l_block(ri, planar, true)).collect();
    let mut l = DMatrix::<f64>::zeros(k, k * n);
    for (i, li) in ls.iter().enumerate() {
        l.view_mut((0, k * i), (k, k)).copy_from(li);
    }
    let eye = DMatrix::<f64>::identity(k, k);

    // Ψ.
    let mut psi = DMatrix::<f64>::zeros(k * n, k * (n - 1));
    if n == 2 && *kind == Distribution::MasterSlave {
        psi.view_mut((0, 0), (k, k))
            .copy_from(&(-(&lis[0] * &ls[1])));
        psi.view_mut((k, 0), (k, k)).copy_from(&eye);
    } else {
        for a in 1..n {
            let col = k * (a - 1);
            psi.view_mut((0, col), (k, k)).copy_from(&(-&lis[0]));
            psi.view_mut((k * a, col), (k, k)).copy_from(&lis[a]);
        }
    }

    // Φ.
    let weighted = |c: &[f64]| {
        let mut phi = DMatrix::<f64>::zeros(k * n, k);
        for (i, (li_inv, ci)) in lis.iter().zip(c).enumerate() {
            phi.view_mut((k * i, 0), (k, k)).copy_from(&(li_inv * *ci));
        }
        phi
    };
    let phi = match *kind {
        Distribution::MasterSlave => {
            let mut phi = DMatrix::<f64>::zeros(k * n, k);
            phi.view_mut((0, 0), (k, k)).copy_from(&lis[0]);
            phi
        }
        Distribution::Weighted { c } => weighted(checked_weights(c, n)?),
        Distribution::NoSqueeze => weighted(&std::vec![1.0 / n as f64; n]),
        Distribution::Orthogonal => {
            let llt_inv = (&l * l.transpose())
                .try_inverse()
                .ok_or(ReferenceError::Singular { what: "LLᵀ" })?;
            l.transpose() * llt_inv
        }
    };

    // M: the last k(N−1) rows of [Φ Ψ]⁻¹.
    let mut s_inv = DMatrix::<f64>::zeros(k * n, k * n);
    s_inv.view_mut((0, 0), (k * n, k)).copy_from(&phi);
    s_inv.view_mut((0, k), (k * n, k * (n - 1))).copy_from(&psi);
    let s = accurate_inverse(&s_inv).ok_or(ReferenceError::Singular { what: "[Φ Ψ]" })?;
    if s.iter().any(|v| !v.is_finite()) {
        return Err(ReferenceError::Singular { what: "[Φ Ψ]" });
    }
    let m = s.rows(k, k * (n - 1)).into_owned();
    Ok(DistributionMatrices {
        dim: k,
        l_blocks: ls,
        l,
        psi,
        m,
        phi,
    })
}

/// [`distribution_matrices`] of the pair's own distribution at joint positions `q`.
pub fn pair_distribution(
    pair: &PairModel,
    q: &[f64],
) -> Result<DistributionMatrices, ReferenceError> {
    let r = grasp_vectors(pair, q)?;
    distribution_matrices(&pair.distribution, &r, pair.planar)
}
