//! Status of the tick with three and four arms: the per-arm flags (`arm3_singular`,
//! `arm3_ill_conditioned`, `arm4_…`) name the arm whose Jacobian drops rank and no other, the
//! state is fatal and the safe output is written (unless damped); a closure violated by arm 3
//! alone gives `closure_position` (or `closure_velocity`) and nothing else; non-finite input on arm
//! 3; the tracking wrapper's null-space damping and integrator per `ε` block, and `track_tick`.
mod closed_chain_support;

use closed_chain_support::n_arms::*;
use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, ObjectReference, Pair, SafeOutput, Status, TrackingState,
};
use coopdyn_runtime::model::ArmModel;
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{self, SampleOptions, XorShift64};
use nalgebra::SVector;
use std::f64::consts::PI;

/// Every arm flag but those of arm `i` (0-based) among `arms` arms.
fn other_arm_flags(i: usize, arms: usize) -> Status {
    (0..arms).filter(|&k| k != i).fold(Status::OK, |s, k| {
        s | Status::arm_singular(k) | Status::arm_ill_conditioned(k)
    })
}

/// `σ_min / σ_max` of an arm's task Jacobian.
fn conditioning(arm: &ArmModel, q: &[f64], planar: bool) -> f64 {
    let sv = reference::task_jacobian(arm, q, planar)
        .unwrap()
        .singular_values();
    sv.min() / sv.max()
}

/// A planar arm's joints 2 … n−1 set so that all its joint axes lie on one line through the base
/// (the task Jacobian `[−d_y, d_x, 1]` per joint then has rank 2): the offset from joint k to joint
/// k + 1 points along `θ_k + ∠xyz_{k+1}`, `θ_k = θ_{k−1} + yaw_k + q_k`.
#[allow(clippy::needless_range_loop)]
fn collinear_planar(arm: &ArmModel, q: &mut [f64]) {
    let ang = |k: usize| {
        let x = arm.joints[k].origin.xyz;
        x[1].atan2(x[0])
    };
    let yaw = |k: usize| {
        let r = arm.joints[k].origin.rot;
        r[1][0].atan2(r[0][0])
    };
    for k in 1..arm.dof() - 1 {
        q[k] = ang(k) - ang(k + 1) - yaw(k);
    }
}

/// A spatial 6R arm's joints with `det J = 0`: a sign change of `det J` along one joint from
/// `q0`, bisected to the last bit.
fn singular_spatial(arm: &ArmModel, q0: &[f64]) -> Vec<f64> {
    let det = |q: &[f64]| reference::jacobian(arm, q).unwrap().determinant();
    for j in (0..arm.dof()).rev() {
        let at = |x: f64| {
            let mut q = q0.to_vec();
            q[j] = x;
            q
        };
        let n = 720;
        let mut lo = -PI;
        let mut f_lo = det(&at(lo));
        for i in 1..=n {
            let hi = -PI + 2.0 * PI * i as f64 / n as f64;
            let f_hi = det(&at(hi));
            if f_lo.signum() != f_hi.signum() {
                let (mut a, mut b, fa) = (lo, hi, f_lo);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if m <= a || m >= b {
                        break;
                    }
                    if det(&at(m)).signum() == fa.signum() {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return at(a);
            }
            (lo, f_lo) = (hi, f_hi);
        }
    }
    panic!("no sign change of det J along any joint");
}

/// The tick at `q` (`q̇ = 0`) with arm `i` singular (`exact`: a zero pivot, else rounding leaves a
/// pivot ratio near 1e-17): its flags and no other, fatal, safe output; the damped fallback makes
/// it non-fatal and finite.
fn singular_arm<P: Pair<M, NA>, const M: usize, const NA: usize>(
    i: usize,
    q: &P::Joints,
    exact: bool,
) {
    let name = P::MODEL.name;
    let qd = P::Joints::ZERO;
    let tau_p = P::Nu::from_fn(|r| 0.1 * r as f64 - 0.2);
    let tau_f = P::Eps::from_fn(|r| 0.5 - 0.1 * r as f64);
    // The other arms stay where they were: the closure is violated too; not fatal here, so
    // that the fatal status is the singular arm's.
    let cfg = Config {
        closure_fatal: false,
        ..Config::DEFAULT
    };
    let mut tau = P::Joints::from_fn(|_| 5.0);
    let st = ClosedChain::<P, M, NA>::tick(q, &qd, &tau_p, &tau_f, &cfg, &mut tau);
    let flagged = Status::arm_ill_conditioned(i)
        | Status::FATAL
        | if exact {
            Status::arm_singular(i)
        } else {
            Status::OK
        };
    assert!(st.contains(flagged), "{name}: {st}");
    assert!(!st.intersects(other_arm_flags(i, NA)), "{name}: {st}");
    let names: Vec<&str> = st.names().collect();
    assert!(
        names.contains(&format!("arm{}_ill_conditioned", i + 1).as_str()),
        "{name}: {names:?}"
    );
    assert_eq!(
        names.contains(&format!("arm{}_singular", i + 1).as_str()),
        exact,
        "{name}: {names:?}"
    );
    assert!(tau.as_flat().iter().all(|&t| t == 0.0), "{name}: {tau:?}");
    // The full state says the same.
    let s = ClosedChain::<P, M, NA>::state(q, &qd, &cfg);
    assert!(s.status().contains(flagged), "{name}: {}", s.status());
    assert!(!s.status().intersects(other_arm_flags(i, NA)));
    // Hold the last torque.
    let hold = Config {
        safe_output: SafeOutput::HoldLast,
        ..cfg
    };
    let mut tau = P::Joints::from_fn(|_| 7.0);
    let st = ClosedChain::<P, M, NA>::tick(q, &qd, &tau_p, &tau_f, &hold, &mut tau);
    assert!(st.contains(flagged));
    assert!(tau.as_flat().iter().all(|&t| t == 7.0));
    // Damped: reported, not fatal, finite torque.
    let damped = Config {
        damping: 0.05,
        ..cfg
    };
    let st = ClosedChain::<P, M, NA>::tick(q, &qd, &tau_p, &tau_f, &damped, &mut tau);
    assert!(
        st.contains(Status::DAMPED | Status::arm_ill_conditioned(i)) && !st.is_fatal(),
        "{name}: {st}"
    );
    assert!(!st.intersects(other_arm_flags(i, NA)), "{name}: {st}");
    assert!(tau.as_flat().iter().all(|t| t.is_finite()));
    eprintln!("{name}: arm {} singular: {st}", i + 1);
}

/// `q` of the pair's home with arm `i`'s joints replaced by `qi`.
fn with_arm<P: Pair<M, NA>, const M: usize, const NA: usize>(i: usize, qi: &[f64]) -> P::Joints {
    let offs = reference::arm_offsets(&P::MODEL).unwrap();
    let home = P::MODEL.home.unwrap();
    P::Joints::from_fn(|r| {
        if (offs[i]..offs[i + 1]).contains(&r) {
            qi[r - offs[i]]
        } else {
            home[r]
        }
    })
}

/// The configuration of the singular-arm cases (the closure is violated as well).
fn cfg() -> Config {
    Config {
        closure_fatal: false,
        ..Config::DEFAULT
    }
}

/// Arm 3 of the three planar arms at a pose where the layer's LU of its Jacobian meets an exactly
/// zero pivot: arm 3's first joint on a grid around `q3`, its second a few ulps around the
/// collinear value of `q3`.
fn exactly_singular_planar_arm3(model: &coopdyn_runtime::model::PairModel, q3: &[f64]) -> Vec<f64> {
    use coopdyn_runtime::closed_chain::ArmState;
    let mut q = q3.to_vec();
    for a in 0..100 {
        q[0] = q3[0] + 0.01 * (a as f64 - 50.0);
        collinear_planar(&model.arms[2], &mut q);
        let start = q[1];
        for k in 0..400u64 {
            q[1] = f64::from_bits(start.to_bits() + k);
            let qa: [f64; 3] = core::array::from_fn(|i| q[i]);
            let st = ArmState::<3, 3, 0>::new::<G3pA3>(&qa, &[0.0; 3], &cfg());
            if st.singular {
                return q;
            }
        }
    }
    panic!("no exactly singular pose found");
}

fn home_of(model: &coopdyn_runtime::model::PairModel, i: usize) -> Vec<f64> {
    let offs = reference::arm_offsets(model).unwrap();
    model.home.unwrap()[offs[i]..offs[i + 1]].to_vec()
}

#[test]
fn arm3_singular_planar() {
    type P = G3p<4>;
    let model = <P as Pair<3, 3>>::MODEL;
    let mut q3 = home_of(&model, 2);
    collinear_planar(&model.arms[2], &mut q3);
    let c = conditioning(&model.arms[2], &q3, true);
    assert!(c < 1e-14, "σ_min/σ_max {c:e}");
    let exact =
        ClosedChain::<P, 3, 3>::tick_state(&with_arm::<P, 3, 3>(2, &q3), &[0.0; 10], &cfg())
            .status
            .contains(Status::arm_singular(2));
    singular_arm::<P, 3, 3>(2, &with_arm::<P, 3, 3>(2, &q3), exact);
    // Exactly singular (a zero pivot): a few ulps away from the collinear pose there are points
    // where the rounding of J's entries cancels exactly.
    let q_exact = exactly_singular_planar_arm3(&model, &q3);
    let c = conditioning(&model.arms[2], &q_exact, true);
    assert!(c < 1e-14, "σ_min/σ_max {c:e}");
    singular_arm::<P, 3, 3>(2, &with_arm::<P, 3, 3>(2, &q_exact), true);
    // Near (not at) the singularity: ill-conditioned by the pivot-ratio threshold, still fatal.
    q3[1] += 1e-9;
    let q = with_arm::<P, 3, 3>(2, &q3);
    let cfg = Config {
        closure_fatal: false,
        ..Config::DEFAULT
    };
    let st = ClosedChain::<P, 3, 3>::state(&q, &[0.0; 10], &cfg).status();
    assert!(
        st.contains(Status::arm_ill_conditioned(2) | Status::FATAL)
            && !st.intersects(other_arm_flags(2, 3)),
        "{st}"
    );
}

#[test]
fn arm4_singular_planar_redundant() {
    // Arm 4 of the four planar arms is a 4R (one redundant joint): all four axes on a line.
    type P = G4p<1>;
    let model = <P as Pair<3, 4>>::MODEL;
    let mut q4 = home_of(&model, 3);
    collinear_planar(&model.arms[3], &mut q4);
    let c = conditioning(&model.arms[3], &q4, true);
    assert!(c < 1e-14, "σ_min/σ_max {c:e}");
    let exact =
        ClosedChain::<P, 3, 4>::tick_state(&with_arm::<P, 3, 4>(3, &q4), &[0.0; 14], &cfg())
            .status
            .contains(Status::arm_singular(3));
    singular_arm::<P, 3, 4>(3, &with_arm::<P, 3, 4>(3, &q4), exact);
}

#[test]
fn arm3_singular_spatial() {
    type P = G3r<4>;
    let model = <P as Pair<6, 3>>::MODEL;
    let q3 = singular_spatial(&model.arms[2], &home_of(&model, 2));
    let c = conditioning(&model.arms[2], &q3, false);
    assert!(c < 1e-13, "σ_min/σ_max {c:e}");
    let exact =
        ClosedChain::<P, 6, 3>::tick_state(&with_arm::<P, 6, 3>(2, &q3), &[0.0; 18], &cfg())
            .status
            .contains(Status::arm_singular(2));
    singular_arm::<P, 6, 3>(2, &with_arm::<P, 6, 3>(2, &q3), exact);
}

#[test]
fn closure_violated_by_arm3_only() {
    type P = G3s<2>;
    type Cc = ClosedChain<P, 6, 3>;
    let model = <P as Pair<6, 3>>::MODEL;
    let mut rng = XorShift64::new(31);
    let (q, qd) = Cc::random_state(&mut rng, &SampleOptions::default()).unwrap();
    let tau_p = SVector::<f64, 8>::from_fn(|r, _| 0.1 * r as f64 - 0.3);
    let tau_f = SVector::<f64, 12>::from_fn(|r, _| 0.4 - 0.05 * r as f64);
    let cfg = Config::DEFAULT;
    let lax = Config {
        closure_fatal: false,
        ..cfg
    };
    // Position: the last joint of arm 3, at rest (no velocity closure to violate).
    let rest = [0.0; 20];
    let mut q2 = q;
    q2[19] += 0.02;
    let mut tau = [3.0; 20];
    let st = Cc::tick(&q2, &rest, &tau_p, &tau_f, &cfg, &mut tau);
    assert_eq!(st, Status::CLOSURE_POSITION | Status::FATAL, "{st}");
    assert!(tau.iter().all(|&t| t == 0.0));
    let st = Cc::tick(&q2, &rest, &tau_p, &tau_f, &lax, &mut tau);
    assert_eq!(st, Status::CLOSURE_POSITION, "{st}");
    assert!(tau.iter().all(|t| t.is_finite()) && tau.iter().any(|&t| t != 0.0));
    // The residuals: arm 2 closes, arm 3 does not, and the worst is the reference's arm 3 error.
    let ts = Cc::tick_state(&q2, &rest, &lax);
    let dp = ts.object.closure_dp;
    assert!(dp[1].iter().all(|x| x.abs() < 1e-11), "{dp:?}");
    let re = reference::closure_error(&model, &q2).unwrap();
    assert!(re[0].0.amax() < 1e-11 && re[0].1.amax() < 1e-11);
    let (dp3, dr3) = re[1];
    assert!(
        (ts.closure.position - dp3.norm()).abs() < 1e-12,
        "{:?} {dp3:?}",
        ts.closure
    );
    assert!(
        (ts.closure.rotation - dr3.norm()).abs() < 1e-12,
        "{:?} {dr3:?}",
        ts.closure
    );
    for r in 0..3 {
        assert!((dp[2][r] - dp3[r]).abs() < 1e-12);
    }
    // Velocity: arm 3's joint velocities off the closure.
    let mut qd2 = qd;
    qd2[15] += 0.5;
    let st = Cc::tick(&q, &qd2, &tau_p, &tau_f, &cfg, &mut tau);
    assert_eq!(st, Status::CLOSURE_VELOCITY | Status::FATAL, "{st}");
    let ts = Cc::tick_state(&q, &qd2, &lax);
    assert!(ts.object.a_qd[1].amax() < 1e-10, "{:?}", ts.object.a_qd);
    assert!(ts.object.a_qd[2].amax() > 1e-2);
    assert_eq!(ts.closure.velocity, ts.object.a_qd[2].amax());
    // The layer's A q̇ says the same: block 1 (arm 3 against arm 1) only.
    let s = Cc::state(&q, &qd2, &lax);
    let aq = Cc::matrices(&s).a * SVector::<f64, 20>::from(qd2);
    assert!(
        aq.rows(0, 6).amax() < 1e-10 && aq.rows(6, 6).amax() > 1e-2,
        "{aq:?}"
    );
    assert!((aq.rows(6, 6) - ts.object.a_qd[2]).amax() < 1e-12);
    // Tolerances are honoured.
    let wide = Config {
        closure_vel_tol: 2.0 * ts.closure.velocity,
        ..cfg
    };
    assert!(Cc::tick(&q, &qd2, &tau_p, &tau_f, &wide, &mut tau).is_ok());
}

#[test]
fn non_finite_input_on_arm3_is_fatal() {
    type Cc = Cc3s<4>;
    let mut rng = XorShift64::new(32);
    let (q, qd) = Cc::random_state(&mut rng, &SampleOptions::default()).unwrap();
    let (tp, tf) = (SVector::<f64, 8>::zeros(), SVector::<f64, 12>::zeros());
    let cfg = Config::DEFAULT;
    let mut bad = q;
    bad[17] = f64::NAN;
    let mut tau = [7.0; 20];
    let st = Cc::tick(&bad, &qd, &tp, &tf, &cfg, &mut tau);
    assert!(
        st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
        "{st}"
    );
    // Arm 3's Jacobian is not finite: that arm (and only it) cannot be factorised.
    assert!(
        st.contains(Status::arm_singular(2) | Status::arm_ill_conditioned(2)),
        "{st}"
    );
    assert!(!st.intersects(other_arm_flags(2, 3)), "{st}");
    assert!(tau.iter().all(|&t| t == 0.0));
    let mut bad = qd;
    bad[19] = f64::INFINITY;
    let mut tau = [7.0; 20];
    let hold = Config {
        safe_output: SafeOutput::HoldLast,
        ..cfg
    };
    let st = Cc::tick(&q, &bad, &tp, &tf, &hold, &mut tau);
    assert!(
        st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 7.0));
    let mut tf2 = tf;
    tf2[11] = f64::NAN;
    let st = Cc::tick(&q, &qd, &tp, &tf2, &cfg, &mut tau);
    assert!(
        st.contains(Status::NON_FINITE_INPUT | Status::FATAL),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 0.0));
}

#[test]
fn per_arm_flag_names() {
    let s = Status::arm_singular(2) | Status::arm_ill_conditioned(2) | Status::FATAL;
    assert_eq!(format!("{s}"), "arm3_singular|arm3_ill_conditioned|fatal");
    let s = Status::arm_ill_conditioned(3) | Status::CLOSURE_POSITION;
    assert_eq!(format!("{s}"), "arm4_ill_conditioned|closure_position");
    assert!(s.any_arm_ill_conditioned() && !s.any_arm_singular());
}

#[test]
fn tracking_with_three_arms() {
    type Cc = Cc3s<1>;
    let mut rng = XorShift64::new(33);
    let (q, qd) = Cc::random_state(&mut rng, &SampleOptions::default()).unwrap();
    let cfg = Config::DEFAULT;
    let s = Cc::state(&q, &qd, &cfg);
    let m = Cc::matrices(&s);
    let off = [0.01, -0.02, 0.03];
    let reference = ObjectReference {
        p: [s.p_o[0] + off[0], s.p_o[1] + off[1], s.p_o[2] + off[2]],
        rot: core::array::from_fn(|i| core::array::from_fn(|j| s.rot_o[(i, j)])),
        twist: s.nu_obj,
        accel: SVector::<f64, 6>::from_fn(|i, _| 0.1 * i as f64),
    };
    let gains = Gains {
        kp: SVector::from_element(16.0),
        kd: SVector::from_element(10.0),
        k_null: 3.0,
        ki_eps: SVector::from_fn(|i, _| 0.5 + 0.1 * i as f64),
        eps_integral_limit: 0.004,
    };
    let eps_d = SVector::<f64, 12>::from_fn(|r, _| 1.0 + 0.1 * r as f64);
    let eps_m = SVector::<f64, 12>::from_fn(|r, _| 0.9 + 0.1 * r as f64);
    let mut ts = TrackingState::default();
    let (tp, tf, st) =
        Cc::tracking_command(&s, &reference, &eps_d, Some(&eps_m), &gains, 0.01, &mut ts);
    assert!(st.is_ok());
    for i in 0..6 {
        let e = if i < 3 { off[i] } else { 0.0 };
        assert!(
            (tp[i] - (reference.accel[i] + 16.0 * e)).abs() < 1e-12,
            "{i}: {}",
            tp[i]
        );
    }
    // The two redundant arms' null-space coordinates are damped, each its own.
    assert_eq!(m.nu.len(), 8);
    for i in 6..8 {
        assert!(
            (tp[i] + 3.0 * m.nu[i]).abs() < 1e-12,
            "{i}: {} {}",
            tp[i],
            m.nu[i]
        );
    }
    // One integrator entry per ε entry, gains per task axis repeated over the blocks.
    for r in 0..12 {
        assert!((ts.eps_integral[r] - 0.001).abs() < 1e-15);
        let ki = 0.5 + 0.1 * (r % 6) as f64;
        assert!((tf[r] - (eps_d[r] + ki * 0.001)).abs() < 1e-15, "{r}");
    }
    for _ in 0..10 {
        let _ = Cc::tracking_command(&s, &reference, &eps_d, Some(&eps_m), &gains, 0.01, &mut ts);
    }
    assert!(ts.eps_integral.iter().all(|&x| (x - 0.004).abs() < 1e-15));
    // track_tick = tick with the tracking law's commands.
    let mut ts2 = TrackingState::default();
    let mut tau = [0.0; 20];
    let st = Cc::track_tick(
        &q, &qd, &reference, &eps_d, None, &gains, 0.01, &mut ts2, &cfg, &mut tau,
    );
    assert!(st.is_ok(), "{st}");
    let (tp2, tf2, _) = Cc::tracking_command(&s, &reference, &eps_d, None, &gains, 0.01, &mut ts2);
    let expect = Cc::control_id(&s, &tp2, &tf2);
    for (a, b) in tau.iter().zip(expect.iter()) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
    }
    // A fatal state: safe output, the integrator is left alone.
    let mut bad = q;
    bad[12] = f64::NAN;
    let mut ts3 = TrackingState {
        eps_integral: SVector::from_element(0.002),
    };
    let mut tau = [2.0; 20];
    let st = Cc::track_tick(
        &bad,
        &qd,
        &reference,
        &eps_d,
        Some(&eps_m),
        &gains,
        0.01,
        &mut ts3,
        &cfg,
        &mut tau,
    );
    assert!(
        st.is_fatal() && st.contains(Status::NON_FINITE_INPUT),
        "{st}"
    );
    assert!(tau.iter().all(|&t| t == 0.0));
    assert!(ts3.eps_integral.iter().all(|&x| x == 0.002));
}
