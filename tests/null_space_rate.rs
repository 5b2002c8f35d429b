//! The null-space rate `Ẇ q̇` of every redundant arm of every compiled-in pair (one redundant
//! joint, spatial task: `W = nᵀ`, `n` the unit cofactor null vector of `J`) against central
//! differences of `W(q) q̇` along `q(t) = q + t q̇` (constant `q̇`, so `d/dt (W q̇) = Ẇ q̇`), on 1000
//! random states per arm (`ArmState::new`: `update_factors`, then `update_null_rate`); and the tick's
//! own state (`ClosedChain::tick_state`, which runs `update_null_rate` for every arm after the
//! object's kinematics) carrying the same `Ẇ q̇` as `ArmState::new`'s steps on the tick's sines and
//! cosines, bit for bit, on every arm (arms that share a chain get those from the lanes).
//! Also `J⁺ᵀ q̇` from the factors (the solve the rate uses) by the residual of
//! `Jᵀ y = q̇ − n nᵀq̇`. Nothing else checks `Ẇ q̇` independently: the paper form of the control law
//! and the inverse-dynamics form take it from the same state, the closed-loop check cancels it, and
//! the object's motion does not see the null-space coordinates.
//!
//! Run with `cargo test --release --features all-pairs --test null_space_rate`.

#[macro_use]
mod support;

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::arm_state::{ArmState, Factor};
use coopdyn_runtime::closed_chain::flat::segment;
use coopdyn_runtime::closed_chain::status::Config;
use coopdyn_runtime::closed_chain::{
    ArmAt, ArmSet, ArmVisitor, ClosedChain, Flat, KernelVisitor, Pair,
};
use coopdyn_tools::reference::closure::XorShift64;
use support::{random_q, random_vec, task_dim};

const STATES: usize = 1000;
/// Step of the central differences in `t` (Richardson-extrapolated over `h`, `h/2`, `h/4`:
/// truncation `~h⁶`, rounding `~ε/h`). Two levels (`~h⁴`) are not enough near singular poses: a
/// Panda state with `q2 ≈ 2e-4` (pivot ratio 2e-3, `Ẇ q̇ ≈ 3.5e3`) came out 7e-7 off with them,
/// 8e-10 with three (step refinement confirms the analytic rate there to 1e-10).
const H: f64 = 3e-5;
/// Observed ≲ 8e-10 (relative to `1 + |q̇|² + |Ẇ q̇|`; seeds 0x5a7e_0001 to 0x5a7e_0010 on every
/// bundled Panda arm); a rate off by 1 % fails by orders of magnitude.
const FD: f64 = 1e-8;

/// `W(q) q̇` of the factorised state (`None` unless the arm has one redundant joint and was
/// factorised without the damped fallback).
fn null_coordinate<const N: usize, const M: usize, const K: usize>(
    st: &ArmState<N, M, K>,
) -> Option<f64> {
    matches!(st.factor, Factor::Null(_)).then(|| (st.w * st.qd_vec())[0])
}

/// Arm `A` with `M = 6`, `K = 1` (the sizes are parameters so that the visitor below can call it
/// for the arms that have them).
fn check_arm<A: Arm<N>, const N: usize, const M: usize, const K: usize>(label: &str, seed: u64) {
    assert!(
        M == 6 && K == 1,
        "{label}: one redundant joint, spatial task"
    );
    let cfg = Config::DEFAULT;
    let mut rng = XorShift64::new(seed);
    let (mut worst, mut worst_pinv_t, mut checked) = (0.0f64, 0.0f64, 0);
    for _ in 0..STATES {
        let q: [f64; N] = random_q(&A::MODEL, &mut rng).try_into().unwrap();
        let qd: [f64; N] = random_vec(N, 2.0, &mut rng).try_into().unwrap();
        let st = ArmState::<N, M, K>::new::<A>(&q, &qd, &cfg);
        if st.ill_conditioned || null_coordinate(&st).is_none() {
            continue;
        }
        let at = |t: f64| {
            let shifted: [f64; N] = core::array::from_fn(|i| q[i] + t * qd[i]);
            null_coordinate(&ArmState::<N, M, K>::new::<A>(&shifted, &qd, &cfg))
        };
        let central = |h: f64| Some((at(h)? - at(-h)?) / (2.0 * h));
        // Richardson extrapolation of three central differences: error O(h⁶).
        let (Some(d1), Some(d2), Some(d4)) = (central(H), central(H / 2.0), central(H / 4.0))
        else {
            continue;
        };
        let (r1, r2) = ((4.0 * d2 - d1) / 3.0, (4.0 * d4 - d2) / 3.0);
        let fd = (16.0 * r2 - r1) / 15.0;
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

/// [`check_arm`] on every arm of the pair with one redundant joint and a spatial task, arm `i`
/// (0-based) with seed `seed + i`; counts the arms checked.
struct RedundantArms {
    pair: &'static str,
    seed: u64,
    checked: usize,
}

impl<const M: usize> KernelVisitor<M> for RedundantArms {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt) {
        if M == 6 && K == 1 {
            check_arm::<A, N, M, K>(
                &format!("{} arm {}", self.pair, at.index + 1),
                self.seed + at.index as u64,
            );
            self.checked += 1;
        }
    }
}

/// Every arm of the tick's state against `ArmState::new`'s steps on its own joints (and the tick's
/// sines and cosines): the same `Ẇ q̇`, bit for bit; counts the arms with a nonzero rate.
struct SameRate<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    cfg: &'a Config,
    nonzero: Vec<usize>,
}

impl<const M: usize> ArmVisitor<M> for SameRate<'_> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        ts: &ArmState<N, M, K>,
    ) {
        let (q, qd) = (
            segment::<N>(self.q, at.joints),
            segment::<N>(self.qd, at.joints),
        );
        // `ArmState::new`'s steps on the tick's trigonometry: the tick computes the sines and
        // cosines in lanes (`coopdyn_runtime::lanes::trig`, libm's to rounding: two arms of one
        // chain together, an arm alone two joints at a time), and everything after them bit for
        // bit as the arm alone would.
        let mut a = ArmState::<N, M, K>::EMPTY;
        let kin = A::tip_kinematics_trig(&q, &ts.trig, &qd);
        a.update_factors_from(&q, &qd, ts.trig, kin, self.cfg, |_| {});
        a.update_null_rate();
        assert_eq!(
            ts.wdot_qd,
            a.wdot_qd,
            "arm {} at q = {:?}, q̇ = {:?}",
            at.index + 1,
            self.q,
            self.qd
        );
        self.nonzero[at.index] += usize::from(a.wdot_qd.iter().any(|w| *w != 0.0));
    }
}

/// The tick's state of pair `P` has the `Ẇ q̇` of `ArmState::new` on the same joints, every arm;
/// every redundant arm's rate is nonzero on most states (the comparison is not between zeros).
fn tick_state_rate<P: Pair<M, NA>, const M: usize, const NA: usize>(seed: u64) {
    let cfg = Config::DEFAULT;
    let mut rng = XorShift64::new(seed);
    let arms = P::MODEL.arms;
    let mut nonzero = vec![0; NA];
    for _ in 0..STATES {
        let q: Vec<f64> = arms.iter().flat_map(|a| random_q(a, &mut rng)).collect();
        let qd: Vec<f64> = arms
            .iter()
            .flat_map(|a| random_vec(a.dof(), 2.0, &mut rng))
            .collect();
        let (q, qd) = (P::Joints::from_fn(|i| q[i]), P::Joints::from_fn(|i| qd[i]));
        let ts = ClosedChain::<P, M, NA>::tick_state(&q, &qd, &cfg);
        let mut same = SameRate {
            q: q.as_flat(),
            qd: qd.as_flat(),
            cfg: &cfg,
            nonzero,
        };
        <P::Arms as ArmSet<M, NA>>::for_each(&ts.arms, &mut same);
        nonzero = same.nonzero;
    }
    for (i, (arm, n)) in arms.iter().zip(&nonzero).enumerate() {
        if arm.dof() > M {
            assert!(
                *n > STATES / 2,
                "{} arm {}: only {n} states with a nonzero rate",
                P::MODEL.name,
                i + 1
            );
        }
    }
}

/// Seeds of the checks of pair `name`: (`tick_state_rate`, `check_arm` of arm 0).
fn seeds(name: &str) -> (u64, u64) {
    match name {
        "dual_panda" => (0x5a7e_0011, 0x5a7e_0001),
        "ur5_panda" => (0x5a7e_0012, 0x5a7e_0002),
        _ => (0x5a7e_0013, 0x5a7e_0004),
    }
}

macro_rules! pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use coopdyn_generated::$pair as g;
            type P = g::Kernels;
            const M: usize = super::task_dim(&g::MODEL);
            const NA: usize = g::DOFS.len();

            #[test]
            fn tick_state() {
                super::tick_state_rate::<P, M, NA>(super::seeds(g::NAME).0);
            }

            #[test]
            fn redundant_arms() {
                let mut v = super::RedundantArms {
                    pair: g::NAME,
                    seed: super::seeds(g::NAME).1,
                    checked: 0,
                };
                <<P as super::Pair<M, NA>>::Arms as super::ArmSet<M, NA>>::for_each_kernel(&mut v);
                let redundant = g::DOFS.iter().filter(|&&n| M == 6 && n == M + 1).count();
                assert_eq!(v.checked, redundant, "{}", g::NAME);
            }
        }
    };
}

bundled_pairs!(pair);
