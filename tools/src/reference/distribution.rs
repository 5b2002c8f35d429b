//! Load distribution matrices `L`, `Ψ`, `M`, `Φ` of SPEC.md §2 (Unseren 1997 §2.3, §3, Examples
//! 1–3; Swain–Morris eq. 23), numerically, from the grasp vectors `r_i`.
//!
//! Spatial: `E_i = −S(r_i)`, `L_i = [[I, 0], [E_i, I]]` (6×6), `L = [L1, L2]` (6×12).
//! Planar (SPEC.md §4): `L_i` is the restriction of the spatial `L_i` to the task coordinates
//! `[x, y, θ_z]` (rows and columns 0, 1, 5), i.e. `[[1, 0, 0], [0, 1, 0], [r_y, −r_x, 1]]` with
//! `r_i` pointing from tip i to the object CM (SPEC.md §1). (SPEC.md §4 prints the last row as
//! `[−r_y, r_x, 1]`, which is this matrix with `r` pointing from the CM to the tip.)

use super::kinematics::tip_pose;
use super::util::{PLANAR_ROWS, pose_xyz, skew};
use super::{ReferenceError, check_vec};
use coopdyn_runtime::model::{Distribution, PairModel};
use nalgebra::{DMatrix, Vector3};

/// Grasp vectors `r_i = R_tip,i · grasp_i.xyz` (tip i → object CM, world frame) at `q`
/// (arm 1's joints then arm 2's).
pub fn grasp_vectors(pair: &PairModel, q: &[f64]) -> Result<[Vector3<f64>; 2], ReferenceError> {
    let n1 = pair.arms[0].dof();
    let n2 = pair.arms[1].dof();
    check_vec("q", q, n1 + n2)?;
    let (_, r1) = tip_pose(&pair.arms[0], &q[..n1])?;
    let (_, r2) = tip_pose(&pair.arms[1], &q[n1..])?;
    Ok([
        r1 * pose_xyz(&pair.arms[0].grasp),
        r2 * pose_xyz(&pair.arms[1].grasp),
    ])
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

/// The four distribution matrices of one state (k = 6 spatial, 3 planar).
#[derive(Clone, Debug)]
pub struct DistributionMatrices {
    /// Task dimension k.
    pub dim: usize,
    /// `L_1`, `L_2` (k×k).
    pub l_blocks: [DMatrix<f64>; 2],
    /// `L = [L1, L2]` (k×2k): `Σ L_i f_ci` = resultant wrench on the object about its CM.
    pub l: DMatrix<f64>,
    /// `Ψ` (2k×k): basis of null(L), internal wrenches `Ψ ε`.
    pub psi: DMatrix<f64>,
    /// `M` (k×2k): `ε = M f_c`.
    pub m: DMatrix<f64>,
    /// `Φ` (2k×k): `f_c = Φ Y + Ψ ε`.
    pub phi: DMatrix<f64>,
}

fn stack_v(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols());
    out.view_mut((0, 0), a.shape()).copy_from(a);
    out.view_mut((a.nrows(), 0), b.shape()).copy_from(b);
    out
}

fn stack_h(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.nrows(), a.ncols() + b.ncols());
    out.view_mut((0, 0), a.shape()).copy_from(a);
    out.view_mut((0, a.ncols()), b.shape()).copy_from(b);
    out
}

/// `L`, `Ψ`, `M`, `Φ` for `kind` (SPEC.md §2 table) from the grasp vectors `r`.
///
/// - master_slave: `Ψ = [−L1⁻¹L2; I]`, `M = [0, I]`, `Φ = [L1⁻¹; 0]`;
/// - weighted {c1, c2}: `Ψ = [−L1⁻¹; L2⁻¹]`, `M = [−c2 L1, c1 L2]`, `Φ = [c1 L1⁻¹; c2 L2⁻¹]`;
/// - orthogonal: `Ψ` as weighted, `M = (ΨᵀΨ)⁻¹Ψᵀ`, `Φ = Lᵀ(LLᵀ)⁻¹`;
/// - no_squeeze: weighted with `c = [½, ½]`.
pub fn distribution_matrices(
    kind: &Distribution,
    r: &[Vector3<f64>; 2],
    planar: bool,
) -> Result<DistributionMatrices, ReferenceError> {
    for ri in r {
        check_vec("r", ri.as_slice(), 3)?;
    }
    let k = if planar { 3 } else { 6 };
    let l1 = l_block(&r[0], planar, false);
    let l2 = l_block(&r[1], planar, false);
    let l1i = l_block(&r[0], planar, true);
    let l2i = l_block(&r[1], planar, true);
    let eye = DMatrix::<f64>::identity(k, k);
    let zero = DMatrix::<f64>::zeros(k, k);
    let l = stack_h(&l1, &l2);
    let weighted = |c1: f64, c2: f64| {
        (
            stack_v(&(-&l1i), &l2i),
            stack_h(&(&l1 * -c2), &(&l2 * c1)),
            stack_v(&(&l1i * c1), &(&l2i * c2)),
        )
    };
    let (psi, m, phi) = match *kind {
        Distribution::MasterSlave => (
            stack_v(&(-(&l1i * &l2)), &eye),
            stack_h(&zero, &eye),
            stack_v(&l1i, &zero),
        ),
        Distribution::Weighted { c } => {
            if !c[0].is_finite() || !c[1].is_finite() || (c[0] + c[1] - 1.0).abs() > 1e-9 {
                return Err(ReferenceError::BadModel {
                    what: "weighted distribution needs finite c1 + c2 = 1",
                });
            }
            weighted(c[0], c[1])
        }
        Distribution::NoSqueeze => weighted(0.5, 0.5),
        Distribution::Orthogonal => {
            let psi = stack_v(&(-&l1i), &l2i);
            let ptp_inv = (psi.transpose() * &psi)
                .try_inverse()
                .ok_or(ReferenceError::Singular { what: "ΨᵀΨ" })?;
            let llt_inv = (&l * l.transpose())
                .try_inverse()
                .ok_or(ReferenceError::Singular { what: "LLᵀ" })?;
            let m = ptp_inv * psi.transpose();
            let phi = l.transpose() * llt_inv;
            (psi, m, phi)
        }
    };
    Ok(DistributionMatrices {
        dim: k,
        l_blocks: [l1, l2],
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
