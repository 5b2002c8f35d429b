//! Issue 6, continued from `tick_status.rs`: singular poses of the UR5 pair's arm 1 (wrist and
//! elbow), flagged ill-conditioned and fatal without the damped fallback, damped and finite with
//! it, and fine again away from the singularity.
//!
//! Run with `cargo test --release --features all-pairs --test tick_singularities`.

mod support;

/// UR5-specific singular poses of arm 1 on the closure manifold's neighbourhood: wrist
/// singularity `q5 = 0` (axes 4 and 6 parallel) and the elbow fully stretched `q3 = 0`.
#[cfg(feature = "pair-ur5_pair")]
mod ur5_singularities {
    use super::support::{LAX, finite};
    use coopdyn_generated::ur5_pair as generated;
    use coopdyn_runtime::closed_chain::{Config, Status};
    use coopdyn_tools::reference::{SampleOptions, XorShift64};
    use nalgebra::SVector;
    type Cc = generated::ClosedChain;

    #[test]
    fn wrist_and_elbow_singularities() {
        let mut rng = XorShift64::new(13);
        let (q, _) = Cc::random_state(&mut rng, &SampleOptions::default()).unwrap();
        let qd = [0.0; 12];
        let (tp, tf) = (SVector::repeat(0.5), SVector::zeros());
        let damped = Config {
            damping: 1e-2,
            ..LAX
        };
        for (joint, what) in [(4, "wrist q5 = 0"), (2, "elbow q3 = 0")] {
            for delta in [0.0, 1e-10, 1e-8] {
                let mut q2 = q;
                q2[joint] = delta;
                let s = Cc::state(&q2, &qd, &LAX);
                assert!(
                    s.status
                        .contains(Status::ARM1_ILL_CONDITIONED | Status::FATAL),
                    "{what} + {delta}: {} (pivot ratio {:e})",
                    s.status,
                    s.arm1.pivot_ratio
                );
                assert!(
                    !s.status
                        .intersects(Status::ARM2_ILL_CONDITIONED | Status::ARM2_SINGULAR)
                );
                if delta == 0.0 {
                    assert!(
                        s.arm1.pivot_ratio < 1e-12,
                        "{what}: {:e}",
                        s.arm1.pivot_ratio
                    );
                }
                let mut tau = [f64::NAN; 12];
                let st = Cc::tick(&q2, &qd, &tp, &tf, &damped, &mut tau);
                assert!(
                    st.contains(Status::DAMPED) && !st.is_fatal(),
                    "{what}: {st}"
                );
                assert!(finite(&tau));
            }
            // Away from the singularity the Jacobian is fine again.
            let mut q2 = q;
            q2[joint] = 0.5;
            let s = Cc::state(&q2, &qd, &LAX);
            assert!(
                !s.status
                    .intersects(Status::ARM1_ILL_CONDITIONED | Status::ARM1_SINGULAR),
                "{}",
                s.status
            );
        }
    }
}
