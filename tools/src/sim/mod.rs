//! Closed-loop simulation of a pair (SPEC.md §3, §5): the closed-chain forward dynamics
//! ([`ClosedChainMatrices::forward_dynamics`], U eq. 48–50) integrated with classical RK4 at a
//! fixed step (1 kHz by default), with the closure restored by projection after every step
//! ([`projection`]), an optional plant mismatch ([`plant`]), and smooth references
//! ([`trajectory`]). Fixed-size, and [`Simulator::step`] allocates nothing; the recording runner
//! ([`run`]) builds on it.
//!
//! The controller is a closure `FnMut(t, &q, &q̇, sample, &mut τ) -> Status` (usually a call of
//! [`ClosedChain::track_tick`](coopdyn_runtime::closed_chain::ClosedChain::track_tick)). With
//! [`ControlHold::ZeroOrder`] it is called once per step, at the sample instant, and its torque is
//! held over the step — what firmware does. With [`ControlHold::PerStage`] it is also called at the
//! RK4 stages (`sample == false`), which integrates the continuous-time control law: the setting in
//! which U eq. 68–69 hold exactly.

pub mod de_pascali;
pub mod moving;
pub mod moving_run;
pub mod plant;
pub mod projection;
pub mod run;
pub mod trajectory;

pub use plant::{Noise, PlantParams};
pub use projection::{ProjectionOptions, ProjectionReport, project_closure};

use coopdyn_runtime::closed_chain::flat::task_vec;
use coopdyn_runtime::closed_chain::{
    ClosedChain as Cc, ClosedChainMatrices, ClosureErrors, Config, Flat, Pair, Status,
};
use nalgebra::SVector;

/// How the controller's torque is applied between samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlHold {
    /// Computed at the sample instant and held constant over the step (firmware).
    ZeroOrder,
    /// Re-evaluated at every RK4 stage (continuous-time control law).
    PerStage,
}

/// Simulator settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Integration and control step (s); 1e-3 by default.
    pub dt: f64,
    /// Torque hold between samples.
    pub hold: ControlHold,
    /// Projection onto the closure after every step (`None`: no stabilisation).
    pub projection: Option<ProjectionOptions>,
    /// Configuration of the plant's state evaluation (closure violations are not fatal there,
    /// the plant does not invert Jacobians).
    pub plant_cfg: Config,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 1e-3,
            hold: ControlHold::ZeroOrder,
            projection: Some(ProjectionOptions::default()),
            plant_cfg: Config {
                cond_threshold: 0.0,
                closure_fatal: false,
                ..Config::DEFAULT
            },
        }
    }
}

/// What happened in one step. Quantities "at the sample" are evaluated at the start of the step,
/// on the state the controller saw.
#[derive(Clone, Copy, Debug)]
pub struct StepReport<P: Pair<M, NA>, const M: usize, const NA: usize> {
    /// Time of the sample (start of the step, s).
    pub t: f64,
    /// The controller's status at the sample.
    pub control_status: Status,
    /// The plant's status (forward dynamics of all stages; fatal: the state was not advanced).
    pub plant_status: Status,
    /// Torque applied at the sample (controller output plus noise).
    pub tau: P::Joints,
    /// The plant's internal-wrench parameters `ε` at the sample (forward dynamics).
    pub eps: P::Eps,
    /// The plant's object acceleration `ẍ_c` at the sample.
    pub xdd: SVector<f64, M>,
    /// Contact wrenches at the sample, motion-inducing parts `Φ_i Y`, arm by arm.
    pub wrench_motion: [SVector<f64, M>; NA],
    /// Contact wrenches at the sample, internal parts `Σ_k Ψ_ik ε_k`.
    pub wrench_internal: [SVector<f64, M>; NA],
    /// Closure errors of the state at the sample.
    pub closure: ClosureErrors,
    /// The projection after the step (errors before it are the step's integration drift).
    pub projection: ProjectionReport,
}

/// Plant evaluation at one state.
struct PlantEval<P: Pair<M, NA>, const M: usize, const NA: usize> {
    qdd: P::Joints,
    eps: P::Eps,
    xdd: SVector<f64, M>,
    motion: [SVector<f64, M>; NA],
    internal: [SVector<f64, M>; NA],
    closure: ClosureErrors,
    status: Status,
}

/// The simulator of one pair: state `(q, q̇)`, time, plant and settings, all preallocated.
pub struct Simulator<P: Pair<M, NA>, const M: usize, const NA: usize> {
    /// Joint positions (the arms' joints stacked).
    pub q: P::Joints,
    /// Joint velocities.
    pub qd: P::Joints,
    /// Simulated time (s).
    pub t: f64,
    /// Steps taken.
    pub steps: u64,
    /// Settings.
    pub cfg: SimConfig,
    /// Plant parameters.
    pub plant: PlantParams<M>,
    noise: Noise,
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Simulator<P, M, NA> {
    /// New simulator at `(q, q̇)`, `t = 0`. The state should be closure-consistent (e.g. the
    /// pair's home at rest); the first step's projection corrects small violations.
    pub fn new(q: P::Joints, qd: P::Joints, cfg: SimConfig, plant: PlantParams<M>) -> Self {
        Simulator {
            q,
            qd,
            t: 0.0,
            steps: 0,
            cfg,
            noise: Noise::new(plant.seed),
            plant,
        }
    }

    fn eval(
        &self,
        q: &P::Joints,
        qd: &P::Joints,
        tau: &P::Joints,
        noise: &P::Joints,
    ) -> PlantEval<P, M, NA> {
        let mut s = Cc::<P, M, NA>::state(q, qd, &self.cfg.plant_cfg);
        self.plant.apply(&mut s);
        let mats = Cc::<P, M, NA>::matrices(&s);
        let tau_v = P::Joints::from_fn(|i| tau.at(i) + noise.at(i));
        let (qdd, eps, mut status) = mats.forward_dynamics(&tau_v);
        if s.status().contains(Status::NON_FINITE_INPUT) {
            status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
        // ẍ_c: the object rows of ν̇ = B q̈ + Ḃ q̇.
        let v = mats.view();
        let xdd = SVector::<f64, M>::from_fn(|r, _| {
            let bq: f64 = (0..v.b.cols).map(|c| v.b.at(r, c) * qdd.at(c)).sum();
            bq + v.bdot_qd.get(r).copied().unwrap_or(0.0)
        });
        let y = s.lambda * xdd + s.y_bias;
        let d = &s.dist;
        let e: [SVector<f64, M>; NA] =
            core::array::from_fn(|k| task_vec::<M>(eps.as_flat(), M * k.saturating_sub(1)));
        PlantEval {
            qdd,
            eps,
            xdd,
            motion: core::array::from_fn(|i| d.phi[i] * y),
            internal: core::array::from_fn(|i| {
                (1..NA).fold(SVector::zeros(), |acc, k| acc + d.psi[i][k] * e[k])
            }),
            closure: s.tick.closure,
            status,
        }
    }

    /// Advance one step of `cfg.dt`: call the controller at the sample (and at the RK4 stages
    /// with [`ControlHold::PerStage`]), integrate with RK4, project onto the closure. On a fatal
    /// plant status the state is left where it was (and the report says so).
    pub fn step<C>(&mut self, controller: &mut C) -> StepReport<P, M, NA>
    where
        C: FnMut(f64, &P::Joints, &P::Joints, bool, &mut P::Joints) -> Status,
    {
        let h = self.cfg.dt;
        let t = self.t;
        let mut noise = P::Joints::ZERO;
        if self.plant.torque_noise > 0.0 {
            for n in noise.as_flat_mut() {
                *n = self.plant.torque_noise * self.noise.gaussian();
            }
        }
        let (q0, qd0) = (self.q, self.qd);
        let mut tau = P::Joints::ZERO;
        let control_status = controller(t, &q0, &qd0, true, &mut tau);
        let e1 = self.eval(&q0, &qd0, &tau, &noise);
        let mut plant_status = e1.status;
        let mut report = StepReport {
            t,
            control_status,
            plant_status,
            tau: P::Joints::from_fn(|i| tau.at(i) + noise.at(i)),
            eps: e1.eps,
            xdd: e1.xdd,
            wrench_motion: e1.motion,
            wrench_internal: e1.internal,
            closure: e1.closure,
            projection: ProjectionReport::default(),
        };
        let per_stage = self.cfg.hold == ControlHold::PerStage;
        let mut stage = |this: &Self, dt: f64, kq: &P::Joints, kv: &P::Joints| {
            let q = P::Joints::from_fn(|i| q0.at(i) + dt * kq.at(i));
            let qd = P::Joints::from_fn(|i| qd0.at(i) + dt * kv.at(i));
            let mut tau_s = tau;
            if per_stage {
                let _ = controller(t + dt, &q, &qd, false, &mut tau_s);
            }
            let e = this.eval(&q, &qd, &tau_s, &noise);
            (qd, e.qdd, e.status)
        };
        let (k2q, k2v, s2) = stage(self, 0.5 * h, &qd0, &e1.qdd);
        let (k3q, k3v, s3) = stage(self, 0.5 * h, &k2q, &k2v);
        let (k4q, k4v, s4) = stage(self, h, &k3q, &k3v);
        plant_status |= s2 | s3 | s4;
        report.plant_status = plant_status;
        if plant_status.is_fatal() {
            return report;
        }
        self.q = P::Joints::from_fn(|i| {
            q0.at(i) + h / 6.0 * (qd0.at(i) + 2.0 * k2q.at(i) + 2.0 * k3q.at(i) + k4q.at(i))
        });
        self.qd = P::Joints::from_fn(|i| {
            qd0.at(i) + h / 6.0 * (e1.qdd.at(i) + 2.0 * k2v.at(i) + 2.0 * k3v.at(i) + k4v.at(i))
        });
        if let Some(opts) = &self.cfg.projection {
            report.projection = project_closure::<P, M, NA>(&mut self.q, &mut self.qd, opts);
        }
        self.t = t + h;
        self.steps += 1;
        report
    }
}
