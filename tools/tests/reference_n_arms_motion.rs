//! The KKT solution of N = 2, 3, 4 arms followed along the solved motion
//! `q(t) = q + q̇ t + ½ q̈ t²` with finite differences of poses and energies only: every tip
//! accelerates as a point of the rigid object (acceleration-level closure of every arm), the
//! object accelerates as the KKT says, and the power balance
//! `Σ τ_i·q̇_i = d/dt(T + V)` (arms and object) holds: the contact wrenches do no net work.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::PairModel;
use coopdyn_tools::reference::{
    KktSolution, XorShift64, closure_error, kinetic_energy, kkt_forward_dynamics, object_pose,
    potential_energy, tip_pose,
};
use nalgebra::{DVector, Matrix3, Vector3};
use reference_fixtures::chain::*;
use reference_fixtures::n_arms::*;
use reference_fixtures::*;

const STATES: usize = 100;

/// Closure-consistent states with the KKT solution for random torques.
fn solved(
    pair: &PairModel,
    seed: u64,
) -> Vec<(
    coopdyn_tools::reference::ClosedState,
    DVector<f64>,
    KktSolution,
)> {
    let mut rng = XorShift64::new(seed);
    states(pair, seed + 100, STATES)
        .into_iter()
        .map(|s| {
            let tau = rand_vec(&mut rng, s.q.len(), 20.0);
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), tau.as_slice())
                .unwrap();
            (s, tau, sol)
        })
        .collect()
}

#[test]
fn every_tip_accelerates_with_the_object() {
    let (mut worst_obj, mut worst_tip, mut worst_cl) = (0.0f64, 0.0f64, 0.0f64);
    for pair in every_pair() {
        for (s, _, sol) in solved(pair, 1) {
            let qt = |t: f64| &s.q + &s.qd * t + &sol.qdd * (0.5 * t * t);
            // Steps near the optimum of truncation (h⁶) against rounding (ε/h²): the chain moves
            // ~0.08 rad (or m) over the largest one.
            let speed = 1.0 + s.qd.amax() + sol.qdd.amax().sqrt();
            let h = 0.08 / speed;
            let obj = |t: f64| {
                let q = qt(t);
                object_pose(&pair.arms[0], split(pair, &q)[0]).unwrap()
            };
            let (do1, do2) = derivatives(&pose_curve(&obj), h);
            let (p_c, _) = obj(0.0);
            let (w, a_c, alpha) = (v3(&do1, 3), v3(&do2, 0), v3(&do2, 3));
            // The object's acceleration is the KKT's ẍ_c.
            let xdd = spatial(pair, sol.xdd_c.as_slice());
            let scale = 1.0 + xdd.amax() + speed * speed;
            for &row in task_rows(pair) {
                let e = (do2[row] - xdd[row]).abs() / scale;
                assert!(
                    e < 1e-10,
                    "{} object row {row}: {} vs {}",
                    pair.name,
                    do2[row],
                    xdd[row]
                );
                worst_obj = worst_obj.max(e);
            }
            // Every tip: a_k = a_c + ω̇ × d_k + ω × (ω × d_k), ω̇_k = ω̇ (d_k = p_k − p_c).
            for (k, arm) in pair.arms.iter().enumerate() {
                let tip = |t: f64| {
                    let q = qt(t);
                    tip_pose(arm, split(pair, &q)[k]).unwrap()
                };
                let (_, dt2) = derivatives(&pose_curve(&tip), h);
                let d = tip(0.0).0 - p_c;
                let a_rigid = a_c + alpha.cross(&d) + w.cross(&w.cross(&d));
                let e = (v3(&dt2, 0) - a_rigid)
                    .amax()
                    .max((v3(&dt2, 3) - alpha).amax())
                    / scale;
                assert!(e < 1e-10, "{} arm {k}: {e:e}", pair.name);
                worst_tip = worst_tip.max(e);
            }
            // And the closure error of every arm has zero second derivative.
            let ce = |t: f64| {
                let v: Vec<f64> = closure_error(pair, qt(t).as_slice())
                    .unwrap()
                    .iter()
                    .flat_map(|(dp, dr)| [dp[0], dp[1], dp[2], dr[0], dr[1], dr[2]])
                    .collect();
                DVector::from_vec(v)
            };
            let (_, d2) = derivatives(&ce, h);
            let e = d2.amax() / scale;
            assert!(
                e < 1e-10,
                "{}: closure error accelerates ({e:e})",
                pair.name
            );
            worst_cl = worst_cl.max(e);
        }
    }
    println!(
        "finite differences: object ẍ_c {worst_obj:e}, tips {worst_tip:e}, closure error {worst_cl:e} (relative to 1 + |ẍ| + speed²)"
    );
}

/// Kinetic plus potential energy of the arms and the object at `(q, q̇)` (object from arm 1).
fn energy(pair: &PairModel, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
    let g = Vector3::from(pair.gravity);
    let (qs, qds) = (split(pair, q), split(pair, qd));
    let mut e = 0.0;
    for (i, arm) in pair.arms.iter().enumerate() {
        e += kinetic_energy(arm, qs[i], qds[i]).unwrap();
        e += potential_energy(arm, &pair.gravity, qs[i]).unwrap();
    }
    let (v, w) = object_twist(pair, 0, qs[0], qds[0]);
    let kc: Matrix3<f64> = object_inertia_world(pair, qs[0]);
    let (pc, _) = object_pose(&pair.arms[0], qs[0]).unwrap();
    let m = pair.object.mass;
    e + 0.5 * m * v.norm_squared() + 0.5 * w.dot(&(kc * w)) - m * g.dot(&pc)
}

#[test]
fn power_balance_of_the_closed_chain() {
    let mut worst = 0.0f64;
    for pair in every_pair() {
        for (s, tau, sol) in solved(pair, 2) {
            let e = |t: f64| {
                let q = &s.q + &s.qd * t + &sol.qdd * (0.5 * t * t);
                let qd = &s.qd + &sol.qdd * t;
                DVector::from_element(1, energy(pair, &q, &qd))
            };
            let speed = 1.0 + s.qd.amax() + sol.qdd.amax().sqrt();
            // Steps near the optimum of truncation (h⁶) against rounding (ε/h).
            let (de, _) = derivatives(&e, 2e-2 / speed);
            let power = s.qd.dot(&tau);
            let scale = 1.0 + power.abs() + e(0.0)[0].abs();
            let err = (de[0] - power).abs() / scale;
            assert!(err < 1e-10, "{}: {} vs {power}", pair.name, de[0]);
            worst = worst.max(err);
        }
    }
    println!("power balance within {worst:e} (relative to 1 + |power| + |energy|)");
}
