//! LU factorisation with partial (row) pivoting of a small square matrix.

use super::{odd_permutation, partial_pivot_lu};
use nalgebra::{SMatrix, SVector};

/// LU factorisation with partial (row) pivoting of an N×N matrix, `P A = L U`.
///
/// Branch-free (see `partial_pivot_lu`).
#[derive(Clone, Copy, Debug)]
pub struct Lu<const N: usize> {
    /// `L` below the diagonal (unit diagonal implied), `U` above it, `1/u_kk` on it.
    lu: [[f64; N]; N],
    /// Original row of each pivot row.
    perm: [usize; N],
    /// `min |u_ii| / max |u_ii|`: a cheap conditioning estimate (0 when singular).
    pub pivot_ratio: f64,
    /// `false` when a pivot is zero or not finite.
    pub ok: bool,
}

impl<const N: usize> Lu<N> {
    /// A placeholder for "not factorised" (`ok == false`, solves are not meaningful).
    pub const NONE: Self = Lu {
        lu: [[0.0; N]; N],
        perm: [0; N],
        pivot_ratio: 0.0,
        ok: false,
    };

    /// Factorise `m`.
    pub fn new(m: &SMatrix<f64, N, N>) -> Self {
        Self::from_rows(&core::array::from_fn(|r| {
            core::array::from_fn(|c| m[(r, c)])
        }))
    }

    /// Factorise the row-major matrix `a`.
    #[inline]
    pub fn from_rows(a: &[[f64; N]; N]) -> Self {
        let mut lu = *a;
        let mut perm = [0; N];
        let (lo, hi, _, bad) = partial_pivot_lu(&mut lu, &mut perm);
        // Entries that never became a pivot are caught by `bad`; finite pivots with non-finite
        // off-diagonal entries make the solution non-finite, which every caller checks.
        let ok = !bad && hi > 0.0;
        Lu {
            lu,
            perm,
            pivot_ratio: if ok { lo / hi } else { 0.0 },
            ok,
        }
    }

    /// Determinant (0 when the factorisation failed).
    pub fn det(&self) -> f64 {
        if !self.ok {
            return 0.0;
        }
        let mut d = if odd_permutation(&self.perm) {
            -1.0
        } else {
            1.0
        };
        for (k, row) in self.lu.iter().enumerate() {
            d /= row[k];
        }
        d
    }

    /// Solve `A x = b`.
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x: [f64; N] = core::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            let mut s = x[i];
            for j in 0..i {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            // Latest unknown last (see `NullLu::factor`).
            for j in (i + 1..N).rev() {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s * self.lu[i][i];
        }
        SVector::from_fn(|i, _| x[i])
    }

    /// Solve `A X = B` for `C` right-hand sides at once: each column goes through the operations
    /// of [`Self::solve`] in the same order (bit-identical results), the columns side by side so
    /// that one row operation serves them all.
    pub fn solve_columns<const C: usize>(&self, b: &SMatrix<f64, N, C>) -> SMatrix<f64, N, C> {
        let mut x: [[f64; C]; N] =
            core::array::from_fn(|i| core::array::from_fn(|c| b[(self.perm[i], c)]));
        for i in 0..N {
            let mut s = x[i];
            for j in 0..i {
                let l = self.lu[i][j];
                for (sc, xc) in s.iter_mut().zip(x[j].iter()) {
                    *sc -= l * xc;
                }
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in (i + 1..N).rev() {
                let u = self.lu[i][j];
                for (sc, xc) in s.iter_mut().zip(x[j].iter()) {
                    *sc -= u * xc;
                }
            }
            let d = self.lu[i][i];
            x[i] = s.map(|v| v * d);
        }
        SMatrix::from_fn(|i, c| x[i][c])
    }

    /// `A⁻¹`, column by column.
    pub fn inverse(&self) -> SMatrix<f64, N, N> {
        let mut out = SMatrix::<f64, N, N>::zeros();
        for k in 0..N {
            let mut e = SVector::<f64, N>::zeros();
            e[k] = 1.0;
            out.set_column(k, &self.solve(&e));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against nalgebra's partial-pivoting LU (the same pivot rule): solution, determinant and
    /// the pivots' ratio (a macro: nalgebra's LU needs concrete sizes).
    macro_rules! against_nalgebra {
        ($rnd:expr, $($n:literal)*) => {$({
            let m = SMatrix::<f64, $n, $n>::from_fn(|_, _| $rnd());
            let b = SVector::<f64, $n>::from_fn(|_, _| $rnd());
            let ours = Lu::new(&m);
            let theirs = m.lu();
            assert!(ours.ok);
            let x = ours.solve(&b);
            let x_ref = theirs.solve(&b).unwrap();
            assert!((x - x_ref).amax() <= 1e-9 * x_ref.amax().max(1.0), "{x} {x_ref}");
            assert!((m * x - b).amax() < 1e-10 * (1.0 + x.amax()));
            let det = theirs.determinant();
            assert!((ours.det() - det).abs() <= 1e-9 * det.abs());
            let diag = theirs.u().diagonal().map(f64::abs);
            let ratio = diag.min() / diag.max();
            assert!((ours.pivot_ratio - ratio).abs() <= 1e-9 * ratio);
            let eye = SMatrix::<f64, $n, $n>::identity();
            assert!((ours.inverse() * m - eye).amax() < 1e-9);
            let bs = SMatrix::<f64, $n, 3>::from_fn(|_, _| $rnd());
            let xs = ours.solve_columns(&bs);
            for c in 0..3 {
                let one = ours.solve(&bs.column(c).into_owned());
                assert_eq!(xs.column(c), one.column(0), "bit-identical to one solve per column");
            }
        })*};
    }

    #[test]
    fn solves_like_a_textbook_lu() {
        let mut rnd = crate::test_uniform_source(0x5eed_1234);
        for _ in 0..2000 {
            against_nalgebra!(rnd, 1 2 3 6 7 9 12);
        }
    }

    #[test]
    fn singular_and_non_finite_matrices_are_flagged() {
        let mut m = SMatrix::<f64, 6, 6>::from_fn(|r, c| (r * 6 + c) as f64);
        assert!(!Lu::new(&m).ok, "rank 2");
        assert_eq!(Lu::new(&m).pivot_ratio, 0.0);
        m = SMatrix::identity();
        m[(3, 3)] = f64::NAN;
        assert!(!Lu::new(&m).ok);
        m[(3, 3)] = f64::INFINITY;
        assert!(!Lu::new(&m).ok);
        m = SMatrix::identity();
        m[(5, 5)] = 0.0;
        assert!(!Lu::new(&m).ok);
        assert_eq!(Lu::new(&m).det(), 0.0);
        // A zero leading entry needs the pivot search (row swap).
        let p = SMatrix::<f64, 3, 3>::new(0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 3.0, 0.0, 0.0);
        let f = Lu::new(&p);
        assert!(f.ok);
        assert_eq!(f.det(), 6.0);
        assert_eq!(f.pivot_ratio, 1.0 / 3.0);
    }
}
