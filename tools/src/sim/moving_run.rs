//! A scenario on a pair with a moving base ([`run_moving_scenario`]): the object path and load
//! cycle of [`run`](super::run) from the home pose with the base at its `[base] pose`, at rest;
//! the firmware loop [`MovingChain::track_tick`] at every sample (a free-flying base held at its
//! start pose by the base's own PD law, S eq. 60); the samples of [`Record`] plus the base's
//! motion, its applied and interaction wrenches and the total momentum.

use super::moving::MovingSimulator;
use super::run::{
    Record, Sample, Scenario, arr3, check_path, scenario_load, scenario_path, spatial,
};
use coopdyn_runtime::closed_chain::linalg::{expand_vec, log_so3, mat3};
use coopdyn_runtime::closed_chain::moving_base::{
    BaseCommand, BaseKind, BaseState, MovingChain, MovingPair,
};
use coopdyn_runtime::closed_chain::{
    ArmSet, ClosedChain, Config, Flat, Gains, ObjectReference, TrackingState,
};
use nalgebra::{SVector, Vector3};
use std::time::Instant;

/// The base at one sample (world).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BaseSample {
    /// Position of the base CM (m).
    pub p: [f64; 3],
    /// Orientation relative to the start, `log(R_b R_b0ᵀ)` (rad).
    pub rot: [f64; 3],
    /// Twist `[v; ω]` (spatial, zero outside the task entries of planar pairs).
    pub twist: [f64; 6],
    /// Applied base wrench `f_b` (the thrust; zero unless free-flying).
    pub f_b: [f64; 6],
    /// Wrench the arms exert on the base body, about its CM.
    pub interaction: [f64; 6],
    /// Total momentum `[p; L]` of base, arms and object about the world origin.
    pub momentum: [f64; 6],
}

/// A recorded run on a moving base.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MovingRecord {
    /// The object, the arms, the closure, as for a fixed pair.
    pub record: Record,
    /// How the base moved (`"fixed"`, `"free_floating"`, `"free_flying"`).
    pub base_kind: String,
    /// The base, sample by sample.
    pub base: Vec<BaseSample>,
    /// `max |R_bᵀR_b − I|∞` over the run.
    pub rotation_drift: f64,
    /// Why the run stopped before the scenario's end (a fatal tick or plant status, e.g. an arm
    /// stretched into a singularity; the samples up to there are kept), `None` when it ran through.
    pub stopped: Option<String>,
}

impl MovingRecord {
    /// `max_t |P(t) − P(0)|∞` and `max_t |L(t) − L(0)|∞` (linear, angular).
    pub fn momentum_drift(&self) -> (f64, f64) {
        let Some(first) = self.base.first() else {
            return (0.0, 0.0);
        };
        let (mut lin, mut ang) = (0.0f64, 0.0f64);
        for b in &self.base {
            for i in 0..3 {
                lin = lin.max((b.momentum[i] - first.momentum[i]).abs());
                ang = ang.max((b.momentum[3 + i] - first.momentum[3 + i]).abs());
            }
        }
        (lin, ang)
    }
}

/// Run `sc` on moving pair `P` with its base moving as `kind`, from the home pose with the base
/// at `[base] pose`, at rest. A fatal tick or plant status ends the run early
/// ([`MovingRecord::stopped`]).
pub fn run_moving_scenario<P: MovingPair<M, NA>, const M: usize, const NA: usize>(
    sc: &Scenario,
    kind: BaseKind,
    progress: &mut dyn FnMut(f64),
) -> Result<MovingRecord, String> {
    type Mc<P, const M: usize, const NA: usize> = MovingChain<P, M, NA>;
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
    let pose = P::BASE.pose;
    let base0 = BaseState::<M> {
        p: pose.xyz,
        rot: pose.rot,
        twist: SVector::zeros(),
    };
    let cfg = Config::DEFAULT;
    let s0 = Mc::<P, M, NA>::state(&q0, &P::Joints::ZERO, &base0, kind, &cfg);
    let (p_h, r_h) = (s0.state.p_o, s0.state.rot_o);
    let path = scenario_path(sc, &p_h, &r_h, model.planar);
    let tips = <P::Arms as ArmSet<M, NA>>::tips(&s0.state.tick.arms);
    let dirs: Vec<Vector3<f64>> = tips[1..]
        .iter()
        .map(|t| Vector3::from(t.p) - Vector3::from(tips[0].p))
        .collect();
    let load = scenario_load(sc, &dirs, &r_h);
    let r_start = mat3(&path.reference::<M>(0.0).rot);
    let rb_start = mat3(&base0.rot);
    let mut sim = MovingSimulator::<P, M, NA>::new(q0, P::Joints::ZERO, base0, kind, sc.dt);
    let gains = Gains::<M> {
        kp: SVector::repeat(sc.kp),
        kd: SVector::repeat(sc.kd),
        k_null: sc.k_null,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let base_command = BaseCommand {
        reference: ObjectReference {
            p: base0.p,
            rot: base0.rot,
            twist: SVector::zeros(),
            accel: SVector::zeros(),
        },
        gains,
    };
    let mut ts = TrackingState::<P::Eps>::default();
    let n_steps = (sc.duration / sc.dt).round() as usize;
    let mut rec = MovingRecord {
        record: Record::start::<P, M, NA>(sc, n_steps),
        base_kind: kind.name().into(),
        base: Vec::with_capacity(n_steps + 1),
        rotation_drift: 0.0,
        stopped: None,
    };
    let dt = sc.dt;
    let mut tick_ns = 0u64;
    for k in 0..=n_steps {
        let s = Mc::<P, M, NA>::state(&sim.q, &sim.qd, &sim.base, kind, &cfg);
        let st = &s.state;
        let (q_now, base_now) = (sim.q.as_flat().to_vec(), sim.base);
        let t = sim.t;
        let r = path.reference::<M>(t);
        let rd = mat3(&r.rot);
        let e = ClosedChain::<P, M, NA>::pose_error(st, &r);
        let eps_d: P::Eps = load.eps::<P::Eps, M>(t, &rd);
        let mut ctrl = |t: f64,
                        q: &P::Joints,
                        qd: &P::Joints,
                        b: &BaseState<M>,
                        tau: &mut P::Joints,
                        f_b: &mut SVector<f64, M>| {
            let r = path.reference::<M>(t);
            let eps_d: P::Eps = load.eps::<P::Eps, M>(t, &mat3(&r.rot));
            let start = Instant::now();
            let st = Mc::<P, M, NA>::track_tick(
                q,
                qd,
                b,
                kind,
                &r,
                &base_command,
                &eps_d,
                &gains,
                dt,
                &mut ts,
                &cfg,
                tau,
                f_b,
            );
            tick_ns = start.elapsed().as_nanos() as u64;
            st
        };
        let rep = sim.step(&mut ctrl);
        rec.record.samples.push(Sample::of_step(
            t, q_now, st, &r, &r_start, &e, &eps_d, &rep.chain, tick_ns,
        ));
        let tw = expand_vec(&base_now.twist);
        rec.base.push(BaseSample {
            p: base_now.p,
            rot: arr3(&log_so3(&(mat3(&base_now.rot) * rb_start.transpose()))),
            twist: core::array::from_fn(|i| tw[i]),
            f_b: spatial(&rep.f_b),
            interaction: spatial(&rep.base_interaction),
            momentum: rep.momentum,
        });
        rec.record.status_union |= rep.chain.control_status.bits();
        rec.rotation_drift = rec.rotation_drift.max(sim.rotation_drift());
        if rep.chain.control_status.is_fatal() || rep.chain.plant_status.is_fatal() {
            let b = rec.base.last().map(|b| (b.p, b.rot)).unwrap_or_default();
            rec.stopped = Some(format!(
                "t = {t:.3} s: tick status {}, plant status {} (base at {:.4?} m, turned {:.4?} rad)",
                rep.chain.control_status, rep.chain.plant_status, b.0, b.1
            ));
            break;
        }
        if rep.chain.projection.failed {
            rec.stopped = Some(format!("t = {t:.3} s: the closure projection failed"));
            break;
        }
        if k % 100 == 0 {
            progress(k as f64 / n_steps.max(1) as f64);
        }
    }
    progress(1.0);
    Ok(rec)
}
