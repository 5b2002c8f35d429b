//! The null-space rate `Ẇ q̇` of every redundant arm of every compiled-in pair (one redundant
//! joint, spatial task: `W = nᵀ`, `n` the unit cofactor null vector of `J`) against central
//! differences of `W(q) q̇` along `q(t) = q + t q̇` (constant `q̇`, so `d/dt (W q̇) = Ẇ q̇`), on 1000
//! random states per arm. `ArmState::new` runs what the tick runs (`update_factors`, then
//! `update_null_rate`). Also `J⁺ᵀ q̇` from the factors (the solve the rate uses) by the residual
//! of `Jᵀ y = q̇ − n nᵀq̇`. Nothing else checks `Ẇ q̇` independently: the paper form of the control law
//! and the inverse-dynamics form take it from the same state, and the object's motion does not
//! see the null-space coordinates.
//!
//! Run with `cargo test --release --features all-pairs --test null_space_rate`.

mod support;

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::arm_state::{ArmState, Factor};
use coopdyn_runtime::closed_chain::status::Config;
use coopdyn_runtime::reference::closure::XorShift64;
use support::{random_q, random_vec};

const STATES: usize = 1000;
/// Step of the central differences in `t` (Richardson-extrapolated: truncation `~h⁴`,
/// rounding `~ε/h`).
const H: f64 = 3e-5;
/// Observed ≲ 2e-10 (relative to `1 + |q̇|² + |Ẇ q̇|`); a rate off by 1 % fails by orders of
/// magnitude.
const FD: f64 = 1e-8;

/// `W(q) q̇` of the factorised state (`None` unless the arm has one redundant joint and was
/// factorised without the damped fallback).
fn null_coordinate<const N: usize>(st: &ArmState<N, 6, 1>) -> Option<f64> {
    matches!(st.factor, Factor::Null(_)).then(|| (st.w * st.qd_vec())[0])
}

fn check_arm<A: Arm<N>, const N: usize>(label: &str, seed: u64) {
    let cfg = Config::DEFAULT;
    let mut rng = XorShift64::new(seed);
    let (mut worst, mut worst_pinv_t, mut checked) = (0.0f64, 0.0f64, 0);
    for _ in 0..STATES {
        let q: [f64; N] = random_q(&A::MODEL, &mut rng).try_into().unwrap();
        let qd: [f64; N] = random_vec(N, 2.0, &mut rng).try_into().unwrap();
        let st = ArmState::<N, 6, 1>::new::<A>(&q, &qd, &cfg);
        if st.ill_conditioned || null_coordinate(&st).is_none() {
            continue;
        }
        let at = |t: f64| {
            let shifted: [f64; N] = core::array::from_fn(|i| q[i] + t * qd[i]);
            null_coordinate(&ArmState::<N, 6, 1>::new::<A>(&shifted, &qd, &cfg))
        };
        let central = |h: f64| Some((at(h)? - at(-h)?) / (2.0 * h));
        // Richardson extrapolation of two central differences: error O(h⁴).
        let (Some(coarse), Some(fine)) = (central(H), central(H / 2.0)) else {
            continue;
        };
        let fd = (4.0 * fine - coarse) / 3.0;
        let scale = 1.0 + qd.iter().map(|x| x * x).sum::<f64>() + fd.abs();
        worst = worst.max((st.wdot_qd[0] - fd).abs() / scale);
        // J⁺ᵀ q̇ = (JJᵀ)⁻¹ J q̇, the solve behind the rate: the y with Jᵀ y = q̇ − n nᵀq̇ (a
        // residual check, well conditioned where forming (JJᵀ)⁻¹ is not; observed ≲ 6e-16).
        let Factor::Null(f) = &st.factor else {
            unreachable!("checked above")
        };
        let y = f.pinv_transpose_times(&qd);
        let n = st.z.column(0);
        let v = st.qd_vec() - n * n.dot(&st.qd_vec());
        let residual = (st.j.transpose() * y - v).amax();
        worst_pinv_t = worst_pinv_t.max(residual / (st.j.amax() * y.amax() + v.amax()));
        checked += 1;
    }
    assert!(
        checked > STATES / 2,
        "{label}: only {checked} states checked"
    );
    assert!(worst <= FD, "{label}: Ẇ q̇ vs central differences {worst:e}");
    assert!(
        worst_pinv_t <= 1e-14,
        "{label}: J⁺ᵀ q̇: residual of Jᵀ y = q̇ − n nᵀq̇ {worst_pinv_t:e}"
    );
}

macro_rules! redundant_arm {
    ($feature:literal, $test:ident, $pair:ident, $arm:ident, $seed:literal) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $test() {
            use coopdyn_generated::$pair::$arm as generated;
            check_arm::<generated::Kernels, { generated::DOF }>(
                concat!(stringify!($pair), " ", stringify!($arm)),
                $seed,
            );
        }
    };
}

redundant_arm!(
    "pair-dual_panda",
    dual_panda_arm1,
    dual_panda,
    arm1,
    0x5a7e_0001
);
redundant_arm!(
    "pair-dual_panda",
    dual_panda_arm2,
    dual_panda,
    arm2,
    0x5a7e_0002
);
redundant_arm!(
    "pair-ur5_panda",
    ur5_panda_arm2,
    ur5_panda,
    arm2,
    0x5a7e_0003
);
