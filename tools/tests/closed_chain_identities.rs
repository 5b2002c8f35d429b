//! Identities of U eq. 12 / eq. 55 for every distribution kind on every fixture pair, on
//! closure-consistent random states; distribution blocks vs the reference.
mod closed_chain_support;

use coopdyn_runtime::closed_chain::Config;
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};

const STATES: usize = 50;

macro_rules! identities_for_kind {
    ($name:ident, $k:literal) => {
        #[test]
        fn $name() {
            for_each_pair!($k, |Cc| {
                let mut rng = XorShift64::new(7 + $k as u64);
                let opts = SampleOptions::default();
                let cfg = Config::DEFAULT;
                for _ in 0..STATES {
                    let (q, qd) = Cc::random_state(&mut rng, &opts).expect("closed state");
                    let s = Cc::state(&q, &qd, &cfg);
                    assert!(s.status().is_ok(), "status {}", s.status());
                    let r = Cc::check_identities(&s);
                    assert!(r.max() < 1e-11, "kind {} identities {:?}", $k, r);
                    let d = Cc::check_distribution(&s).unwrap();
                    assert!(d < 1e-13, "kind {} distribution vs reference {d:e}", $k);
                    assert!(
                        s.tick.closure.position < 1e-11 && s.tick.closure.rotation < 1e-11,
                        "{:?}",
                        s.tick.closure
                    );
                    assert!(s.tick.closure.velocity < 1e-10, "{:?}", s.tick.closure);
                }
            });
        }
    };
}

identities_for_kind!(identities_master_slave, 0);
identities_for_kind!(identities_weighted_half, 1);
identities_for_kind!(identities_weighted_03_07, 2);
identities_for_kind!(identities_orthogonal, 3);
identities_for_kind!(identities_no_squeeze, 4);
