//! Small helpers shared by the reference modules: pose conversion, skew matrices, Rodrigues'
//! formula, the rotation logarithm, URDF rpy.

use coopdyn_runtime::model::Pose;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Rotation matrix of a [`Pose`] (stored row-major).
pub fn pose_rot(p: &Pose) -> Matrix3<f64> {
    let r = &p.rot;
    Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    )
}

/// Translation of a [`Pose`].
pub fn pose_xyz(p: &Pose) -> Vector3<f64> {
    Vector3::new(p.xyz[0], p.xyz[1], p.xyz[2])
}

/// Build a [`Pose`] from a rotation matrix and a translation.
pub fn make_pose(rot: &Matrix3<f64>, xyz: &Vector3<f64>) -> Pose {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = rot[(i, j)];
        }
    }
    Pose {
        rot: r,
        xyz: [xyz[0], xyz[1], xyz[2]],
    }
}

/// URDF rpy: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
pub fn rpy_to_rot(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// Skew matrix: `skew(a) * b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Rotation by `angle` about the unit vector `axis` (Rodrigues' formula).
pub fn axis_angle(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = skew(axis);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// Rotation logarithm: the vector `θ a` with `R = exp(S(θ a))`, `0 ≤ θ ≤ π`.
///
/// Accurate near the identity (uses `atan2` of the skew part rather than `acos` of the trace)
/// and near `θ = π` (axis from the symmetric part).
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let vee = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = vee.norm();
    let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let theta = s.atan2(c);
    if c > -0.9 {
        // θ < ~154°: the skew part is well conditioned.
        if s < 1e-300 {
            return Vector3::zeros();
        }
        return vee * (theta / s);
    }
    // Near π: R + Rᵀ = 2 cosθ I + 2 (1 − cosθ) a aᵀ.
    let sym = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
    let k = (0..3)
        .max_by(|&i, &j| sym[(i, i)].total_cmp(&sym[(j, j)]))
        .unwrap_or(0);
    let mut a: Vector3<f64> = sym.column(k).into_owned();
    let n = a.norm();
    if n < 1e-300 {
        return Vector3::zeros();
    }
    a /= n;
    if a.dot(&vee) < 0.0 {
        a = -a;
    }
    a * theta
}

/// Rows of a 6-row matrix that make up the planar task space `[v_x, v_y, ω_z]` (SPEC.md §4).
pub const PLANAR_ROWS: [usize; 3] = [0, 1, 5];

/// Select rows of a matrix (e.g. [`PLANAR_ROWS`] of a 6×N Jacobian).
pub fn select_rows(m: &DMatrix<f64>, rows: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), m.ncols(), |i, j| m[(rows[i], j)])
}

/// Select entries of a vector.
pub fn select_entries(v: &DVector<f64>, rows: &[usize]) -> DVector<f64> {
    DVector::from_fn(rows.len(), |i, _| v[rows[i]])
}

/// Moore–Penrose pseudo-inverse through the SVD; `None` if the SVD fails.
pub fn pinv(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let svd = m.clone().svd(true, true);
    let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    let tol = smax * 1e-13 * (m.nrows().max(m.ncols()) as f64);
    svd.pseudo_inverse(tol).ok()
}

/// `a·b` as the unevaluated sum `p + e` (exact; Dekker's TwoProduct through a fused multiply-add).
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// `a + b` as the unevaluated sum `s + e` (exact; Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let z = s - a;
    (s, (a - (s - z)) + (b - z))
}

/// Inverse of a square matrix, accurate to about one rounding of its entries: a full-pivoting LU
/// inverse `X`, then steps of iterative refinement `X ← X + X(I − A X)` whose residual `I − A X`
/// is computed as if in twice the working precision (compensated dot products, Ogita–Rump–Oishi
/// 2005, "Accurate sum and dot product", Algorithm Dot2; refinement: Higham, *Accuracy and
/// Stability of Numerical Algorithms*, §14.3). `None` if `a` is not square or is singular.
///
/// A plain LU inverse leaves errors of a few units in the last place even where the exact
/// inverse has structural zeros and ones; refined, such entries come out (nearly) exact.
pub fn accurate_inverse(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    if a.ncols() != n {
        return None;
    }
    let mut x = a.clone().full_piv_lu().try_inverse()?;
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    for _ in 0..2 {
        let r = DMatrix::from_fn(n, n, |i, j| {
            let (mut s, mut c) = (if i == j { 1.0 } else { 0.0 }, 0.0);
            for k in 0..n {
                let (p, e) = two_product(-a[(i, k)], x[(k, j)]);
                let (t, f) = two_sum(s, p);
                s = t;
                c += f + e;
            }
            s + c
        });
        x += &x * r;
    }
    Some(x)
}
