//! Unit tests of the simulator's parts on the fixture pairs: the run-time object mismatch equals a
//! model generated with the scaled object, the references' derivatives match finite differences,
//! the projection restores the closure, the noise is standard normal; with three arms, steps of
//! the simulator under a `track_tick` controller keep the closure.
mod closed_chain_support;

use closed_chain_support::fixtures::*;
use closed_chain_support::n_arms::{G3p, G3s};
use closed_chain_support::pairs::*;
use coopdyn_runtime::closed_chain::linalg::log_so3;
use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, Matrices, Member, Pair, TrackingState,
};
use coopdyn_runtime::model::{Inertia, PairModel};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{self, SampleOptions, XorShift64};
use coopdyn_tools::sim::trajectory::{LoadCycle, MAX_MOVES, Move, Path, min_jerk};
use coopdyn_tools::sim::{
    Noise, PlantParams, ProjectionOptions, SimConfig, Simulator, project_closure,
};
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

/// Steps of `Simulator<P, M, 3>` (1 kHz, zero-order hold, projection after every step) from a
/// closure-consistent state, a `track_tick` controller following a small lift-and-turn of the
/// object: after every step the closure holds to < 1e-9 (the layer's closure errors and the
/// reference's residual), the controller never reports anything. Returns the worst
/// `[integration drift before the projection, closure after it]`.
fn three_arm_simulation<P: Pair<M, 3>, const M: usize>(
    seed: u64,
    steps: usize,
    projection: bool,
) -> [f64; 2] {
    type Cc<P, const M: usize> = ClosedChain<P, M, 3>;
    let name = P::MODEL.name;
    let planar = P::MODEL.planar;
    let cfg = Config::DEFAULT;
    let mut rng = XorShift64::new(seed);
    let opts = SampleOptions {
        twist_scale: 0.2,
        null_scale: 0.2,
        ..SampleOptions::default()
    };
    let (q, qd) = Cc::<P, M>::random_state(&mut rng, &opts).expect("closed state");
    let s = Cc::<P, M>::state(&q, &qd, &cfg);
    let mut moves = [Move::NONE; MAX_MOVES];
    moves[0] = Move {
        t0: 0.05,
        duration: 0.2,
        dp: if planar {
            [0.02, 0.03, 0.0]
        } else {
            [0.01, -0.02, 0.03]
        },
        axis: if planar {
            [0.0, 0.0, 1.0]
        } else {
            [0.3, -0.2, 1.0]
        },
        angle: 0.05,
    };
    let path = Path::Moves {
        p0: [s.p_o[0], s.p_o[1], s.p_o[2]],
        r0: core::array::from_fn(|i| core::array::from_fn(|j| s.rot_o[(i, j)])),
        moves,
        count: 1,
    };
    let gains = Gains {
        kp: SVector::from_element(64.0),
        kd: SVector::from_element(16.0),
        k_null: 10.0,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let sim_cfg = SimConfig {
        projection: projection.then(ProjectionOptions::default),
        ..SimConfig::default()
    };
    let dt = sim_cfg.dt;
    let eps_d = P::Eps::ZERO;
    let mut tracking = TrackingState::default();
    let mut controller = |t: f64, q: &P::Joints, qd: &P::Joints, _: bool, tau: &mut P::Joints| {
        let r = path.reference::<M>(t);
        Cc::<P, M>::track_tick(
            q,
            qd,
            &r,
            &eps_d,
            None,
            &gains,
            dt,
            &mut tracking,
            &cfg,
            tau,
        )
    };
    let mut sim = Simulator::<P, M, 3>::new(q, qd, sim_cfg, PlantParams::nominal());
    let mut worst = [0.0f64; 2];
    for _ in 0..steps {
        let rep = sim.step(&mut controller);
        assert!(
            rep.control_status.is_ok() && rep.plant_status.is_ok(),
            "{name} t = {}: control {}, plant {}",
            rep.t,
            rep.control_status,
            rep.plant_status
        );
        let p = rep.projection;
        assert!(
            !projection || (p.converged && !p.failed),
            "{name} t = {}: {p:?}",
            rep.t
        );
        let c = Cc::<P, M>::state(&sim.q, &sim.qd, &cfg).tick.closure;
        let residual = reference::closure_residual(&P::MODEL, sim.q.as_flat()).unwrap();
        let after = c.position.max(c.rotation).max(c.velocity).max(residual);
        assert!(
            after < 1e-9,
            "{name} t = {}: {c:?}, reference {residual:e}",
            rep.t
        );
        worst = [
            worst[0].max(p.position_before).max(p.velocity_before),
            worst[1].max(after),
        ];
    }
    // The controller tracked: the object is near the end of the move (the initial twist error of
    // up to 0.2 decays as t e^{−8t} with these gains: ≈ 2e-3 after 0.5 s).
    let s = Cc::<P, M>::state(&sim.q, &sim.qd, &cfg);
    let e = Cc::<P, M>::pose_error(&s, &path.reference::<M>(sim.t));
    assert!(e.amax() < 5e-3, "{name}: pose error {e:?}");
    worst
}

#[test]
fn three_arm_simulation_keeps_the_closure() {
    let spatial = three_arm_simulation::<G3s<4>, 6>(41, 500, true);
    let planar = three_arm_simulation::<G3p<2>, 3>(42, 500, true);
    // The projection removes the integration drift (to rounding).
    assert!(spatial[1] < spatial[0] && planar[1] < planar[0]);
    // Without it the closure holds as well over these steps: the forward dynamics of the three
    // arms keep A q̈ + Ȧ q̇ = 0, only RK4's truncation and rounding drift.
    let spatial_free = three_arm_simulation::<G3s<4>, 6>(41, 500, false);
    let planar_free = three_arm_simulation::<G3p<2>, 3>(42, 500, false);
    eprintln!(
        "three arms, 500 steps: worst [drift in a step, closure after the step]: with projection \
         spatial {spatial:?}, planar {planar:?}; without spatial {spatial_free:?}, planar \
         {planar_free:?}"
    );
}
