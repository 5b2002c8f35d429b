//! The tick fills its state in place (`ClosedChain::tick_state_in`: `ArmState::update_factors`, then
//! `ArmState::update_null_rate`): a state
//! reused from an earlier tick must come out exactly as a freshly built one, whatever the earlier
//! tick left in it (a normal state, a damped or singular one, a non-finite input). Compared through
//! the `Debug` text of the whole `TickState` (every field, every bit that prints).
//!
//! Run with `cargo test --release --features all-pairs --test tick_state_reuse`.

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::{ClosedChain, Config, Flat, Pair};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use support::task_dim;

/// Forces the damped fallback on every state (conditioning threshold above any pivot ratio).
const DAMPED: Config = Config {
    cond_threshold: 2.0,
    damping: 0.05,
    ..Config::DEFAULT
};
/// Marks every state ill-conditioned without the fallback (fatal, factors left singular).
const SINGULAR: Config = Config {
    cond_threshold: 2.0,
    damping: 0.0,
    ..Config::DEFAULT
};

fn check<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let mut rng = XorShift64::new(0x2E05_E000);
    let opts = SampleOptions::default();
    let configs = [Config::DEFAULT, DAMPED, SINGULAR];
    let mut ts = Cc::<P, M, NA>::tick_state(&P::Joints::ZERO, &P::Joints::ZERO, &Config::DEFAULT);
    for k in 0..300 {
        let (mut q, qd) =
            Cc::<P, M, NA>::random_state(&mut rng, &opts).expect("closure-consistent state");
        if k % 7 == 3 {
            let q = q.as_flat_mut();
            let n = q.len();
            q[k % n] = f64::NAN;
        }
        let cfg = &configs[k % configs.len()];
        let fresh = Cc::<P, M, NA>::tick_state(&q, &qd, cfg);
        Cc::<P, M, NA>::tick_state_in(&q, &qd, cfg, &mut ts);
        assert_eq!(
            format!("{ts:?}"),
            format!("{fresh:?}"),
            "{}: state {k} (config {}) differs when reused",
            P::MODEL.name,
            k % configs.len()
        );
    }
}

macro_rules! pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            check::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>();
        }
    };
}

bundled_pairs!(pair);
