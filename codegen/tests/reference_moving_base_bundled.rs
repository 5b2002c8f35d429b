//! The moving-base reference (`coopdyn_tools::reference::moving_base`) on the bundled pairs with
//! a `[base]`, as the frontend resolves them: `swain_morris` (planar, 200 kg base),
//! `planar_tri_base` (three planar arms on it), `space_ur5` (two UR5 on a 300 kg base, zero
//! gravity), `space_tri` (three UR5, free-flying) and `space_ur5_panda` (a UR5 and a redundant
//! Panda, free-flying). The physics checks are the tools
//! crate's (`tools/tests/moving_base_support`, `#[path]`-included): `H`, kinetic energy and
//! momentum link by link, the tree's rows against the momentum rate and Lagrange, tips against
//! poses, momentum and energy balance along the forward dynamics, the acceleration-level
//! closure, welded = fixed-base KKT, a 1e12 kg base ≈ welded, control round trips, the welded
//! control = SPEC.md §3's form, the no-squeeze split.

#[path = "support/arm_model.rs"]
mod arm_model;
#[path = "../../tools/tests/moving_base_support/mod.rs"]
mod moving_base_support;

use coopdyn_codegen::load_pair;
use coopdyn_codegen::model::{Distribution as OwnedDistribution, Pair};
use coopdyn_runtime::model::{ArmModel, BaseKind, BaseModel, Distribution, PairModel};
use coopdyn_tools::reference::moving_base::BaseState;
use moving_base_support::{closed_checks as cc, object_pose_from, tree_checks as tc};
use std::path::Path;

fn leak<T>(v: Vec<T>) -> &'static [T] {
    Box::leak(v.into_boxed_slice())
}

/// The bundled pair `name` as the runtime's `&'static` model (leaked; tests only).
fn bundled(name: &str) -> &'static PairModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../robots/{name}/pair.toml"));
    let p: Pair = load_pair(&path).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    let arms: Vec<ArmModel> = p.arms.iter().map(|a| *arm_model::leak(a)).collect();
    let distribution = match &p.distribution {
        OwnedDistribution::MasterSlave => Distribution::MasterSlave,
        OwnedDistribution::Weighted { c } => Distribution::Weighted { c: leak(c.clone()) },
        OwnedDistribution::Orthogonal => Distribution::Orthogonal,
        OwnedDistribution::NoSqueeze => Distribution::NoSqueeze,
    };
    let b = p.base.as_ref().expect("a [base] table");
    Box::leak(Box::new(PairModel {
        name: Box::leak(p.name.clone().into_boxed_str()),
        gravity: p.gravity,
        planar: p.planar,
        arms: leak(arms),
        object: p.object,
        distribution,
        home: p.home.clone().map(leak),
        base: Some(BaseModel {
            kind: b.kind,
            body: b.body,
            lumped: b.lumped,
            pose: b.pose,
        }),
    }))
}

fn pairs() -> Vec<&'static PairModel> {
    vec![
        bundled("swain_morris"),
        bundled("space_ur5"),
        bundled("space_tri"),
        bundled("planar_tri_base"),
        bundled("space_ur5_panda"),
    ]
}

#[test]
fn bundled_homes_close_on_the_base() {
    for pair in pairs() {
        let base = BaseState::at_rest(&pair.base.unwrap().pose);
        let q = pair.home.unwrap();
        let (p1, r1) = object_pose_from(pair, 0, &base, q);
        for i in 1..pair.arms.len() {
            let (pi, ri) = object_pose_from(pair, i, &base, q);
            let e = (pi - p1).amax().max((ri - r1).amax());
            assert!(
                e < 1e-9,
                "{}: arm {i} holds the object elsewhere ({e:e})",
                pair.name
            );
        }
        if pair.name == "swain_morris" {
            // SPEC.md §4: the object CM starts at (0, −√3).
            assert!(
                (p1[0]).abs() < 1e-9 && (p1[1] + 3f64.sqrt()).abs() < 1e-9,
                "{p1}"
            );
        }
        if pair.name == "planar_tri_base" {
            // Its pair.toml: the object CM 2 m below the base CM, not turned.
            assert!(
                p1[0].abs() < 1e-9
                    && (p1[1] + 2.0).abs() < 1e-9
                    && (r1 - nalgebra::Matrix3::identity()).amax() < 1e-9,
                "{p1} {r1}"
            );
        }
    }
}

#[test]
fn bundled_tree() {
    for (i, pair) in pairs().into_iter().enumerate() {
        let s = 400 + i as u64;
        for (name, f, n) in [
            (
                "mass matrix",
                tc::mass_matrix as fn(&PairModel, u64, usize) -> f64,
                200,
            ),
            ("kinetic energy", tc::kinetic_energy, 200),
            ("momentum", tc::momentum, 200),
            ("base rows", tc::base_rows, 100),
            ("joint rows", tc::joint_rows, 20),
            ("fixed-base RNEA", tc::fixed_base_rnea, 500),
            ("tip kinematics", tc::tip_kinematics, 200),
        ] {
            let w = f(pair, s, n);
            println!("{name} {}: worst {w:.2e} over {n} states", pair.name);
        }
    }
}

#[test]
fn bundled_closed_chain() {
    for (i, pair) in pairs().into_iter().enumerate() {
        let s = 500 + i as u64;
        for kind in [
            BaseKind::Fixed,
            BaseKind::FreeFloating,
            BaseKind::FreeFlying,
        ] {
            for (name, f, n) in [
                (
                    "momentum",
                    cc::momentum_balance as fn(&PairModel, BaseKind, u64, usize) -> f64,
                    200,
                ),
                ("energy", cc::energy_balance, 100),
                ("closure", cc::closure, 100),
                ("round trip", cc::round_trip, 300),
            ] {
                let w = f(pair, kind, s, n);
                println!(
                    "{name} {} {kind:?}: worst {w:.2e} over {n} states",
                    pair.name
                );
            }
        }
        for (name, f, n) in [
            (
                "welded = KKT",
                cc::fixed_equals_kkt as fn(&PairModel, u64, usize) -> f64,
                500,
            ),
            ("heavy base", cc::heavy_base, 300),
            ("welded control", cc::fixed_control, 300),
            ("no squeeze", cc::no_squeeze, 200),
        ] {
            let w = f(pair, s, n);
            println!("{name} {}: worst {w:.2e} over {n} states", pair.name);
        }
    }
}
