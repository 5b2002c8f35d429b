//! Status cases of the tick and the tracking wrapper.
mod closed_chain_support;

use closed_chain_support::pairs::{Cc53, Cc66, CcSm};
use coopdyn_runtime::closed_chain::{
    Config, Gains, ObjectReference, SafeOutput, Status, TrackingState,
};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::{Matrix3, SVector, Vector3};

type Cc = Cc66<1>;

fn closed() -> ([f64; 12], [f64; 12]) {
    let mut rng = XorShift64::new(5);
    Cc::random_state(&mut rng, &SampleOptions::default()).unwrap()
}

fn cmd() -> (SVector<f64, 6>, SVector<f64, 6>) {
    (
        SVector::from_fn(|i, _| 0.1 * i as f64 - 0.2),
        SVector::from_fn(|i, _| 0.5 - 0.3 * i as f64),
    )
}

#[test]
fn ok_state_gives_ok_and_the_inverse_dynamics_torque() {
    let (q, qd) = closed();
    let (tp, tf) = cmd();
    let cfg = Config::DEFAULT;
    let mut tau = [0.0; 12];
    let st = Cc::tick(&q, &qd, &tp, &tf, &cfg, &mut tau);
    assert!(st.is_ok(), "{st}");
    let s = Cc::state(&q, &qd, &cfg);
    let expect = Cc::control_id(&s, &tp, &tf);
    for (a, b) in tau.iter().zip(expect.iter()) {
        assert_eq!(a, b);
    }
}

#[test]
fn non_finite_inputs_are_fatal_with_safe_output() {
    let (q, qd) = closed();
    let (tp, tf) = cmd();
    let cfg = Config::DEFAULT;
    let mut bad_q = q;
    bad_q[3] = f64::NAN;
    let mut tau = [7.0; 12];
    let st = Cc::tick(&bad_q, &qd, &tp, &tf, &cfg, &mut tau);
    assert!(
        st.is_fatal() && st.contains(Status::NON_FINITE_INPUT),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 0.0));
    // Hold the last valid torque.
    let hold = Config {
        safe_output: SafeOutput::HoldLast,
        ..cfg
    };
    let mut tau = [7.0; 12];
    let mut bad_qd = qd;
    bad_qd[0] = f64::INFINITY;
    let st = Cc::tick(&q, &bad_qd, &tp, &tf, &hold, &mut tau);
    assert!(
        st.is_fatal() && st.contains(Status::NON_FINITE_INPUT),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 7.0));
    // Non-finite command.
    let mut tp2 = tp;
    tp2[2] = f64::NAN;
    let mut tau = [1.0; 12];
    let st = Cc::tick(&q, &qd, &tp2, &tf, &cfg, &mut tau);
    assert!(
        st.is_fatal() && st.contains(Status::NON_FINITE_INPUT),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 0.0));
    // Forward dynamics with a non-finite torque.
    let s = Cc::state(&q, &qd, &cfg);
    let m = Cc::matrices(&s);
    let mut t = [0.0f64; 12];
    t[0] = f64::NAN;
    let (qdd, eps, st) = Cc::forward_dynamics(&m, &t);
    assert!(st.is_fatal() && st.contains(Status::NON_FINITE_INPUT));
    assert!(qdd.iter().chain(eps.iter()).all(|x| *x == 0.0));
}

#[test]
fn closure_violations_are_reported() {
    let (q, qd) = closed();
    let (tp, tf) = cmd();
    let cfg = Config::DEFAULT;
    let mut q2 = q;
    q2[8] += 0.02;
    let mut tau = [3.0; 12];
    let st = Cc::tick(&q2, &qd, &tp, &tf, &cfg, &mut tau);
    assert!(
        st.contains(Status::CLOSURE_POSITION) && st.is_fatal(),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 0.0));
    // Non-fatal when the caller says so: flagged, torque computed.
    let lax = Config {
        closure_fatal: false,
        ..cfg
    };
    let st = Cc::tick(&q2, &qd, &tp, &tf, &lax, &mut tau);
    assert!(
        st.contains(Status::CLOSURE_POSITION) && !st.is_fatal(),
        "{st}"
    );
    assert!(tau.iter().all(|t| t.is_finite()) && tau.iter().any(|&t| t != 0.0));
    // Velocity closure.
    let mut qd2 = qd;
    qd2[1] += 0.5;
    let st = Cc::tick(&q, &qd2, &tp, &tf, &cfg, &mut tau);
    assert!(
        st.contains(Status::CLOSURE_VELOCITY) && !st.contains(Status::CLOSURE_POSITION),
        "{st}"
    );
    assert!(st.is_fatal());
    // Tolerances are honoured.
    let s = Cc::state(&q, &qd2, &cfg);
    let wide = Config {
        closure_vel_tol: 2.0 * s.tick.closure.velocity,
        ..cfg
    };
    assert!(Cc::tick(&q, &qd2, &tp, &tf, &wide, &mut tau).is_ok());
}

#[test]
fn singular_jacobian_is_fatal_unless_damped() {
    // Swain–Morris arm 1 fully stretched: planar 3R Jacobian of rank 2.
    type Sm = CcSm<1>;
    let q = [0.0, 0.0, 0.0, -2.0, 1.0, 1.0];
    let qd = [0.0; 6];
    let tp = SVector::<f64, 3>::new(0.1, 0.0, 0.0);
    let tf = SVector::<f64, 3>::zeros();
    let cfg = Config {
        closure_fatal: false,
        ..Config::DEFAULT
    };
    let mut tau = [5.0; 6];
    let st = Sm::tick(&q, &qd, &tp, &tf, &cfg, &mut tau);
    assert!(
        st.intersects(Status::arm_singular(0) | Status::arm_ill_conditioned(0)),
        "{st}"
    );
    assert!(
        !st.intersects(Status::arm_singular(1) | Status::arm_ill_conditioned(1)),
        "{st}"
    );
    assert!(st.is_fatal());
    assert!(tau.iter().all(|&t| t == 0.0));
    let damped = Config {
        damping: 0.05,
        ..cfg
    };
    let st = Sm::tick(&q, &qd, &tp, &tf, &damped, &mut tau);
    assert!(st.contains(Status::DAMPED) && !st.is_fatal(), "{st}");
    assert!(tau.iter().all(|t| t.is_finite()));
    // Near-singular (not exactly): ill-conditioned by the pivot-ratio threshold.
    let q = [1e-9, 0.0, 0.0, -2.0, 1.0, 1.0];
    let st = Sm::state(&q, &qd, &cfg).status();
    assert!(
        st.contains(Status::arm_ill_conditioned(0)) && st.is_fatal(),
        "{st}"
    );
    // Redundant arm (planar 5R, two redundant degrees) stretched.
    type P = Cc53<3>;
    let q = [0.0, 0.0, 0.0, 0.0, 0.0, -2.0, 0.9, 0.7];
    let st = P::state(&q, &[0.0; 8], &cfg).status();
    assert!(
        st.intersects(Status::arm_singular(0) | Status::arm_ill_conditioned(0)),
        "{st}"
    );
    assert!(st.is_fatal());
}

#[test]
fn status_display_and_flags() {
    let s = Status::CLOSURE_POSITION | Status::FATAL;
    assert_eq!(format!("{s}"), "closure_position|fatal");
    assert_eq!(format!("{}", Status::OK), "ok");
    assert!(s.contains(Status::FATAL) && !s.contains(Status::DAMPED));
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn arr(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

#[test]
fn tracking_command_pd_and_integrator() {
    let (q, qd) = closed();
    let cfg = Config::DEFAULT;
    let s = Cc::state(&q, &qd, &cfg);
    let off = Vector3::new(0.01, -0.02, 0.03);
    let p = s.p_o + off;
    let rd = rot_z(0.1) * s.rot_o;
    let accel = SVector::<f64, 6>::from_fn(|i, _| 0.1 * i as f64);
    let reference = ObjectReference {
        p: [p[0], p[1], p[2]],
        rot: arr(&rd),
        twist: s.nu_obj,
        accel,
    };
    let gains = Gains {
        kp: SVector::from_element(16.0),
        kd: SVector::from_element(10.0),
        k_null: 2.0,
        ki_eps: SVector::from_element(0.5),
        eps_integral_limit: 0.004,
    };
    let eps_d = SVector::<f64, 6>::from_element(1.0);
    let eps_m = SVector::<f64, 6>::from_element(0.9);
    let mut ts = TrackingState::default();
    let (tp, tf, st) =
        Cc::tracking_command(&s, &reference, &eps_d, Some(&eps_m), &gains, 0.01, &mut ts);
    assert!(st.is_ok());
    let e = [off[0], off[1], off[2], 0.0, 0.0, 0.1];
    for i in 0..6 {
        assert!(
            (tp[i] - (accel[i] + 16.0 * e[i])).abs() < 1e-12,
            "{i}: {}",
            tp[i]
        );
        assert!((ts.eps_integral[i] - 0.001).abs() < 1e-15);
        assert!((tf[i] - (1.0 + 0.5 * 0.001)).abs() < 1e-15);
    }
    // The integrator clamps.
    for _ in 0..10 {
        let _ = Cc::tracking_command(&s, &reference, &eps_d, Some(&eps_m), &gains, 0.01, &mut ts);
    }
    assert!(ts.eps_integral.iter().all(|&x| (x - 0.004).abs() < 1e-15));
    // track_tick = tick with the same commands.
    let mut ts2 = TrackingState::default();
    let mut tau = [0.0; 12];
    let st = Cc::track_tick(
        &q, &qd, &reference, &eps_d, None, &gains, 0.01, &mut ts2, &cfg, &mut tau,
    );
    assert!(st.is_ok(), "{st}");
    let (tp2, tf2, _) = Cc::tracking_command(&s, &reference, &eps_d, None, &gains, 0.01, &mut ts2);
    let expect = Cc::control_id(&s, &tp2, &tf2);
    for (a, b) in tau.iter().zip(expect.iter()) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
    }
    // Non-finite reference.
    let mut bad = reference;
    bad.p[0] = f64::NAN;
    let mut tau = [2.0; 12];
    let st = Cc::track_tick(
        &q, &qd, &bad, &eps_d, None, &gains, 0.01, &mut ts2, &cfg, &mut tau,
    );
    assert!(st.is_fatal() && st.contains(Status::NON_FINITE_INPUT));
    assert!(tau.iter().all(|&t| t == 0.0));
}

#[test]
fn tracking_null_space_damping_on_redundant_arm() {
    type P = Cc53<4>;
    let mut rng = XorShift64::new(9);
    let (q, qd) = P::random_state(&mut rng, &SampleOptions::default()).unwrap();
    let cfg = Config::DEFAULT;
    let s = P::state(&q, &qd, &cfg);
    let m = P::matrices(&s);
    let reference = ObjectReference {
        p: [s.p_o[0], s.p_o[1], 0.0],
        rot: arr(&s.rot_o),
        twist: s.nu_obj,
        accel: SVector::zeros(),
    };
    let gains = Gains {
        kp: SVector::from_element(16.0),
        kd: SVector::from_element(10.0),
        k_null: 3.0,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let mut ts = TrackingState::default();
    let (tp, _, st) = P::tracking_command(
        &s,
        &reference,
        &SVector::zeros(),
        None,
        &gains,
        0.001,
        &mut ts,
    );
    assert!(st.is_ok());
    for i in 0..3 {
        assert!(tp[i].abs() < 1e-12);
    }
    for i in 3..5 {
        assert!((tp[i] + 3.0 * m.nu[i]).abs() < 1e-12);
    }
}
