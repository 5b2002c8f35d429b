//! The moving-base reference's base + arms tree against physics (`moving_base_support`): `H`
//! symmetric positive definite and equal to the inverse dynamics' columns, `½ ζᵀ H ζ` and the
//! momentum link by link, the base rows as the momentum rate, the joint rows as Lagrange's
//! equations and (base at rest) the fixed-base RNEA, the tips' kinematics on the moving base.
//! N = 2 and 3 arms, spatial (non-redundant, redundant with a prismatic joint) and planar.

mod moving_base_support;
mod reference_fixtures;

use coopdyn_runtime::model::{BaseKind, Distribution, PairModel};
use moving_base_support::tree_checks as tc;
use moving_base_support::with_base;
use reference_fixtures::n_arms::{group_3_planar, group_3_spatial};
use reference_fixtures::{pair_6r_6r, pair_7p_6r, planar_4r_3r, swain_morris};

/// The fixture pairs on a free-floating base (spatial: 40 kg, planar: 200 kg as Swain–Morris').
pub fn moving_pairs() -> Vec<&'static PairModel> {
    let d = Distribution::NoSqueeze;
    let sp = |p: &PairModel| with_base(p, BaseKind::FreeFloating, 40.0, [3.0, 4.0, 5.0]);
    let pl = |p: &PairModel| with_base(p, BaseKind::FreeFloating, 200.0, [20.0, 20.0, 40.0]);
    vec![
        sp(pair_6r_6r(d)),
        sp(pair_7p_6r(d)),
        sp(group_3_spatial(d)),
        pl(swain_morris(d)),
        pl(planar_4r_3r(d)),
        pl(group_3_planar(d)),
    ]
}

fn run(name: &str, f: fn(&PairModel, u64, usize) -> f64, n: usize) {
    for (i, p) in moving_pairs().into_iter().enumerate() {
        let w = f(p, 100 + i as u64, n);
        println!("{name} {}: worst {w:.2e} over {n} states", p.name);
    }
}

#[test]
fn mass_matrix_symmetric_positive_definite_and_rnea_columns() {
    run("mass matrix", tc::mass_matrix, 300);
}

#[test]
fn kinetic_energy_link_by_link() {
    run("kinetic energy", tc::kinetic_energy, 300);
}

#[test]
fn momentum_link_by_link() {
    run("momentum", tc::momentum, 300);
}

#[test]
fn base_rows_are_the_momentum_rate() {
    run("base rows", tc::base_rows, 200);
}

#[test]
fn joint_rows_satisfy_lagrange() {
    run("joint rows", tc::joint_rows, 40);
}

#[test]
fn base_at_rest_equals_fixed_base_rnea() {
    run("fixed-base RNEA", tc::fixed_base_rnea, 1000);
}

#[test]
fn tip_kinematics_on_the_moving_base() {
    run("tip kinematics", tc::tip_kinematics, 300);
}
