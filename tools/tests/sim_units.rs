//! Unit tests of the simulator's parts on the fixture pairs: the run-time object mismatch equals a
//! model generated with the scaled object, the references' derivatives match finite differences,
//! the projection restores the closure, the noise is standard normal.
mod closed_chain_support;

use closed_chain_support::fixtures::*;
use closed_chain_support::pairs::*;
use coopdyn_runtime::closed_chain::linalg::log_so3;
use coopdyn_runtime::closed_chain::{ClosedChain, Config, Matrices, Member, Pair};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_runtime::model::{Inertia, PairModel};
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use coopdyn_tools::sim::trajectory::{LoadCycle, Move, Path, min_jerk};
use coopdyn_tools::sim::{Noise, PlantParams, ProjectionOptions, project_closure};
use nalgebra::SVector;

const MF: f64 = 1.1;
const IF: f64 = 0.8;

const fn scaled(o: Inertia) -> Inertia {
    let i = o.inertia;
    Inertia {
        mass: o.mass * MF,
        com: o.com,
        inertia: [
            [i[0][0] * IF, i[0][1] * IF, i[0][2] * IF],
            [i[1][0] * IF, i[1][1] * IF, i[1][2] * IF],
            [i[2][0] * IF, i[2][1] * IF, i[2][2] * IF],
        ],
    }
}

/// The 6R + 6R fixture with the object scaled in its constants.
struct Heavy;
impl Pair<6, 2> for Heavy {
    const MODEL: PairModel = PairModel {
        object: scaled(<P66<3> as Pair<6, 2>>::MODEL.object),
        ..<P66<3> as Pair<6, 2>>::MODEL
    };
    type Arms = (Member<Arm6A, 6, 0>, Member<Arm6B, 6, 0>);
    type Joints = [f64; 12];
    type Nu = SVector<f64, 6>;
    type Eps = SVector<f64, 6>;
    type Matrices = Matrices<12, 6, 6>;
}
type CcHeavy = ClosedChain<Heavy, 6, 2>;

#[test]
fn run_time_mismatch_equals_scaled_constants() {
    let mut rng = XorShift64::new(9);
    let cfg = Config::DEFAULT;
    let plant = PlantParams::<6> {
        mass_factor: MF,
        inertia_factor: IF,
        ..PlantParams::nominal()
    };
    for _ in 0..20 {
        let (q, qd) = Cc66::<3>::random_state(&mut rng, &SampleOptions::default()).unwrap();
        let mut s = Cc66::<3>::state(&q, &qd, &cfg);
        plant.apply(&mut s);
        let m = Cc66::<3>::matrices(&s);
        let mh = CcHeavy::matrices(&CcHeavy::state(&q, &qd, &cfg));
        let tau: [f64; 12] = core::array::from_fn(|i| (i as f64 - 5.0) * 0.7);
        let (qdd, eps, st) = Cc66::<3>::forward_dynamics(&m, &tau);
        let (qddh, epsh, sth) = CcHeavy::forward_dynamics(&mh, &tau);
        assert!(st.is_ok() && sth.is_ok());
        let rel = |a: f64, b: f64| (a - b).abs() / (1.0 + b.abs());
        assert!((m.d - mh.d).amax() < 1e-12 * mh.d.amax());
        assert!((m.hv - mh.hv).amax() < 1e-12 * (1.0 + mh.hv.amax()));
        assert!((m.hm_qd - mh.hm_qd).amax() < 1e-12 * (1.0 + mh.hm_qd.amax()));
        for i in 0..12 {
            assert!(rel(qdd[i], qddh[i]) < 1e-10, "qdd {i}");
        }
        for i in 0..6 {
            assert!(rel(eps[i], epsh[i]) < 1e-10, "eps {i}");
        }
    }
}

#[test]
fn disturbance_enters_the_object_equation() {
    // With arms at rest and a pure force w on the object, Y = L f_c = Λẍ + y_bias − w.
    let cfg = Config::DEFAULT;
    let q = HOME_66;
    let w = SVector::<f64, 6>::new(3.0, -2.0, 5.0, 0.3, 0.1, -0.2);
    let plant = PlantParams::<6> {
        disturbance: w,
        ..PlantParams::nominal()
    };
    let mut s = Cc66::<1>::state(&q, &[0.0; 12], &cfg);
    let nominal = s.y_bias;
    plant.apply(&mut s);
    assert!((s.y_bias - (nominal - w)).amax() < 1e-15);
}

#[test]
fn references_have_consistent_derivatives() {
    // min-jerk: s(0) = 0, s(1) = 1, derivatives vs central differences.
    let h = 1e-5;
    for &t in &[0.1, 0.37, 0.5, 0.81, 0.99] {
        let [s, sd, sdd] = min_jerk(t, 0.0, 1.0);
        let [sp, sdp, _] = min_jerk(t + h, 0.0, 1.0);
        let [sm, sdm, _] = min_jerk(t - h, 0.0, 1.0);
        assert!(((sp - sm) / (2.0 * h) - sd).abs() < 1e-8);
        assert!(((sdp - sdm) / (2.0 * h) - sdd).abs() < 1e-6);
        assert!((0.0..=1.0).contains(&s));
    }
    assert_eq!(min_jerk(-1.0, 0.0, 1.0), [0.0; 3]);
    assert_eq!(min_jerk(2.0, 0.0, 1.0), [1.0, 0.0, 0.0]);
    let mut moves = [Move::NONE; 6];
    moves[0] = Move {
        t0: 0.0,
        duration: 1.0,
        dp: [0.1, 0.0, 0.2],
        axis: [1.0, 0.0, 0.0],
        angle: 0.4,
    };
    moves[1] = Move {
        t0: 0.5,
        duration: 1.0,
        dp: [0.0, -0.1, 0.0],
        axis: [0.2, 1.0, 0.3],
        angle: -0.3,
    };
    let path = Path::Moves {
        p0: [0.1, 0.2, 0.3],
        r0: I3,
        moves,
        count: 2,
    };
    let circle = Path::Circle {
        centre: [0.0, -1.5],
        radius: 0.2,
        xi: std::f64::consts::PI,
        r1: 0.1,
        r0: I3,
        z: 0.0,
    };
    for p in [path, circle] {
        for &t in &[0.3, 0.7, 1.2] {
            let (a, b, c) = (p.sample(t - h), p.sample(t), p.sample(t + h));
            let v = (c.p - a.p) / (2.0 * h);
            let w = log_so3(&(c.rot * a.rot.transpose())) / (2.0 * h);
            for i in 0..3 {
                assert!((v[i] - b.twist[i]).abs() < 1e-8, "v {i} at {t}");
                assert!((w[i] - b.twist[3 + i]).abs() < 1e-8, "w {i} at {t}");
                let acc = (c.twist[i] - a.twist[i]) / (2.0 * h);
                let alpha = (c.twist[3 + i] - a.twist[3 + i]) / (2.0 * h);
                assert!((acc - b.accel[i]).abs() < 1e-6, "a {i} at {t}");
                assert!((alpha - b.accel[3 + i]).abs() < 1e-6, "alpha {i} at {t}");
            }
        }
    }
    let mut load = LoadCycle::ZERO;
    load.steps[0] = (0.0, 1.0, -20.0);
    load.steps[1] = (2.0, 1.0, 30.0);
    load.count = 2;
    assert_eq!(load.level(1.5), -20.0);
    assert_eq!(load.level(3.5), 10.0);
}

#[test]
fn projection_restores_the_closure() {
    let mut rng = XorShift64::new(21);
    let cfg = Config::DEFAULT;
    let opts = ProjectionOptions::default();
    for _ in 0..20 {
        let (q, qd) = Cc77::<1>::random_state(&mut rng, &SampleOptions::default()).unwrap();
        let (mut qp, mut qdp) = (q, qd);
        for i in 0..14 {
            qp[i] += 1e-4 * (i as f64 - 6.5) / 7.0;
            qdp[i] += 1e-3 * ((i * 7) % 5) as f64;
        }
        let before = Cc77::<1>::state(&qp, &qdp, &cfg).tick.closure;
        let rep = project_closure::<P77<1>, 6, 2>(&mut qp, &mut qdp, &opts);
        let after = Cc77::<1>::state(&qp, &qdp, &cfg).tick.closure;
        assert!(rep.converged && !rep.failed, "{rep:?}");
        assert!(before.position > 1e-6 && before.velocity > 1e-5);
        assert!(
            after.position < 1e-13 && after.rotation < 1e-13 && after.velocity < 1e-12,
            "{after:?}"
        );
        // Arm 1 untouched.
        assert_eq!(
            &qp[..7],
            &core::array::from_fn::<f64, 7, _>(|i| q[i] + 1e-4 * (i as f64 - 6.5) / 7.0)
        );
    }
}

#[test]
fn noise_is_standard_normal() {
    let mut n = Noise::new(3);
    let k = 200_000;
    let xs: Vec<f64> = (0..k).map(|_| n.gaussian()).collect();
    let mean = xs.iter().sum::<f64>() / k as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / k as f64;
    // 5 standard errors.
    assert!(mean.abs() < 5.0 / (k as f64).sqrt(), "{mean}");
    assert!((var - 1.0).abs() < 5.0 * (2.0 / k as f64).sqrt(), "{var}");
    let mut m = Noise::new(3);
    assert_eq!(m.gaussian(), xs[0]);
}
