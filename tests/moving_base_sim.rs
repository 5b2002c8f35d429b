//! Swain & Morris's section 7 on the bundled `swain_morris` pair, in the closed-loop simulator on a
//! moving base (`sim::moving_run`), as assertions (the README's "Moving bases" table has the
//! numbers):
//! - circle, every base kind: the object tracks after the start transient (position error at the
//!   end below 1 mm), the internal forces cancel at every instant (|ε − ε_d| to rounding with the
//!   no-squeeze split), the closure holds;
//! - free-floating: total linear and angular momentum constant over the run (zero gravity, no
//!   thrust), the base rotation stays a rotation; the object's trajectory matches the welded
//!   run's (both track the same reference: the difference is the transient's);
//! - free-flying: the base held at its start pose by the thrusters (to ~2e-6: the thrust is held
//!   over each 1 ms step), so the arms see an all but still base and the object motion equals the
//!   welded run's.
//!
//! Run with `cargo test --release --features all-pairs --test moving_base_sim`.

#![cfg(feature = "pair-swain_morris")]

use coopdyn_runtime::closed_chain::moving_base::BaseKind;
use coopdyn_tools::sim::moving_run::{MovingRecord, run_moving_scenario};
use coopdyn_tools::sim::run::{PathKind, Scenario};

type SwainMorris = coopdyn_generated::swain_morris::Kernels;

fn circle() -> Scenario {
    let mut sc = Scenario::new("circle", PathKind::Circle, 4.0);
    sc.kp = 16.0;
    sc.kd = 10.0;
    sc
}

fn run(kind: BaseKind) -> MovingRecord {
    let rec = run_moving_scenario::<SwainMorris, 3, 2>(&circle(), kind, &mut |_| {})
        .expect("the circle runs");
    assert_eq!(rec.stopped, None, "{kind:?}: the run stopped early");
    rec
}

fn norm2(e: &[f64]) -> f64 {
    e[0].hypot(e[1])
}

fn check_tracking(rec: &MovingRecord) {
    let last = rec.record.samples.last().expect("samples");
    assert!(
        norm2(&last.error) < 1e-3,
        "{}: final error {:?}",
        rec.base_kind,
        &last.error[..2]
    );
    for s in &rec.record.samples {
        for (e, d) in s.eps.iter().zip(&s.eps_d) {
            for i in 0..6 {
                assert!(
                    (e[i] - d[i]).abs() < 1e-9,
                    "{}: eps {e:?} vs {d:?} at {}",
                    rec.base_kind,
                    s.t
                );
            }
        }
        assert!(
            s.closure[0] < 1e-9 && s.closure[1] < 1e-9,
            "{}: closure {:?}",
            rec.base_kind,
            s.closure
        );
    }
}

#[test]
fn swain_morris_circle_on_every_base() {
    let fixed = run(BaseKind::Fixed);
    let floating = run(BaseKind::FreeFloating);
    let flying = run(BaseKind::FreeFlying);
    for rec in [&fixed, &floating, &flying] {
        check_tracking(rec);
    }
    // Free-floating: momentum conserved, the rotation stays one.
    let (lin, ang) = floating.momentum_drift();
    assert!(
        lin < 1e-8 && ang < 1e-8,
        "momentum drift {lin:e} N s, {ang:e} N m s"
    );
    assert!(
        floating.rotation_drift < 1e-12,
        "|RᵀR − I| = {:e}",
        floating.rotation_drift
    );
    // The base moves (it is not welded in disguise)...
    let turned = floating
        .base
        .iter()
        .map(|b| b.rot[2].abs())
        .fold(0.0f64, f64::max);
    assert!(
        turned > 1e-3,
        "the free-floating base did not turn ({turned:e} rad)"
    );
    // ...and the object's trajectory is the welded run's to within the start transient.
    let dev = fixed
        .record
        .samples
        .iter()
        .zip(&floating.record.samples)
        .filter(|(a, _)| a.t >= 2.0)
        .map(|(a, b)| (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]))
        .fold(0.0f64, f64::max);
    assert!(
        dev < 2e-3,
        "free-floating vs welded object path after 2 s: {dev:e} m"
    );
    // Free-flying: the thrusters hold the base, the object moves as on a welded base.
    let held = flying
        .base
        .iter()
        .map(|b| b.p[0].hypot(b.p[1]).max(b.rot[2].abs()))
        .fold(0.0f64, f64::max);
    assert!(held < 1e-5, "free-flying base left its pose by {held:e}");
    let dev = fixed
        .record
        .samples
        .iter()
        .zip(&flying.record.samples)
        .map(|(a, b)| (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]))
        .fold(0.0f64, f64::max);
    assert!(dev < 1e-5, "free-flying vs welded object path: {dev:e} m");
}
