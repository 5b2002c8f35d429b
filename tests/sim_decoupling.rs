//! The decoupling experiment (U §7, eq. 68–69) on every bundled pair compiled in: the same object
//! trajectory with ε_d = 0 and with a large squeeze/pull cycle (150 N / 100 N) coincides to 1e-9 m
//! and rad in the nominal model under the continuous-time control law, while ε tracks ε_d
//! (1e-9 relative to the cycle's amplitude).
mod sim_support;

use coopdyn_tools::sim::ControlHold;
use coopdyn_tools::sim::run::{PathKind, Scenario, decoupling};

#[test]
fn object_motion_does_not_see_the_internal_wrench() {
    for sim in sim_support::pairs() {
        let planar = sim.model().planar;
        let (path, dur) = if planar {
            (PathKind::Circle, 4.0)
        } else {
            (PathKind::LiftTranslateRotate, 6.0)
        };
        let mut sc = Scenario::new("decoupling", path, dur);
        if planar {
            (sc.kp, sc.kd) = (16.0, 10.0);
        }
        sc.hold = ControlHold::PerStage;
        let d = decoupling(sim, &sc, 150.0, 100.0, &mut |_| {}).expect("runs");
        let name = sim.model().name;
        assert!(
            d.max_position_diff <= 1e-9,
            "{name}: |Δp| = {:e}",
            d.max_position_diff
        );
        assert!(
            d.max_rotation_diff <= 1e-9,
            "{name}: |Δθ| = {:e}",
            d.max_rotation_diff
        );
        assert!(
            d.max_eps_error <= 150.0 * 1e-9,
            "{name}: |ε − ε_d| = {:e}",
            d.max_eps_error
        );
        // The load cycle was really applied: every block of ε (arm k + 1 against arm 1) reached
        // the squeeze level.
        let blocks = sim.model().arms.len() - 1;
        for b in 0..blocks {
            let peak = d
                .loaded
                .samples
                .iter()
                .map(|s| s.eps_d[b][..3].iter().map(|x| x * x).sum::<f64>().sqrt())
                .fold(0.0, f64::max);
            assert!(
                (peak - 150.0).abs() < 1e-9,
                "{name}: block {b}: peak |ε_d| = {peak}"
            );
        }
        eprintln!(
            "{name}: |Δp| {:.1e} m, |Δθ| {:.1e} rad, |ε − ε_d| {:.1e}",
            d.max_position_diff, d.max_rotation_diff, d.max_eps_error
        );
    }
}
