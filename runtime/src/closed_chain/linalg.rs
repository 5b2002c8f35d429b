//! Small fixed-size linear-algebra helpers of the closed-chain layer: task-space selection, skew
//! matrices, a partial-pivoting LU with a pivot-ratio conditioning estimate, the rotation log.
//!
//! Everything is stack-allocated and panic-free: loops are bounded by the const sizes, so every
//! index is in range by construction.

use nalgebra::{Matrix3, Matrix6, SMatrix, SVector, Vector3, Vector6};

/// Index in the spatial `[v; ω]` (or `[f; n]`) 6-vector of task coordinate `i`: the identity for
/// `M = 6`, `[v_x, v_y, ω_z]` = spatial 0, 1, 5 for the planar `M = 3` (SPEC.md §4).
#[inline]
pub const fn task_index<const M: usize>(i: usize) -> usize {
    if M == 6 {
        i
    } else {
        match i {
            0 => 0,
            1 => 1,
            _ => 5,
        }
    }
}

/// The zero matrix, in constant context.
pub const fn zeros<const R: usize, const C: usize>() -> SMatrix<f64, R, C> {
    SMatrix::from_array_storage(nalgebra::ArrayStorage([[0.0; R]; C]))
}

/// Restrict a spatial 6×6 matrix to the task coordinates (M×M).
#[inline]
pub fn restrict<const M: usize>(m: &Matrix6<f64>) -> SMatrix<f64, M, M> {
    SMatrix::from_fn(|i, j| m[(task_index::<M>(i), task_index::<M>(j))])
}

/// Restrict a spatial 6-vector to the task coordinates.
#[inline]
pub fn restrict_vec<const M: usize>(v: &Vector6<f64>) -> SVector<f64, M> {
    SVector::from_fn(|i, _| v[task_index::<M>(i)])
}

/// Embed a task vector into a spatial 6-vector (zeros in the non-task coordinates).
#[inline]
pub fn expand_vec<const M: usize>(v: &SVector<f64, M>) -> Vector6<f64> {
    let mut out = Vector6::zeros();
    for i in 0..M {
        out[task_index::<M>(i)] = v[i];
    }
    out
}

/// Task rows of a 6×N kernel matrix (rows `[v; ω]`).
#[inline]
pub fn task_rows<const M: usize, const N: usize>(j: &[[f64; N]; 6]) -> SMatrix<f64, M, N> {
    SMatrix::from_fn(|i, k| j[task_index::<M>(i)][k])
}

/// Task entries of a 6-vector kernel output.
#[inline]
pub fn task_entries<const M: usize>(v: &[f64; 6]) -> SVector<f64, M> {
    SVector::from_fn(|i, _| v[task_index::<M>(i)])
}

/// `S(a)`: `S(a) b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Row-major array to a fixed-size matrix.
#[inline]
pub fn mat_from<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| a[i][j])
}

/// Row-major 3×3 array to a matrix.
#[inline]
pub fn mat3(a: &[[f64; 3]; 3]) -> Matrix3<f64> {
    mat_from(a)
}

/// Rotation logarithm `θ a` (`R = exp(S(θ a))`, `0 ≤ θ ≤ π`): `atan2` of the skew part away from
/// `π` (accurate near the identity), the axis from the symmetric part near `π`.
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let vee = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = libm::sqrt(vee.dot(&vee));
    let c = ((r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - 1.0) * 0.5).clamp(-1.0, 1.0);
    let theta = libm::atan2(s, c);
    if c > -0.5 {
        if s < 1e-300 {
            return Vector3::zeros();
        }
        return vee * (theta / s);
    }
    // Near π: (R + Rᵀ)/2 − cos θ I = (1 − cos θ) a aᵀ; take the largest column.
    let sym = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
    let mut k = 0;
    for i in 1..3 {
        if sym[(i, i)] > sym[(k, k)] {
            k = i;
        }
    }
    let a: Vector3<f64> = sym.column(k).into_owned();
    let n = libm::sqrt(a.dot(&a));
    if !(n > 1e-300) {
        return Vector3::zeros();
    }
    let mut a = a / n;
    if a.dot(&vee) < 0.0 {
        a = -a;
    }
    a * theta
}

/// `Σ terms` added pairwise (a balanced tree): `⌈log₂ N⌉` dependent additions instead of `N − 1`.
/// The terms of a dot product are ready together; a running sum would make each one wait for the
/// previous addition (floating-point addition is not reassociated by the compiler).
#[inline(always)]
pub(crate) fn tree_sum<const N: usize>(terms: [f64; N]) -> f64 {
    let mut t = terms;
    let mut len = N;
    while len > 1 {
        let half = len / 2;
        for i in 0..half {
            t[i] = t[2 * i] + t[2 * i + 1];
        }
        if len % 2 == 1 {
            t[half] = t[len - 1];
        }
        len = half + len % 2;
    }
    t.first().copied().unwrap_or(0.0)
}

mod lu;
mod null_lu;
pub use lu::Lu;
pub use null_lu::{NullLu, cofactor_null_vector};

use core::hint::select_unpredictable as select;

/// The permutation `perm` (distinct entries) is odd: the parity of its inversions.
#[inline(always)]
fn odd_permutation(perm: &[usize]) -> bool {
    let mut inversions = 0usize;
    for (i, a) in perm.iter().enumerate() {
        for b in &perm[i + 1..] {
            inversions += usize::from(a > b);
        }
    }
    inversions % 2 == 1
}

/// In-place LU with partial (row) pivoting of a tall `R × C` matrix (`R ≥ C`): `P A = L U` with
/// `L` (R×C, unit diagonal implied) below the diagonal, `U` (C×C) above it and `1/u_kk` on it;
/// `perm[i]` is the original row now at row `i`. Returns the pivots' `(min |u_kk|, max |u_kk|,
/// sign of Π u_kk negative, some pivot zero or not finite)`.
///
/// No store to a data-dependent address and no early exit: the pivot row is bubbled to row `k`
/// while the column is searched ([`pivot_to_top`]), and the first steps are unrolled, so a 6×6
/// factorisation costs about what its arithmetic does (≈ 45–60 ns here, against ≈ 120 ns for the
/// textbook loop with `swap` and an early exit). A zero pivot does not stop the elimination: the
/// caller flags the result instead.
#[inline(always)]
fn partial_pivot_lu<const R: usize, const C: usize>(
    a: &mut [[f64; C]; R],
    perm: &mut [usize; R],
) -> (f64, f64, bool, bool) {
    *perm = core::array::from_fn(|i| i);
    let (mut lo, mut hi, mut negative) = (f64::INFINITY, 0.0f64, false);
    // Sum of the pivot magnitudes: NaN or ∞ if any pivot is (min/max skip NaN).
    let mut sum = 0.0;
    for_each_step!(C, |k| {
        pivot_to_top(a, perm, k);
        let best = a[k][k].abs();
        lo = lo.min(best);
        hi = hi.max(best);
        sum += best;
        negative ^= a[k][k] < 0.0;
        eliminate_below(a, k);
    });
    (lo, hi, negative, !(lo > 0.0 && sum.is_finite()))
}

/// Row `k`'s elimination step shared by [`Lu`] and [`NullLu`]: rows below `k` lose their column-`k`
/// entry (`row_i -= f_i row_k`, `f_i = a_ik / a_kk` kept in place of the eliminated entry), and
/// `1/a_kk` replaces the pivot.
#[inline(always)]
fn eliminate_below<const R: usize, const C: usize>(a: &mut [[f64; C]; R], k: usize) {
    let inv = 1.0 / a[k][k];
    let pivot_row = a[k];
    for row in a.iter_mut().skip(k + 1) {
        let f = row[k] * inv;
        row[k] = f;
        for j in k + 1..C {
            row[j] -= f * pivot_row[j];
        }
    }
    a[k][k] = inv;
}

/// Partial pivoting's row exchange without a store to a data-dependent address: rows `k+1..R` are
/// compared in turn with row `k`, and a row whose column-`k` entry is larger in magnitude trades
/// places with it (both rows, and their `tag`s, rewritten through selects). Row `k` ends up
/// holding the first row of largest `|a_ik|`, as with a search and one swap; the other rows are
/// permuted among themselves, which `tag` records. The selects depend on comparisons of the
/// entries, not on an index: with a searched pivot index `p` and selects on `i == p`, LLVM turned
/// the unrolled exchange into a jump table on `p`. (It may still compile these selects to a
/// branch per comparison; forcing bit blends through an opaque mask was slower: 16.2 k → 18.1 k
/// instructions per dual_panda tick.)
#[inline(always)]
fn pivot_to_top<const R: usize, const C: usize>(
    a: &mut [[f64; C]; R],
    tag: &mut [usize; R],
    k: usize,
) {
    let (mut top, mut top_tag) = (a[k], tag[k]);
    for i in k + 1..R {
        let row = a[i];
        let larger = row[k].abs() > top[k].abs();
        for j in 0..C {
            a[i][j] = select(larger, top[j], row[j]);
            top[j] = select(larger, row[j], top[j]);
        }
        let t = tag[i];
        tag[i] = select(larger, top_tag, t);
        top_tag = select(larger, t, top_tag);
    }
    a[k] = top;
    tag[k] = top_tag;
}

/// Run `$body` for `$k = 0..$n`, the first eight steps written out: after inlining, each step's
/// loops then have constant bounds and are unrolled (LLVM does not unroll the outer loop of an
/// elimination by itself, and the rolled version is several times slower at these sizes). A
/// macro, not a function taking a closure: the closure would not be inlined.
macro_rules! for_each_step {
    ($n:expr, |$k:ident| $body:block) => {{
        let n: usize = $n;
        for_each_step!(@steps n, $k, $body, 0 1 2 3 4 5 6 7);
        for $k in 8..n $body
    }};
    (@steps $n:ident, $k:ident, $body:block, $($step:literal)*) => {
        $( if $step < $n { let $k: usize = $step; $body } )*
    };
}
use for_each_step;

#[cfg(test)]
mod tests {
    use super::tree_sum;

    #[test]
    fn tree_sum_adds_every_term_once() {
        assert_eq!(tree_sum([0.0f64; 0]), 0.0);
        assert_eq!(tree_sum([3.5]), 3.5);
        // Distinct powers of two: any lost or doubled term changes the (exact) sum.
        assert_eq!(
            tree_sum(core::array::from_fn::<f64, 7, _>(|i| (1u32 << i) as f64)),
            127.0
        );
        assert_eq!(
            tree_sum(core::array::from_fn::<f64, 12, _>(|i| (1u32 << i) as f64)),
            4095.0
        );
        // Pairwise: ((a + b) + (c + d)) + e, not a running sum.
        let t = [1.0, 1e-16, 1e-16, 1e-16, 1e-16];
        assert_eq!(tree_sum(t), (1.0 + 1e-16) + (1e-16 + 1e-16) + 1e-16);
    }
}
