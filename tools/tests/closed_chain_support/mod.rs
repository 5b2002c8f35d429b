//! Shared support of the `closed_chain_*` tests: reference-backed arms and const pair fixtures
//! (two arms: `fixtures`, `pairs`; three and four arms: `n_arm_models`, `n_arms`).
#![allow(dead_code)]

pub mod arms;
pub mod fixtures;
pub mod n_arm_models;
pub mod n_arms;
pub mod pairs;
