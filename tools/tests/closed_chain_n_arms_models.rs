//! The const models of the N-arm fixture pairs (`closed_chain_support/n_arm_models.rs`, what a
//! `Pair::MODEL` needs) are exactly the reference fixtures' models (`reference_fixtures/n_arms.rs`,
//! built at run time from seeded random arms with closing grasps), bit for bit, for every
//! distribution kind; plus one three-arm group of non-redundant 6R arms built the same way.
//!
//! `print_n_arm_models` (ignored) regenerates the const file:
//! `cargo test --release -p coopdyn-tools --test closed_chain_n_arms_models -- --ignored
//! --nocapture print_n_arm_models`, then rustfmt.
#![allow(clippy::needless_range_loop)]
mod closed_chain_support;
mod reference_fixtures;

use closed_chain_support::n_arms::*;
use coopdyn_runtime::closed_chain::Pair;
use coopdyn_runtime::model::{ArmModel, Distribution, Inertia, JointKind, PairModel, Pose};
use reference_fixtures::n_arms::*;
use reference_fixtures::*;
use std::fmt::Write;

/// Three non-redundant spatial arms: the 6R arms of the reference fixtures' `pair_6r_6r` (seeds
/// 11, 12) and of `pair_7p_6r` (seed 22), bases spread around the object, their homes.
fn group_3_6r(distribution: Distribution) -> &'static PairModel {
    use JointKind::Revolute as R;
    let a1 = random_arm(11, &[R; 6], pose([-0.5, 0.0, 0.0], [0.0, 0.0, 0.3]));
    let a2 = random_arm(12, &[R; 6], pose([0.5, 0.1, 0.0], [0.1, 0.0, 2.9]));
    let a3 = random_arm(22, &[R; 6], pose([0.0, 0.7, 0.0], [0.0, 0.0, -1.6]));
    let home = vec![
        -0.7, 1.4, 0.7, 1.3, 0.2, -0.8, // arm 1
        -0.2, 0.7, -0.6, 0.5, 0.3, -0.8, // arm 2
        0.4, -0.3, 0.2, 0.7, -0.5, 0.1, // arm 3
    ];
    closed_group(
        "group_3_6r",
        vec![a1, a2, a3],
        home,
        pose([0.05, -0.02, 0.12], [0.2, -0.3, 0.5]),
        object_inertia(),
        distribution,
        false,
    )
}

/// The reference models, `(const prefix, model)`, distribution as given.
fn reference_models(kind: usize) -> Vec<(&'static str, &'static PairModel)> {
    let (d3, d4) = (kinds_for(3)[kind], kinds_for(4)[kind]);
    vec![
        ("G3R", group_3_6r(d3)),
        ("G3S", group_3_spatial(d3)),
        ("G4S", group_4_spatial(d4)),
        ("G3P", group_3_planar(d3)),
        ("G4P", group_4_planar(d4)),
    ]
}

#[test]
fn const_models_are_the_reference_fixtures() {
    for kind in 0..6 {
        let refs = reference_models(kind);
        let consts: [PairModel; 5] = match kind {
            0 => models::<0>(),
            1 => models::<1>(),
            2 => models::<2>(),
            3 => models::<3>(),
            4 => models::<4>(),
            _ => models::<5>(),
        };
        for ((name, r), c) in refs.iter().zip(consts.iter()) {
            assert_eq!(c, *r, "{name}, kind {kind}");
        }
    }
    // Every arm type's MODEL is the pair's arm.
    use coopdyn_runtime::closed_chain::ArmSet;
    fn arms_match<P: Pair<M, NA>, const M: usize, const NA: usize>() {
        let set = <P::Arms as ArmSet<M, NA>>::MODELS;
        assert_eq!(&set[..], P::MODEL.arms, "{}", P::MODEL.name);
    }
    arms_match::<G3r<4>, 6, 3>();
    arms_match::<G3s<4>, 6, 3>();
    arms_match::<G4s<4>, 6, 4>();
    arms_match::<G3p<4>, 3, 3>();
    arms_match::<G4p<4>, 3, 4>();
}

fn models<const K: u8>() -> [PairModel; 5] {
    [
        <G3r<K> as Pair<6, 3>>::MODEL,
        <G3s<K> as Pair<6, 3>>::MODEL,
        <G4s<K> as Pair<6, 4>>::MODEL,
        <G3p<K> as Pair<3, 3>>::MODEL,
        <G4p<K> as Pair<3, 4>>::MODEL,
    ]
}

// ---- the generator ------------------------------------------------------------------------------

fn f(x: f64) -> String {
    // `{:?}` is the shortest representation that reads back to the same f64.
    format!("{x:?}")
}

fn v3(a: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", f(a[0]), f(a[1]), f(a[2]))
}

fn m3(m: &[[f64; 3]; 3]) -> String {
    format!("[{}, {}, {}]", v3(&m[0]), v3(&m[1]), v3(&m[2]))
}

fn pose_code(p: &Pose) -> String {
    format!("Pose {{ rot: {}, xyz: {} }}", m3(&p.rot), v3(&p.xyz))
}

fn inertia_code(b: &Inertia) -> String {
    format!(
        "Inertia {{ mass: {}, com: {}, inertia: {} }}",
        f(b.mass),
        v3(&b.com),
        m3(&b.inertia)
    )
}

fn arm_code(prefix: &str, i: usize, a: &ArmModel, out: &mut String) -> String {
    let jname = format!("{prefix}_J{}", i + 1);
    writeln!(out, "const {jname}: [JointModel; {}] = [", a.joints.len()).unwrap();
    for j in a.joints {
        assert!(j.limits.is_none() && j.effort.is_none() && j.velocity.is_none());
        writeln!(
            out,
            "JointModel {{ name: {:?}, kind: JointKind::{:?}, origin: {}, axis: {}, limits: None, \
             effort: None, velocity: None, body: {} }},",
            j.name,
            j.kind,
            pose_code(&j.origin),
            v3(&j.axis),
            inertia_code(&j.body)
        )
        .unwrap();
    }
    writeln!(out, "];").unwrap();
    format!(
        "ArmModel {{ base_link: {:?}, tip_link: {:?}, base_pose: {}, joints: &{jname}, tip: {}, \
         grasp: {} }}",
        a.base_link,
        a.tip_link,
        pose_code(&a.base_pose),
        pose_code(&a.tip),
        pose_code(&a.grasp)
    )
}

fn pair_code(prefix: &str, p: &PairModel, out: &mut String) {
    writeln!(out, "\n// ---- {} ----", p.name).unwrap();
    let arms: Vec<String> = p
        .arms
        .iter()
        .enumerate()
        .map(|(i, a)| arm_code(prefix, i, a, out))
        .collect();
    writeln!(
        out,
        "pub const {prefix}_ARMS: [ArmModel; {}] = [{}];",
        arms.len(),
        arms.join(", ")
    )
    .unwrap();
    let home = p.home.unwrap();
    let h: Vec<String> = home.iter().map(|x| f(*x)).collect();
    writeln!(
        out,
        "pub const {prefix}_HOME: [f64; {}] = [{}];",
        home.len(),
        h.join(", ")
    )
    .unwrap();
    writeln!(
        out,
        "pub const {prefix}_OBJECT: Inertia = {};",
        inertia_code(&p.object)
    )
    .unwrap();
    writeln!(
        out,
        "pub const {prefix}_GRAVITY: [f64; 3] = {};",
        v3(&p.gravity)
    )
    .unwrap();
    writeln!(out, "pub const {prefix}_NAME: &str = {:?};", p.name).unwrap();
}

#[test]
#[ignore]
fn print_n_arm_models() {
    let mut out = String::from(
        "//! Const models of the N-arm fixture pairs, generated from the reference fixtures\n\
         //! (`reference_fixtures/n_arms.rs`) by `closed_chain_n_arms_models::print_n_arm_models`,\n\
         //! which also checks that they are equal. Do not edit by hand.\n\
         #![allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]\n\n\
         use coopdyn_runtime::model::{ArmModel, Inertia, JointKind, JointModel, Pose};\n",
    );
    for (prefix, p) in reference_models(4) {
        pair_code(prefix, p, &mut out);
    }
    println!("{out}");
}
