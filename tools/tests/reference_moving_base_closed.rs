//! The moving-base reference's closed chain against physics (`moving_base_support`): momentum
//! and energy balance along the forward dynamics (free-floating, free-flying, welded; with and
//! without gravity), the closure at acceleration level, the welded base against the fixed-base
//! KKT reference, a 1e12 kg free-floating base against the welded one, control → forward
//! dynamics round trips, the welded control against SPEC.md §3's inverse-dynamics form, the
//! no-squeeze split. N = 2 and 3 arms, spatial and planar.

mod moving_base_support;
mod reference_fixtures;

use coopdyn_runtime::model::{BaseKind, Distribution, PairModel};
use moving_base_support::closed_checks as cc;
use moving_base_support::{with_base, with_gravity};
use reference_fixtures::n_arms::{group_3_planar, group_3_spatial, kinds_for};
use reference_fixtures::{pair_6r_6r, pair_7p_6r, planar_4r_3r, swain_morris};

const KINDS: [BaseKind; 3] = [
    BaseKind::Fixed,
    BaseKind::FreeFloating,
    BaseKind::FreeFlying,
];

/// The fixture pairs on a moving base, with distribution `d2` (two arms) / `d3` (three).
fn moving_pairs(d2: Distribution, d3: Distribution) -> Vec<&'static PairModel> {
    let sp = |p: &PairModel| with_base(p, BaseKind::FreeFloating, 40.0, [3.0, 4.0, 5.0]);
    let pl = |p: &PairModel| with_base(p, BaseKind::FreeFloating, 200.0, [20.0, 20.0, 40.0]);
    vec![
        sp(pair_6r_6r(d2)),
        sp(pair_7p_6r(d2)),
        sp(group_3_spatial(d3)),
        pl(swain_morris(d2)),
        pl(planar_4r_3r(d2)),
        pl(group_3_planar(d3)),
    ]
}

fn default_pairs() -> Vec<&'static PairModel> {
    moving_pairs(Distribution::NoSqueeze, Distribution::NoSqueeze)
}

fn run_kinds(
    name: &str,
    pairs: &[&'static PairModel],
    f: fn(&PairModel, BaseKind, u64, usize) -> f64,
    n: usize,
) {
    for (i, p) in pairs.iter().enumerate() {
        for kind in KINDS {
            let w = f(p, kind, 200 + i as u64, n);
            println!("{name} {} {kind:?}: worst {w:.2e} over {n} states", p.name);
        }
    }
}

fn run(name: &str, pairs: &[&'static PairModel], f: fn(&PairModel, u64, usize) -> f64, n: usize) {
    for (i, p) in pairs.iter().enumerate() {
        let w = f(p, 300 + i as u64, n);
        println!("{name} {}: worst {w:.2e} over {n} states", p.name);
    }
}

#[test]
fn momentum_conserved_in_zero_gravity() {
    let pairs: Vec<_> = default_pairs()
        .into_iter()
        .map(|p| with_gravity(p, [0.0; 3]))
        .collect();
    run_kinds("momentum (g = 0)", &pairs, cc::momentum_balance, 300);
}

#[test]
fn momentum_rate_is_the_external_wrench_with_gravity() {
    run_kinds(
        "momentum (gravity)",
        &default_pairs(),
        cc::momentum_balance,
        300,
    );
}

#[test]
fn energy_changes_by_actuator_power() {
    run_kinds("energy", &default_pairs(), cc::energy_balance, 200);
}

#[test]
fn closure_holds_at_acceleration_level() {
    run_kinds("closure", &default_pairs(), cc::closure, 200);
}

#[test]
fn welded_base_equals_fixed_base_kkt() {
    run("welded = KKT", &default_pairs(), cc::fixed_equals_kkt, 1000);
}

#[test]
fn heavy_free_floating_base_is_nearly_welded() {
    run("heavy base", &default_pairs(), cc::heavy_base, 500);
}

#[test]
fn control_then_forward_dynamics_round_trip() {
    // Every distribution kind (the two- and three-arm lists of the fixtures).
    for kind in 0..kinds_for(2).len() {
        let (d2, d3) = (kinds_for(2)[kind], kinds_for(3)[kind]);
        run_kinds("round trip", &moving_pairs(d2, d3), cc::round_trip, 200);
    }
}

#[test]
fn welded_control_equals_spec3_inverse_dynamics_form() {
    for kind in 0..kinds_for(2).len() {
        let (d2, d3) = (kinds_for(2)[kind], kinds_for(3)[kind]);
        run(
            "welded control",
            &moving_pairs(d2, d3),
            cc::fixed_control,
            200,
        );
    }
}

#[test]
fn no_squeeze_split_with_zero_eps() {
    run("no squeeze", &default_pairs(), cc::no_squeeze, 300);
}
