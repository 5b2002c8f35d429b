//! Scenario runner (`std`): builds the references of a named scenario from the pair's home, runs
//! the firmware-shaped loop (fixed step, preallocated state, the tick's status checked every
//! step) on a [`Simulator`], and records every sample. [`SimDyn`] is the object-safe face of it,
//! implemented for every [`ClosedChain`] instantiation, so the CLI and the tests can run any
//! compiled-in pair by name.

use super::trajectory::{LoadCycle, MAX_MOVES, Move, Path};
use super::{ControlHold, PlantParams, SimConfig, Simulator};
use crate::arm::Arm;
use crate::closed_chain::linalg::{log_so3, mat3};
use crate::closed_chain::{ClosedChain, Config, Gains, PairConsts, TrackingState};
use crate::model::PairModel;
use nalgebra::{Matrix3, SVector, Vector3};
use std::format;
use std::string::String;
use std::time::Instant;
use std::vec::Vec;

/// The object trajectory of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathKind {
    /// From the home pose: lift 0.1 m (0.5–2 s), translate (0.05, 0.1, 0) m (2–3.5 s), rotate
    /// 0.3 rad about the world axis (0.3, −0.2, 1) (3.5–5 s), minimum-jerk moves, then hold.
    /// Planar pairs: lift +0.1 m in y, translate +0.1 m in x, rotate −0.2 rad about z.
    LiftTranslateRotate,
    /// Hold the home pose.
    Hold,
    /// Swain–Morris circle (SPEC.md §4; planar pairs only): centre (0, −1.5), r = 0.2 m,
    /// orientation 0.1 sin(πt) rad, ξ = π.
    Circle,
}

/// A scenario, independent of the pair's sizes (task vectors are spatial `[f; n]` / `[x; θ]`
/// 6-vectors, restricted to the task coordinates of planar pairs).
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Name (for reports).
    pub name: String,
    /// Object trajectory.
    pub path: PathKind,
    /// Simulated time (s).
    pub duration: f64,
    /// Step (s).
    pub dt: f64,
    /// Torque hold between samples.
    pub hold: ControlHold,
    /// Pose gain (1/s², every task axis).
    pub kp: f64,
    /// Twist gain (1/s).
    pub kd: f64,
    /// Null-space velocity damping of redundant arms (1/s).
    pub k_null: f64,
    /// Squeeze level of the load cycle (N, ≥ 0; 0 with `pull` 0: ε_d = 0).
    pub squeeze: f64,
    /// Pull level of the load cycle (N, ≥ 0).
    pub pull: f64,
    /// Offset of the reference from the home object pose at t = 0: `[dp (m); rotation vector
    /// (rad)]`, world (the initial tracking error is minus this).
    pub reference_offset: [f64; 6],
    /// Object mass factor of the plant.
    pub mass_factor: f64,
    /// Object inertia factor of the plant.
    pub inertia_factor: f64,
    /// Torque noise standard deviation (N·m).
    pub torque_noise: f64,
    /// Disturbance wrench on the object `[f; n]` (world, at the CM).
    pub disturbance: [f64; 6],
    /// Noise seed.
    pub seed: u64,
}

impl Scenario {
    /// `name` with the defaults: 1 kHz zero-order hold, Kp = 64, Kd = 16 (critically damped,
    /// both poles at −8 /s), k_null = 10, nominal plant, no load, no offset.
    pub fn new(name: &str, path: PathKind, duration: f64) -> Self {
        Scenario {
            name: name.into(),
            path,
            duration,
            dt: 1e-3,
            hold: ControlHold::ZeroOrder,
            kp: 64.0,
            kd: 16.0,
            k_null: 10.0,
            squeeze: 0.0,
            pull: 0.0,
            reference_offset: [0.0; 6],
            mass_factor: 1.0,
            inertia_factor: 1.0,
            torque_noise: 0.0,
            disturbance: [0.0; 6],
            seed: 1,
        }
    }
}

/// One recorded sample (at the start of a step, on the state the controller saw). Task vectors
/// are spatial 6-vectors (zero outside the task coordinates of planar pairs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Joint positions (arm 1 then arm 2).
    pub q: Vec<f64>,
    /// Object CM position (m).
    pub p: [f64; 3],
    /// Desired CM position (m).
    pub p_d: [f64; 3],
    /// Orientation relative to the start, `log(R R_0ᵀ)` (rad, world).
    pub rot: [f64; 3],
    /// Desired orientation relative to the start, `log(R_d R_0ᵀ)` (rad, world).
    pub rot_d: [f64; 3],
    /// Pose error `[p_d − p; log(R_d Rᵀ)]`.
    pub error: [f64; 6],
    /// The plant's ε (forward dynamics) and its reference ε_d.
    pub eps: [f64; 6],
    /// ε_d.
    pub eps_d: [f64; 6],
    /// Applied joint torques (arm 1 then arm 2).
    pub tau: Vec<f64>,
    /// Contact wrench parts: `Φ_1 Y`, `Φ_2 Y` (motion-inducing), `Ψ_1 ε`, `Ψ_2 ε` (internal).
    pub wrench: [[f64; 6]; 4],
    /// Closure errors at the sample: position (m), rotation (rad), velocity.
    pub closure: [f64; 3],
    /// The step's integration drift before projection: tip-2 pose, tip-2 twist (`|·|∞`).
    pub drift: [f64; 2],
    /// Wall time of the tick (`track_tick`) at this sample (ns).
    pub tick_ns: u64,
    /// Control status bits.
    pub status: u16,
}

/// A recorded run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// Pair name.
    pub pair: String,
    /// Scenario name.
    pub scenario: String,
    /// Planar pair (task coordinates x, y, θ_z).
    pub planar: bool,
    /// Step (s).
    pub dt: f64,
    /// Joint names, arm 1 then arm 2.
    pub joints: Vec<String>,
    /// Joints of arm 1 (the first `arm1_dof` of `joints` and of each `tau`).
    pub arm1_dof: usize,
    /// Samples.
    pub samples: Vec<Sample>,
    /// Union of the control statuses seen.
    pub status_union: u16,
}

fn spatial<const M: usize>(v: &SVector<f64, M>) -> [f64; 6] {
    let e = crate::closed_chain::linalg::expand_vec::<M>(v);
    core::array::from_fn(|i| e[i])
}

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

fn exp_rv(v: &Vector3<f64>) -> Matrix3<f64> {
    let n = v.norm();
    if n > 0.0 {
        super::trajectory::axis_angle(&(v / n), n)
    } else {
        Matrix3::identity()
    }
}

/// The scenario's object path from the home object pose `(p_h, R_h)`.
pub fn scenario_path(sc: &Scenario, p_h: &Vector3<f64>, r_h: &Matrix3<f64>, planar: bool) -> Path {
    let o = &sc.reference_offset;
    let p0 = p_h + Vector3::new(o[0], o[1], o[2]);
    let r0m = exp_rv(&Vector3::new(o[3], o[4], o[5])) * r_h;
    let r0: [[f64; 3]; 3] = core::array::from_fn(|i| core::array::from_fn(|j| r0m[(i, j)]));
    let mut moves = [Move::NONE; MAX_MOVES];
    let mut count = 0;
    match sc.path {
        PathKind::Hold => {}
        PathKind::LiftTranslateRotate => {
            // Planar: turning the Swain–Morris object positively stretches arm 2 into its
            // straight-elbow singularity within 0.3 rad, so the planar rotation is −0.2 rad.
            let (lift, side, axis, angle) = if planar {
                ([0.0, 0.1, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 1.0], -0.2)
            } else {
                ([0.0, 0.0, 0.1], [0.05, 0.1, 0.0], [0.3, -0.2, 1.0], 0.3)
            };
            moves[0] = Move {
                t0: 0.5,
                duration: 1.5,
                dp: lift,
                ..Move::NONE
            };
            moves[1] = Move {
                t0: 2.0,
                duration: 1.5,
                dp: side,
                ..Move::NONE
            };
            moves[2] = Move {
                t0: 3.5,
                duration: 1.5,
                axis,
                angle,
                ..Move::NONE
            };
            count = 3;
        }
        PathKind::Circle => {
            return Path::Circle {
                centre: [0.0, -1.5],
                radius: 0.2,
                xi: core::f64::consts::PI,
                r1: 0.1,
                r0,
                z: p0[2],
            };
        }
    }
    Path::Moves {
        p0: arr3(&p0),
        r0,
        moves,
        count,
    }
}

/// The scenario's load cycle: squeeze to `−squeeze` (0.5–1.5 s), pull to `+pull` (2.5–3.5 s),
/// release (4.5–5.5 s), along the home tip-1 → tip-2 direction fixed in the object.
pub fn scenario_load(sc: &Scenario, u_world: &Vector3<f64>, r_h: &Matrix3<f64>) -> LoadCycle {
    if sc.squeeze == 0.0 && sc.pull == 0.0 {
        return LoadCycle::ZERO;
    }
    let n = u_world.norm();
    let u = if n > 1e-9 { u_world / n } else { Vector3::x() };
    let ub = r_h.transpose() * u;
    let mut steps = [(0.0, 0.0, 0.0); MAX_MOVES];
    steps[0] = (0.5, 1.0, -sc.squeeze);
    steps[1] = (2.5, 1.0, sc.squeeze + sc.pull);
    steps[2] = (4.5, 1.0, -sc.pull);
    LoadCycle {
        dir_body: arr3(&ub),
        steps,
        count: 3,
    }
}

/// Run `sc` on the pair from its home at rest; `progress` gets the completed fraction now and
/// then. Stops with an error when the tick or the plant reports a fatal status.
pub fn run_scenario<
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
>(
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Record, String> {
    type Sim<
        P,
        A1,
        A2,
        const N1: usize,
        const N2: usize,
        const N12: usize,
        const M: usize,
        const NR: usize,
        const K1: usize,
        const K2: usize,
    > = Simulator<P, A1, A2, N1, N2, N12, M, NR, K1, K2>;
    let model = &P::MODEL;
    let home = model
        .home
        .ok_or_else(|| format!("pair '{}' has no home pose in its pair.toml", model.name))?;
    if home.len() != N12 {
        return Err(format!(
            "pair '{}': home has {} entries, expected {N12}",
            model.name,
            home.len()
        ));
    }
    if sc.path == PathKind::Circle && !model.planar {
        return Err("the circle scenario is planar (SPEC.md §4)".into());
    }
    if !(sc.dt > 0.0 && sc.duration >= 0.0) {
        return Err("the scenario needs dt > 0 and a duration ≥ 0".into());
    }
    let q0: [f64; N12] = core::array::from_fn(|i| home[i]);
    let cfg = Config::DEFAULT;
    let s0 = ClosedChain::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::state(&q0, &[0.0; N12], &cfg);
    let (p_h, r_h) = (s0.p_o, s0.rot_o);
    let path = scenario_path(sc, &p_h, &r_h, model.planar);
    let load = scenario_load(sc, &(s0.arm2.tip_pos() - s0.arm1.tip_pos()), &r_h);
    let r_start = mat3(&path.reference::<M>(0.0).rot);
    let plant = PlantParams::<M> {
        mass_factor: sc.mass_factor,
        inertia_factor: sc.inertia_factor,
        disturbance: SVector::from_fn(|i, _| sc.disturbance[if M == 3 { [0, 1, 5][i] } else { i }]),
        torque_noise: sc.torque_noise,
        seed: sc.seed,
    };
    let sim_cfg = SimConfig {
        dt: sc.dt,
        hold: sc.hold,
        ..SimConfig::default()
    };
    let mut sim = Sim::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::new(q0, [0.0; N12], sim_cfg, plant);
    let gains = Gains::<M> {
        kp: SVector::repeat(sc.kp),
        kd: SVector::repeat(sc.kd),
        k_null: sc.k_null,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let mut ts = TrackingState::<M>::default();
    let n_steps = (sc.duration / sc.dt).round() as usize;
    let mut rec = Record {
        pair: model.name.into(),
        scenario: sc.name.clone(),
        planar: model.planar,
        dt: sc.dt,
        joints: model
            .arms
            .iter()
            .flat_map(|a| a.joints.iter().map(|j| j.name.into()))
            .collect(),
        arm1_dof: N1,
        samples: Vec::with_capacity(n_steps + 1),
        status_union: 0,
    };
    let mut tick_ns = 0u64;
    let dt = sc.dt;
    for k in 0..=n_steps {
        let s = ClosedChain::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::state(&sim.q, &sim.qd, &cfg);
        let t = sim.t;
        let r = path.reference::<M>(t);
        let rd = mat3(&r.rot);
        let e = ClosedChain::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::pose_error(&s, &r);
        let eps_d = load.eps::<M>(t, &rd);
        let mut ctrl =
            |t: f64, q: &[f64; N12], qd: &[f64; N12], sample: bool, tau: &mut [f64; N12]| {
                let r = path.reference::<M>(t);
                let eps_d = load.eps::<M>(t, &mat3(&r.rot));
                let start = sample.then(Instant::now);
                let st = ClosedChain::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::track_tick(
                    q, qd, &r, &eps_d, None, &gains, dt, &mut ts, &cfg, tau,
                );
                if let Some(s0) = start {
                    tick_ns = s0.elapsed().as_nanos() as u64;
                }
                st
            };
        let rep = sim.step(&mut ctrl);
        let w = |v: &SVector<f64, M>| spatial(v);
        rec.samples.push(Sample {
            t,
            q: s.arm1.q.iter().chain(s.arm2.q.iter()).copied().collect(),
            p: arr3(&s.p_o),
            p_d: r.p,
            rot: arr3(&log_so3(&(s.rot_o * r_start.transpose()))),
            rot_d: arr3(&log_so3(&(rd * r_start.transpose()))),
            error: spatial(&e),
            eps: spatial(&rep.eps),
            eps_d: spatial(&eps_d),
            tau: rep.tau.to_vec(),
            wrench: [
                w(&rep.wrench_motion[0]),
                w(&rep.wrench_motion[1]),
                w(&rep.wrench_internal[0]),
                w(&rep.wrench_internal[1]),
            ],
            closure: [
                rep.closure.position,
                rep.closure.rotation,
                rep.closure.velocity,
            ],
            drift: [
                rep.projection.position_before,
                rep.projection.velocity_before,
            ],
            tick_ns,
            status: rep.control_status.bits(),
        });
        rec.status_union |= rep.control_status.bits();
        // The firmware check: a fatal tick stops the loop.
        if rep.control_status.is_fatal() || rep.plant_status.is_fatal() {
            return Err(format!(
                "t = {t:.3} s: tick status {}, plant status {}",
                rep.control_status, rep.plant_status
            ));
        }
        if rep.projection.failed {
            return Err(format!("t = {t:.3} s: the closure projection failed"));
        }
        if k % 100 == 0 {
            progress(k as f64 / n_steps.max(1) as f64);
        }
    }
    progress(1.0);
    Ok(rec)
}

/// Object-safe scenario runner of one pair.
pub trait SimDyn: Sync {
    /// The pair.
    fn model(&self) -> &'static PairModel;
    /// [`run_scenario`] on this pair.
    fn run(&self, sc: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Record, String>;
}

impl<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
> SimDyn for ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>
where
    P: PairConsts + Sync,
    A1: Arm<N1> + Sync,
    A2: Arm<N2> + Sync,
{
    fn model(&self) -> &'static PairModel {
        P::MODEL_REF
    }
    fn run(&self, sc: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Record, String> {
        run_scenario::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(sc, progress)
    }
}

/// Result of the decoupling experiment (U §7, eq. 68–69).
#[derive(Clone, Debug)]
pub struct Decoupling {
    /// Run with ε_d = 0.
    pub zero: Record,
    /// Run with the load cycle.
    pub loaded: Record,
    /// `max_t |p_loaded − p_zero|` (m).
    pub max_position_diff: f64,
    /// `max_t |log(R_loaded R_zeroᵀ)|` (rad), from the recorded orientations.
    pub max_rotation_diff: f64,
    /// `max_t |ε − ε_d|∞` of the loaded run (N, N·m).
    pub max_eps_error: f64,
}

/// Run `sc` twice, with ε_d = 0 and with the load cycle (`squeeze`, `pull`), and compare the
/// object trajectories.
pub fn decoupling(
    sim: &dyn SimDyn,
    sc: &Scenario,
    squeeze: f64,
    pull: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<Decoupling, String> {
    let mut zero_sc = sc.clone();
    zero_sc.squeeze = 0.0;
    zero_sc.pull = 0.0;
    zero_sc.name = format!("{} (eps = 0)", sc.name);
    let mut load_sc = sc.clone();
    load_sc.squeeze = squeeze;
    load_sc.pull = pull;
    load_sc.name = format!("{} (load cycle)", sc.name);
    let zero = sim.run(&zero_sc, &mut |f| progress(0.5 * f))?;
    let loaded = sim.run(&load_sc, &mut |f| progress(0.5 + 0.5 * f))?;
    let (mut dp, mut dr, mut de) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in zero.samples.iter().zip(&loaded.samples) {
        let d = Vector3::from(b.p) - Vector3::from(a.p);
        dp = dp.max(d.norm());
        let ra = exp_rv(&Vector3::from(a.rot));
        let rb = exp_rv(&Vector3::from(b.rot));
        dr = dr.max(log_so3(&(rb * ra.transpose())).norm());
        for i in 0..6 {
            de = de.max((b.eps[i] - b.eps_d[i]).abs());
        }
    }
    Ok(Decoupling {
        zero,
        loaded,
        max_position_diff: dp,
        max_rotation_diff: dr,
        max_eps_error: de,
    })
}
