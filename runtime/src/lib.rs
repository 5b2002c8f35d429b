//! coopdyn runtime: the types and traits users program against, status values, and (with the `std`
//! feature) the generic numeric reference implementation and the simulator.
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

pub mod arm;
pub mod closed_chain;
pub mod kernels;
pub mod model;

#[cfg(feature = "std")]
pub mod reference;
pub mod sim;

/// Uniform numbers in [−1, 1) from a xorshift sequence, for the unit tests (the reference
/// implementation's `XorShift64` needs `std`).
#[cfg(test)]
pub(crate) fn test_uniform_source(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}
