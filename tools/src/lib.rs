//! std tooling around the coopdyn runtime (`coopdyn-runtime` is what firmware links; nothing here
//! is needed to run a tick):
//! - [`reference`](mod@reference): the generic numeric reference implementation every generated kernel and the
//!   closed-chain layer are tested against (dynamic nalgebra types, written from the textbooks);
//! - [`sim`]: the closed-loop simulator (RK4 on the closed-chain forward dynamics with closure
//!   projection, allocation-free per step) and its scenarios;
//! - [`registry`]: slice-based, object-safe access to a compiled-in pair's closed-chain layer
//!   (the CLI's `eval`) and the monomorphised timing harness behind `coopdyn bench`;
//! - [`checks`]: reusable numerical checks of a closed-chain instantiation against the identities
//!   of SPEC.md §2–3 and the reference implementation.
#![forbid(unsafe_code)]

pub mod checks;
pub mod dense;
pub mod reference;
pub mod registry;
pub mod sim;
