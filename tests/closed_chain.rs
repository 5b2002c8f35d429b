//! The closed-chain layer instantiated with every compiled-in pair's GENERATED kernels, for every
//! distribution kind (the pair's own MODEL with its distribution swapped), against the identities
//! of SPEC.md §2–3 and the independent reference KKT forward dynamics (`check_closed_loop`).
//!
//! States per pair and kind: `COOPDYN_CC_STATES` (default 1000; the README's test command runs in
//! release).

use coopdyn_runtime::closed_chain::{Config, PairConsts};
use coopdyn_runtime::model::{Distribution, PairModel};
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::SVector;

fn states() -> usize {
    std::env::var("COOPDYN_CC_STATES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

const KINDS: [Distribution; 4] = [
    Distribution::MasterSlave,
    Distribution::Weighted { c: &[0.3, 0.7] },
    Distribution::Orthogonal,
    Distribution::NoSqueeze,
];

/// A pair's model with distribution kind `K` (index into `KINDS`).
pub const fn with_kind(model: PairModel, k: usize) -> PairModel {
    PairModel {
        distribution: KINDS[k],
        ..model
    }
}

macro_rules! pair_tests {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use super::*;
            use coopdyn_generated::$pair as generated;

            pub struct Kind<const K: usize>;
            impl<const K: usize> PairConsts for Kind<K> {
                const MODEL: PairModel = with_kind(generated::MODEL, K);
            }
            const N1: usize = generated::arm1::DOF;
            const N2: usize = generated::arm2::DOF;
            const N12: usize = N1 + N2;
            const M: usize = if generated::MODEL.planar { 3 } else { 6 };
            const NR: usize = N12 - M;
            type Cc<const K: usize> = coopdyn_runtime::closed_chain::ClosedChain<
                Kind<K>,
                generated::arm1::Kernels,
                generated::arm2::Kernels,
                N1,
                N2,
                N12,
                M,
                NR,
                { N1 - M },
                { N2 - M },
            >;

            fn run<const K: usize>() {
                let mut rng = XorShift64::new(0xC1_05ED + K as u64);
                let opts = SampleOptions::default();
                let cfg = Config::DEFAULT;
                let (mut worst_id, mut worst_loop) = (0.0f64, 0.0f64);
                let mut report = Default::default();
                for _ in 0..states() {
                    let (q, qd) =
                        Cc::<K>::random_state(&mut rng, &opts).expect("closure-consistent state");
                    let s = Cc::<K>::state(&q, &qd, &cfg);
                    assert!(
                        !s.status.is_fatal(),
                        "{}: fatal state status {}",
                        stringify!($pair),
                        s.status
                    );
                    worst_id = worst_id.max(Cc::<K>::check_identities(&s).max());
                    let tau_p = SVector::<f64, NR>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
                    let tau_f = SVector::<f64, M>::from_fn(|_, _| rng.uniform(-20.0, 20.0));
                    let r = Cc::<K>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg)
                        .expect("KKT solve");
                    if r.max() > worst_loop {
                        worst_loop = r.max();
                        report = r;
                    }
                }
                let kind = KINDS[K];
                assert!(
                    worst_id <= 1e-10,
                    "{} {kind:?}: identity residual {worst_id:e}",
                    stringify!($pair)
                );
                assert!(
                    worst_loop <= 1e-9,
                    "{} {kind:?}: closed loop {report:?}",
                    stringify!($pair)
                );
            }

            /// The pair's own tick (emitted object kernels) against the full-state control law on
            /// the generic numeric blocks: same torque to rounding.
            #[test]
            fn emitted_tick_matches_the_full_state_control_law() {
                let mut rng = XorShift64::new(0x71C4);
                let opts = SampleOptions::default();
                let cfg = Config::DEFAULT;
                let mut worst = 0.0f64;
                for _ in 0..states() {
                    let (q, qd) = generated::ClosedChain::random_state(&mut rng, &opts)
                        .expect("closure-consistent state");
                    let tau_p = SVector::<f64, NR>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
                    let tau_f = SVector::<f64, M>::from_fn(|_, _| rng.uniform(-20.0, 20.0));
                    let mut tau = [0.0; N12];
                    let st = generated::ClosedChain::tick(&q, &qd, &tau_p, &tau_f, &cfg, &mut tau);
                    assert!(!st.is_fatal(), "{}: {st}", stringify!($pair));
                    let s = generated::ClosedChain::state(&q, &qd, &cfg);
                    let full = generated::ClosedChain::control_id(&s, &tau_p, &tau_f);
                    let paper = generated::ClosedChain::control_paper(
                        &generated::ClosedChain::matrices(&s),
                        &tau_p,
                        &tau_f,
                    );
                    let t = SVector::<f64, N12>::from_fn(|i, _| tau[i]);
                    let scale = full.amax().max(1.0);
                    worst = worst
                        .max((t - full).amax() / scale)
                        .max((t - paper).amax() / scale);
                    // The emitted object twist ν_obj = ΦᵀJq̇ and velocity closure Aq̇ = ΨᵀJq̇ against
                    // the generic dense distribution blocks of the full state.
                    let d = &s.dist;
                    let (tw1, tw2) = (s.arm1.twist, s.arm2.twist);
                    let nu_dense = d.phi[0].transpose() * tw1 + d.phi[1].transpose() * tw2;
                    let aq_dense = d.psi[0].transpose() * tw1 + d.psi[1].transpose() * tw2;
                    let tol = 1e-12 * nu_dense.amax().max(1.0);
                    assert!(
                        (s.nu_obj - nu_dense).amax() <= tol,
                        "{}: nu_obj",
                        stringify!($pair)
                    );
                    assert!(
                        (s.a_qd - aq_dense).amax() <= tol,
                        "{}: A qd",
                        stringify!($pair)
                    );
                }
                assert!(
                    worst <= 1e-10,
                    "{}: tick vs full-state law {worst:e}",
                    stringify!($pair)
                );
            }

            #[test]
            fn master_slave() {
                run::<0>();
            }
            #[test]
            fn weighted() {
                run::<1>();
            }
            #[test]
            fn orthogonal() {
                run::<2>();
            }
            #[test]
            fn no_squeeze() {
                run::<3>();
            }
        }
    };
}

pair_tests!("pair-ur5_pair", ur5_pair);
pair_tests!("pair-planar_pair", planar_pair);
pair_tests!("pair-dual_panda", dual_panda);
pair_tests!("pair-ur5_panda", ur5_panda);
