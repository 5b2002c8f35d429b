//! Closure error and the closure-consistent random state generator.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::{Distribution, PairModel};
use coopdyn_tools::reference::util::PLANAR_ROWS;
use coopdyn_tools::reference::{
    ReferenceError, SampleOptions, XorShift64, closure_error, grasp_vectors, l_block,
    random_closed_state, solve_closure, task_jacobian,
};
use nalgebra::DVector;
use reference_fixtures::*;

fn task_err(pair: &PairModel, q: &DVector<f64>) -> DVector<f64> {
    let (dp, dr) = closure_error(pair, q.as_slice()).unwrap()[0];
    let e = DVector::from_column_slice(&[dp[0], dp[1], dp[2], dr[0], dr[1], dr[2]]);
    if pair.planar {
        DVector::from_fn(3, |i, _| e[PLANAR_ROWS[i]])
    } else {
        e
    }
}

#[test]
fn fixtures_close_at_home() {
    for pair in all_pairs(Distribution::Orthogonal) {
        let (dp, dr) = closure_error(pair, pair.home.unwrap()).unwrap()[0];
        assert!(
            dp.amax() < 1e-14 && dr.amax() < 1e-14,
            "{}: {dp} {dr}",
            pair.name
        );
    }
}

#[test]
fn random_states_are_closure_consistent() {
    let opts = SampleOptions::default();
    for pair in all_pairs(Distribution::Orthogonal) {
        let mut xs = XorShift64::new(17);
        let mut rng = || xs.next_f64();
        let n1 = pair.arms[0].dof();
        let home = DVector::from_column_slice(pair.home.unwrap());
        let mut moved = 0.0f64;
        for _ in 0..100 {
            let s = random_closed_state(pair, &mut rng, &opts)
                .unwrap_or_else(|e| panic!("{}: {e}", pair.name));
            moved = moved.max((&s.q - &home).amax());
            // Positions: the object poses coincide (all 6 components, also for planar pairs).
            let (dp, dr) = closure_error(pair, s.q.as_slice()).unwrap()[0];
            assert!(
                dp.amax() < 1e-12 && dr.amax() < 1e-12,
                "{}: {dp} {dr}",
                pair.name
            );
            // Velocities: each tip moves with the object, J_i q̇_i = L_iᵀ ν.
            let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
            for i in 0..2 {
                let (qi, qdi) = if i == 0 {
                    (s.q.rows(0, n1), s.qd.rows(0, n1))
                } else {
                    (s.q.rows(n1, s.q.len() - n1), s.qd.rows(n1, s.q.len() - n1))
                };
                let j = task_jacobian(&pair.arms[i], qi.as_slice(), pair.planar).unwrap();
                let lhs = j * qdi;
                let rhs = l_block(&r[i], pair.planar, false).transpose() * &s.nu;
                assert!((lhs - rhs).amax() < 1e-10, "{}", pair.name);
            }
            // Velocity closure seen independently: d/dt closure error along q̇ vanishes.
            // (Richardson-extrapolated central differences.)
            let cd = |h: f64| {
                (task_err(pair, &(&s.q + &s.qd * h)) - task_err(pair, &(&s.q - &s.qd * h)))
                    / (2.0 * h)
            };
            let h = 1e-5;
            let de = (cd(h / 2.0) * 4.0 - cd(h)) / 3.0;
            assert!(de.amax() < 1e-8, "{}: {de} qd {}", pair.name, s.qd.amax());
        }
        assert!(
            moved > 0.05,
            "{}: states should spread (moved {moved})",
            pair.name
        );
    }
}

#[test]
fn redundant_arms_get_null_space_motion() {
    // Arm 1 of pair_7p_6r has 7 joints: q̇_1 must not always be the minimum-norm solution.
    let pair = pair_7p_6r(Distribution::NoSqueeze);
    let mut xs = XorShift64::new(3);
    let mut rng = || xs.next_f64();
    let mut max_null = 0.0f64;
    for _ in 0..50 {
        let s = random_closed_state(pair, &mut rng, &SampleOptions::default()).unwrap();
        let j = task_jacobian(&pair.arms[0], &s.q.as_slice()[..7], false).unwrap();
        let qd1 = s.qd.rows(0, 7).into_owned();
        let jp = j.clone().pseudo_inverse(1e-12).unwrap();
        let null = &qd1 - &jp * (&j * &qd1);
        max_null = max_null.max(null.norm());
    }
    assert!(max_null > 0.05, "{max_null}");
}

#[test]
fn solve_closure_recovers_a_perturbed_home() {
    let pair = pair_6r_6r(Distribution::MasterSlave);
    let mut q = pair.home.unwrap().to_vec();
    for v in &mut q[6..] {
        *v += 0.05;
    }
    let qc = solve_closure(pair, &q, &SampleOptions::default()).unwrap();
    // Arm 1 untouched, arm 2 back on the closure (near the original home).
    assert_eq!(&qc.as_slice()[..6], &q[..6]);
    let home = pair.home.unwrap();
    assert!((0..6).all(|k| (qc[6 + k] - home[6 + k]).abs() < 1e-9));
}

#[test]
fn unreachable_closure_is_an_error() {
    // Move arm 2's base 100 m away: the chain cannot close.
    let mut pair = *pair_6r_6r(Distribution::MasterSlave);
    let mut arms = pair.arms.to_vec();
    arms[1].base_pose.xyz[0] += 100.0;
    pair.arms = Box::leak(arms.into_boxed_slice());
    let opts = SampleOptions {
        max_iter: 30,
        attempts: 2,
        ..SampleOptions::default()
    };
    let mut xs = XorShift64::new(1);
    let mut rng = || xs.next_f64();
    let e = random_closed_state(&pair, &mut rng, &opts).unwrap_err();
    assert!(matches!(e, ReferenceError::ClosureFailed { .. }), "{e}");
    assert!(e.to_string().contains("closure did not converge"));
    // Wrong length of q.
    assert!(matches!(
        solve_closure(&pair, &[0.0; 3], &opts),
        Err(ReferenceError::Dimension { .. })
    ));
}
