//! coopdyn runtime: the `no_std` layer firmware links — the types and traits the generated kernels
//! implement, the closed-chain layer they plug into, status values. The std tooling (reference
//! implementation, simulator, registry and timing harness) is the `coopdyn-tools` crate.
#![no_std]
#![forbid(unsafe_code)]

#[cfg(test)]
extern crate std;

pub mod arm;
pub mod closed_chain;
pub mod formation;
pub mod kernels;
pub mod lanes;
pub mod model;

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
