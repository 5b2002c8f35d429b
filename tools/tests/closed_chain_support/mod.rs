//! Shared support of the `closed_chain_*` tests: reference-backed arms and const pair fixtures
//! (two arms: `fixtures`, `pairs`; three and four arms: `n_arm_models`, `n_arms`, with the
//! helpers of their tests in `n_arm_checks`).
#![allow(dead_code)]

pub mod arms;
pub mod fixtures;
pub mod n_arm_checks;
#[rustfmt::skip]
pub mod n_arm_models;
pub mod n_arms;
pub mod pairs;
