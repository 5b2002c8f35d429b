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
//!   welded run's;
//! - Egeland–Sagli (the augmented path, r = 0.05 rad): welded, the object tracks and the torques'
//!   start transient settles (to < 30 % of its initial size by 0.2 s, < 10 % by 0.4 s);
//!   free-flying as welded; free-floating, the base turns and the run stops where arm 2's elbow
//!   straightens (momentum conserved until the approach to that singularity).
//!
//! - the three-arm `planar_tri_base` on the circle, free-floating: tracking, internal wrenches at
//!   their command (orthogonal distribution), closure, momentum conserved, the base turning;
//! - a redundant arm on a moving base, `space_ur5_panda` (a UR5 and a 7-joint Panda) on
//!   `lift_translate_rotate` with its load cycle, free-floating: tracking, internal wrenches
//!   following the cycle, momentum conserved.
//!
//! Run with `cargo test --release --features all-pairs --test moving_base_sim`.

#![cfg(all(
    feature = "pair-swain_morris",
    feature = "pair-planar_tri_base",
    feature = "pair-space_ur5_panda"
))]

use coopdyn_runtime::closed_chain::moving_base::BaseKind;
use coopdyn_tools::sim::moving_run::{MovingRecord, run_moving_scenario};
use coopdyn_tools::sim::run::{PathKind, Scenario};

type SwainMorris = coopdyn_generated::swain_morris::Kernels;
type PlanarTri = coopdyn_generated::planar_tri_base::Kernels;
type SpaceUr5Panda = coopdyn_generated::space_ur5_panda::Kernels;

fn circle() -> Scenario {
    let mut sc = Scenario::new("circle", PathKind::Circle, 4.0);
    sc.kp = 16.0;
    sc.kd = 10.0;
    sc
}

/// The augmented Egeland–Sagli path (SPEC.md §4; orientation amplitude 0.05 rad, see the README),
/// 6 s with the step at 4 s.
fn egeland_sagli() -> Scenario {
    let mut sc = Scenario::new("egeland_sagli", PathKind::EgelandSagli, 6.0);
    sc.kp = 16.0;
    sc.kd = 10.0;
    sc
}

fn run_scenario(sc: &Scenario, kind: BaseKind) -> MovingRecord {
    run_moving_scenario::<SwainMorris, 3, 2>(sc, kind, &mut |_| {}).expect("the scenario runs")
}

fn run(kind: BaseKind) -> MovingRecord {
    let rec = run_scenario(&circle(), kind);
    assert_eq!(rec.stopped, None, "{kind:?}: the run stopped early");
    rec
}

fn norm2(e: &[f64]) -> f64 {
    e[0].hypot(e[1])
}

fn check_tracking(rec: &MovingRecord) {
    check_tracking_to(rec, 1e-3);
}

/// The position error at the end below `end`, the internal forces cancelling and the closure
/// holding at every sample.
fn check_tracking_to(rec: &MovingRecord, end: f64) {
    let last = rec.record.samples.last().expect("samples");
    assert!(
        norm2(&last.error) < end,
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

/// The position error at time `t` (m).
fn error_at(rec: &MovingRecord, t: f64) -> f64 {
    rec.record
        .samples
        .iter()
        .find(|s| s.t >= t - 1e-9)
        .map_or(f64::INFINITY, |s| norm2(&s.error))
}

/// What is left of the start transient in the joint torques at `t`: `max_j |τ_j(t) − τ_j(t + 1 s)|`
/// (the Egeland–Sagli path repeats every second before its step at 4 s).
fn torque_transient(rec: &MovingRecord, t: f64) -> f64 {
    let s = &rec.record.samples;
    let dt = s[1].t - s[0].t;
    let (k, period) = ((t / dt).round() as usize, (1.0 / dt).round() as usize);
    s[k].tau
        .iter()
        .zip(&s[k + period].tau)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max)
}

/// Largest distance between two runs' object positions over the samples both have up to `until`.
fn path_difference(a: &MovingRecord, b: &MovingRecord, until: f64) -> f64 {
    a.record
        .samples
        .iter()
        .zip(&b.record.samples)
        .filter(|(x, _)| x.t <= until)
        .map(|(x, y)| (x.p[0] - y.p[0]).hypot(x.p[1] - y.p[1]))
        .fold(0.0f64, f64::max)
}

/// S §7 on the augmented Egeland–Sagli path. Welded: the object tracks after the start transient,
/// the internal forces cancel at every instant, and the torques settle after about 0.2 s (the
/// transient is the closed loop's, Kp = 16 and Kd = 10: poles at −2 and −8 s⁻¹). Free-flying: the
/// thrusters hold the base and the object moves as on the welded base. Free-floating: the base
/// turns while the path stays fixed in the world, and the run stops when arm 2 stretches into its
/// singularity (the README's table); up to there it tracks as the welded run does.
#[test]
fn swain_morris_egeland_sagli_on_every_base() {
    let sc = egeland_sagli();
    let fixed = run_scenario(&sc, BaseKind::Fixed);
    assert_eq!(fixed.stopped, None, "the welded run stopped early");
    check_tracking_to(&fixed, 6e-3);
    let (e2, end) = (error_at(&fixed, 2.0), error_at(&fixed, 6.0));
    let d: Vec<f64> = [0.0, 0.2, 0.4, 1.0]
        .iter()
        .map(|&t| torque_transient(&fixed, t))
        .collect();
    println!(
        "egeland_sagli fixed: error {e2:.3e} m at 2 s, {end:.3e} m at the end; torque transient {:.3} / {:.3} / {:.3} / {:.3} N m at 0 / 0.2 / 0.4 / 1 s",
        d[0], d[1], d[2], d[3]
    );
    assert!(e2 < 2e-3, "welded: error {e2:e} m at 2 s");
    assert!(
        d[0] > 10.0,
        "welded: no start transient in the torques ({} N m)",
        d[0]
    );
    assert!(
        d[1] < 0.3 * d[0] && d[2] < 0.1 * d[0] && d[3] < 0.02 * d[0],
        "welded: the torques do not settle: {d:?} N m"
    );

    let flying = run_scenario(&sc, BaseKind::FreeFlying);
    assert_eq!(flying.stopped, None, "the free-flying run stopped early");
    check_tracking_to(&flying, 6e-3);
    let dev = path_difference(&fixed, &flying, 6.0);
    println!("egeland_sagli free-flying vs welded object path: {dev:.3e} m");
    assert!(dev < 1e-5, "free-flying vs welded object path: {dev:e} m");

    let floating = run_scenario(&sc, BaseKind::FreeFloating);
    let stop = floating.record.samples.last().map_or(0.0, |s| s.t);
    let dev = path_difference(&fixed, &floating, stop);
    // Arm 2's elbow (its joint 2) straightens: the singularity the run stops at.
    let elbow = floating
        .record
        .samples
        .iter()
        .map(|s| s.q[4].abs())
        .fold(f64::INFINITY, f64::min);
    println!(
        "egeland_sagli free-floating: stopped at {stop:.3} s ({:?}), arm 2's elbow down to |q| = {elbow:.3} rad; object path vs welded {dev:.3e} m up to there",
        floating.stopped
    );
    assert!(
        stop > 2.5 && floating.stopped.is_some() && elbow < 0.15,
        "free-floating: expected to run past 2.5 s and stop where arm 2's elbow straightens (min |q| {elbow} rad), stopped at {stop} s: {:?}",
        floating.stopped
    );
    assert!(dev < 1e-2, "free-floating vs welded object path: {dev:e} m");
    // Momentum is conserved until the approach to the singularity (its last ~30 ms, where the
    // accelerations grow without bound) ...
    let first = floating.base[0].momentum;
    let drift = floating
        .record
        .samples
        .iter()
        .zip(&floating.base)
        .filter(|(s, _)| s.t <= 2.6)
        .map(|(_, b)| {
            b.momentum
                .iter()
                .zip(&first)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0f64, f64::max)
        })
        .fold(0.0f64, f64::max);
    println!("egeland_sagli free-floating: momentum drift up to 2.6 s {drift:.1e}");
    assert!(drift < 1e-8, "momentum drift up to 2.6 s: {drift:e}");
    // ... and the base turns (0.08 rad by the stop) while the path stays fixed in the world.
    let turned = floating
        .base
        .iter()
        .map(|b| b.rot[2].abs())
        .fold(0.0f64, f64::max);
    assert!(
        turned > 0.05,
        "the free-floating base turned only {turned} rad"
    );
}

/// N = 3 on a free-floating base: `planar_tri_base` (three of the paper's arms, orthogonal
/// distribution) on the circle.
#[test]
fn planar_tri_base_circle_free_floating() {
    let rec =
        run_moving_scenario::<PlanarTri, 3, 3>(&circle(), BaseKind::FreeFloating, &mut |_| {})
            .expect("the circle runs");
    assert_eq!(rec.stopped, None, "the run stopped early");
    check_tracking(&rec);
    let (lin, ang) = rec.momentum_drift();
    println!(
        "planar_tri_base circle, free-floating: error {:.3e} m at 2 s, {:.3e} m at the end; momentum drift {lin:.1e} N s, {ang:.1e} N m s",
        error_at(&rec, 2.0),
        error_at(&rec, 4.0)
    );
    assert!(
        lin < 1e-8 && ang < 1e-8,
        "momentum drift {lin:e} N s, {ang:e} N m s"
    );
    assert!(rec.rotation_drift < 1e-12);
    let turned = rec
        .base
        .iter()
        .map(|b| b.rot[2].abs())
        .fold(0.0f64, f64::max);
    assert!(turned > 1e-3, "the base did not turn ({turned:e} rad)");
}

/// A redundant arm on a free-floating base: `space_ur5_panda` on `lift_translate_rotate` (the
/// demo's load cycle: squeeze to 20 N, pull to 10 N).
#[test]
fn space_ur5_panda_lift_free_floating() {
    let mut sc = Scenario::new("lift_translate_rotate", PathKind::LiftTranslateRotate, 6.0);
    (sc.squeeze, sc.pull) = (20.0, 10.0);
    let rec = run_moving_scenario::<SpaceUr5Panda, 6, 2>(&sc, BaseKind::FreeFloating, &mut |_| {})
        .expect("the scenario runs");
    assert_eq!(rec.stopped, None, "the run stopped early");
    check_tracking_to(&rec, 1e-6);
    let (lin, ang) = rec.momentum_drift();
    println!(
        "space_ur5_panda lift, free-floating: error {:.3e} m at 2 s, {:.3e} m at the end; momentum drift {lin:.1e} N s, {ang:.1e} N m s",
        error_at(&rec, 2.0),
        error_at(&rec, 6.0)
    );
    assert!(error_at(&rec, 2.0) < 1e-5, "error at 2 s");
    assert!(
        lin < 1e-8 && ang < 1e-8,
        "momentum drift {lin:e} N s, {ang:e} N m s"
    );
    // The load cycle reaches the internal wrench.
    let squeeze = rec
        .record
        .samples
        .iter()
        .map(|s| s.eps_d[0].iter().fold(0.0f64, |a, x| a.max(x.abs())))
        .fold(0.0f64, f64::max);
    assert!(squeeze > 10.0, "no load cycle in the run ({squeeze} N)");
}
