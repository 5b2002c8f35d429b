//! Shared helpers of the integration tests: random states, normwise relative errors.
#![allow(dead_code)]

use coopdyn_runtime::closed_chain::Config;
use coopdyn_runtime::model::ArmModel;
use coopdyn_tools::reference::closure::XorShift64;

/// Normwise relative error `‖a − b‖∞ / ‖b‖∞` (absolute when `b` is exactly zero).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "length mismatch");
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let scale = b.iter().map(|y| y.abs()).fold(0.0, f64::max);
    if scale == 0.0 { diff } else { diff / scale }
}

/// A random joint vector: inside the URDF limits when they are finite and narrower than ±π.
pub fn random_q(arm: &ArmModel, rng: &mut XorShift64) -> Vec<f64> {
    arm.joints
        .iter()
        .map(|j| match j.limits {
            Some((lo, hi)) => {
                rng.uniform(lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI))
            }
            None => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        })
        .collect()
}

pub fn random_vec(n: usize, scale: f64, rng: &mut XorShift64) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(-scale, scale)).collect()
}

/// Column-major nalgebra matrix to row-major flat.
pub fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(m.len());
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            v.push(m[(r, c)]);
        }
    }
    v
}

/// Closure not fatal: the status tests that move the state off the closure on purpose (limits,
/// singular poses) still exercise the rest of the tick.
pub const LAX: Config = Config {
    closure_fatal: false,
    ..Config::DEFAULT
};

/// Every entry finite.
pub fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Calls `$m!("pair-<name>", <name>)` for every bundled pair (the pair modules exist only under
/// their `pair-<name>` features, which the invoked macro puts its items under): the one list the
/// typed per-pair tests share, so a newly bundled pair is one line here.
#[allow(unused_macros)]
macro_rules! bundled_pairs {
    ($m:ident) => {
        $m!("pair-ur5_pair", ur5_pair);
        $m!("pair-planar_pair", planar_pair);
        $m!("pair-dual_panda", dual_panda);
        $m!("pair-ur5_panda", ur5_panda);
        $m!("pair-tri_ur5", tri_ur5);
        $m!("pair-quad_mixed", quad_mixed);
    };
}

/// Task dimension `M` of a pair model (6, or 3 when planar): for the const arguments of the typed
/// per-pair tests, `{ task_dim(&g::MODEL) }`.
pub const fn task_dim(model: &coopdyn_runtime::model::PairModel) -> usize {
    if model.planar { 3 } else { 6 }
}

/// Every arm's joints as a range of the stacked joint vector (pair.toml order).
pub fn arm_ranges(model: &coopdyn_runtime::model::PairModel) -> Vec<std::ops::Range<usize>> {
    let mut at = 0;
    model
        .arms
        .iter()
        .map(|a| {
            let r = at..at + a.joints.len();
            at = r.end;
            r
        })
        .collect()
}

/// Every joint of the pair, arms stacked in pair.toml order.
pub fn pair_joints(
    model: &coopdyn_runtime::model::PairModel,
) -> Vec<&'static coopdyn_runtime::model::JointModel> {
    model.arms.iter().flat_map(|a| a.joints.iter()).collect()
}

/// A random base pose and twist (planar pairs: in the plane).
pub fn random_base<const M: usize>(
    rng: &mut XorShift64,
    planar: bool,
) -> coopdyn_runtime::closed_chain::moving_base::BaseState<M> {
    let mut u = |s: f64| rng.uniform(-s, s);
    let rot: nalgebra::Matrix3<f64> = if planar {
        *nalgebra::Rotation3::from_euler_angles(0.0, 0.0, u(3.0)).matrix()
    } else {
        *nalgebra::Rotation3::from_euler_angles(u(3.0), u(1.5), u(3.0)).matrix()
    };
    let p = if planar {
        [u(2.0), u(2.0), 0.0]
    } else {
        [u(2.0), u(2.0), u(2.0)]
    };
    coopdyn_runtime::closed_chain::moving_base::BaseState {
        p,
        rot: core::array::from_fn(|i| core::array::from_fn(|j| rot[(i, j)])),
        twist: nalgebra::SVector::from_fn(|_, _| u(0.5)),
    }
}
