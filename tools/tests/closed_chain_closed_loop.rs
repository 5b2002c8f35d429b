//! Closed-loop test that does not trust the code under test: the tick's control torque applied to
//! the reference KKT forward dynamics gives ν̇ = τ_p and ε = τ_f; the paper form of the control
//! law, the closed-chain forward dynamics and the reduced-order model agree. 1e-9 relative.
//!
//! States per pair: `COOPDYN_CC_STATES` (default 1000 in release builds, 100 in debug builds);
//! every state is checked with all five distribution kinds.
mod closed_chain_support;

use closed_chain_support::fixtures::KIND_IDS;
use coopdyn_runtime::closed_chain::Config;
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::SVector;

const TOL: f64 = 1e-9;

fn n_states() -> usize {
    std::env::var("COOPDYN_CC_STATES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) { 100 } else { 1000 })
}

macro_rules! closed_loop_pair {
    ($name:ident, $cc:ident, $seed:literal) => {
        #[test]
        fn $name() {
            use closed_chain_support::pairs::$cc;
            let mut rng = XorShift64::new($seed);
            let opts = SampleOptions::default();
            let cfg = Config::DEFAULT;
            let mut worst = [0.0f64; 5];
            for _ in 0..n_states() {
                // The state does not depend on the distribution kind: draw it once.
                let (q, qd) = $cc::<0>::random_state(&mut rng, &opts).expect("closed state");
                for &k in &KIND_IDS {
                    let tau_p = SVector::from_fn(|_, _| rng.uniform(-2.0, 2.0));
                    let tau_f = SVector::from_fn(|_, _| rng.uniform(-5.0, 5.0));
                    let r = match k {
                        0 => $cc::<0>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg),
                        1 => $cc::<1>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg),
                        2 => $cc::<2>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg),
                        3 => $cc::<3>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg),
                        _ => $cc::<4>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg),
                    }
                    .expect("reference KKT");
                    assert!(r.max() < TOL, "kind {k}: {r:?}\nq = {q:?}\nqd = {qd:?}");
                    worst[k as usize] = worst[k as usize].max(r.max());
                }
            }
            eprintln!(
                "{}: worst relative error per kind {worst:?}",
                stringify!($cc)
            );
        }
    };
}

closed_loop_pair!(closed_loop_6r_6r, Cc66, 101);
closed_loop_pair!(closed_loop_7r_7r, Cc77, 202);
closed_loop_pair!(closed_loop_swain_morris, CcSm, 303);
closed_loop_pair!(closed_loop_planar_5r_3r, Cc53, 404);
