//! Issue 6, continued from `tick_status.rs`: singular poses of the UR5 arms of the all-UR5 pairs
//! (wrist and elbow, every arm in turn), flagged ill-conditioned and fatal without the damped
//! fallback, damped and finite with it, and fine again away from the singularity.
//!
//! Run with `cargo test --release --features all-pairs --test tick_singularities`.

mod support;

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::{
    ArmAt, ArmSet, ArmState, ArmVisitor, ClosedChain, Config, Flat, Pair, Status,
};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use support::{LAX, arm_ranges, finite};

/// Every arm's LU pivot ratio.
struct PivotRatios(Vec<f64>);

impl<const M: usize> ArmVisitor<M> for PivotRatios {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, _: ArmAt, s: &ArmState<N, M, K>) {
        self.0.push(s.pivot_ratio);
    }
}

/// UR5-specific singular poses of each arm (every arm of `P` a UR5) on the closure manifold's
/// neighbourhood: wrist singularity `q5 = 0` (axes 4 and 6 parallel) and the elbow fully stretched
/// `q3 = 0`. Only the arm made singular is flagged.
fn wrist_and_elbow_singularities<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let name = P::MODEL.name;
    let mut rng = XorShift64::new(13);
    let (q, _) = Cc::<P, M, NA>::random_state(&mut rng, &SampleOptions::default()).unwrap();
    let qd = P::Joints::ZERO;
    let (tp, tf) = (P::Nu::from_fn(|_| 0.5), P::Eps::ZERO);
    let damped = Config {
        damping: 1e-2,
        ..LAX
    };
    let others_flagged = |st: Status, arm: usize| {
        (0..NA)
            .filter(|&i| i != arm)
            .any(|i| st.intersects(Status::arm_ill_conditioned(i) | Status::arm_singular(i)))
    };
    for (arm, range) in arm_ranges(&P::MODEL).into_iter().enumerate() {
        assert_eq!(range.len(), 6, "{name}: arm {} is not a UR5", arm + 1);
        let (ill, sing) = (Status::arm_ill_conditioned(arm), Status::arm_singular(arm));
        for (joint, what) in [(4, "wrist q5 = 0"), (2, "elbow q3 = 0")] {
            for delta in [0.0, 1e-10, 1e-8] {
                let mut q2 = q;
                q2.as_flat_mut()[range.start + joint] = delta;
                let s = Cc::<P, M, NA>::state(&q2, &qd, &LAX);
                let mut pivots = PivotRatios(Vec::new());
                <P::Arms as ArmSet<M, NA>>::for_each(&s.tick.arms, &mut pivots);
                let pivot = pivots.0[arm];
                assert!(
                    s.status().contains(ill | Status::FATAL),
                    "{name} arm {}: {what} + {delta}: {} (pivot ratio {pivot:e})",
                    arm + 1,
                    s.status(),
                );
                assert!(
                    !others_flagged(s.status(), arm),
                    "{name} arm {}: {what} + {delta}: {}",
                    arm + 1,
                    s.status()
                );
                if delta == 0.0 {
                    assert!(pivot < 1e-12, "{name} arm {}: {what}: {pivot:e}", arm + 1);
                }
                let mut tau = P::Joints::from_fn(|_| f64::NAN);
                let st = Cc::<P, M, NA>::tick(&q2, &qd, &tp, &tf, &damped, &mut tau);
                assert!(
                    st.contains(Status::DAMPED) && !st.is_fatal(),
                    "{name} arm {}: {what}: {st}",
                    arm + 1
                );
                assert!(finite(tau.as_flat()));
            }
            // Away from the singularity the Jacobian is fine again.
            let mut q2 = q;
            q2.as_flat_mut()[range.start + joint] = 0.5;
            let s = Cc::<P, M, NA>::state(&q2, &qd, &LAX);
            assert!(
                !s.status().intersects(ill | sing),
                "{name} arm {}: {}",
                arm + 1,
                s.status()
            );
        }
    }
}

/// Pairs whose arms are all UR5s.
macro_rules! ur5_pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            wrist_and_elbow_singularities::<
                g::Kernels,
                { support::task_dim(&g::MODEL) },
                { g::DOFS.len() },
            >();
        }
    };
}

ur5_pair!("pair-ur5_pair", ur5_pair);
ur5_pair!("pair-tri_ur5", tri_ur5);
