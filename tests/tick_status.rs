//! Issue 6: the tick on the GENERATED pairs never panics and never passes bad input silently.
//! Non-finite q, q̇, commands, references and gains; singular and nearly singular Jacobians (with
//! and without the damped fallback, every arm in turn); joint positions beyond the URDF limits;
//! torques beyond the URDF effort limits (flagged, saturated on request); violated closure. Every
//! case checks the status flags and that the torque written is finite (the safe value when fatal).
//!
//! Each check is a function generic over the pair (`P: Pair<M, NA>`, any number of arms), run on
//! every compiled-in bundled pair. (UR5-specific singular poses: `tick_singularities.rs`.)
//!
//! Run with `cargo test --release --features all-pairs --test tick_status`.

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, ObjectReference, Pair, SafeOutput, Status, TrackingState,
};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use coopdyn_tools::sim::{PlantParams, SimConfig, Simulator};
use nalgebra::SVector;
use support::{LAX, arm_ranges, finite, pair_joints, task_dim};

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;

#[test]
fn new_flags_have_names() {
    let s = Status::JOINT_LIMIT | Status::EFFORT_LIMIT;
    assert_eq!(s.to_string(), "joint_limit|effort_limit");
    assert!(!s.is_fatal() && !s.is_ok());
    const { assert!(!Config::DEFAULT.saturate_effort) };
}

/// `n` closure-consistent random states of `P`.
fn states<P: Pair<M, NA>, const M: usize, const NA: usize>(
    seed: u64,
    n: usize,
) -> Vec<(P::Joints, P::Joints)> {
    let mut rng = XorShift64::new(seed);
    (0..n)
        .map(|_| Cc::<P, M, NA>::random_state(&mut rng, &SampleOptions::default()).unwrap())
        .collect()
}

/// Random commands `(τ_p, τ_f)` with entries in `±scale`.
fn commands<P: Pair<M, NA>, const M: usize, const NA: usize>(
    rng: &mut XorShift64,
    scale: f64,
) -> (P::Nu, P::Eps) {
    (
        P::Nu::from_fn(|_| rng.uniform(-scale, scale)),
        P::Eps::from_fn(|_| rng.uniform(-scale, scale)),
    )
}

/// Every joint's URDF effort limit, arms stacked.
fn efforts<P: Pair<M, NA>, const M: usize, const NA: usize>() -> Vec<Option<f64>> {
    pair_joints(&P::MODEL).iter().map(|j| j.effort).collect()
}

/// A joint vector with every entry `x`.
fn filled<J: Flat>(x: f64) -> J {
    J::from_fn(|_| x)
}

fn valid_states_are_ok_and_finite<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let mut rng = XorShift64::new(1);
    for (q, qd) in states::<P, M, NA>(11, 50) {
        let (tp, tf) = commands::<P, M, NA>(&mut rng, 0.1);
        let mut tau = filled::<P::Joints>(f64::NAN);
        let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut tau);
        assert!(st.names().all(|n| n == "effort_limit"), "{st}: q = {q:?}");
        assert!(finite(tau.as_flat()));
    }
}

fn non_finite_q_qd_and_commands_give_the_safe_output<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    let (q, qd) = states::<P, M, NA>(2, 1)[0];
    let mut rng = XorShift64::new(2);
    let (tp, tf) = commands::<P, M, NA>(&mut rng, 1.0);
    let (nt, nr, ne) = (
        <P::Joints as Flat>::LEN,
        <P::Nu as Flat>::LEN,
        <P::Eps as Flat>::LEN,
    );
    let zero = P::Joints::ZERO;
    let hold = Config {
        safe_output: SafeOutput::HoldLast,
        ..Config::DEFAULT
    };
    let mut cases = 0;
    for bad in BAD {
        for k in 0..nt {
            for which in 0..2 {
                let (mut q2, mut qd2) = (q, qd);
                if which == 0 {
                    q2.as_flat_mut()[k] = bad
                } else {
                    qd2.as_flat_mut()[k] = bad
                }
                let mut tau = filled::<P::Joints>(5.0);
                let st = Cc::<P, M, NA>::tick(&q2, &qd2, &tp, &tf, &Config::DEFAULT, &mut tau);
                assert!(
                    st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                    "{st}"
                );
                assert_eq!(tau, zero);
                let mut tau = filled::<P::Joints>(5.0);
                let st = Cc::<P, M, NA>::tick(&q2, &qd2, &tp, &tf, &hold, &mut tau);
                assert!(st.is_fatal());
                assert_eq!(tau, filled(5.0), "HoldLast keeps the last torque");
                cases += 2;
            }
        }
        for k in 0..nr {
            let mut tp2 = tp;
            tp2.as_flat_mut()[k] = bad;
            let mut tau = filled::<P::Joints>(5.0);
            let st = Cc::<P, M, NA>::tick(&q, &qd, &tp2, &tf, &Config::DEFAULT, &mut tau);
            assert!(
                st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                "{st}"
            );
            assert_eq!(tau, zero);
            cases += 1;
        }
        for k in 0..ne {
            let mut tf2 = tf;
            tf2.as_flat_mut()[k] = bad;
            let mut tau = filled::<P::Joints>(f64::NAN);
            // HoldLast with a non-finite last torque falls back to zero.
            let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf2, &hold, &mut tau);
            assert!(
                st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                "{st}"
            );
            assert_eq!(tau, zero);
            cases += 1;
        }
    }
    assert_eq!(cases, 3 * (4 * nt + nr + ne));
}

fn huge_but_finite_commands_never_write_nan<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let mut rng = XorShift64::new(3);
    for (q, qd) in states::<P, M, NA>(3, 10) {
        for scale in [1e150, 1e300, 8e307] {
            let (tp, tf) = commands::<P, M, NA>(&mut rng, scale);
            let mut tau = P::Joints::ZERO;
            let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut tau);
            assert!(finite(tau.as_flat()), "{st}: {tau:?}");
            if st.is_fatal() {
                assert!(st.contains(Status::NON_FINITE_OUTPUT), "{st}");
                assert_eq!(tau, P::Joints::ZERO);
            }
        }
    }
}

fn non_finite_tracking_inputs_are_fatal_and_leave_the_integrator<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    let (q, qd) = states::<P, M, NA>(4, 1)[0];
    let s = Cc::<P, M, NA>::state(&q, &qd, &Config::DEFAULT);
    let rot: [[f64; 3]; 3] = core::array::from_fn(|r| core::array::from_fn(|c| s.rot_o[(r, c)]));
    let reference = ObjectReference::<M> {
        p: [s.p_o[0], s.p_o[1], s.p_o[2]],
        rot,
        twist: SVector::zeros(),
        accel: SVector::zeros(),
    };
    let gains = Gains::<M> {
        kp: SVector::repeat(100.0),
        kd: SVector::repeat(20.0),
        k_null: 1.0,
        ki_eps: SVector::repeat(1.0),
        eps_integral_limit: 10.0,
    };
    let eps = P::Eps::ZERO;
    let meas = filled::<P::Eps>(0.5);
    let mut ts = TrackingState::<P::Eps>::default();
    let mut tau = P::Joints::ZERO;
    let st = Cc::<P, M, NA>::track_tick(
        &q,
        &qd,
        &reference,
        &eps,
        Some(&meas),
        &gains,
        1e-3,
        &mut ts,
        &Config::DEFAULT,
        &mut tau,
    );
    assert!(!st.is_fatal(), "{st}");
    assert!(finite(tau.as_flat()));
    let before = ts;
    let ne = <P::Eps as Flat>::LEN;
    let mut variants: Vec<(ObjectReference<M>, Gains<M>, P::Eps, f64, &str)> = Vec::new();
    for bad in BAD {
        let mut r = reference;
        r.p[1] = bad;
        variants.push((r, gains, meas, 1e-3, "p"));
        let mut r = reference;
        r.rot[2][0] = bad;
        variants.push((r, gains, meas, 1e-3, "rot"));
        let mut r = reference;
        r.twist[0] = bad;
        variants.push((r, gains, meas, 1e-3, "twist"));
        let mut r = reference;
        r.accel[M - 1] = bad;
        variants.push((r, gains, meas, 1e-3, "accel"));
        let mut g = gains;
        g.kp[0] = bad;
        variants.push((reference, g, meas, 1e-3, "kp"));
        let mut g = gains;
        g.kd[1] = bad;
        variants.push((reference, g, meas, 1e-3, "kd"));
        let mut g = gains;
        g.k_null = bad;
        variants.push((reference, g, meas, 1e-3, "k_null"));
        let mut g = gains;
        g.ki_eps[0] = bad;
        variants.push((reference, g, meas, 1e-3, "ki"));
        let mut e = meas;
        e.as_flat_mut()[0] = bad;
        variants.push((reference, gains, e, 1e-3, "eps_meas"));
        // The last block of ε (arm N against arm 1).
        let mut e = meas;
        e.as_flat_mut()[ne - 1] = bad;
        variants.push((reference, gains, e, 1e-3, "eps_meas (last entry)"));
        variants.push((reference, gains, meas, bad, "dt"));
    }
    // The anti-windup limit may be infinite (no clamp) but not NaN (it used to reach `f64::clamp`
    // with unordered bounds, which panics).
    let mut g = gains;
    g.eps_integral_limit = f64::NAN;
    variants.push((reference, g, meas, 1e-3, "eps_integral_limit"));
    for (r, g, e, dt, what) in variants {
        let mut tau = filled::<P::Joints>(3.0);
        let st = Cc::<P, M, NA>::track_tick(
            &q,
            &qd,
            &r,
            &eps,
            Some(&e),
            &g,
            dt,
            &mut ts,
            &Config::DEFAULT,
            &mut tau,
        );
        assert!(
            st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
            "{what}: {st}"
        );
        assert_eq!(tau, P::Joints::ZERO, "{what}");
        assert_eq!(ts, before, "{what}: integrator moved");
    }
}

fn non_finite_torque_into_forward_dynamics<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let (q, qd) = states::<P, M, NA>(5, 1)[0];
    let mats = Cc::<P, M, NA>::matrices(&Cc::<P, M, NA>::state(&q, &qd, &Config::DEFAULT));
    for bad in BAD {
        let mut t = P::Joints::ZERO;
        let last = <P::Joints as Flat>::LEN - 1;
        t.as_flat_mut()[last] = bad;
        let (qdd, eps, st) = Cc::<P, M, NA>::forward_dynamics(&mats, &t);
        assert!(
            st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
            "{st}"
        );
        assert!(qdd.as_flat().iter().chain(eps.as_flat()).all(|x| *x == 0.0));
    }
}

fn closure_violations_are_flagged_exactly_at_the_tolerance<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    let mut rng = XorShift64::new(6);
    let cfg = Config::DEFAULT;
    let arms = arm_ranges(&P::MODEL);
    for (q, qd) in states::<P, M, NA>(6, 20) {
        let (tp, tf) = commands::<P, M, NA>(&mut rng, 0.1);
        for size in [1e-5, 3e-4, 1e-3, 3e-3, 1e-2, 0.1] {
            // A joint of an arm after the first (arm 2 of a two-arm pair), from one draw.
            let r = rng.next_u64() as usize;
            let arm = &arms[1 + r % (NA - 1)];
            let k = arm.start + (r / (NA - 1)) % arm.len();
            let mut q2 = q;
            q2.as_flat_mut()[k] += size;
            let s = Cc::<P, M, NA>::state(&q2, &qd, &cfg);
            let closure = s.tick.closure;
            let want =
                closure.position > cfg.closure_pos_tol || closure.rotation > cfg.closure_rot_tol;
            assert_eq!(
                s.status().contains(Status::CLOSURE_POSITION),
                want,
                "{}",
                s.status()
            );
            // Moving q also moves A(q) q̇: the velocity closure may fail too.
            let vel = closure.velocity > cfg.closure_vel_tol;
            assert_eq!(s.status().contains(Status::CLOSURE_VELOCITY), vel);
            let mut tau = filled::<P::Joints>(1.0);
            let st = Cc::<P, M, NA>::tick(&q2, &qd, &tp, &tf, &cfg, &mut tau);
            assert_eq!(st.is_fatal(), want || vel, "{st}");
            if want || vel {
                assert_eq!(tau, P::Joints::ZERO);
            }
            let mut tau = filled::<P::Joints>(f64::NAN);
            let st = Cc::<P, M, NA>::tick(&q2, &qd, &tp, &tf, &LAX, &mut tau);
            assert_eq!(st.contains(Status::CLOSURE_POSITION), want);
            assert!(!st.is_fatal() && finite(tau.as_flat()), "{st}");
            // Velocity closure.
            let mut qd2 = qd;
            qd2.as_flat_mut()[k] += 100.0 * size;
            let s = Cc::<P, M, NA>::state(&q, &qd2, &cfg);
            let want = s.tick.closure.velocity > cfg.closure_vel_tol;
            assert_eq!(
                s.status().contains(Status::CLOSURE_VELOCITY),
                want,
                "{}",
                s.status()
            );
            assert_eq!(s.status().is_fatal(), want);
        }
    }
}

fn joint_positions_beyond_the_urdf_limits_are_flagged<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    let (q, qd) = states::<P, M, NA>(7, 1)[0];
    let joints = pair_joints(&P::MODEL);
    let (tp, tf) = (P::Nu::ZERO, P::Eps::ZERO);
    let mut tau = P::Joints::ZERO;
    let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut tau);
    assert!(!st.contains(Status::JOINT_LIMIT), "{st}");
    let mut limited = 0;
    for (k, j) in joints.iter().enumerate() {
        let Some((lo, hi)) = j.limits else { continue };
        limited += 1;
        for (x, flagged) in [
            (lo, false),
            (hi, false),
            (hi + 1e-9, true),
            (lo - 1e-9, true),
            (hi + 10.0, true),
            (lo - 10.0, true),
        ] {
            let mut q2 = q;
            q2.as_flat_mut()[k] = x;
            let mut tau = filled::<P::Joints>(f64::NAN);
            let st = Cc::<P, M, NA>::tick(&q2, &qd, &tp, &tf, &LAX, &mut tau);
            assert_eq!(
                st.contains(Status::JOINT_LIMIT),
                flagged,
                "{} = {x}: {st}",
                j.name
            );
            assert!(finite(tau.as_flat()), "{st}");
        }
    }
    assert!(limited > 0, "the pair has no joint limits to test");
}

fn torques_beyond_the_effort_limits_are_flagged_and_saturated_on_request<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    let eff = efforts::<P, M, NA>();
    assert!(
        eff.iter().any(|e| e.is_some()),
        "the pair has no effort limits"
    );
    let sat = Config {
        saturate_effort: true,
        ..Config::DEFAULT
    };
    let mut rng = XorShift64::new(8);
    let (mut flagged, mut clean) = (0, 0);
    for (q, qd) in states::<P, M, NA>(8, 30) {
        for scale in [0.0, 1.0, 1e2, 1e4] {
            let (tp, tf) = commands::<P, M, NA>(&mut rng, scale);
            let mut raw = P::Joints::ZERO;
            let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut raw);
            assert!(!st.is_fatal(), "{st}");
            let over = raw
                .as_flat()
                .iter()
                .zip(&eff)
                .any(|(t, e)| e.is_some_and(|e| t.abs() > e));
            assert_eq!(st.contains(Status::EFFORT_LIMIT), over, "{st}: {raw:?}");
            if over {
                flagged += 1
            } else {
                clean += 1
            }
            let mut out = P::Joints::ZERO;
            let st2 = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &sat, &mut out);
            assert_eq!(st2, st);
            let (raw, out) = (raw.as_flat(), out.as_flat());
            for k in 0..raw.len() {
                let want = match eff[k] {
                    Some(e) => raw[k].clamp(-e, e),
                    None => raw[k],
                };
                assert_eq!(out[k], want, "joint {k}");
            }
        }
    }
    assert!(flagged > 0 && clean > 0, "{flagged} flagged, {clean} clean");
}

/// `q = 0` is a singular pose of every bundled arm (stretched / aligned axes): one pose per arm
/// (0-based index), that arm's joints zeroed.
fn singular_poses<P: Pair<M, NA>, const M: usize, const NA: usize>() -> Vec<(usize, P::Joints)> {
    let (q, _) = states::<P, M, NA>(9, 1)[0];
    arm_ranges(&P::MODEL)
        .into_iter()
        .enumerate()
        .map(|(arm, range)| {
            let mut a = q;
            a.as_flat_mut()[range].iter_mut().for_each(|x| *x = 0.0);
            (arm, a)
        })
        .collect()
}

fn singular_and_nearly_singular_jacobians<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let qd = P::Joints::ZERO;
    let (tp, tf) = (P::Nu::from_fn(|i| 0.1 * i as f64), P::Eps::ZERO);
    let damped = Config {
        damping: 1e-2,
        ..LAX
    };
    let ranges = arm_ranges(&P::MODEL);
    for (arm, q0) in singular_poses::<P, M, NA>() {
        let (sing, ill) = (Status::arm_singular(arm), Status::arm_ill_conditioned(arm));
        let range = ranges[arm].clone();
        let arm = arm + 1;
        let mut rng = XorShift64::new(10);
        for delta in [0.0, 1e-12, 1e-9] {
            let mut q = q0;
            for k in range.clone() {
                q.as_flat_mut()[k] += delta * rng.uniform(-1.0, 1.0);
            }
            let mut tau = filled::<P::Joints>(9.0);
            let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &LAX, &mut tau);
            assert!(
                st.contains(ill | Status::FATAL),
                "arm {arm}, δ {delta}: {st}"
            );
            assert_eq!(tau, P::Joints::ZERO);
            if delta == 1e-9 && range.len() == M {
                assert!(!st.contains(sing), "arm {arm}, δ {delta}: {st}");
            }
            let mut tau = filled::<P::Joints>(f64::NAN);
            let st = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &damped, &mut tau);
            assert!(st.contains(ill | Status::DAMPED), "arm {arm}: {st}");
            assert!(!st.is_fatal() && finite(tau.as_flat()), "arm {arm}: {st}");
            // The damped inverse is continuous: the torque at δ = 0 is close.
            let mut tau0 = P::Joints::ZERO;
            let _ = Cc::<P, M, NA>::tick(&q0, &qd, &tp, &tf, &damped, &mut tau0);
            let (tau, tau0) = (tau.as_flat(), tau0.as_flat());
            let scale = tau0.iter().fold(1.0f64, |a, b| a.max(b.abs()));
            let diff = tau
                .iter()
                .zip(tau0)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            assert!(diff <= 1e-5 * scale, "arm {arm}, δ {delta}: {diff:e}");
        }
    }
}

/// The simulator under bad input: a non-finite start state, a controller writing NaN, huge
/// torques. The plant status says so and the state is never advanced to non-finite values.
fn simulator_with_bad_states_and_torques<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let (q, qd) = states::<P, M, NA>(14, 1)[0];
    let last = <P::Joints as Flat>::LEN - 1;
    let cases: [(&str, f64, f64); 4] = [
        ("nan torque", f64::NAN, 0.0),
        ("inf torque", f64::INFINITY, 0.0),
        ("huge torque", 1e300, 0.0),
        ("nan start", 0.0, f64::NAN),
    ];
    for (what, torque, start) in cases {
        let mut q0 = q;
        q0.as_flat_mut()[0] += start;
        let mut sim =
            Simulator::<P, M, NA>::new(q0, qd, SimConfig::default(), PlantParams::nominal());
        let mut ctrl = |_t: f64, q: &P::Joints, qd: &P::Joints, _s: bool, tau: &mut P::Joints| {
            let st = Cc::<P, M, NA>::tick(q, qd, &P::Nu::ZERO, &P::Eps::ZERO, &LAX, tau);
            tau.as_flat_mut()[last] += torque;
            st
        };
        let r = sim.step(&mut ctrl);
        assert!(
            r.plant_status.is_fatal(),
            "{what}: plant {}",
            r.plant_status
        );
        assert!(
            r.plant_status.intersects(
                Status::NON_FINITE_INPUT | Status::NON_FINITE_OUTPUT | Status::MODEL_SINGULAR
            ),
            "{what}: {}",
            r.plant_status
        );
        assert_eq!((sim.steps, sim.t), (0, 0.0), "{what}: the state advanced");
        if start == 0.0 {
            assert!(
                finite(sim.q.as_flat()) && finite(sim.qd.as_flat()),
                "{what}"
            );
        } else {
            assert!(
                r.control_status
                    .contains(Status::NON_FINITE_INPUT | Status::FATAL)
            );
        }
    }
    // A good controller keeps stepping with finite states and flags only limits.
    let mut sim = Simulator::<P, M, NA>::new(
        q,
        P::Joints::ZERO,
        SimConfig::default(),
        PlantParams::nominal(),
    );
    let mut ctrl = |_t: f64, q: &P::Joints, qd: &P::Joints, _s: bool, tau: &mut P::Joints| {
        Cc::<P, M, NA>::tick(q, qd, &P::Nu::ZERO, &P::Eps::ZERO, &LAX, tau)
    };
    for _ in 0..200 {
        let r = sim.step(&mut ctrl);
        assert!(
            !r.plant_status.is_fatal() && !r.control_status.is_fatal(),
            "{} / {}",
            r.plant_status,
            r.control_status
        );
    }
    assert!(finite(sim.q.as_flat()) && finite(sim.qd.as_flat()) && sim.steps == 200);
}

fn damping_changes_nothing_on_well_conditioned_states<
    P: Pair<M, NA>,
    const M: usize,
    const NA: usize,
>() {
    let mut rng = XorShift64::new(12);
    let damped = Config {
        damping: 1e-2,
        ..Config::DEFAULT
    };
    for (q, qd) in states::<P, M, NA>(12, 20) {
        let (tp, tf) = commands::<P, M, NA>(&mut rng, 1.0);
        let (mut a, mut b) = (P::Joints::ZERO, P::Joints::ZERO);
        let sa = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut a);
        let sb = Cc::<P, M, NA>::tick(&q, &qd, &tp, &tf, &damped, &mut b);
        assert_eq!((sa, a), (sb, b));
        assert!(!sb.contains(Status::DAMPED));
    }
}

/// One `#[test]` per check, on the pair `P` (`M`, `NA`) of the enclosing module.
macro_rules! tests {
    ($($check:ident),* $(,)?) => {
        $(
            #[test]
            fn $check() {
                super::$check::<P, M, NA>();
            }
        )*
    };
}

macro_rules! pair_tests {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use coopdyn_generated::$pair as g;
            type P = g::Kernels;
            const M: usize = super::task_dim(&g::MODEL);
            const NA: usize = g::DOFS.len();

            tests!(
                valid_states_are_ok_and_finite,
                non_finite_q_qd_and_commands_give_the_safe_output,
                huge_but_finite_commands_never_write_nan,
                non_finite_tracking_inputs_are_fatal_and_leave_the_integrator,
                non_finite_torque_into_forward_dynamics,
                closure_violations_are_flagged_exactly_at_the_tolerance,
                joint_positions_beyond_the_urdf_limits_are_flagged,
                torques_beyond_the_effort_limits_are_flagged_and_saturated_on_request,
                singular_and_nearly_singular_jacobians,
                simulator_with_bad_states_and_torques,
                damping_changes_nothing_on_well_conditioned_states,
            );
        }
    };
}

bundled_pairs!(pair_tests);
