//! Shared support of the `closed_chain_*` tests: reference-backed arms and const pair fixtures.
#![allow(dead_code)]

pub mod arms;
pub mod fixtures;
pub mod pairs;
