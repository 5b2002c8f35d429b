//! LU with complete pivoting of an `M × (M + 1)` matrix: null vector and minimum-norm solves.

use super::{eliminate_below, for_each_step, swap_rows_select};
use core::hint::select_unpredictable as select;
use nalgebra::{SMatrix, SVector};

/// LU with complete pivoting of an `M × (M + 1)` matrix (an arm with one redundant joint):
/// `J P_c = P_r⁻¹ L [U₁ | u₂]`. It gives the unit null vector as the generalised cross product
/// of the rows (see [`cofactor_null_vector`]) and minimum-norm solutions of `J x = b`, so a
/// redundant arm's tick needs one factorisation.
#[derive(Clone, Copy, Debug)]
pub struct NullLu<const M: usize, const N: usize> {
    /// `L` below the diagonal (unit diagonal implied), `U₁` above it with `1/u_ii` on it, `u₂` in
    /// the last column; columns in pivot order.
    a: [[f64; N]; M],
    /// Original row of each pivot row.
    rows: [usize; M],
    /// Original column of each pivot column; `cols[M]` is the one left over.
    cols: [usize; N],
    /// `n = c/|c|`, `c_j = (−1)^j det(J without column j)`.
    pub null: SVector<f64, N>,
    /// `min |u_ii| / max |u_ii|` (0 when rank deficient).
    pub pivot_ratio: f64,
    /// `false` when `N ≠ M + 1`, J is rank deficient or not finite.
    pub ok: bool,
}

impl<const M: usize, const N: usize> NullLu<M, N> {
    /// A placeholder for "not factorised".
    pub const NONE: Self = NullLu {
        a: [[0.0; N]; M],
        rows: [0; M],
        cols: [0; N],
        null: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
        pivot_ratio: 0.0,
        ok: false,
    };

    /// Factorise `j`. The sign of the null vector: `c = c_k v` with `v` the null vector with a 1
    /// at the column `k` left over, `sign(c_k) = (−1)^k sign(det J₋ₖ)`,
    /// `det J₋ₖ = sgn(P_r) · sgn(sort of the kept columns) · Π u_ii`.
    pub fn new(j: &SMatrix<f64, M, N>) -> Self {
        let mut out = Self::NONE;
        if N != M + 1 {
            return out;
        }
        let a = &mut out.a;
        *a = core::array::from_fn(|r| core::array::from_fn(|c| j[(r, c)]));
        out.rows = core::array::from_fn(|i| i);
        out.cols = core::array::from_fn(|i| i);
        let (mut negative, mut bad) = (false, false);
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        // Branch-free like `Lu::from_rows`: pivot search, row and column swaps through selects.
        for_each_step!(M, |i| {
            let (mut pr, mut pc, mut best) = (i, i, -1.0f64);
            for (r, row) in a.iter().enumerate().skip(i) {
                for (c, e) in row.iter().enumerate().skip(i) {
                    let better = e.abs() > best;
                    best = select(better, e.abs(), best);
                    pr = select(better, r, pr);
                    pc = select(better, c, pc);
                }
            }
            bad |= !(best > 0.0 && best.is_finite());
            negative ^= pr != i;
            swap_rows_select(a, &mut out.rows, i, pr);
            swap_cols_select(a, &mut out.cols, i, pc);
            lo = lo.min(best);
            hi = hi.max(best);
            negative ^= a[i][i] < 0.0;
            eliminate_below(a, i);
        });
        if bad {
            return out;
        }
        // Null vector: U₁ y = −u₂, y_M = 1, then un-permute and normalise with the cofactor sign.
        let mut y = [0.0; N];
        y[M] = 1.0;
        for i in (0..M).rev() {
            let mut s = -a[i][M];
            for c in i + 1..M {
                s -= a[i][c] * y[c];
            }
            y[i] = s * a[i][i];
        }
        let k = out.cols[M];
        let mut inversions = 0usize;
        for p in 0..M {
            for q in p + 1..M {
                if out.cols[p] > out.cols[q] {
                    inversions += 1;
                }
            }
        }
        let flip = negative ^ (inversions % 2 == 1) ^ (k % 2 == 1);
        let mut v = SVector::<f64, N>::zeros();
        for (i, &c) in out.cols.iter().enumerate() {
            v[c] = y[i];
        }
        let norm = libm::sqrt(v.dot(&v));
        if !(norm > 0.0 && norm.is_finite()) {
            return out;
        }
        out.null = v * if flip { -1.0 / norm } else { 1.0 / norm };
        out.pivot_ratio = lo / hi;
        out.ok = true;
        out
    }

    /// The minimum-norm solution `J⁺ b` of `J x = b`: the particular solution with `x_k = 0`
    /// (forward and back substitution), minus its component along the null vector.
    pub fn solve_min_norm(&self, b: &SVector<f64, M>) -> SVector<f64, N> {
        if !self.ok {
            return SVector::zeros();
        }
        let a = &self.a;
        let mut z = [0.0; N];
        for i in 0..M {
            let mut s = b[self.rows[i]];
            for c in 0..i {
                s -= a[i][c] * z[c];
            }
            z[i] = s;
        }
        for i in (0..M).rev() {
            let mut s = z[i];
            for c in i + 1..M {
                s -= a[i][c] * z[c];
            }
            z[i] = s * a[i][i];
        }
        let mut x = SVector::<f64, N>::zeros();
        for i in 0..M {
            x[self.cols[i]] = z[i];
        }
        let along = self.null.dot(&x);
        x - self.null * along
    }
}

/// Unit generalised cross product of the `M` rows of an `M × (M + 1)` matrix: `n = c / |c|` with
/// `c_j = (−1)^j det(J without column j)`, a null vector of `J` that is a smooth function of `J`
/// wherever `J` has full rank (no pivot choice shows in the result, no sign flips); from one LU
/// with complete pivoting ([`NullLu`]). `None` when `N ≠ M + 1`, when `J` is rank deficient or not
/// finite.
pub fn cofactor_null_vector<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
) -> Option<SVector<f64, N>> {
    let f = NullLu::new(j);
    f.ok.then_some(f.null)
}

/// Swap columns `k` and `p ≥ k` of `a` (and entries `k`, `p` of `tag`) through selects (see
/// [`swap_rows_select`]).
#[inline(always)]
fn swap_cols_select<const R: usize, const C: usize>(
    a: &mut [[f64; C]; R],
    tag: &mut [usize; C],
    k: usize,
    p: usize,
) {
    for row in a.iter_mut() {
        let kept = row[k];
        let mut moved = kept;
        for c in k + 1..C {
            let hit = c == p;
            moved = select(hit, row[c], moved);
            row[c] = select(hit, kept, row[c]);
        }
        row[k] = moved;
    }
    let kept = tag[k];
    let mut moved = kept;
    for c in k + 1..C {
        let hit = c == p;
        moved = select(hit, tag[c], moved);
        tag[c] = select(hit, kept, tag[c]);
    }
    tag[k] = moved;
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
    fn cofactor_null_vector_matches_the_determinant_definition() {
        let mut seed = 0x1234_5678_u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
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
        assert!(cofactor_null_vector(&SMatrix::<f64, 2, 3>::zeros()).is_none());
        assert!(cofactor_null_vector(&SMatrix::<f64, 2, 4>::from_fn(|_, _| 1.0)).is_none());
    }
}
