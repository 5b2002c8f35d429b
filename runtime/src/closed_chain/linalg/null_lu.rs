//! Null vector and minimum-norm solves of an `M × (M + 1)` matrix from one LU of its transpose.

use super::{odd_permutation, partial_pivot_lu, tree_sum};
use nalgebra::{SMatrix, SVector};

/// LU with partial pivoting of `Jᵀ` for an `M × (M + 1)` matrix `J` (an arm with one redundant
/// joint): `P Jᵀ = [L₁; l₂ᵀ] U`, i.e. `J` with its columns pivoted. The `M` pivot rows of `Jᵀ`
/// are the columns kept, the one left over (`k`) gives the null vector `J n = 0` as the
/// generalised cross product of the rows of `J` (see [`cofactor_null_vector`]): with `n_k = 1`,
/// `L₁ᵀ n₁ = −l₂`. Minimum-norm solutions of `J x = b` come from the same factors
/// (`Uᵀ L₁ᵀ x₁ = b`, then the null component removed), so a redundant arm's tick needs one
/// factorisation. Partial pivoting of a full-column-rank `Jᵀ` never meets a zero pivot, so this
/// finds an invertible `M × M` part of `J` whenever `J` has full rank.
#[derive(Clone, Copy, Debug)]
pub struct NullLu<const M: usize, const N: usize> {
    /// The factors of `P Jᵀ` (N×M): `L` below the diagonal (unit diagonal implied; row `M` is
    /// `l₂ᵀ`), `U` above it, `1/u_ii` on it.
    a: [[f64; M]; N],
    /// Original column of `J` at each pivot position; `cols[M]` is the one left over.
    cols: [usize; N],
    /// Pivot position of each original column (`cols[pos[c]] = c`).
    pos: [usize; N],
    /// `n = c/|c|`, `c_j = (−1)^j det(J without column j)`.
    pub null: SVector<f64, N>,
    /// `n` in pivot order (`null_pivot[i] = n[cols[i]]`).
    null_pivot: [f64; N],
    /// `min |u_ii| / max |u_ii|` (0 when rank deficient).
    pub pivot_ratio: f64,
    /// `false` when `N ≠ M + 1`, J is rank deficient or not finite.
    pub ok: bool,
}

impl<const M: usize, const N: usize> NullLu<M, N> {
    /// A placeholder for "not factorised".
    pub const NONE: Self = NullLu {
        a: [[0.0; M]; N],
        cols: [0; N],
        pos: [0; N],
        null: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
        null_pivot: [0.0; N],
        pivot_ratio: 0.0,
        ok: false,
    };

    /// Factorise `j`. The sign of the null vector: `c = c_k v` with `v` the null vector with a 1
    /// at the column `k` left over, `sign(c_k) = (−1)^k sign(det J₋ₖ)`, and
    /// `det J₋ₖ = sgn(sort of the kept columns) · Π u_ii` (the rows of `J` are not permuted).
    pub fn new(j: &SMatrix<f64, M, N>) -> Self {
        let mut out = Self::NONE;
        out.factor(j);
        out
    }

    /// [`NullLu::new`] in place, where the tick keeps it (what the solves read is overwritten; when
    /// `ok` comes out false, `null` is zero and the other fields are not meaningful).
    pub fn factor(&mut self, j: &SMatrix<f64, M, N>) {
        let out = self;
        out.ok = false;
        out.pivot_ratio = 0.0;
        if N != M + 1 {
            return;
        }
        // J's column-major storage is Jᵀ row by row. Factorised in a local copy and stored after:
        // in place in `self` every elimination step went through memory (dual_panda's tick was
        // ≈ 65 ns slower, 290 instructions more).
        let mut a = j.data.0;
        let mut cols = [0; N];
        let (lo, hi, negative, bad) = partial_pivot_lu(&mut a, &mut cols);
        out.a = a;
        out.cols = cols;
        out.null = SVector::zeros();
        if bad {
            return;
        }
        // Null vector in pivot order: L₁ᵀ y = −l₂, y_M = 1.
        let mut y: [f64; N] = core::array::from_fn(|i| if i < M { -out.a[M][i] } else { 1.0 });
        solve_l1_transpose(&out.a, &mut y);
        let k = out.cols[M];
        let flip = negative ^ odd_permutation(&out.cols[..M]) ^ (k % 2 == 1);
        out.pos = inverse_permutation(&out.cols);
        let norm = libm::sqrt(tree_sum(y.map(|v| v * v)));
        if !(norm > 0.0 && norm.is_finite()) {
            return;
        }
        let scale = if flip { -1.0 / norm } else { 1.0 / norm };
        out.null_pivot = y.map(|v| v * scale);
        out.null = SVector::from_fn(|c, _| at(&out.null_pivot, out.pos[c]));
        out.pivot_ratio = lo / hi;
        out.ok = true;
    }

    /// The minimum-norm solution `J⁺ b` of `J x = b`: the particular solution with `x_k = 0`
    /// (`Self::particular`), minus its component along the null vector.
    pub fn solve_min_norm(&self, b: &SVector<f64, M>) -> SVector<f64, N> {
        self.solve_min_norm_plus(b, 0.0)
    }

    /// `J⁺ b + t n` (the solutions of `J x = b` are `J⁺ b` plus multiples of `n`): the particular
    /// solution `x` with its component along `n` set to `t`, `x − n (nᵀx − t)`. Zero when not
    /// factorised.
    pub fn solve_min_norm_plus(&self, b: &SVector<f64, M>, t: f64) -> SVector<f64, N> {
        if !self.ok {
            return SVector::zeros();
        }
        let z = self.particular(b);
        let along = self.null_dot(&z) - t;
        SVector::from_fn(|c, _| at(&z, self.pos[c]) - self.null[c] * along)
    }

    /// `J⁺ᵀ v = (JJᵀ)⁻¹ J v`, so that `vᵀ J⁺ b = (J⁺ᵀ v) · b` for any `b` with one solve that does
    /// not wait for `b`. It solves `Jᵀ y = v − n (nᵀv)` (the part of `v` in the row space of
    /// `J`, for which the system is consistent) with the first `M` rows of `P Jᵀ = L U`:
    /// `L₁ w = (P v)₁` forward, `U y = w` backward. Zero when not factorised.
    pub fn pinv_transpose_times(&self, v: &[f64; N]) -> SVector<f64, M> {
        if !self.ok {
            return SVector::zeros();
        }
        let a = &self.a;
        let pv: [f64; N] = core::array::from_fn(|i| at(v, self.cols[i]));
        let along = self.null_dot(&pv);
        let mut w = [0.0; M];
        for i in 0..M {
            let mut s = pv[i] - self.null_pivot[i] * along;
            for (r, wr) in w.iter().enumerate().take(i) {
                s -= a[i][r] * wr;
            }
            w[i] = s;
        }
        for i in (0..M).rev() {
            let mut s = w[i];
            for j in (i + 1..M).rev() {
                s -= a[i][j] * w[j];
            }
            w[i] = s * a[i][i];
        }
        SVector::from_fn(|i, _| w[i])
    }

    /// The particular solution of `J x = b` with `x_k = 0`, in pivot order: `Uᵀ w = b` forward,
    /// `L₁ᵀ x₁ = w` backward ([`solve_l1_transpose`]); `z[M] = 0`.
    #[inline(always)]
    fn particular(&self, b: &SVector<f64, M>) -> [f64; N] {
        let a = &self.a;
        let mut z = [0.0; N];
        for i in 0..M {
            let mut s = b[i];
            for (r, zr) in z.iter().enumerate().take(i) {
                s -= a[r][i] * zr;
            }
            z[i] = s * a[i][i];
        }
        solve_l1_transpose(a, &mut z);
        z
    }

    /// `nᵀx` for `x` in pivot order (pairwise sum: the terms are ready together).
    #[inline(always)]
    fn null_dot(&self, z: &[f64; N]) -> f64 {
        tree_sum(core::array::from_fn::<f64, N, _>(|i| {
            self.null_pivot[i] * z[i]
        }))
    }
}

/// `L₁ᵀ x = b` in place (`b` in `x[..M]`; `x[M]` is not read): back substitution with the unit
/// upper triangular `L₁ᵀ` of the factors `a` (`L₁` below the diagonal of its first `M` rows),
/// adding each step's latest unknown last, so a step waits on one multiply-add, not on `M − i`.
/// Serves the null vector (`b = −l₂`) and the particular solutions.
#[inline(always)]
fn solve_l1_transpose<const M: usize, const N: usize>(a: &[[f64; M]; N], x: &mut [f64; N]) {
    for i in (0..M).rev() {
        let mut s = x[i];
        for r in (i + 1..M).rev() {
            s -= a[r][i] * x[r];
        }
        x[i] = s;
    }
}

/// `x[i]`, 0 for an index out of range (the permutations' entries are in range by construction;
/// this keeps the gathers free of a panic path).
#[inline(always)]
fn at<const N: usize>(x: &[f64; N], i: usize) -> f64 {
    x.get(i).copied().unwrap_or(0.0)
}

/// The inverse of the permutation `cols` of `0..N` (`pos[cols[i]] = i`) without stores to
/// computed addresses or a branch: position `i` is written into the 4-bit field `cols[i]` of one
/// integer, then read back field by field. (Selects on `cols[i] == c` compiled to branches; a
/// scatter `pos[cols[i]] = i` makes the following loads wait on the stores, so it serves only
/// chains of more than 16 joints, which the fields cannot hold.)
#[inline(always)]
fn inverse_permutation<const N: usize>(cols: &[usize; N]) -> [usize; N] {
    if N > 16 {
        let mut pos = [0; N];
        for (i, &c) in cols.iter().enumerate() {
            if let Some(p) = pos.get_mut(c) {
                *p = i;
            }
        }
        return pos;
    }
    let mut fields = 0u64;
    for (i, &c) in cols.iter().enumerate() {
        fields |= (i as u64) << (4 * (c % 16));
    }
    core::array::from_fn(|c| ((fields >> (4 * (c % 16))) & 0xF) as usize)
}

/// Unit generalised cross product of the `M` rows of an `M × (M + 1)` matrix: `n = c / |c|` with
/// `c_j = (−1)^j det(J without column j)`, a null vector of `J` that is a smooth function of `J`
/// wherever `J` has full rank (no pivot choice shows in the result, no sign flips); from one LU
/// of `Jᵀ` ([`NullLu`]). `None` when `N ≠ M + 1`, when `J` is rank deficient or not
/// finite.
pub fn cofactor_null_vector<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
) -> Option<SVector<f64, N>> {
    let f = NullLu::new(j);
    f.ok.then_some(f.null)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition: `c_j = (−1)^j det(J without column j)` by M×M determinants.
    fn by_determinants<const M: usize, const N: usize, const K: usize>(
        j: &SMatrix<f64, M, N>,
    ) -> SVector<f64, N> {
        let mut c = SVector::<f64, N>::zeros();
        for col in 0..N {
            let sub = SMatrix::<f64, M, K>::from_fn(|r, s| j[(r, if s < col { s } else { s + 1 })]);
            let sq = SMatrix::<f64, M, M>::from_fn(|r, s| sub[(r, s)]);
            let det = super::super::Lu::new(&sq).det();
            c[col] = if col % 2 == 0 { det } else { -det };
        }
        c / libm::sqrt(c.dot(&c))
    }

    #[test]
    fn inverse_permutation_inverts() {
        let cols = [3usize, 0, 6, 1, 5, 2, 4];
        let pos = inverse_permutation(&cols);
        for (i, &c) in cols.iter().enumerate() {
            assert_eq!(pos[c], i);
        }
        let long: [usize; 20] = core::array::from_fn(|i| (7 * i + 3) % 20);
        let pos = inverse_permutation(&long);
        for (i, &c) in long.iter().enumerate() {
            assert_eq!(pos[c], i);
        }
    }

    #[test]
    fn cofactor_null_vector_matches_the_determinant_definition() {
        let mut rnd = crate::test_uniform_source(0x1234_5678_u64);
        for _ in 0..2000 {
            let j6 = SMatrix::<f64, 6, 7>::from_fn(|_, _| rnd());
            let n = cofactor_null_vector(&j6).unwrap();
            assert!((n - by_determinants::<6, 7, 6>(&j6)).amax() < 1e-11);
            assert!((j6 * n).amax() < 1e-12);
            let j3 = SMatrix::<f64, 3, 4>::from_fn(|_, _| rnd());
            let n = cofactor_null_vector(&j3).unwrap();
            assert!((n - by_determinants::<3, 4, 3>(&j3)).amax() < 1e-12);
        }
        for _ in 0..500 {
            let j6 = SMatrix::<f64, 6, 7>::from_fn(|_, _| rnd());
            let b = SVector::<f64, 6>::from_fn(|_, _| rnd());
            let x = NullLu::new(&j6).solve_min_norm(&b);
            let pinv = j6.transpose() * (j6 * j6.transpose()).try_inverse().unwrap();
            assert!((x - pinv * b).amax() < 1e-10 * (pinv * b).amax().max(1.0));
        }
        for _ in 0..500 {
            let j6 = SMatrix::<f64, 6, 7>::from_fn(|_, _| rnd());
            let v: [f64; 7] = core::array::from_fn(|_| rnd());
            let y = NullLu::new(&j6).pinv_transpose_times(&v);
            let dense = (j6 * j6.transpose()).try_inverse().unwrap() * (j6 * SVector::from(v));
            assert!((y - dense).amax() < 1e-10 * dense.amax().max(1.0));
            let j3 = SMatrix::<f64, 3, 4>::from_fn(|_, _| rnd());
            let v: [f64; 4] = core::array::from_fn(|_| rnd());
            let y = NullLu::new(&j3).pinv_transpose_times(&v);
            let dense = (j3 * j3.transpose()).try_inverse().unwrap() * (j3 * SVector::from(v));
            assert!((y - dense).amax() < 1e-10 * dense.amax().max(1.0));
        }
        let rank_deficient = NullLu::new(&SMatrix::<f64, 2, 3>::zeros());
        assert_eq!(
            rank_deficient.pinv_transpose_times(&[1.0; 3]),
            SVector::<f64, 2>::zeros()
        );
        assert!(cofactor_null_vector(&SMatrix::<f64, 2, 3>::zeros()).is_none());
        assert!(cofactor_null_vector(&SMatrix::<f64, 2, 4>::from_fn(|_, _| 1.0)).is_none());
    }
}
