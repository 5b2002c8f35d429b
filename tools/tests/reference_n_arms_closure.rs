//! Closure error, closure solver and closure-consistent random states for three and four arms.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::{Distribution, PairModel};
use coopdyn_tools::reference::util::PLANAR_ROWS;
use coopdyn_tools::reference::{
    ReferenceError, SampleOptions, XorShift64, arm_offsets, closure_error, closure_residual,
    grasp_vectors, kkt_forward_dynamics, l_block, random_closed_state, solve_closure,
    task_jacobian,
};
use nalgebra::DVector;
use reference_fixtures::n_arms::*;

/// Every arm's closure error in task coordinates, stacked (k(N−1)).
fn task_err(pair: &PairModel, q: &DVector<f64>) -> DVector<f64> {
    let mut out = Vec::new();
    for (dp, dr) in closure_error(pair, q.as_slice()).unwrap() {
        let e = [dp[0], dp[1], dp[2], dr[0], dr[1], dr[2]];
        if pair.planar {
            out.extend(PLANAR_ROWS.iter().map(|&i| e[i]));
        } else {
            out.extend(e);
        }
    }
    DVector::from_vec(out)
}

#[test]
fn groups_close_at_home() {
    for pair in all_groups(Distribution::Orthogonal) {
        let ce = closure_error(pair, pair.home.unwrap()).unwrap();
        assert_eq!(ce.len(), pair.arms.len() - 1);
        for (k, (dp, dr)) in ce.iter().enumerate() {
            assert!(
                dp.amax() < 1e-14 && dr.amax() < 1e-14,
                "{} arm {}: {dp} {dr}",
                pair.name,
                k + 2
            );
        }
        assert!(closure_residual(pair, pair.home.unwrap()).unwrap() < 1e-14);
    }
}

#[test]
fn random_states_of_the_groups_are_closure_consistent() {
    let opts = SampleOptions::default();
    let (mut worst_pos, mut worst_vel, mut worst_fd) = (0.0f64, 0.0f64, 0.0f64);
    for pair in all_groups(Distribution::Orthogonal) {
        let mut xs = XorShift64::new(17);
        let mut rng = || xs.next_f64();
        let offs = arm_offsets(pair).unwrap();
        let home = DVector::from_column_slice(pair.home.unwrap());
        let mut moved = vec![0.0f64; pair.arms.len()];
        for _ in 0..100 {
            let s = random_closed_state(pair, &mut rng, &opts)
                .unwrap_or_else(|e| panic!("{}: {e}", pair.name));
            for i in 0..pair.arms.len() {
                let d = (&s.q - &home).rows(offs[i], offs[i + 1] - offs[i]).amax();
                moved[i] = moved[i].max(d);
            }
            // Positions: every arm's object pose is arm 1's (all 6 components, also planar).
            for (dp, dr) in closure_error(pair, s.q.as_slice()).unwrap() {
                let e = dp.amax().max(dr.amax());
                assert!(e < 1e-12, "{}: {dp} {dr}", pair.name);
                worst_pos = worst_pos.max(e);
            }
            // Velocities: each tip moves with the object, J_i q̇_i = L_iᵀ ν.
            let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
            for i in 0..pair.arms.len() {
                let n = offs[i + 1] - offs[i];
                let qi = s.q.rows(offs[i], n);
                let j = task_jacobian(&pair.arms[i], qi.as_slice(), pair.planar).unwrap();
                let lhs = j * s.qd.rows(offs[i], n);
                let rhs = l_block(&r[i], pair.planar, false).transpose() * &s.nu;
                let e = (lhs - &rhs).amax() / rhs.amax().max(1.0);
                assert!(e < 1e-12, "{} arm {i}: {e:e}", pair.name);
                worst_vel = worst_vel.max(e);
            }
            // Independently: d/dt of every arm's closure error along q̇ vanishes
            // (Richardson-extrapolated central differences).
            let cd = |h: f64| {
                (task_err(pair, &(&s.q + &s.qd * h)) - task_err(pair, &(&s.q - &s.qd * h)))
                    / (2.0 * h)
            };
            let h = 1e-3 / (1.0 + s.qd.amax());
            let de = (cd(h / 2.0) * 4.0 - cd(h)) / 3.0;
            let scale = 1.0 + s.qd.amax();
            assert!(de.amax() < 1e-9 * scale, "{}: {de}", pair.name);
            worst_fd = worst_fd.max(de.amax() / scale);
        }
        for (i, m) in moved.iter().enumerate() {
            assert!(
                *m > 0.05,
                "{} arm {i}: states should spread ({m})",
                pair.name
            );
        }
    }
    println!(
        "closure: positions {worst_pos:e}, J q̇ = Lᵀν {worst_vel:e}, d/dt closure error {worst_fd:e}"
    );
}

#[test]
fn redundant_arms_of_the_groups_get_null_space_motion() {
    for pair in all_groups(Distribution::NoSqueeze) {
        let k = if pair.planar { 3 } else { 6 };
        let offs = arm_offsets(pair).unwrap();
        let mut xs = XorShift64::new(3);
        let mut rng = || xs.next_f64();
        let mut max_null = vec![0.0f64; pair.arms.len()];
        for _ in 0..50 {
            let s = random_closed_state(pair, &mut rng, &SampleOptions::default()).unwrap();
            for i in 0..pair.arms.len() {
                let n = offs[i + 1] - offs[i];
                let qi = s.q.rows(offs[i], n).into_owned();
                let j = task_jacobian(&pair.arms[i], qi.as_slice(), pair.planar).unwrap();
                let qdi = s.qd.rows(offs[i], n).into_owned();
                let jp = j.clone().pseudo_inverse(1e-12).unwrap();
                max_null[i] = max_null[i].max((&qdi - &jp * (&j * &qdi)).norm());
            }
        }
        let mut redundant = 0;
        for (i, arm) in pair.arms.iter().enumerate() {
            if arm.dof() > k {
                redundant += 1;
                assert!(max_null[i] > 0.05, "{} arm {i}: {}", pair.name, max_null[i]);
            } else {
                assert!(max_null[i] < 1e-9, "{} arm {i}: {}", pair.name, max_null[i]);
            }
        }
        assert!(redundant >= 1, "{}", pair.name);
    }
}

#[test]
fn solve_closure_moves_every_arm_but_the_first() {
    for pair in all_groups(Distribution::MasterSlave) {
        let k = if pair.planar { 3 } else { 6 };
        let offs = arm_offsets(pair).unwrap();
        let home = pair.home.unwrap();
        let mut q = home.to_vec();
        for (t, v) in q[offs[1]..].iter_mut().enumerate() {
            *v += 0.05 * (t as f64 + 0.5).cos();
        }
        assert!(closure_residual(pair, &q).unwrap() > 1e-3);
        let qc = solve_closure(pair, &q, &SampleOptions::default()).unwrap();
        assert_eq!(&qc.as_slice()[..offs[1]], &q[..offs[1]], "arm 1 untouched");
        assert!(closure_residual(pair, qc.as_slice()).unwrap() <= 1e-12);
        // A non-redundant arm has one solution nearby: its home.
        for i in 1..pair.arms.len() {
            if pair.arms[i].dof() == k {
                let back = (offs[i]..offs[i + 1]).all(|t| (qc[t] - home[t]).abs() < 1e-9);
                assert!(back, "{} arm {i}", pair.name);
            }
        }
    }
}

#[test]
fn closure_residual_is_the_worst_task_component() {
    let pair = group_4_planar(Distribution::Orthogonal);
    let mut q = pair.home.unwrap().to_vec();
    let n = q.len();
    q[n - 1] += 0.2; // arm 4 only
    let ce = closure_error(pair, &q).unwrap();
    let (dp, dr) = ce[2];
    let want = dp[0].abs().max(dp[1].abs()).max(dr[2].abs());
    assert!(want > 0.01);
    assert!(ce[0].0.amax() < 1e-14 && ce[1].0.amax() < 1e-14);
    assert_eq!(closure_residual(pair, &q).unwrap(), want);
}

#[test]
fn unreachable_arm_and_bad_inputs_are_errors() {
    // Move arm 3's base 100 m away: the chain cannot close.
    let mut pair = *group_3_spatial(Distribution::MasterSlave);
    let mut arms = pair.arms.to_vec();
    arms[2].base_pose.xyz[0] += 100.0;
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
    assert!(matches!(
        solve_closure(&pair, &[0.0; 3], &opts),
        Err(ReferenceError::Dimension { what: "q", .. })
    ));
    // A "pair" of one arm is refused everywhere, not indexed out of bounds.
    let mut single = *group_3_spatial(Distribution::Orthogonal);
    single.arms = &single.arms[..1];
    single.home = None;
    let q = [0.0; 6];
    let bad = |e: ReferenceError| matches!(e, ReferenceError::BadModel { .. });
    assert!(bad(closure_error(&single, &q).unwrap_err()));
    assert!(bad(closure_residual(&single, &q).unwrap_err()));
    assert!(bad(solve_closure(&single, &q, &opts).unwrap_err()));
    assert!(bad(
        random_closed_state(&single, &mut rng, &opts).unwrap_err()
    ));
    assert!(bad(grasp_vectors(&single, &q).unwrap_err()));
    assert!(bad(kkt_forward_dynamics(&single, &q, &q, &q).unwrap_err()));
    assert!(bad(arm_offsets(&single).unwrap_err()));
}
