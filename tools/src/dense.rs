//! Dense forms of the closed-chain layer's blocks for N arms (nalgebra's dynamic matrices), for
//! the inspection CLI and the checks: `L` (M×MN), `Ψ` (MN×M(N−1)), `M` (M(N−1)×MN), `Φ` (MN×M),
//! the matrices of [`MatricesView`](coopdyn_runtime::closed_chain::matrices::MatricesView), and De Pascali's `G`, `Ā`, `b̄` (SPEC.md §5, P's conventions).

use coopdyn_runtime::closed_chain::linalg::task_index;
use coopdyn_runtime::closed_chain::matrices::DenseView;
use coopdyn_runtime::closed_chain::{DistributionBlocks, TipState};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// `L`, `Ψ`, `M`, `Φ` of one state as dense matrices.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseDistribution {
    /// `L = [L_1 … L_N]` (M×MN).
    pub l: DMatrix<f64>,
    /// `Ψ` (MN×M(N−1)).
    pub psi: DMatrix<f64>,
    /// `M` (M(N−1)×MN).
    pub m: DMatrix<f64>,
    /// `Φ = [Φ_1; …; Φ_N]` (MN×M).
    pub phi: DMatrix<f64>,
}

/// The dense forms of `d` (block layout of `coopdyn_runtime::closed_chain::distribution`).
pub fn distribution<const M: usize, const NA: usize>(
    d: &DistributionBlocks<M, NA>,
) -> DenseDistribution {
    let (n, e) = (M * NA, M * (NA - 1));
    DenseDistribution {
        l: DMatrix::from_fn(M, n, |r, c| d.l[c / M][(r, c % M)]),
        psi: DMatrix::from_fn(n, e, |r, c| d.psi[r / M][1 + c / M][(r % M, c % M)]),
        m: DMatrix::from_fn(e, n, |r, c| d.m[1 + r / M][c / M][(r % M, c % M)]),
        phi: DMatrix::from_fn(n, M, |r, c| d.phi[r / M][(r % M, c)]),
    }
}

/// A [`DenseView`] as a matrix.
pub fn matrix(v: &DenseView<'_>) -> DMatrix<f64> {
    DMatrix::from_fn(v.rows, v.cols, |r, c| v.at(r, c))
}

/// Rows of a matrix (for JSON output: lists of rows).
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// De Pascali et al.'s grasp matrix and rigid-formation constraint at one state (SPEC.md §5, P
/// eq. 1, 3–5, 23), in P's conventions (its `r` points from the object CM to the tip; `h = −f_c`),
/// restricted to the task coordinates (`M` = 6, or the planar `[x, y, θ_z]`).
#[derive(Clone, Debug, PartialEq)]
pub struct DePascali {
    /// `G(r^P)` (M×MN): equal to U's `L`, since `h_o = −G h = G f_c`.
    pub g: DMatrix<f64>,
    /// `Ā` (M(N−1)×MN): block row `k − 1` has `−X_kᵀ` in block column 1 and `I` in block column
    /// `k`, `X_k = [[I, 0], [S(p_k − p_1), I]]`.
    pub a_bar: DMatrix<f64>,
    /// `b̄` (M(N−1)): `b̄_k = [S(ω_o)²(p_k − p_1); 0]`.
    pub b_bar: DVector<f64>,
}

fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// [`DePascali`] from the tip positions `p_i` and the object angular velocity `omega` (world);
/// `r` are U's grasp vectors (tip → CM), for `G`.
pub fn de_pascali<const M: usize, const NA: usize>(
    tips: &[&TipState<M>; NA],
    r: &[Vector3<f64>; NA],
    omega: &Vector3<f64>,
    planar: bool,
) -> DePascali {
    let w = if planar {
        Vector3::new(0.0, 0.0, omega[2])
    } else {
        *omega
    };
    let p: Vec<Vector3<f64>> = tips.iter().map(|t| Vector3::from(t.p)).collect();
    let task = |m6: &dyn Fn(usize, usize) -> f64, i: usize, j: usize| {
        m6(task_index::<M>(i), task_index::<M>(j))
    };
    // Spatial 6×6 blocks: G_i = [[I, 0], [S(r^P_i), I]], r^P_i = −r_i (planar: z dropped).
    let g = DMatrix::from_fn(M, M * NA, |row, col| {
        let (i, c) = (col / M, col % M);
        let rp = -if planar {
            Vector3::new(r[i][0], r[i][1], 0.0)
        } else {
            r[i]
        };
        let s = skew(&rp);
        task(
            &|a, b| match (a < 3, b < 3) {
                (true, true) | (false, false) => f64::from(u8::from(a == b)),
                (false, true) => s[(a - 3, b)],
                (true, false) => 0.0,
            },
            row,
            c,
        )
    });
    let mut a_bar = DMatrix::zeros(M * (NA - 1), M * NA);
    let mut b_bar = DVector::zeros(M * (NA - 1));
    for k in 1..NA {
        let mut d = p[k] - p[0];
        if planar {
            d[2] = 0.0;
        }
        let s = skew(&d);
        // −X_kᵀ = −[[I, S(d)ᵀ], [0, I]].
        let neg_xt = |a: usize, b: usize| match (a < 3, b < 3) {
            (true, true) | (false, false) => -f64::from(u8::from(a == b)),
            (true, false) => -s[(b - 3, a)],
            (false, true) => 0.0,
        };
        let acc = skew(&w) * skew(&w) * d;
        for i in 0..M {
            for j in 0..M {
                a_bar[(M * (k - 1) + i, j)] = task(&neg_xt, i, j);
            }
            a_bar[(M * (k - 1) + i, M * k + i)] = 1.0;
            let t = task_index::<M>(i);
            b_bar[M * (k - 1) + i] = if t < 3 { acc[t] } else { 0.0 };
        }
    }
    DePascali { g, a_bar, b_bar }
}
