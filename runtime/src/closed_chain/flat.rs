//! Fixed-size vectors seen as slices: the stacked vectors of a set of arms (`q`, `τ`: `[f64; Σ N_i]`;
//! `ν`, `τ_p`: Σ N_i − M(N − 1) entries; `ε`, `τ_f`: M(N − 1) entries). Their lengths are sums over
//! the arms, which generic code cannot write as array lengths, so each pair names the concrete
//! types ([`Pair::Joints`](super::Pair::Joints), …) and the layer reads and writes them through
//! this trait; after monomorphisation every length is a constant.

use nalgebra::SVector;

/// A fixed-size vector of `f64`.
pub trait Flat: Copy + core::fmt::Debug + PartialEq + 'static {
    /// Number of entries.
    const LEN: usize;
    /// All zero.
    const ZERO: Self;
    /// The entries.
    fn as_flat(&self) -> &[f64];
    /// The entries, mutable.
    fn as_flat_mut(&mut self) -> &mut [f64];
    /// A vector whose entry `i` is `f(i)`.
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        let mut v = Self::ZERO;
        for (i, x) in v.as_flat_mut().iter_mut().enumerate() {
            *x = f(i);
        }
        v
    }
    /// Entry `i`, 0 beyond the end.
    #[inline(always)]
    fn at(&self, i: usize) -> f64 {
        self.as_flat().get(i).copied().unwrap_or(0.0)
    }
}

impl<const N: usize> Flat for [f64; N] {
    const LEN: usize = N;
    const ZERO: Self = [0.0; N];
    #[inline(always)]
    fn as_flat(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn as_flat_mut(&mut self) -> &mut [f64] {
        self
    }
}

impl<const N: usize> Flat for SVector<f64, N> {
    const LEN: usize = N;
    const ZERO: Self = super::linalg::zeros();
    #[inline(always)]
    fn as_flat(&self) -> &[f64] {
        self.as_slice()
    }
    #[inline(always)]
    fn as_flat_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

/// `N` entries of `v` from `offset` on (NaN where `v` is too short: a caller's length mistake
/// shows up as a non-finite value, never as a panic).
#[inline(always)]
pub fn segment<const N: usize>(v: &[f64], offset: usize) -> [f64; N] {
    // One bounds check and a block copy when the entries are there (the common case).
    match offset
        .checked_add(N)
        .and_then(|end| v.get(offset..end))
        .and_then(|s| <[f64; N]>::try_from(s).ok())
    {
        Some(entries) => entries,
        None => core::array::from_fn(|i| entry(v, offset, i).unwrap_or(f64::NAN)),
    }
}

/// Entry `offset + i` of `v`, if there is one (`None` also when the index overflows).
#[inline(always)]
fn entry(v: &[f64], offset: usize, i: usize) -> Option<f64> {
    offset.checked_add(i).and_then(|k| v.get(k)).copied()
}

/// The entries of `v` from `offset` on, at most `len` of them.
#[inline(always)]
pub fn sub(v: &[f64], offset: usize, len: usize) -> &[f64] {
    let end = offset.saturating_add(len).min(v.len());
    v.get(offset.min(end)..end).unwrap_or(&[])
}

/// Mutable [`sub`].
#[inline(always)]
pub fn sub_mut(v: &mut [f64], offset: usize, len: usize) -> &mut [f64] {
    let end = offset.saturating_add(len).min(v.len());
    let start = offset.min(end);
    v.get_mut(start..end).unwrap_or(&mut [])
}

/// An `M`-vector from `M` entries of `v` from `offset` on (0 beyond the end).
#[inline(always)]
pub fn task_vec<const M: usize>(v: &[f64], offset: usize) -> SVector<f64, M> {
    SVector::from_fn(|i, _| entry(v, offset, i).unwrap_or(0.0))
}

#[cfg(test)]
mod tests {
    use super::{segment, task_vec};

    /// In range: the entries themselves; running past the end (or an offset that overflows): the
    /// entries there, NaN for the rest.
    #[test]
    fn segment_copies_or_pads_with_nan() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(segment::<3>(&v, 0), [1.0, 2.0, 3.0]);
        assert_eq!(segment::<3>(&v, 2), [3.0, 4.0, 5.0]);
        assert_eq!(segment::<0>(&v, 5), [0.0; 0]);
        let tail = segment::<3>(&v, 3);
        assert_eq!(&tail[..2], &[4.0, 5.0]);
        assert!(tail[2].is_nan());
        assert!(segment::<2>(&v, 7).iter().all(|x| x.is_nan()));
        assert!(segment::<2>(&v, usize::MAX).iter().all(|x| x.is_nan()));
    }

    /// Zero past the end, also for an offset that overflows.
    #[test]
    fn task_vec_pads_with_zero() {
        let v = [1.0, 2.0, 3.0];
        assert_eq!(task_vec::<3>(&v, 1).as_slice(), &[2.0, 3.0, 0.0]);
        assert_eq!(task_vec::<2>(&v, usize::MAX).as_slice(), &[0.0, 0.0]);
    }
}
