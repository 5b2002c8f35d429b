//! Issue 6: the tick on the GENERATED pairs never panics and never passes bad input silently.
//! Non-finite q, q̇, commands, references and gains; singular and nearly singular Jacobians (with
//! and without the damped fallback); joint positions beyond the URDF limits; torques beyond the
//! URDF effort limits (flagged, saturated on request); violated closure. Every case checks the
//! status flags and that the torque written is finite (the safe value when fatal).
//!
//! (UR5-specific singular poses: `tick_singularities.rs`.)
//!
//! Run with `cargo test --release --features all-pairs --test tick_status`.

use coopdyn_runtime::closed_chain::{Config, SafeOutput, Status};
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use support::{LAX, finite};

mod support;

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn new_flags_have_names() {
    let s = Status::JOINT_LIMIT | Status::EFFORT_LIMIT;
    assert_eq!(s.to_string(), "joint_limit|effort_limit");
    assert!(!s.is_fatal() && !s.is_ok());
    assert!(!Config::DEFAULT.saturate_effort);
}

macro_rules! pair_tests {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use super::*;
            use coopdyn_generated::$pair as generated;
            use coopdyn_runtime::closed_chain::{Gains, ObjectReference, TrackingState};
            use nalgebra::SVector;

            const N1: usize = generated::arm1::DOF;
            const N2: usize = generated::arm2::DOF;
            const N12: usize = N1 + N2;
            const M: usize = if generated::MODEL.planar { 3 } else { 6 };
            const NR: usize = N12 - M;
            type Cc = generated::ClosedChain;

            fn states(seed: u64, n: usize) -> Vec<([f64; N12], [f64; N12])> {
                let mut rng = XorShift64::new(seed);
                (0..n)
                    .map(|_| Cc::random_state(&mut rng, &SampleOptions::default()).unwrap())
                    .collect()
            }

            fn commands(rng: &mut XorShift64, scale: f64) -> (SVector<f64, NR>, SVector<f64, M>) {
                (
                    SVector::from_fn(|_, _| rng.uniform(-scale, scale)),
                    SVector::from_fn(|_, _| rng.uniform(-scale, scale)),
                )
            }

            fn efforts() -> Vec<Option<f64>> {
                let m = &generated::MODEL;
                m.arms[0]
                    .joints
                    .iter()
                    .chain(m.arms[1].joints)
                    .map(|j| j.effort)
                    .collect()
            }

            #[test]
            fn valid_states_are_ok_and_finite() {
                let mut rng = XorShift64::new(1);
                for (q, qd) in states(11, 50) {
                    let (tp, tf) = commands(&mut rng, 0.1);
                    let mut tau = [f64::NAN; N12];
                    let st = Cc::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut tau);
                    assert!(st.names().all(|n| n == "effort_limit"), "{st}: q = {q:?}");
                    assert!(finite(&tau));
                }
            }

            #[test]
            fn non_finite_q_qd_and_commands_give_the_safe_output() {
                let (q, qd) = states(2, 1)[0];
                let mut rng = XorShift64::new(2);
                let (tp, tf) = commands(&mut rng, 1.0);
                let hold = Config {
                    safe_output: SafeOutput::HoldLast,
                    ..Config::DEFAULT
                };
                let mut cases = 0;
                for bad in BAD {
                    for k in 0..N12 {
                        for which in 0..2 {
                            let (mut q2, mut qd2) = (q, qd);
                            if which == 0 {
                                q2[k] = bad
                            } else {
                                qd2[k] = bad
                            }
                            let mut tau = [5.0; N12];
                            let st = Cc::tick(&q2, &qd2, &tp, &tf, &Config::DEFAULT, &mut tau);
                            assert!(
                                st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                                "{st}"
                            );
                            assert_eq!(tau, [0.0; N12]);
                            let mut tau = [5.0; N12];
                            let st = Cc::tick(&q2, &qd2, &tp, &tf, &hold, &mut tau);
                            assert!(st.is_fatal());
                            assert_eq!(tau, [5.0; N12], "HoldLast keeps the last torque");
                            cases += 2;
                        }
                    }
                    for k in 0..NR {
                        let mut tp2 = tp;
                        tp2[k] = bad;
                        let mut tau = [5.0; N12];
                        let st = Cc::tick(&q, &qd, &tp2, &tf, &Config::DEFAULT, &mut tau);
                        assert!(
                            st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                            "{st}"
                        );
                        assert_eq!(tau, [0.0; N12]);
                        cases += 1;
                    }
                    for k in 0..M {
                        let mut tf2 = tf;
                        tf2[k] = bad;
                        let mut tau = [f64::NAN; N12];
                        // HoldLast with a non-finite last torque falls back to zero.
                        let st = Cc::tick(&q, &qd, &tp, &tf2, &hold, &mut tau);
                        assert!(
                            st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                            "{st}"
                        );
                        assert_eq!(tau, [0.0; N12]);
                        cases += 1;
                    }
                }
                assert_eq!(cases, 3 * (4 * N12 + NR + M));
            }

            #[test]
            fn huge_but_finite_commands_never_write_nan() {
                let mut rng = XorShift64::new(3);
                for (q, qd) in states(3, 10) {
                    for scale in [1e150, 1e300, 8e307] {
                        let (tp, tf) = commands(&mut rng, scale);
                        let mut tau = [0.0; N12];
                        let st = Cc::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut tau);
                        assert!(finite(&tau), "{st}: {tau:?}");
                        if st.is_fatal() {
                            assert!(st.contains(Status::NON_FINITE_OUTPUT), "{st}");
                            assert_eq!(tau, [0.0; N12]);
                        }
                    }
                }
            }

            #[test]
            fn non_finite_tracking_inputs_are_fatal_and_leave_the_integrator() {
                let (q, qd) = states(4, 1)[0];
                let s = Cc::state(&q, &qd, &Config::DEFAULT);
                let rot: [[f64; 3]; 3] =
                    core::array::from_fn(|r| core::array::from_fn(|c| s.rot_o[(r, c)]));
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
                let eps = SVector::<f64, M>::zeros();
                let meas = SVector::<f64, M>::repeat(0.5);
                let mut ts = TrackingState::<M>::default();
                let mut tau = [0.0; N12];
                let st = Cc::track_tick(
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
                assert!(finite(&tau));
                let before = ts;
                let mut variants: Vec<(ObjectReference<M>, Gains<M>, SVector<f64, M>, f64, &str)> =
                    Vec::new();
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
                    e[0] = bad;
                    variants.push((reference, gains, e, 1e-3, "eps_meas"));
                    variants.push((reference, gains, meas, bad, "dt"));
                }
                for (r, g, e, dt, what) in variants {
                    let mut tau = [3.0; N12];
                    let st = Cc::track_tick(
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
                    assert_eq!(tau, [0.0; N12], "{what}");
                    assert_eq!(ts, before, "{what}: integrator moved");
                }
            }

            #[test]
            fn non_finite_torque_into_forward_dynamics() {
                let (q, qd) = states(5, 1)[0];
                let mats = Cc::matrices(&Cc::state(&q, &qd, &Config::DEFAULT));
                for bad in BAD {
                    let mut t = SVector::<f64, N12>::zeros();
                    t[N12 - 1] = bad;
                    let (qdd, eps, st) = Cc::forward_dynamics(&mats, &t);
                    assert!(
                        st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
                        "{st}"
                    );
                    assert!(qdd.iter().chain(eps.iter()).all(|x| *x == 0.0));
                }
            }

            #[test]
            fn closure_violations_are_flagged_exactly_at_the_tolerance() {
                let mut rng = XorShift64::new(6);
                let cfg = Config::DEFAULT;
                for (q, qd) in states(6, 20) {
                    let (tp, tf) = commands(&mut rng, 0.1);
                    for size in [1e-5, 3e-4, 1e-3, 3e-3, 1e-2, 0.1] {
                        let mut q2 = q;
                        let k = N1 + (rng.next_u64() as usize) % N2;
                        q2[k] += size;
                        let s = Cc::state(&q2, &qd, &cfg);
                        let want = s.closure.position > cfg.closure_pos_tol
                            || s.closure.rotation > cfg.closure_rot_tol;
                        assert_eq!(
                            s.status.contains(Status::CLOSURE_POSITION),
                            want,
                            "{}",
                            s.status
                        );
                        // Moving q also moves A(q) q̇: the velocity closure may fail too.
                        let vel = s.closure.velocity > cfg.closure_vel_tol;
                        assert_eq!(s.status.contains(Status::CLOSURE_VELOCITY), vel);
                        let mut tau = [1.0; N12];
                        let st = Cc::tick(&q2, &qd, &tp, &tf, &cfg, &mut tau);
                        assert_eq!(st.is_fatal(), want || vel, "{st}");
                        if want || vel {
                            assert_eq!(tau, [0.0; N12]);
                        }
                        let mut tau = [f64::NAN; N12];
                        let st = Cc::tick(&q2, &qd, &tp, &tf, &LAX, &mut tau);
                        assert_eq!(st.contains(Status::CLOSURE_POSITION), want);
                        assert!(!st.is_fatal() && finite(&tau), "{st}");
                        // Velocity closure.
                        let mut qd2 = qd;
                        qd2[k] += 100.0 * size;
                        let s = Cc::state(&q, &qd2, &cfg);
                        let want = s.closure.velocity > cfg.closure_vel_tol;
                        assert_eq!(
                            s.status.contains(Status::CLOSURE_VELOCITY),
                            want,
                            "{}",
                            s.status
                        );
                        assert_eq!(s.status.is_fatal(), want);
                    }
                }
            }

            #[test]
            fn joint_positions_beyond_the_urdf_limits_are_flagged() {
                let (q, qd) = states(7, 1)[0];
                let m = &generated::MODEL;
                let joints: Vec<_> = m.arms[0].joints.iter().chain(m.arms[1].joints).collect();
                let (tp, tf) = (SVector::zeros(), SVector::zeros());
                let mut tau = [0.0; N12];
                let st = Cc::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut tau);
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
                        q2[k] = x;
                        let mut tau = [f64::NAN; N12];
                        let st = Cc::tick(&q2, &qd, &tp, &tf, &LAX, &mut tau);
                        assert_eq!(
                            st.contains(Status::JOINT_LIMIT),
                            flagged,
                            "{} = {x}: {st}",
                            j.name
                        );
                        assert!(finite(&tau), "{st}");
                    }
                }
                assert!(limited > 0, "the pair has no joint limits to test");
            }

            #[test]
            fn torques_beyond_the_effort_limits_are_flagged_and_saturated_on_request() {
                let eff = efforts();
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
                for (q, qd) in states(8, 30) {
                    for scale in [0.0, 1.0, 1e2, 1e4] {
                        let (tp, tf) = commands(&mut rng, scale);
                        let mut raw = [0.0; N12];
                        let st = Cc::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut raw);
                        assert!(!st.is_fatal(), "{st}");
                        let over = raw
                            .iter()
                            .zip(&eff)
                            .any(|(t, e)| e.is_some_and(|e| t.abs() > e));
                        assert_eq!(st.contains(Status::EFFORT_LIMIT), over, "{st}: {raw:?}");
                        if over {
                            flagged += 1
                        } else {
                            clean += 1
                        }
                        let mut out = [0.0; N12];
                        let st2 = Cc::tick(&q, &qd, &tp, &tf, &sat, &mut out);
                        assert_eq!(st2, st);
                        for k in 0..N12 {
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

            /// `q = 0` is a singular pose of every bundled arm (stretched / aligned axes).
            fn singular_poses() -> Vec<(usize, [f64; N12])> {
                let (q, _) = states(9, 1)[0];
                let mut out = Vec::new();
                let mut a1 = q;
                a1[..N1].iter_mut().for_each(|x| *x = 0.0);
                out.push((1, a1));
                let mut a2 = q;
                a2[N1..].iter_mut().for_each(|x| *x = 0.0);
                out.push((2, a2));
                out
            }

            #[test]
            fn singular_and_nearly_singular_jacobians() {
                let qd = [0.0; N12];
                let (tp, tf) = (SVector::from_fn(|i, _| 0.1 * i as f64), SVector::zeros());
                let damped = Config {
                    damping: 1e-2,
                    ..LAX
                };
                for (arm, q0) in singular_poses() {
                    let (sing, ill) = if arm == 1 {
                        (Status::ARM1_SINGULAR, Status::ARM1_ILL_CONDITIONED)
                    } else {
                        (Status::ARM2_SINGULAR, Status::ARM2_ILL_CONDITIONED)
                    };
                    let range = if arm == 1 { 0..N1 } else { N1..N12 };
                    let mut rng = XorShift64::new(10);
                    for delta in [0.0, 1e-12, 1e-9] {
                        let mut q = q0;
                        for k in range.clone() {
                            q[k] += delta * rng.uniform(-1.0, 1.0);
                        }
                        let mut tau = [9.0; N12];
                        let st = Cc::tick(&q, &qd, &tp, &tf, &LAX, &mut tau);
                        assert!(
                            st.contains(ill | Status::FATAL),
                            "arm {arm}, δ {delta}: {st}"
                        );
                        assert_eq!(tau, [0.0; N12]);
                        let n = if arm == 1 { N1 } else { N2 };
                        if delta == 1e-9 && n == M {
                            assert!(!st.contains(sing), "δ {delta}: {st}");
                        }
                        let mut tau = [f64::NAN; N12];
                        let st = Cc::tick(&q, &qd, &tp, &tf, &damped, &mut tau);
                        assert!(st.contains(ill | Status::DAMPED), "{st}");
                        assert!(!st.is_fatal() && finite(&tau), "{st}");
                        // The damped inverse is continuous: the torque at δ = 0 is close.
                        let mut tau0 = [0.0; N12];
                        let _ = Cc::tick(&q0, &qd, &tp, &tf, &damped, &mut tau0);
                        let scale = tau0.iter().fold(1.0f64, |a, b| a.max(b.abs()));
                        let diff = tau
                            .iter()
                            .zip(&tau0)
                            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                        assert!(diff <= 1e-5 * scale, "δ {delta}: {diff:e}");
                    }
                }
            }

            type Sim = generated::Simulator;

            /// The simulator under bad input: a non-finite start state, a controller writing
            /// NaN, huge torques. The plant status says so and the state is never advanced to
            /// non-finite values.
            #[test]
            fn simulator_with_bad_states_and_torques() {
                use coopdyn_tools::sim::{PlantParams, SimConfig};
                let (q, qd) = states(14, 1)[0];
                let cases: [(&str, f64, f64); 4] = [
                    ("nan torque", f64::NAN, 0.0),
                    ("inf torque", f64::INFINITY, 0.0),
                    ("huge torque", 1e300, 0.0),
                    ("nan start", 0.0, f64::NAN),
                ];
                for (what, torque, start) in cases {
                    let mut q0 = q;
                    q0[0] += start;
                    let mut sim = Sim::new(q0, qd, SimConfig::default(), PlantParams::nominal());
                    let mut ctrl = |_t: f64,
                                    q: &[f64; N12],
                                    qd: &[f64; N12],
                                    _s: bool,
                                    tau: &mut [f64; N12]| {
                        let st = Cc::tick(q, qd, &SVector::zeros(), &SVector::zeros(), &LAX, tau);
                        tau[N12 - 1] += torque;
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
                            Status::NON_FINITE_INPUT
                                | Status::NON_FINITE_OUTPUT
                                | Status::MODEL_SINGULAR
                        ),
                        "{what}: {}",
                        r.plant_status
                    );
                    assert_eq!((sim.steps, sim.t), (0, 0.0), "{what}: the state advanced");
                    if start == 0.0 {
                        assert!(finite(&sim.q) && finite(&sim.qd), "{what}");
                    } else {
                        assert!(
                            r.control_status
                                .contains(Status::NON_FINITE_INPUT | Status::FATAL)
                        );
                    }
                }
                // A good controller keeps stepping with finite states and flags only limits.
                let mut sim = Sim::new(q, [0.0; N12], SimConfig::default(), PlantParams::nominal());
                let mut ctrl =
                    |_t: f64, q: &[f64; N12], qd: &[f64; N12], _s: bool, tau: &mut [f64; N12]| {
                        Cc::tick(q, qd, &SVector::zeros(), &SVector::zeros(), &LAX, tau)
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
                assert!(finite(&sim.q) && finite(&sim.qd) && sim.steps == 200);
            }

            #[test]
            fn damping_changes_nothing_on_well_conditioned_states() {
                let mut rng = XorShift64::new(12);
                let damped = Config {
                    damping: 1e-2,
                    ..Config::DEFAULT
                };
                for (q, qd) in states(12, 20) {
                    let (tp, tf) = commands(&mut rng, 1.0);
                    let (mut a, mut b) = ([0.0; N12], [0.0; N12]);
                    let sa = Cc::tick(&q, &qd, &tp, &tf, &Config::DEFAULT, &mut a);
                    let sb = Cc::tick(&q, &qd, &tp, &tf, &damped, &mut b);
                    assert_eq!((sa, a), (sb, b));
                    assert!(!sb.contains(Status::DAMPED));
                }
            }
        }
    };
}

pair_tests!("pair-ur5_pair", ur5_pair);
pair_tests!("pair-planar_pair", planar_pair);
pair_tests!("pair-dual_panda", dual_panda);
pair_tests!("pair-ur5_panda", ur5_panda);
