//! Shared by the `sim_*` tests: the compiled-in pairs (the registry, `coopdyn_generated::PAIRS`:
//! every entry runs the simulator) and the closed-chain quantity the tests derive bounds from.
#![allow(dead_code)]

use coopdyn_tools::registry::PairEntry;
use nalgebra::DMatrix;

/// Every compiled-in pair on a fixed base (the pairs on a moving base have their own simulation
/// tests, `moving_base_sim.rs`: their plant is the base + arms tree and a free-flying base is held
/// by its own feedback, so the fixed layer's exact error dynamics do not apply to them).
pub fn pairs() -> Vec<&'static dyn PairEntry> {
    let v: Vec<&'static dyn PairEntry> = coopdyn_generated::PAIRS
        .iter()
        .copied()
        .filter(|p| p.base_kind().is_none())
        .collect();
    assert!(!v.is_empty(), "no pair compiled in");
    v
}

/// `λ_min(ΓᵀDΓ)` of the nominal model of `pair` at `q` (at rest), from the registry's evaluation
/// of the closed-chain matrices.
pub fn min_inertia(pair: &dyn PairEntry, q: &[f64]) -> f64 {
    let e = pair
        .evaluate(q, &vec![0.0; q.len()], None, None, None)
        .expect("evaluate");
    let dense = |rows: &[Vec<f64>]| {
        DMatrix::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |r, c| {
            rows[r][c]
        })
    };
    let (gamma, d) = (dense(&e.gamma), dense(&e.d));
    let g = gamma.transpose() * d * gamma;
    g.symmetric_eigenvalues().min()
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
