//! The closed-chain layer instantiated with every compiled-in pair's GENERATED kernels, for every
//! distribution kind (the pair's own MODEL with its distribution swapped), against the identities
//! of SPEC.md §2–3, §5 and the independent reference KKT forward dynamics (`check_closed_loop`).
//!
//! States per pair and kind: `COOPDYN_CC_STATES` (default 1000; the README's test command runs in
//! release).

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::{ArmSet, ClosedChain, Config, Flat, Pair};
use coopdyn_runtime::model::{Distribution, PairModel};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::SVector;
use support::task_dim;

fn states() -> usize {
    std::env::var("COOPDYN_CC_STATES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000)
}

/// Weights of the weighted kind for `NA` arms: `[0.3, 0.7]` for two, `c_i ∝ i` (1-based) for more.
struct Weights<const NA: usize>;

impl<const NA: usize> Weights<NA> {
    const C: [f64; NA] = {
        let mut c = [0.0; NA];
        if NA == 2 {
            c[0] = 0.3;
            c[1] = 0.7;
        } else {
            let total = (NA * (NA + 1) / 2) as f64;
            let mut i = 0;
            while i < NA {
                c[i] = (i + 1) as f64 / total;
                i += 1;
            }
        }
        c
    };
}

/// Distribution kind `k` for `NA` arms.
const fn kind<const NA: usize>(k: usize) -> Distribution {
    match k {
        0 => Distribution::MasterSlave,
        1 => Distribution::Weighted {
            c: &Weights::<NA>::C,
        },
        2 => Distribution::Orthogonal,
        _ => Distribution::NoSqueeze,
    }
}

/// Pair `P` (its generated arm kernels and sizes) with distribution kind `K` (see [`kind`]) and
/// the generic numeric object kernels (the emitted ones have `P`'s own kind built in).
struct Kind<P, const K: usize>(P);

impl<P: Pair<M, NA>, const M: usize, const NA: usize, const K: usize> Pair<M, NA> for Kind<P, K> {
    const MODEL: PairModel = PairModel {
        distribution: kind::<NA>(K),
        ..P::MODEL
    };
    type Arms = P::Arms;
    type Joints = P::Joints;
    type Nu = P::Nu;
    type Eps = P::Eps;
    type Matrices = P::Matrices;
}

fn run<P: Pair<M, NA>, const M: usize, const NA: usize, const K: usize>() {
    type Cc<P, const M: usize, const NA: usize, const K: usize> = ClosedChain<Kind<P, K>, M, NA>;
    let name = P::MODEL.name;
    let mut rng = XorShift64::new(0xC1_05ED + K as u64);
    let opts = SampleOptions::default();
    let cfg = Config::DEFAULT;
    let (mut worst_id, mut worst_loop) = (0.0f64, 0.0f64);
    let mut report = Default::default();
    for _ in 0..states() {
        let (q, qd) =
            Cc::<P, M, NA, K>::random_state(&mut rng, &opts).expect("closure-consistent state");
        let s = Cc::<P, M, NA, K>::state(&q, &qd, &cfg);
        assert!(
            !s.status().is_fatal(),
            "{name}: fatal state status {}",
            s.status()
        );
        worst_id = worst_id.max(Cc::<P, M, NA, K>::check_identities(&s).max());
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-20.0, 20.0));
        let r =
            Cc::<P, M, NA, K>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg).expect("KKT solve");
        if r.max() > worst_loop {
            worst_loop = r.max();
            report = r;
        }
    }
    let kind = kind::<NA>(K);
    assert!(
        worst_id <= 1e-10,
        "{name} {kind:?}: identity residual {worst_id:e}"
    );
    assert!(
        worst_loop <= 1e-9,
        "{name} {kind:?}: closed loop {report:?}"
    );
}

/// The pair's own tick (emitted object kernels) against the full-state control law on the generic
/// numeric blocks: same torque to rounding.
fn emitted_tick_matches_the_full_state_control_law<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let name = P::MODEL.name;
    let mut rng = XorShift64::new(0x71C4);
    let opts = SampleOptions::default();
    let cfg = Config::DEFAULT;
    let mut worst = 0.0f64;
    for _ in 0..states() {
        let (q, qd) =
            Cc::<P, M, NA>::random_state(&mut rng, &opts).expect("closure-consistent state");
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-20.0, 20.0));
        let mut tau = P::Joints::ZERO;
        let st = Cc::<P, M, NA>::tick(&q, &qd, &tau_p, &tau_f, &cfg, &mut tau);
        assert!(!st.is_fatal(), "{name}: {st}");
        let s = Cc::<P, M, NA>::state(&q, &qd, &cfg);
        let full = Cc::<P, M, NA>::control_id(&s, &tau_p, &tau_f);
        let paper = Cc::<P, M, NA>::control_paper(&Cc::<P, M, NA>::matrices(&s), &tau_p, &tau_f);
        let (t, full, paper) = (tau.as_flat(), full.as_flat(), paper.as_flat());
        let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let scale = amax(full).max(1.0);
        worst = worst.max(diff(t, full) / scale).max(diff(t, paper) / scale);
        // The emitted object twist ν_obj = ΦᵀJq̇ and velocity closure Aq̇ = ΨᵀJq̇ (every block)
        // against the generic dense distribution blocks of the full state.
        let d = &s.dist;
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&s.tick.arms);
        let nu_dense = (0..NA).fold(SVector::<f64, M>::zeros(), |acc, i| {
            acc + d.phi[i].transpose() * tips[i].twist
        });
        let tol = 1e-12 * nu_dense.amax().max(1.0);
        assert!((s.nu_obj - nu_dense).amax() <= tol, "{name}: nu_obj");
        for k in 1..NA {
            let aq_dense = (0..NA).fold(SVector::<f64, M>::zeros(), |acc, i| {
                acc + d.psi[i][k].transpose() * tips[i].twist
            });
            assert!(
                (s.tick.object.a_qd[k] - aq_dense).amax() <= tol,
                "{name}: A qd, block {k}"
            );
        }
    }
    assert!(worst <= 1e-10, "{name}: tick vs full-state law {worst:e}");
}

macro_rules! pair_tests {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use coopdyn_generated::$pair as g;
            type P = g::Kernels;
            const M: usize = super::task_dim(&g::MODEL);
            const NA: usize = g::DOFS.len();

            #[test]
            fn emitted_tick_matches_the_full_state_control_law() {
                super::emitted_tick_matches_the_full_state_control_law::<P, M, NA>();
            }
            #[test]
            fn master_slave() {
                super::run::<P, M, NA, 0>();
            }
            #[test]
            fn weighted() {
                super::run::<P, M, NA, 1>();
            }
            #[test]
            fn orthogonal() {
                super::run::<P, M, NA, 2>();
            }
            #[test]
            fn no_squeeze() {
                super::run::<P, M, NA, 3>();
            }
        }
    };
}

bundled_pairs!(pair_tests);
