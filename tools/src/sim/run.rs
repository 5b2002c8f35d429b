//! Scenario runner (`std`): builds the references of a named scenario from the pair's home, runs
//! the firmware-shaped loop (fixed step, preallocated state, the tick's status checked every
//! step) on a [`Simulator`], and records every sample. [`SimDyn`] is the object-safe face of it
//! (the registry's entries implement it), so the CLI and the tests can run any compiled-in pair by
//! name.

use super::StepReport;
use super::trajectory::{LoadCycle, MAX_MOVES, Move, Path};
use super::{ControlHold, PlantParams, SimConfig, Simulator};
use coopdyn_runtime::closed_chain::linalg::{expand_vec, log_so3, mat3};
use coopdyn_runtime::closed_chain::{
    ArmSet, ClosedChain, Config, Flat, Gains, MAX_ARMS, ObjectReference, Pair, State, TrackingState,
};
use coopdyn_runtime::model::PairModel;
use nalgebra::{Matrix3, SVector, Vector3};
use std::time::Instant;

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
    /// Swain–Morris augmented Egeland–Sagli (SPEC.md §4; planar pairs only): arm 1's tip at
    /// `(0.5 + 0.1 t, h + 0.05 sin 2πt)`, its last link at `−π − r sin 2πt`, `h` stepping from
    /// −√3 to −√3 + 0.2 m at t = 4 s; the object 0.5 m beyond the tip. `r` = 0.05 rad, not the
    /// paper's 0.2 (which leaves the arms' workspace, see `scenario_path`).
    EgelandSagli,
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
    /// Joint positions (the arms' joints stacked).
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
    /// The plant's ε (forward dynamics), one spatial 6-vector per block (arm k + 1 against arm 1).
    pub eps: Vec<[f64; 6]>,
    /// ε_d, likewise.
    pub eps_d: Vec<[f64; 6]>,
    /// Applied joint torques (the arms' joints stacked).
    pub tau: Vec<f64>,
    /// Contact wrench parts per arm: `Φ_i Y` (motion-inducing).
    pub wrench_motion: Vec<[f64; 6]>,
    /// Contact wrench parts per arm: `Σ_k Ψ_ik ε_k` (internal).
    pub wrench_internal: Vec<[f64; 6]>,
    /// Closure errors at the sample: position (m), rotation (rad), velocity.
    pub closure: [f64; 3],
    /// The step's integration drift before projection: tip pose, tip twist (`|·|∞`, worst arm).
    pub drift: [f64; 2],
    /// Wall time of the tick (`track_tick`) at this sample (ns).
    pub tick_ns: u64,
    /// Control status bits.
    pub status: u64,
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
    /// Joint names, the arms' joints stacked.
    pub joints: Vec<String>,
    /// Joints per arm (`joints` and each `tau` hold arm 1's first, then arm 2's, …).
    pub arm_dofs: Vec<usize>,
    /// Samples.
    pub samples: Vec<Sample>,
    /// Union of the control statuses seen.
    pub status_union: u64,
}

impl Record {
    /// An empty record of scenario `sc` on pair `P` (room for `n_steps + 1` samples).
    pub(crate) fn start<P: Pair<M, NA>, const M: usize, const NA: usize>(
        sc: &Scenario,
        n_steps: usize,
    ) -> Record {
        let model = &P::MODEL;
        Record {
            pair: model.name.into(),
            scenario: sc.name.clone(),
            planar: model.planar,
            dt: sc.dt,
            joints: model
                .arms
                .iter()
                .flat_map(|a| a.joints.iter().map(|j| j.name.into()))
                .collect(),
            arm_dofs: <P::Arms as ArmSet<M, NA>>::DOFS.to_vec(),
            samples: Vec::with_capacity(n_steps + 1),
            status_union: 0,
        }
    }
}

impl Sample {
    /// The sample at time `t` of a closed-loop run, fixed or moving base: joint positions `q`,
    /// the object's pose in `state` against the reference `r` (orientations relative to the
    /// start reference's `r_start`), the tracking error `e`, the commanded `eps_d`, and what the
    /// plant's step `rep` reports.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn of_step<P: Pair<M, NA>, const M: usize, const NA: usize>(
        t: f64,
        q: Vec<f64>,
        state: &State<P, M, NA>,
        r: &ObjectReference<M>,
        r_start: &Matrix3<f64>,
        e: &SVector<f64, M>,
        eps_d: &P::Eps,
        rep: &StepReport<P, M, NA>,
        tick_ns: u64,
    ) -> Sample {
        Sample {
            t,
            q,
            p: arr3(&state.p_o),
            p_d: r.p,
            rot: arr3(&log_so3(&(state.rot_o * r_start.transpose()))),
            rot_d: arr3(&log_so3(&(mat3(&r.rot) * r_start.transpose()))),
            error: spatial(e),
            eps: spatial_blocks::<M>(rep.eps.as_flat()),
            eps_d: spatial_blocks::<M>(eps_d.as_flat()),
            tau: rep.tau.as_flat().to_vec(),
            wrench_motion: rep.wrench_motion.iter().map(spatial).collect(),
            wrench_internal: rep.wrench_internal.iter().map(spatial).collect(),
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
        }
    }
}

pub(crate) fn spatial<const M: usize>(v: &SVector<f64, M>) -> [f64; 6] {
    let e = expand_vec::<M>(v);
    core::array::from_fn(|i| e[i])
}

/// The blocks of an `ε`-sized vector as spatial 6-vectors.
pub(crate) fn spatial_blocks<const M: usize>(v: &[f64]) -> Vec<[f64; 6]> {
    v.chunks(M)
        .map(|b| spatial::<M>(&SVector::from_fn(|i, _| b.get(i).copied().unwrap_or(0.0))))
        .collect()
}

pub(crate) fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

pub(crate) fn exp_rv(v: &Vector3<f64>) -> Matrix3<f64> {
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
        PathKind::EgelandSagli => {
            // The paper's orientation amplitude r = 0.2 rad takes the path out of the arms' reach
            // (with 1 m links arm 1's wrist would have to be 2.22 m from its base at t ≈ 0.6 s and
            // 3.75 s; it stretches into its straight-elbow singularity at 0.54 s in simulation):
            // r = 0.05 rad keeps every wrist within 1.92 m (README, "Moving bases").
            let h0 = -(3.0f64.sqrt());
            return Path::EgelandSagli {
                x0: 0.5,
                vx: 0.1,
                a: 0.05,
                r: 0.05,
                xi: 2.0 * core::f64::consts::PI,
                h: [h0, h0 + 0.2],
                t_switch: 4.0,
                l_e: 0.5,
                r0,
                z: p0[2],
            };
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
/// release (4.5–5.5 s), block k along the home direction from tip 1 to tip k + 1 (`u_world[k]`),
/// fixed in the object.
pub fn scenario_load(sc: &Scenario, u_world: &[Vector3<f64>], r_h: &Matrix3<f64>) -> LoadCycle {
    if sc.squeeze == 0.0 && sc.pull == 0.0 {
        return LoadCycle::ZERO;
    }
    let mut dirs_body = [[1.0, 0.0, 0.0]; MAX_ARMS - 1];
    for (d, u_world) in dirs_body.iter_mut().zip(u_world) {
        let n = u_world.norm();
        let u = if n > 1e-9 { u_world / n } else { Vector3::x() };
        *d = arr3(&(r_h.transpose() * u));
    }
    let mut steps = [(0.0, 0.0, 0.0); MAX_MOVES];
    steps[0] = (0.5, 1.0, -sc.squeeze);
    steps[1] = (2.5, 1.0, sc.squeeze + sc.pull);
    steps[2] = (4.5, 1.0, -sc.pull);
    LoadCycle {
        dirs_body,
        blocks: u_world.len().min(MAX_ARMS - 1),
        steps,
        count: 3,
    }
}

/// The Swain–Morris paths are for planar pairs.
pub(crate) fn check_path(sc: &Scenario, planar: bool) -> Result<(), String> {
    match sc.path {
        PathKind::Circle | PathKind::EgelandSagli if !planar => Err(format!(
            "the {} scenario is for planar pairs (SPEC.md §4)",
            sc.name
        )),
        _ => Ok(()),
    }
}

/// Run `sc` on the pair from its home at rest; `progress` gets the completed fraction now and
/// then. Stops with an error when the tick or the plant reports a fatal status.
pub fn run_scenario<P: Pair<M, NA>, const M: usize, const NA: usize>(
    sc: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Record, String> {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let model = &P::MODEL;
    let n = <P::Joints as Flat>::LEN;
    let home = model
        .home
        .ok_or_else(|| format!("pair '{}' has no home pose in its pair.toml", model.name))?;
    if home.len() != n {
        return Err(format!(
            "pair '{}': home has {} entries, expected {n}",
            model.name,
            home.len()
        ));
    }
    check_path(sc, model.planar)?;
    if !(sc.dt > 0.0 && sc.duration >= 0.0) {
        return Err("the scenario needs dt > 0 and a duration ≥ 0".into());
    }
    let q0 = P::Joints::from_fn(|i| home[i]);
    let cfg = Config::DEFAULT;
    let s0 = Cc::<P, M, NA>::state(&q0, &P::Joints::ZERO, &cfg);
    let (p_h, r_h) = (s0.p_o, s0.rot_o);
    let path = scenario_path(sc, &p_h, &r_h, model.planar);
    let tips = <P::Arms as ArmSet<M, NA>>::tips(&s0.tick.arms);
    let dirs: Vec<Vector3<f64>> = tips[1..]
        .iter()
        .map(|t| Vector3::from(t.p) - Vector3::from(tips[0].p))
        .collect();
    let load = scenario_load(sc, &dirs, &r_h);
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
    let mut sim = Simulator::<P, M, NA>::new(q0, P::Joints::ZERO, sim_cfg, plant);
    let gains = Gains::<M> {
        kp: SVector::repeat(sc.kp),
        kd: SVector::repeat(sc.kd),
        k_null: sc.k_null,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let mut ts = TrackingState::<P::Eps>::default();
    let n_steps = (sc.duration / sc.dt).round() as usize;
    let mut rec = Record::start::<P, M, NA>(sc, n_steps);
    let mut tick_ns = 0u64;
    let dt = sc.dt;
    for k in 0..=n_steps {
        let s = Cc::<P, M, NA>::state(&sim.q, &sim.qd, &cfg);
        let q_now = sim.q.as_flat().to_vec();
        let t = sim.t;
        let r = path.reference::<M>(t);
        let rd = mat3(&r.rot);
        let e = Cc::<P, M, NA>::pose_error(&s, &r);
        let eps_d: P::Eps = load.eps::<P::Eps, M>(t, &rd);
        let mut ctrl =
            |t: f64, q: &P::Joints, qd: &P::Joints, sample: bool, tau: &mut P::Joints| {
                let r = path.reference::<M>(t);
                let eps_d: P::Eps = load.eps::<P::Eps, M>(t, &mat3(&r.rot));
                let start = sample.then(Instant::now);
                let st = Cc::<P, M, NA>::track_tick(
                    q, qd, &r, &eps_d, None, &gains, dt, &mut ts, &cfg, tau,
                );
                if let Some(s0) = start {
                    tick_ns = s0.elapsed().as_nanos() as u64;
                }
                st
            };
        let rep = sim.step(&mut ctrl);
        rec.samples.push(Sample::of_step(
            t, q_now, &s, &r, &r_start, &e, &eps_d, &rep, tick_ns,
        ));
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

/// Object-safe scenario runner of one pair (the registry's entries implement it).
pub trait SimDyn: Sync {
    /// The pair.
    fn model(&self) -> &'static PairModel;
    /// [`run_scenario`] on this pair.
    fn run(&self, sc: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Record, String>;
    /// De Pascali's experiment on this pair's arms ([`super::de_pascali::run_arms`]).
    fn run_de_pascali(
        &self,
        sc: &super::de_pascali::DpScenario,
        gains: &coopdyn_runtime::closed_chain::ImpedanceGains,
    ) -> Result<super::de_pascali::DpRecord, String>;
    /// The decoupled law on the same experiment ([`super::de_pascali::run_arms_decoupled`]).
    fn run_de_pascali_decoupled(
        &self,
        sc: &super::de_pascali::DpScenario,
    ) -> Result<(f64, super::de_pascali::DpRecord), String>;
    /// [`super::moving_run::run_moving_scenario`] on a pair with a moving base, the base moving
    /// as `kind` (`None`: the pair.toml's kind). A fixed pair refuses.
    fn run_moving(
        &self,
        _sc: &Scenario,
        _kind: Option<coopdyn_runtime::model::BaseKind>,
        _progress: &mut dyn FnMut(f64),
    ) -> Result<super::moving_run::MovingRecord, String> {
        Err(format!(
            "pair {} has no moving base (a [base] table of kind free_floating or free_flying): --base does not apply",
            self.model().name
        ))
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
        for (e, e_d) in b.eps.iter().zip(&b.eps_d) {
            for i in 0..6 {
                de = de.max((e[i] - e_d[i]).abs());
            }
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
