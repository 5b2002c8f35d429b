//! The raw-pointer side of the C ABI, in one place: checking a pointer, copying a value in and
//! out, and the boundary every `extern "C"` function runs its body in (no panic leaves it).
//!
//! Values are copied (`ptr::read` / `ptr::write` / `copy_nonoverlapping` between the caller's
//! memory and locals); no Rust reference to the caller's memory is ever made, so an output that
//! overlaps an input (`tau == q`) is harmless: every input is read before any output is written.
//!
//! The contract with the C caller (said in the header): a pointer is either null or points to
//! the documented number of readable (inputs) or readable and writable (outputs) values, aligned
//! as their C type. Null and misaligned pointers are detected and reported
//! (`COOPDYN_STATUS_INVALID_ARGUMENT`); a pointer to too little memory cannot be detected.

use coopdyn_runtime::closed_chain::{Flat, Status};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The status of a call whose arguments could not be used (nothing was computed).
pub const INVALID: Status = Status::INVALID_ARGUMENT.union(Status::FATAL);

/// `p` can be dereferenced as far as can be checked: non-null and aligned for `T`.
#[inline(always)]
pub fn usable<T>(p: *const T) -> bool {
    !p.is_null() && p.is_aligned()
}

/// A copy of the `T` at `p`, or `None` when `p` is null or misaligned.
///
/// # Safety
/// A non-null, aligned `p` points to an initialised, readable `T` (the C caller's contract).
#[inline(always)]
pub unsafe fn load<T: Copy>(p: *const T) -> Option<T> {
    if !usable(p) {
        return None;
    }
    // SAFETY: `p` is non-null and aligned (checked above) and, by the caller's contract, points
    // to a readable `T`; the value is copied, no reference to the caller's memory is kept.
    Some(unsafe { p.read() })
}

/// A copy of the `N` doubles at `p`.
///
/// # Safety
/// As [`load`]: a non-null, aligned `p` points to `N` readable doubles.
#[inline(always)]
pub unsafe fn load_array<const N: usize>(p: *const f64) -> Option<[f64; N]> {
    // SAFETY: `[f64; N]` has the alignment of `f64`; the caller's contract covers `N` doubles.
    unsafe { load(p.cast::<[f64; N]>()) }
}

/// A fixed-size vector of the runtime (`[f64; Σ N_i]`, `SVector`) copied from the `V::LEN`
/// doubles at `p`.
///
/// # Safety
/// As [`load`]: a non-null, aligned `p` points to `V::LEN` readable doubles.
#[inline(always)]
pub unsafe fn load_flat<V: Flat>(p: *const f64) -> Option<V> {
    if !usable(p) {
        return None;
    }
    let mut v = V::ZERO;
    let dst = v.as_flat_mut();
    // SAFETY: `p` is non-null and aligned and points to `V::LEN` readable doubles (the caller's
    // contract); `dst` is a local of exactly `V::LEN` entries, so the copy stays in bounds and
    // the two regions cannot overlap.
    unsafe { core::ptr::copy_nonoverlapping(p, dst.as_mut_ptr(), dst.len()) };
    Some(v)
}

/// Writes `v` to `p`; false (nothing written) when `p` is null or misaligned.
///
/// # Safety
/// A non-null, aligned `p` points to writable memory for a `T`.
#[inline(always)]
pub unsafe fn store<T>(p: *mut T, v: T) -> bool {
    if !usable(p.cast_const()) {
        return false;
    }
    // SAFETY: `p` is non-null and aligned (checked above) and, by the caller's contract, points
    // to writable memory for a `T`; `T` here is plain data (doubles), so nothing is dropped.
    unsafe { p.write(v) };
    true
}

/// Writes the `N` doubles of `v` to `p`.
///
/// # Safety
/// As [`store`]: a non-null, aligned `p` points to `N` writable doubles.
#[inline(always)]
pub unsafe fn store_array<const N: usize>(p: *mut f64, v: [f64; N]) -> bool {
    // SAFETY: `[f64; N]` has the alignment of `f64`; the caller's contract covers `N` doubles.
    unsafe { store(p.cast::<[f64; N]>(), v) }
}

/// Writes the entries of `v` to the `V::LEN` doubles at `p`.
///
/// # Safety
/// As [`store`]: a non-null, aligned `p` points to `V::LEN` writable doubles.
#[inline(always)]
pub unsafe fn store_flat<V: Flat>(p: *mut f64, v: &V) -> bool {
    if !usable(p.cast_const()) {
        return false;
    }
    let src = v.as_flat();
    // SAFETY: `p` is non-null and aligned and points to `V::LEN` writable doubles (the caller's
    // contract); `src` is a local of exactly `V::LEN` entries, not the caller's memory.
    unsafe { core::ptr::copy_nonoverlapping(src.as_ptr(), p, src.len()) };
    true
}

/// Runs the body of an `extern "C"` function: its status, [`INVALID`] when it found an unusable
/// argument (`None`), or `INTERNAL_ERROR | FATAL` if it panicked. The body is written not to
/// panic (no indexing, no unwrap, no arithmetic that can overflow); the catch is the guarantee
/// that a bug there still does not unwind into C (`extern "C"` would abort the process).
/// `on_failure` runs on both failures, e.g. to write the safe torque.
#[inline(always)]
pub fn boundary(body: impl FnOnce() -> Option<Status>, on_failure: impl FnOnce()) -> u64 {
    let status = match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Some(status)) => return status.bits(),
        Ok(None) => INVALID,
        Err(_) => Status::INTERNAL_ERROR | Status::FATAL,
    };
    // A panic of `on_failure` itself is caught too; nothing else can be reported then.
    let _ = catch_unwind(AssertUnwindSafe(on_failure));
    status.bits()
}
