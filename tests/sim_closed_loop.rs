//! Closed-loop tests of the simulator on every bundled pair compiled in (run with
//! `--features all-pairs`; release builds keep them short).
//!
//! Nominal model, continuous-time control law (re-evaluated at every RK4 stage): U eq. 68 gives
//! `ν̇ = τ_p` exactly, so with `τ_p = K_p e + K_d ė` (static reference, start at rest) every pose-error
//! component obeys `ë + K_d ė + K_p e = 0`. With K_p = 64, K_d = 16 (double pole at −8 /s) and
//! `ė(0) = 0`: `e(t) = e(0) (1 + 8t) e^{−8t}` — the tests compare against this solution (1e-9
//! absolute, the RK4 error of a 1 ms step on these poles being ~1e-12) and check the bound after
//! the transient. Orientation errors obey it too because the initial rotation error is about a
//! fixed axis and the object starts at rest (it then rotates about that axis only).
#![allow(clippy::needless_range_loop)]
mod sim_support;

use coopdyn_tools::sim::ControlHold;
use coopdyn_tools::sim::run::{PathKind, Scenario};
use sim_support::{min_inertia, norm, pairs};

const OFFSET: [f64; 6] = [0.02, -0.01, 0.015, 0.02, 0.0, -0.01];

fn envelope(t: f64) -> f64 {
    (1.0 + 8.0 * t) * (-8.0 * t).exp()
}

#[test]
fn hold_converges_as_the_linear_error_dynamics_on_every_pair() {
    let list = pairs();
    assert!(!list.is_empty());
    for sim in list {
        let planar = sim.model().planar;
        let mut sc = Scenario::new("hold", PathKind::Hold, 2.5);
        sc.hold = ControlHold::PerStage;
        // Planar pairs: only the in-plane offset (x, y, θz); an out-of-plane rotation of the
        // reference would make the z part of log(R_d Rᵀ) nonlinear in θz.
        let offset: [f64; 6] = core::array::from_fn(|i| {
            if planar && ![0, 1, 5].contains(&i) {
                0.0
            } else {
                OFFSET[i]
            }
        });
        sc.reference_offset = offset;
        let rec = sim.run(&sc, &mut |_| {}).expect("run");
        let active: Vec<usize> = if planar {
            vec![0, 1, 5]
        } else {
            (0..6).collect()
        };
        let e0 = rec.samples[0].error;
        for i in &active {
            assert!(
                (e0[*i] - offset[*i]).abs() < 1e-12,
                "{}: e(0) = {e0:?}",
                sim.model().name
            );
        }
        let mut worst = 0.0f64;
        for s in &rec.samples {
            for &i in &active {
                let exact = offset[i] * envelope(s.t);
                worst = worst.max((s.error[i] - exact).abs());
            }
        }
        assert!(
            worst < 1e-9,
            "{}: |e − e_exact| up to {worst:e}",
            sim.model().name
        );
        // After the transient (t ≥ 2 s): |e| ≤ |e(0)| (1 + 8t) e^{−8t} (+ the 1e-9 above).
        let e0n = norm(&active.iter().map(|&i| offset[i]).collect::<Vec<_>>());
        for s in rec.samples.iter().filter(|s| s.t >= 2.0) {
            let en = norm(&active.iter().map(|&i| s.error[i]).collect::<Vec<_>>());
            assert!(
                en <= e0n * envelope(s.t) + 1e-9,
                "{}: t = {}: |e| = {en:e}",
                sim.model().name,
                s.t
            );
        }
        eprintln!("{}: |e − e_exact| ≤ {worst:.2e}", sim.model().name);
    }
}

/// Firmware loop (torque held over the 1 ms step), ε_d = 0: once the trajectory has ended (5 s) the
/// held torque is exact again up to the residual motion, so from t = 5 s the error must follow the
/// homogeneous solution `e(5)(1 + 8τ)e^{−8τ} + ė(5) τ e^{−8τ}` (τ = t − 5) within 1 % + 1e-10.
#[test]
fn firmware_loop_tracks_lift_translate_rotate_on_every_pair() {
    for sim in pairs() {
        let name = sim.model().name;
        let mut sc = Scenario::new("lift_translate_rotate", PathKind::LiftTranslateRotate, 6.0);
        sc.hold = ControlHold::ZeroOrder;
        let rec = sim.run(&sc, &mut |_| {}).expect("run");
        let k5 = rec.samples.iter().position(|s| s.t >= 5.0 - 1e-9).unwrap();
        let (a, b) = (&rec.samples[k5], &rec.samples[k5 + 1]);
        let dt = b.t - a.t;
        let mut max_e = 0.0f64;
        for s in &rec.samples {
            max_e = max_e.max(norm(&s.error));
        }
        for s in &rec.samples[k5..] {
            let tau = s.t - a.t;
            for i in 0..6 {
                let ed = (b.error[i] - a.error[i]) / dt;
                let hom = a.error[i] * envelope(tau) + ed * tau * (-8.0 * tau).exp();
                let bound = 0.01 * (a.error[i].abs() + ed.abs() * tau)
                    + 1e-10
                    + (hom - a.error[i] * envelope(tau)).abs();
                assert!(
                    (s.error[i] - hom).abs() <= bound,
                    "{name}: t = {}, axis {i}: e = {:e}, homogeneous {hom:e}",
                    s.t,
                    s.error[i]
                );
            }
        }
        eprintln!(
            "{name}: firmware loop max |e| = {max_e:.2e}, |e(6 s)| = {:.2e}",
            norm(&rec.samples.last().unwrap().error)
        );
    }
}

/// 10 % object-mass mismatch (the controller keeps the nominal mass), continuous-time law along
/// lift/translate/rotate. The plant then gives `ν̇ = τ_p + d` with, on the object rows,
/// `d = −(ΓᵀD'Γ)⁻¹[ΔY; 0]`, `ΔY = 0.1 m (ẍ − g)` (the moment part of Y does not depend on m), so
/// `|d| ≤ 0.1 m (|g| + a_max) / λ_min(ΓᵀDΓ)` (D' ⪰ D: the heavier object only adds inertia). The
/// error dynamics `ë + K_d ė + K_p e = d` have a non-negative impulse response (double pole) of
/// integral 1/K_p, so `|e(t)| ≤ sup|d| / K_p` (zero initial error).
#[test]
fn ten_percent_mass_mismatch_keeps_the_error_bounded() {
    for sim in pairs() {
        let model = sim.model();
        let mut sc = Scenario::new("lift_translate_rotate", PathKind::LiftTranslateRotate, 6.0);
        sc.hold = ControlHold::PerStage;
        sc.mass_factor = 1.1;
        let rec = sim.run(&sc, &mut |_| {}).expect("run");
        // a_max of the reference: min-jerk peak 5.7735 d / T² per move, 0.1 m over 1.5 s.
        let a_max = 5.7735 * 0.1 * 2f64.sqrt() / (1.5 * 1.5);
        let lam = rec
            .samples
            .iter()
            .step_by(50)
            .map(|s| min_inertia(sim, &s.q))
            .fold(f64::INFINITY, f64::min);
        let dy = 0.1 * model.object.mass * (norm(&model.gravity) + a_max);
        let bound = dy / lam / sc.kp;
        let max_e = rec
            .samples
            .iter()
            .map(|s| norm(&s.error))
            .fold(0.0, f64::max);
        assert!(
            max_e <= bound,
            "{}: max |e| = {max_e:e} > bound {bound:e}",
            model.name
        );
        assert!(
            max_e > 1e-3 * bound,
            "{}: the mismatch had no visible effect ({max_e:e})",
            model.name
        );
        eprintln!(
            "{}: mass +10 %: max |e| = {max_e:.3e} ≤ bound {bound:.3e} (λ_min = {lam:.3})",
            model.name
        );
    }
}

/// Nominal model, firmware loop, 10 s at 1 kHz of lift/translate/rotate (then holding): the closure
/// error stays below 1e-9 at every sample, and so does each step's drift before the projection.
#[test]
fn closure_error_below_1e_9_over_10_s() {
    for sim in pairs() {
        let mut sc = Scenario::new("lift_translate_rotate", PathKind::LiftTranslateRotate, 10.0);
        (sc.squeeze, sc.pull) = (20.0, 10.0);
        let rec = sim.run(&sc, &mut |_| {}).expect("run");
        assert_eq!(rec.samples.len(), 10_001);
        let mut worst = [0.0f64; 5];
        for s in &rec.samples {
            for i in 0..3 {
                worst[i] = worst[i].max(s.closure[i]);
            }
            worst[3] = worst[3].max(s.drift[0]);
            worst[4] = worst[4].max(s.drift[1]);
        }
        assert!(
            worst.iter().all(|w| *w < 1e-9),
            "{}: closure {worst:?}",
            sim.model().name
        );
        eprintln!(
            "{}: closure (pos, rot, vel, drift pose, drift twist) ≤ {worst:?}",
            sim.model().name
        );
    }
}
