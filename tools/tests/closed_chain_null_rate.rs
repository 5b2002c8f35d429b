//! The null-space rate `Ẇ q̇` of `ArmState` against Richardson-extrapolated central differences of
//! `W(q) q̇` along `q(t) = q + t q̇` (constant `q̇`, so `d/dt (W q̇) = Ẇ q̇`), on the reference-backed
//! fixture arms, one per code path: a spatial 7R arm (one redundant joint, `W = nᵀ`, the rate the
//! tick computes last), a planar 4R arm (one redundant joint, planar task: `J̇ n` with the
//! moving-point term, computed with the factorisation) and the planar 5R arm (two redundant
//! joints: the projector basis and the general formula). The generated arms of the bundled pairs
//! have their own test (`tests/null_space_rate.rs`).
mod closed_chain_support;

use closed_chain_support::fixtures::{G_PLANAR, JOINTS_5R, arm, at};
use closed_chain_support::pairs::{Arm5, Arm7A};
use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::arm_state::ArmState;
use coopdyn_runtime::closed_chain::status::Config;
use coopdyn_runtime::model::ArmModel;
use coopdyn_tools::reference::XorShift64;

/// The planar 5R fixture without its last link: one redundant joint for the planar task.
const ARM_4: ArmModel = arm(
    at([1.2, 0.0, 0.0]),
    JOINTS_5R.split_at(4).0,
    at([0.3, 0.0, 0.0]),
    at([0.25, 0.05, 0.0]),
);
reference_arm!(Arm4, 4, ARM_4, G_PLANAR);

const STATES: usize = 400;
/// Step of the central differences in `t`.
const H: f64 = 3e-5;

/// Worst `|Ẇ q̇ − d/dt (W q̇)|` relative to `1 + |q̇|² + |d/dt (W q̇)|` over the states where the
/// null-space basis is smooth across the differences (the `k ≥ 2` basis may switch its pivot
/// columns), and how many states that was.
fn worst_rate<A: Arm<N>, const N: usize, const M: usize, const K: usize>(
    seed: u64,
) -> (f64, usize) {
    let cfg = Config::DEFAULT;
    let mut rng = XorShift64::new(seed);
    let (mut worst, mut checked) = (0.0f64, 0);
    for _ in 0..STATES {
        let q: [f64; N] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
        let qd: [f64; N] = core::array::from_fn(|_| rng.uniform(-1.5, 1.5));
        let st = ArmState::<N, M, K>::new::<A>(&q, &qd, &cfg);
        if st.ill_conditioned {
            continue;
        }
        let at = |t: f64| {
            let shifted: [f64; N] = core::array::from_fn(|i| q[i] + t * qd[i]);
            let s = ArmState::<N, M, K>::new::<A>(&shifted, &qd, &cfg);
            (!s.ill_conditioned).then(|| s.w * s.qd_vec())
        };
        let central = |h: f64| Some((at(h)? - at(-h)?) / (2.0 * h));
        let (Some(coarse), Some(fine)) = (central(H), central(H / 2.0)) else {
            continue;
        };
        let fd = (fine * 4.0 - coarse) / 3.0;
        let scale = 1.0 + qd.iter().map(|x| x * x).sum::<f64>() + fd.amax();
        // A basis that switched within ±H shows as two central differences far apart.
        if (fine - coarse).amax() > 1e-5 * scale {
            continue;
        }
        worst = worst.max((st.wdot_qd - fd).amax() / scale);
        checked += 1;
    }
    (worst, checked)
}

#[test]
fn spatial_arm_with_one_redundant_joint() {
    let (worst, checked) = worst_rate::<Arm7A, 7, 6, 1>(0x7a7e_0001);
    assert!(checked > STATES * 3 / 4, "only {checked} states checked");
    // Observed ≈ 1e-11.
    assert!(worst <= 1e-9, "Ẇ q̇ vs central differences {worst:e}");
}

#[test]
fn planar_arm_with_one_redundant_joint() {
    let (worst, checked) = worst_rate::<Arm4, 4, 3, 1>(0x7a7e_0002);
    assert!(checked > STATES * 3 / 4, "only {checked} states checked");
    // Observed ≈ 3e-11.
    assert!(worst <= 1e-9, "Ẇ q̇ vs central differences {worst:e}");
}

#[test]
fn planar_arm_with_two_redundant_joints() {
    let (worst, checked) = worst_rate::<Arm5, 5, 3, 2>(0x7a7e_0003);
    assert!(checked > STATES / 2, "only {checked} states checked");
    // Observed ≈ 5e-10.
    assert!(worst <= 1e-8, "Ẇ q̇ vs central differences {worst:e}");
}
