//! De Pascali et al. 2019 (P, `papers/depascali-2019-decoupling-internal-wrenches.txt`): the grasp
//! matrix, the rigid-grasp constraint and the internal wrenches of N ≥ 2 end effectors holding
//! one object (SPEC.md §5, "De Pascali's quantities"), dense, **in P's own conventions**:
//!
//! - P's grasp vector `r^P_i = p_i − p_o` points from the object CM to end effector i — the
//!   opposite of Unseren's `r_i` ([`super::grasp_vectors`], tip → CM): `r^P_i = −r_i`. To keep the
//!   two apart, everything here is built from absolute world positions (tip origins `p_i`, object
//!   CM `p_o`), and P's vector is only ever called `r_p`.
//! - P's `h_i` is the wrench the object exerts **on** end effector i, at the tip origin: `h = −f_c`
//!   (`f_c` = Unseren's wrench by the arms on the object). `h_o = −G h` (eq. 1) is the wrench on
//!   the object about its CM; with `G(r^P) = L` numerically, `h_o = L f_c`.
//! - Twists and wrenches are `[linear; angular]`, world-aligned, as in SPEC.md §1; `ẍ_i` is the
//!   classical acceleration `[p̈_i; ω̇_i]` of tip i.
//!
//! Planar pairs use the task coordinates `[x, y, θ_z]` (rows 0, 1, 5 of every 6-block): `G` is
//! 3×3N, `Ā` 3(N−1)×3N, `b`, `b̄` their task entries, and only `ω_z` of the angular velocity.

use super::crba::crba;
use super::jacobian::{jacobian, task_jacobian};
use super::kinematics::{object_pose, tip_pose};
use super::util::{PLANAR_ROWS, skew};
use super::{ReferenceError, check_vec, split_arms};
use coopdyn_runtime::model::{ArmModel, PairModel};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::vec::Vec;

/// The geometry P's quantities are built from, at one instant.
#[derive(Clone, Debug)]
pub struct DePascaliGeometry {
    /// Planar task space `[x, y, θ_z]` instead of the spatial one.
    pub planar: bool,
    /// Object CM position `p_o` (world).
    pub p_o: Vector3<f64>,
    /// End-effector (tip origin) positions `p_1 … p_N` (world), pair.toml order.
    pub p: Vec<Vector3<f64>>,
    /// Object angular velocity `ω_o` (world); planar pairs use only its z component.
    pub omega_o: Vector3<f64>,
}

/// `[[I, 0], [S(a), I]]` (6×6): `G`'s block for `a = r^P_i`, `X_k` for `a = p_k − p_1`.
fn lower_shear(a: &Vector3<f64>) -> DMatrix<f64> {
    let mut x = DMatrix::identity(6, 6);
    x.view_mut((3, 0), (3, 3)).copy_from(&skew(a));
    x
}

/// Restrict a matrix of 6×6 blocks to the planar rows and columns 0, 1, 5 of every block.
fn planar_blocks(m: &DMatrix<f64>) -> DMatrix<f64> {
    let idx = |t: usize| 6 * (t / 3) + PLANAR_ROWS[t % 3];
    DMatrix::from_fn(m.nrows() / 2, m.ncols() / 2, |i, j| m[(idx(i), idx(j))])
}

/// Restrict a vector of 6-blocks to the planar entries 0, 1, 5 of every block.
fn planar_entries(v: &DVector<f64>) -> DVector<f64> {
    DVector::from_fn(v.len() / 2, |t, _| v[6 * (t / 3) + PLANAR_ROWS[t % 3]])
}

fn finite3(what: &'static str, v: &Vector3<f64>) -> Result<(), ReferenceError> {
    check_vec(what, v.as_slice(), 3)
}

impl DePascaliGeometry {
    /// Geometry from explicit positions and angular velocity; needs N ≥ 2 end effectors and
    /// finite inputs.
    pub fn new(
        p_o: Vector3<f64>,
        p: Vec<Vector3<f64>>,
        omega_o: Vector3<f64>,
        planar: bool,
    ) -> Result<Self, ReferenceError> {
        if p.len() < 2 {
            return Err(ReferenceError::BadModel {
                what: "De Pascali's quantities need at least two end effectors",
            });
        }
        finite3("p_o", &p_o)?;
        finite3("omega_o", &omega_o)?;
        for pi in &p {
            finite3("p", pi)?;
        }
        Ok(DePascaliGeometry {
            planar,
            p_o,
            p,
            omega_o,
        })
    }

    /// Geometry of a pair at `q`, `q̇` (arm by arm): `p_i` = tip origins, `p_o` = the object CM
    /// as arm 1 holds it, `ω_o` = arm 1's tip angular velocity (= the object's, on
    /// closure-consistent states).
    pub fn of_pair(pair: &PairModel, q: &[f64], qd: &[f64]) -> Result<Self, ReferenceError> {
        let qs = split_arms(pair, "q", q)?;
        let qds = split_arms(pair, "qd", qd)?;
        let mut p = Vec::with_capacity(qs.len());
        for (arm, qi) in pair.arms.iter().zip(&qs) {
            p.push(tip_pose(arm, qi)?.0);
        }
        let (p_o, _) = object_pose(&pair.arms[0], qs[0])?;
        let tw = jacobian(&pair.arms[0], qs[0])? * DVector::from_column_slice(qds[0]);
        let w = Vector3::new(tw[3], tw[4], tw[5]);
        Self::new(p_o, p, w, pair.planar)
    }

    /// Number of end effectors N.
    pub fn arms(&self) -> usize {
        self.p.len()
    }

    /// Task dimension k: 6, or 3 planar.
    pub fn dim(&self) -> usize {
        if self.planar { 3 } else { 6 }
    }

    /// P's grasp vectors `r^P_i = p_i − p_o` (object CM → end effector i; `= −r_i` of Unseren).
    pub fn r_p(&self) -> Vec<Vector3<f64>> {
        self.p.iter().map(|pi| pi - self.p_o).collect()
    }

    /// The angular velocity the formulas use: `ω_o`, or `(0, 0, ω_z)` for planar pairs.
    fn omega(&self) -> Vector3<f64> {
        if self.planar {
            Vector3::new(0.0, 0.0, self.omega_o[2])
        } else {
            self.omega_o
        }
    }

    /// Grasp matrix `G(r^P) = [[I, 0, …, I, 0], [S(r^P_1), I, …, S(r^P_N), I]]` (P eq. 1; k×kN):
    /// `h_o = −G h`. Numerically `G = L` of [`super::distribution_matrices`].
    pub fn grasp_matrix(&self) -> DMatrix<f64> {
        let n = self.arms();
        let mut g = DMatrix::zeros(6, 6 * n);
        for (i, ri) in self.r_p().iter().enumerate() {
            g.view_mut((0, 6 * i), (6, 6)).copy_from(&lower_shear(ri));
        }
        if self.planar { planar_blocks(&g) } else { g }
    }

    /// Centripetal term of the rigid-grasp constraint `ẍ = Gᵀ ẍ_o + b` (P eq. 3b, 5; kN):
    /// `b_i = [S(ω_o)² r^P_i; 0]`.
    pub fn b(&self) -> DVector<f64> {
        let w2 = skew(&self.omega()).pow(2);
        let mut b = DVector::zeros(6 * self.arms());
        for (i, ri) in self.r_p().iter().enumerate() {
            b.rows_mut(6 * i, 3).copy_from(&(w2 * ri));
        }
        if self.planar { planar_entries(&b) } else { b }
    }

    /// `X_k = [[I, 0], [S(p_k − p_1), I]]` (6×6, spatial; `1 ≤ k < N`, 0-based): `ẋ_k = X_kᵀ ẋ_1`
    /// is the rigid motion of end effector k with end effector 1.
    fn x_k(&self, k: usize) -> DMatrix<f64> {
        lower_shear(&(self.p[k] - self.p[0]))
    }

    /// `Ā` (P eq. 23b, sign as in SPEC.md §5; k(N−1)×kN): block row k−1 (k = 2…N) holds `−X_kᵀ`
    /// in block column 1 and `I` in block column k, so `Ā ẋ = 0` is the rigid constraint between
    /// end effectors 1 and k. P prints the offsets as `r_1i = r_1 − r_i = p_1 − p_i`; with that
    /// sign `G Āᵀ ≠ 0`. The version here (`p_k − p_1`) satisfies `G Āᵀ = 0` (eq. 24), since
    /// `G_1 X_k = G_k`.
    pub fn a_bar(&self) -> DMatrix<f64> {
        let n = self.arms();
        let mut a = DMatrix::zeros(6 * (n - 1), 6 * n);
        for k in 1..n {
            let row = 6 * (k - 1);
            a.view_mut((row, 0), (6, 6))
                .copy_from(&(-self.x_k(k).transpose()));
            a.view_mut((row, 6 * k), (6, 6))
                .copy_from(&DMatrix::identity(6, 6));
        }
        if self.planar { planar_blocks(&a) } else { a }
    }

    /// `b̄` (P eq. 23c with the sign of [`Self::a_bar`]; k(N−1)): `b̄_k = [S(ω_o)²(p_k − p_1); 0]`,
    /// so that the rigid grasp gives `Ā ẍ = b̄` (and `Ā b = b̄`, `Ā Gᵀ = 0`).
    pub fn b_bar(&self) -> DVector<f64> {
        let n = self.arms();
        let w2 = skew(&self.omega()).pow(2);
        let mut b = DVector::zeros(6 * (n - 1));
        for k in 1..n {
            b.rows_mut(6 * (k - 1), 3)
                .copy_from(&(w2 * (self.p[k] - self.p[0])));
        }
        if self.planar { planar_entries(&b) } else { b }
    }
}

/// Inverse of `M = blkdiag(M_1 … M_N)` (each k×k), dense kN×kN.
fn block_inverse(m: &[DMatrix<f64>], k: usize) -> Result<DMatrix<f64>, ReferenceError> {
    let n = m.len();
    let mut out = DMatrix::zeros(k * n, k * n);
    for (i, mi) in m.iter().enumerate() {
        if mi.shape() != (k, k) {
            return Err(ReferenceError::Dimension {
                what: "M_i (rows × columns)",
                expected: k * k,
                got: mi.nrows() * mi.ncols(),
            });
        }
        check_vec("M_i", mi.as_slice(), k * k)?;
        let inv = mi
            .clone()
            .full_piv_lu()
            .try_inverse()
            .ok_or(ReferenceError::Singular { what: "M_i" })?;
        out.view_mut((k * i, k * i), (k, k)).copy_from(&inv);
    }
    Ok(out)
}

fn check_shape(
    what: &'static str,
    a: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ReferenceError> {
    if a.shape() != (rows, cols) {
        return Err(ReferenceError::Dimension {
            what,
            expected: rows * cols,
            got: a.nrows() * a.ncols(),
        });
    }
    check_vec(what, a.as_slice(), rows * cols)
}

/// Formation-maintaining (internal) wrenches, P eq. 23a:
/// `h^int = Āᵀ(Ā M⁻¹ Āᵀ)⁻¹(b̄ − Ā M⁻¹ h^Σ)` (kN), for end-effector inertias `m` = `[M_1 … M_N]`
/// (k×k each, invertible), the non-interaction wrenches `h_sigma` (kN) and `Ā`, `b̄` of
/// [`DePascaliGeometry`]. In P's convention (wrenches on the end effectors); `G h^int = 0`.
pub fn internal_wrenches(
    a_bar: &DMatrix<f64>,
    b_bar: &DVector<f64>,
    m: &[DMatrix<f64>],
    h_sigma: &DVector<f64>,
) -> Result<DVector<f64>, ReferenceError> {
    let n = m.len();
    if n < 2 {
        return Err(ReferenceError::BadModel {
            what: "internal wrenches need at least two end effectors (M_i)",
        });
    }
    let k = m[0].nrows();
    check_shape("a_bar", a_bar, k * (n - 1), k * n)?;
    check_vec("b_bar", b_bar.as_slice(), k * (n - 1))?;
    check_vec("h_sigma", h_sigma.as_slice(), k * n)?;
    let m_inv = block_inverse(m, k)?;
    let s = (a_bar * &m_inv * a_bar.transpose())
        .full_piv_lu()
        .solve(&(b_bar - a_bar * &m_inv * h_sigma))
        .ok_or(ReferenceError::Singular {
            what: "Ā M⁻¹ Āᵀ"
        })?;
    let h = a_bar.transpose() * s;
    if h.iter().any(|v| !v.is_finite()) {
        return Err(ReferenceError::Singular {
            what: "Ā M⁻¹ Āᵀ"
        });
    }
    Ok(h)
}

/// Interaction wrenches of the whole system (object and end effectors), P eq. 10 (Gauss'
/// principle): with `A = [−Gᵀ | I]`, `M̌ = blkdiag(M_o, M_1 … M_N)`,
/// `[h_o; h] = Aᵀ(A M̌⁻¹ Aᵀ)⁻¹(b − A M̌⁻¹ [h_o^Σ; h^Σ])`. Inputs: `g` = `G` (k×kN), `b` (kN, eq. 5),
/// the object inertia `m_o` (k×k), the end-effector inertias `m`, the non-interaction wrenches
/// `h_o_sigma` (k) on the object and `h_sigma` (kN) on the end effectors. Returns `(h_o, h)`;
/// the accelerations then follow from `M_o ẍ_o = h_o^Σ + h_o` (eq. 8) and `M ẍ = h^Σ + h` (eq. 6).
pub fn interaction_wrenches(
    g: &DMatrix<f64>,
    b: &DVector<f64>,
    m_o: &DMatrix<f64>,
    m: &[DMatrix<f64>],
    h_o_sigma: &DVector<f64>,
    h_sigma: &DVector<f64>,
) -> Result<(DVector<f64>, DVector<f64>), ReferenceError> {
    let n = m.len();
    if n < 2 {
        return Err(ReferenceError::BadModel {
            what: "interaction wrenches need at least two end effectors (M_i)",
        });
    }
    let k = m[0].nrows();
    check_shape("g", g, k, k * n)?;
    check_vec("b", b.as_slice(), k * n)?;
    check_vec("h_o_sigma", h_o_sigma.as_slice(), k)?;
    check_vec("h_sigma", h_sigma.as_slice(), k * n)?;
    check_shape("m_o", m_o, k, k)?;
    let mut all = std::vec![m_o.clone()];
    all.extend(m.iter().cloned());
    let m_inv = block_inverse(&all, k)?;
    let size = k * (n + 1);
    let mut a = DMatrix::zeros(k * n, size);
    a.view_mut((0, 0), (k * n, k)).copy_from(&(-g.transpose()));
    a.view_mut((0, k), (k * n, k * n))
        .copy_from(&DMatrix::identity(k * n, k * n));
    let mut hs = DVector::zeros(size);
    hs.rows_mut(0, k).copy_from(h_o_sigma);
    hs.rows_mut(k, k * n).copy_from(h_sigma);
    let lambda = (&a * &m_inv * a.transpose())
        .full_piv_lu()
        .solve(&(b - &a * &m_inv * hs))
        .ok_or(ReferenceError::Singular {
            what: "A M̌⁻¹ Aᵀ"
        })?;
    let w = a.transpose() * lambda;
    if w.iter().any(|v| !v.is_finite()) {
        return Err(ReferenceError::Singular {
            what: "A M̌⁻¹ Aᵀ"
        });
    }
    Ok((w.rows(0, k).into_owned(), w.rows(k, k * n).into_owned()))
}

/// End-effector inertia of an arm, `Λ_i = (J_i D_i⁻¹ J_iᵀ)⁻¹` (k×k; SPEC.md §5 "On URDF arms"),
/// with the task Jacobian (rows `[v_x, v_y, ω_z]` when `planar`). With
/// `τ_i = C_i + J_iᵀ(h_i^Σ − Λ_i J̇_i q̇_i)` the arm's tip obeys P's eq. 6, `Λ_i ẍ_i = h_i^Σ + h_i`.
pub fn end_effector_inertia(
    arm: &ArmModel,
    q: &[f64],
    planar: bool,
) -> Result<DMatrix<f64>, ReferenceError> {
    let j = task_jacobian(arm, q, planar)?;
    let d = crba(arm, q)?;
    let d_inv_jt = d
        .full_piv_lu()
        .solve(&j.transpose())
        .ok_or(ReferenceError::Singular { what: "D_i" })?;
    let lambda = (&j * d_inv_jt)
        .full_piv_lu()
        .try_inverse()
        .ok_or(ReferenceError::Singular {
            what: "J_i D_i⁻¹ J_iᵀ",
        })?;
    if lambda.iter().any(|v| !v.is_finite()) {
        return Err(ReferenceError::Singular {
            what: "J_i D_i⁻¹ J_iᵀ",
        });
    }
    Ok(lambda)
}

/// Object inertia in P's form, `M_o = blkdiag(m I, K_c)` (6×6), or `diag(m, m, K_c,zz)` planar.
pub fn object_inertia_matrix(m: f64, kc: &Matrix3<f64>, planar: bool) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(6, 6);
    for t in 0..3 {
        out[(t, t)] = m;
    }
    out.view_mut((3, 3), (3, 3)).copy_from(kc);
    if planar { planar_blocks(&out) } else { out }
}
