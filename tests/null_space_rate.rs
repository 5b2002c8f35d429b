//! The null-space rate `Ẇ q̇` of every redundant arm of every compiled-in pair (one redundant
//! joint, spatial task: `W = nᵀ`, `n` the unit cofactor null vector of `J`) against central
//! differences of `W(q) q̇` along `q(t) = q + t q̇` (constant `q̇`, so `d/dt (W q̇) = Ẇ q̇`), on 1000
//! random states per arm (`ArmState::new`: `update_factors`, then `update_null_rate`); and the tick's
//! own state (`ClosedChain::tick_state`, which runs `update_null_rate` for both arms after the
//! object's kinematics) carrying the same `Ẇ q̇` as `ArmState::new`, bit for bit. Also `J⁺ᵀ q̇`
//! from the factors (the solve the rate uses) by the residual of `Jᵀ y = q̇ − n nᵀq̇`. Nothing else
//! checks `Ẇ q̇` independently: the paper form of the control law and the inverse-dynamics form take
//! it from the same state, the closed-loop check cancels it, and the object's motion does not see
//! the null-space coordinates.
//!
//! Run with `cargo test --release --features all-pairs --test null_space_rate`.
#![cfg(any(feature = "pair-dual_panda", feature = "pair-ur5_panda"))]

mod support;

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::arm_state::{ArmState, Factor};
use coopdyn_runtime::closed_chain::status::Config;
use coopdyn_tools::reference::closure::XorShift64;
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

/// The tick's state of pair `Cc` (arm 2 redundant; arm 1 too when `K1 = 1`) has the `Ẇ q̇` of
/// `ArmState::new` on the same joints.
macro_rules! tick_state_rate {
    ($feature:literal, $test:ident, $pair:ident, $seed:literal) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $test() {
            use coopdyn_generated::$pair as generated;
            const N1: usize = generated::arm1::DOF;
            const N2: usize = generated::arm2::DOF;
            let cfg = Config::DEFAULT;
            let mut rng = XorShift64::new($seed);
            let mut redundant = 0;
            for _ in 0..STATES {
                let q1: [f64; N1] = random_q(&generated::arm1::MODEL, &mut rng)
                    .try_into()
                    .unwrap();
                let q2: [f64; N2] = random_q(&generated::arm2::MODEL, &mut rng)
                    .try_into()
                    .unwrap();
                let qd1: [f64; N1] = random_vec(N1, 2.0, &mut rng).try_into().unwrap();
                let qd2: [f64; N2] = random_vec(N2, 2.0, &mut rng).try_into().unwrap();
                let q: [f64; N1 + N2] =
                    core::array::from_fn(|i| if i < N1 { q1[i] } else { q2[i - N1] });
                let qd: [f64; N1 + N2] =
                    core::array::from_fn(|i| if i < N1 { qd1[i] } else { qd2[i - N1] });
                let ts = generated::ClosedChain::tick_state(&q, &qd, &cfg);
                let a1 =
                    ArmState::<N1, 6, { N1 - 6 }>::new::<generated::arm1::Kernels>(&q1, &qd1, &cfg);
                let a2 =
                    ArmState::<N2, 6, { N2 - 6 }>::new::<generated::arm2::Kernels>(&q2, &qd2, &cfg);
                assert_eq!(
                    ts.arm1.wdot_qd, a1.wdot_qd,
                    "arm 1 at q = {q:?}, q̇ = {qd:?}"
                );
                assert_eq!(
                    ts.arm2.wdot_qd, a2.wdot_qd,
                    "arm 2 at q = {q:?}, q̇ = {qd:?}"
                );
                redundant += usize::from(a2.wdot_qd.iter().any(|w| *w != 0.0));
            }
            // The comparison is not between zeros.
            assert!(
                redundant > STATES / 2,
                "only {redundant} states with a nonzero rate"
            );
        }
    };
}

tick_state_rate!(
    "pair-dual_panda",
    dual_panda_tick_state,
    dual_panda,
    0x5a7e_0011
);
tick_state_rate!(
    "pair-ur5_panda",
    ur5_panda_tick_state,
    ur5_panda,
    0x5a7e_0012
);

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
