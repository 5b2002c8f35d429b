//! Closed-loop simulation of a pair (SPEC.md §3): the closed-chain forward dynamics
//! ([`ClosedChain::forward_dynamics`](crate::closed_chain::ClosedChain::forward_dynamics), U eq. 48–50) integrated with classical RK4 at a fixed step
//! (1 kHz by default), with the closure restored by projection after every step
//! ([`projection`]), an optional plant mismatch ([`plant`]), and smooth references
//! ([`trajectory`]). `no_std`, fixed-size, and [`Simulator::step`] allocates nothing; the
//! recording runner ([`run`], `std`) builds on it.
//!
//! The controller is a closure `FnMut(t, &q, &q̇, sample, &mut τ) -> Status` (usually a call of
//! [`ClosedChain::track_tick`](crate::closed_chain::ClosedChain::track_tick)). With [`ControlHold::ZeroOrder`] it is called once per step, at
//! the sample instant, and its torque is held over the step — what firmware does. With
//! [`ControlHold::PerStage`] it is also called at the RK4 stages (`sample == false`), which
//! integrates the continuous-time control law: the setting in which U eq. 68–69 hold exactly.

pub mod plant;
pub mod projection;
#[cfg(feature = "std")]
pub mod run;
pub mod trajectory;

pub use plant::{Noise, PlantParams};
pub use projection::{ProjectionOptions, ProjectionReport, project_closure};

use crate::arm::Arm;
use crate::closed_chain::{ClosedChain as Cc, ClosureErrors, Config, PairConsts, Status};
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
pub struct StepReport<const N12: usize, const M: usize> {
    /// Time of the sample (start of the step, s).
    pub t: f64,
    /// The controller's status at the sample.
    pub control_status: Status,
    /// The plant's status (forward dynamics of all stages; fatal: the state was not advanced).
    pub plant_status: Status,
    /// Torque applied at the sample (controller output plus noise).
    pub tau: [f64; N12],
    /// The plant's internal-wrench parameter `ε` at the sample (forward dynamics).
    pub eps: SVector<f64, M>,
    /// The plant's object acceleration `ẍ_c` at the sample.
    pub xdd: SVector<f64, M>,
    /// Contact wrenches at the sample, motion-inducing parts `Φ_i Y` (arm 1, arm 2).
    pub wrench_motion: [SVector<f64, M>; 2],
    /// Contact wrenches at the sample, internal parts `Ψ_i ε`.
    pub wrench_internal: [SVector<f64, M>; 2],
    /// Closure errors of the state at the sample.
    pub closure: ClosureErrors,
    /// The projection after the step (errors before it are the step's integration drift).
    pub projection: ProjectionReport,
}

/// Plant evaluation at one state.
struct PlantEval<const N12: usize, const M: usize> {
    qdd: SVector<f64, N12>,
    eps: SVector<f64, M>,
    xdd: SVector<f64, M>,
    motion: [SVector<f64, M>; 2],
    internal: [SVector<f64, M>; 2],
    closure: ClosureErrors,
    status: Status,
}

/// The simulator of one pair: state `(q, q̇)`, time, plant and settings, all preallocated.
pub struct Simulator<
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
> {
    /// Joint positions (arm 1 then arm 2).
    pub q: [f64; N12],
    /// Joint velocities.
    pub qd: [f64; N12],
    /// Simulated time (s).
    pub t: f64,
    /// Steps taken.
    pub steps: u64,
    /// Settings.
    pub cfg: SimConfig,
    /// Plant parameters.
    pub plant: PlantParams<M>,
    noise: Noise,
    _pair: core::marker::PhantomData<(P, A1, A2)>,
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
> Simulator<P, A1, A2, N1, N2, N12, M, NR, K1, K2>
where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    /// New simulator at `(q, q̇)`, `t = 0`. The state should be closure-consistent (e.g. the
    /// pair's home at rest); the first step's projection corrects small violations.
    pub fn new(q: [f64; N12], qd: [f64; N12], cfg: SimConfig, plant: PlantParams<M>) -> Self {
        Simulator {
            q,
            qd,
            t: 0.0,
            steps: 0,
            cfg,
            noise: Noise::new(plant.seed),
            plant,
            _pair: core::marker::PhantomData,
        }
    }

    fn eval(
        &self,
        q: &[f64; N12],
        qd: &[f64; N12],
        tau: &[f64; N12],
        noise: &[f64; N12],
    ) -> PlantEval<N12, M> {
        let mut s = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::state(q, qd, &self.cfg.plant_cfg);
        self.plant.apply(&mut s);
        let mats = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::matrices(&s);
        let tau_v = SVector::<f64, N12>::from_fn(|i, _| tau[i] + noise[i]);
        let (qdd, eps, mut status) =
            Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::forward_dynamics(&mats, &tau_v);
        if s.status.contains(Status::NON_FINITE_INPUT) {
            status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
        let nu_dot = mats.b * qdd + mats.bdot_qd;
        let xdd = SVector::<f64, M>::from_fn(|i, _| nu_dot[i]);
        let y = s.lambda * xdd + s.y_bias;
        let d = &s.dist;
        PlantEval {
            qdd,
            eps,
            xdd,
            motion: [d.phi[0] * y, d.phi[1] * y],
            internal: [d.psi[0] * eps, d.psi[1] * eps],
            closure: s.closure,
            status,
        }
    }

    /// Advance one step of `cfg.dt`: call the controller at the sample (and at the RK4 stages
    /// with [`ControlHold::PerStage`]), integrate with RK4, project onto the closure. On a fatal
    /// plant status the state is left where it was (and the report says so).
    pub fn step<C>(&mut self, controller: &mut C) -> StepReport<N12, M>
    where
        C: FnMut(f64, &[f64; N12], &[f64; N12], bool, &mut [f64; N12]) -> Status,
    {
        let h = self.cfg.dt;
        let t = self.t;
        let mut noise = [0.0; N12];
        if self.plant.torque_noise > 0.0 {
            for n in noise.iter_mut() {
                *n = self.plant.torque_noise * self.noise.gaussian();
            }
        }
        let (q0, qd0) = (self.q, self.qd);
        let mut tau = [0.0; N12];
        let control_status = controller(t, &q0, &qd0, true, &mut tau);
        let e1 = self.eval(&q0, &qd0, &tau, &noise);
        let mut plant_status = e1.status;
        let mut report = StepReport {
            t,
            control_status,
            plant_status,
            tau: core::array::from_fn(|i| tau[i] + noise[i]),
            eps: e1.eps,
            xdd: e1.xdd,
            wrench_motion: e1.motion,
            wrench_internal: e1.internal,
            closure: e1.closure,
            projection: ProjectionReport::default(),
        };
        let per_stage = self.cfg.hold == ControlHold::PerStage;
        let mut stage = |this: &Self, dt: f64, kq: &[f64; N12], kv: &SVector<f64, N12>| {
            let q: [f64; N12] = core::array::from_fn(|i| q0[i] + dt * kq[i]);
            let qd: [f64; N12] = core::array::from_fn(|i| qd0[i] + dt * kv[i]);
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
        for i in 0..N12 {
            self.q[i] = q0[i] + h / 6.0 * (qd0[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            self.qd[i] = qd0[i] + h / 6.0 * (e1.qdd[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        if let Some(opts) = &self.cfg.projection {
            report.projection =
                project_closure::<P, A1, A2, N1, N2, N12, M>(&mut self.q, &mut self.qd, opts);
        }
        self.t = t + h;
        self.steps += 1;
        report
    }
}
