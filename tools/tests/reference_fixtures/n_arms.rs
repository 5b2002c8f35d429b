//! Pairs of three and four arms, built from the two-arm fixtures' arms (same seeds, same homes),
//! with bases spread around the object; every arm k ≥ 2 gets the grasp that closes the chain at
//! the home (as the two-arm fixtures do).

use super::*;
use coopdyn_runtime::model::{ArmModel, Distribution, JointKind, PairModel};

/// The 6R arm of `pair_6r_6r` (arm 1) and its home.
fn arm_6r_a(base: Pose) -> (ArmModel, Vec<f64>) {
    use JointKind::Revolute as R;
    (
        random_arm(11, &[R; 6], base),
        vec![-0.7, 1.4, 0.7, 1.3, 0.2, -0.8],
    )
}

/// The 6R arm of `pair_6r_6r` (arm 2) and its home.
fn arm_6r_b(base: Pose) -> (ArmModel, Vec<f64>) {
    use JointKind::Revolute as R;
    (
        random_arm(12, &[R; 6], base),
        vec![-0.2, 0.7, -0.6, 0.5, 0.3, -0.8],
    )
}

/// The redundant RRPRRRR arm of `pair_7p_6r` (arm 1) and its home.
fn arm_7p(base: Pose) -> (ArmModel, Vec<f64>) {
    use JointKind::{Prismatic as P, Revolute as R};
    (
        random_arm(21, &[R, R, P, R, R, R, R], base),
        vec![0.1, 0.4, 0.05, -0.3, 0.6, -0.2, 0.5],
    )
}

/// The 7R arm of `pair_7r_7r` (arm 1) and its home.
fn arm_7r(base: Pose) -> (ArmModel, Vec<f64>) {
    use JointKind::Revolute as R;
    (
        random_arm(31, &[R; 7], base),
        vec![0.2, -0.3, 0.4, -0.5, 0.6, -0.7, 0.8],
    )
}

fn group(
    name: &'static str,
    arms: Vec<(ArmModel, Vec<f64>)>,
    grasp1: Pose,
    object: Inertia,
    distribution: Distribution,
    planar: bool,
) -> &'static PairModel {
    let home: Vec<f64> = arms.iter().flat_map(|(_, h)| h.iter().copied()).collect();
    let arms = arms.into_iter().map(|(a, _)| a).collect();
    let p = closed_group(name, arms, home, grasp1, object, distribution, planar);
    if !planar {
        return p;
    }
    let mut q = *p;
    q.gravity = [0.0, -9.81, 0.0];
    Box::leak(Box::new(q))
}

/// Three spatial arms, 6R + RRPRRRR + 7R (6 + 7 + 7 joints).
pub fn group_3_spatial(distribution: Distribution) -> &'static PairModel {
    group(
        "group_3_spatial",
        vec![
            arm_6r_a(pose([-0.5, 0.0, 0.0], [0.0, 0.0, 0.3])),
            arm_7p(pose([0.6, 0.0, 0.1], [0.0, 0.1, 0.0])),
            arm_7r(pose([0.0, 0.7, 0.0], [0.0, 0.0, -1.6])),
        ],
        pose([0.05, -0.02, 0.12], [0.2, -0.3, 0.5]),
        object_inertia(),
        distribution,
        false,
    )
}

/// Four spatial arms, 6R + 7R + 6R + RRPRRRR (6 + 7 + 6 + 7 joints).
pub fn group_4_spatial(distribution: Distribution) -> &'static PairModel {
    group(
        "group_4_spatial",
        vec![
            arm_6r_a(pose([-0.5, 0.0, 0.0], [0.0, 0.0, 0.3])),
            arm_7r(pose([0.0, -0.6, 0.0], [0.0, 0.0, 1.5])),
            arm_6r_b(pose([0.5, 0.1, 0.0], [0.1, 0.0, 2.9])),
            arm_7p(pose([0.0, 0.6, 0.1], [0.0, 0.1, -1.6])),
        ],
        pose([0.0, 0.03, 0.1], [-0.4, 0.2, 0.1]),
        object_inertia(),
        distribution,
        false,
    )
}

/// Three planar arms: the 4R and 3R of `planar_4r_3r` and a third 3R (4 + 3 + 3 joints).
pub fn group_3_planar(distribution: Distribution) -> &'static PairModel {
    group(
        "group_3_planar",
        vec![
            (
                random_planar_arm(41, 4, pose([1.2, 0.0, 0.0], [0.0; 3])),
                vec![-1.2, -0.5, -0.6, -0.4],
            ),
            (
                random_planar_arm(42, 3, pose([-1.2, 0.0, 0.0], [0.0; 3])),
                vec![-2.0, 0.8, 0.6],
            ),
            (
                random_planar_arm(43, 3, pose([0.0, -2.6, 0.0], [0.0; 3])),
                vec![1.9, -0.7, -0.8],
            ),
        ],
        pose([0.3, 0.05, 0.0], [0.0, 0.0, 0.7]),
        diag_inertia(1.5, [0.0; 3], [0.05, 0.05, 0.2]),
        distribution,
        true,
    )
}

/// Four planar arms: 4R + 3R + 3R + 4R (4 + 3 + 3 + 4 joints).
pub fn group_4_planar(distribution: Distribution) -> &'static PairModel {
    group(
        "group_4_planar",
        vec![
            (
                random_planar_arm(41, 4, pose([1.2, 0.0, 0.0], [0.0; 3])),
                vec![-1.2, -0.5, -0.6, -0.4],
            ),
            (
                random_planar_arm(42, 3, pose([-1.2, 0.0, 0.0], [0.0; 3])),
                vec![-2.0, 0.8, 0.6],
            ),
            (
                random_planar_arm(43, 3, pose([0.0, -2.6, 0.0], [0.0; 3])),
                vec![1.9, -0.7, -0.8],
            ),
            (
                random_planar_arm(44, 4, pose([0.2, 1.4, 0.0], [0.0; 3])),
                vec![-1.3, 0.6, -0.9, 0.5],
            ),
        ],
        pose([0.3, 0.05, 0.0], [0.0, 0.0, 0.7]),
        diag_inertia(1.5, [0.0; 3], [0.05, 0.05, 0.2]),
        distribution,
        true,
    )
}

fn leak_c(c: Vec<f64>) -> &'static [f64] {
    Box::leak(c.into_boxed_slice())
}

/// Every distribution kind for `n` arms: master_slave, weighted (uniform, uneven, one weight
/// zero), orthogonal, no_squeeze.
pub fn kinds_for(n: usize) -> Vec<Distribution> {
    let uneven: Vec<f64> = (1..=n).map(|i| i as f64).collect();
    let sum: f64 = uneven.iter().sum();
    let mut with_zero = vec![1.0 / (n - 1) as f64; n];
    with_zero[n - 1] = 0.0;
    vec![
        Distribution::MasterSlave,
        Distribution::Weighted {
            c: leak_c(vec![1.0 / n as f64; n]),
        },
        Distribution::Weighted {
            c: leak_c(uneven.iter().map(|x| x / sum).collect()),
        },
        Distribution::Weighted {
            c: leak_c(with_zero),
        },
        Distribution::Orthogonal,
        Distribution::NoSqueeze,
    ]
}

/// The three- and four-arm pairs with a given distribution (its weights, if any, must have the
/// right length for each: use [`groups_with`] for weighted ones).
pub fn all_groups(d: Distribution) -> Vec<&'static PairModel> {
    vec![
        group_3_spatial(d),
        group_4_spatial(d),
        group_3_planar(d),
        group_4_planar(d),
    ]
}

/// The three- and four-arm pairs, each with the `kind`-th entry of [`kinds_for`] its arm count.
pub fn groups_with(kind: usize) -> Vec<&'static PairModel> {
    let d3 = kinds_for(3)[kind];
    let d4 = kinds_for(4)[kind];
    vec![
        group_3_spatial(d3),
        group_4_spatial(d4),
        group_3_planar(d3),
        group_4_planar(d4),
    ]
}

/// Every pair with 2, 3 or 4 arms (distribution: orthogonal).
pub fn every_pair() -> Vec<&'static PairModel> {
    let mut v = all_pairs(Distribution::Orthogonal);
    v.extend(all_groups(Distribution::Orthogonal));
    v
}
