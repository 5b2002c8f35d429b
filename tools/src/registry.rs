//! One registry entry per compiled-in pair: everything the CLI (`eval`, `simulate`, `bench`), the
//! tests and the benches find of a pair by name, behind one object-safe trait ([`PairEntry`]).
//! Generated code (`coopdyn_generated::PAIRS`, with its `std` feature) lists an [`Entry`] for
//! every pair it emitted, including those added through `COOPDYN_PAIR`.
//!
//! Everything behind the trait is monomorphised per pair: the only dynamic dispatch is the one
//! call that starts an evaluation, a timing run or a simulation.

pub mod moving;
pub mod timing;

pub use moving::{ArmWorld, BaseInputs, MovingEntry, MovingEval};

use crate::dense::{self, DePascali, rows};
use crate::reference::ClosedState;
use crate::sim::de_pascali::{DpRecord, DpScenario};
use crate::sim::run::{Record, Scenario, SimDyn, run_scenario};
use coopdyn_runtime::closed_chain::{
    ArmSet, ClosedChain, ClosedChainMatrices, Config, Flat, Pair, Status,
};
use coopdyn_runtime::formation::EeWrenches;
use coopdyn_runtime::kernels::PairKernels;
use coopdyn_runtime::model::PairModel;
use std::time::Duration;
pub use timing::{
    ArmKernel, TickInputs, TimedPart, closed_state_ring, tick_inputs, timer_overhead_ns,
};

/// Closed-chain quantities of one state, as lists of rows (the `eval` CLI's keys).
#[derive(Clone, Debug, Default)]
pub struct ClosedChainEval {
    pub r: Vec<Vec<f64>>,
    pub l: Vec<Vec<f64>>,
    pub psi: Vec<Vec<f64>>,
    pub m: Vec<Vec<f64>>,
    pub phi: Vec<Vec<f64>>,
    pub a: Vec<Vec<f64>>,
    pub gamma: Vec<Vec<f64>>,
    pub upsilon: Vec<Vec<f64>>,
    /// Closed-chain inertia (Σ N_i × Σ N_i).
    pub d: Vec<Vec<f64>>,
    pub nu: Vec<f64>,
    /// De Pascali's grasp matrix `G` (M×MN), P's conventions.
    pub g: Vec<Vec<f64>>,
    /// De Pascali's `Ā` (M(N−1)×MN).
    pub a_bar: Vec<Vec<f64>>,
    /// De Pascali's `b̄` (M(N−1)).
    pub b_bar: Vec<f64>,
    /// The control law's τ for the given `nu_dot` (τ_p) and `eps` (τ_f).
    pub control_tau: Option<Vec<f64>>,
    /// Forward dynamics for the given τ.
    pub fd_qdd: Option<Vec<f64>>,
    pub fd_eps: Option<Vec<f64>>,
    /// Status names of the state / tick / forward dynamics (empty when all is well).
    pub status: Vec<&'static str>,
}

impl ClosedChainEval {
    /// The state-level keys of a state and its matrices (no control, no forward dynamics).
    pub fn of<P: Pair<M, NA>, const M: usize, const NA: usize>(
        s: &coopdyn_runtime::closed_chain::State<P, M, NA>,
        view: &coopdyn_runtime::closed_chain::matrices::MatricesView<'_>,
    ) -> ClosedChainEval {
        let dd = dense::distribution(&s.dist);
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&s.tick.arms);
        let DePascali { g, a_bar, b_bar } =
            dense::de_pascali(&tips, &s.r, &s.omega, P::MODEL.planar);
        ClosedChainEval {
            r: s.r.iter().map(|x| vec![x[0], x[1], x[2]]).collect(),
            l: rows(&dd.l),
            psi: rows(&dd.psi),
            m: rows(&dd.m),
            phi: rows(&dd.phi),
            a: rows(&dense::matrix(&view.a)),
            gamma: rows(&dense::matrix(&view.gamma)),
            upsilon: rows(&dense::matrix(&view.upsilon)),
            d: rows(&dense::matrix(&view.d)),
            nu: view.nu.to_vec(),
            g: rows(&g),
            a_bar: rows(&a_bar),
            b_bar: b_bar.iter().copied().collect(),
            ..ClosedChainEval::default()
        }
    }
}

/// De Pascali's quantities of one state (the `eval` CLI's keys `h_int`, `h_w`), flat.
#[derive(Clone, Debug, Default)]
pub struct FormationEval {
    pub h_int: Option<Vec<f64>>,
    pub h_w: Option<Vec<f64>>,
}

/// A pair behind slices: its model and kernels, the closed-chain layer, the timing harness and the
/// simulator. Lengths are checked; errors are messages.
pub trait PairEntry: SimDyn {
    /// The pair's slice-based per-arm kernels.
    fn kernels(&self) -> &'static dyn PairKernels;
    /// Joints per arm.
    fn dofs(&self) -> Vec<usize>;
    /// Task dimension `M` (6, or 3 when planar).
    fn task_dim(&self) -> usize;
    /// Evaluate the closed-chain quantities at `(q, q̇)`; with `nu_dot` (Σ N_i − M(N−1) entries)
    /// and `eps` (M(N−1)) also the control torque; with `tau` (Σ N_i) also the forward dynamics.
    fn evaluate(
        &self,
        q: &[f64],
        qd: &[f64],
        nu_dot: Option<&[f64]>,
        eps: Option<&[f64]>,
        tau: Option<&[f64]>,
    ) -> Result<ClosedChainEval, String>;
    /// The pair's base kind when it has a moving `[base]` (then [`Self::evaluate_moving`] is
    /// its `eval`), `None` for a fixed pair.
    fn base_kind(&self) -> Option<coopdyn_runtime::model::BaseKind> {
        None
    }
    /// [`Self::evaluate`] for a pair on a moving base, at the base state `base` (SPEC.md §6):
    /// also `fd_base_acc` with `tau` (and `f_b`, free-flying), `control_f_b` (free-flying, with
    /// `base_acc_d`), and every arm's world tip pose, `J`, `J̇q̇` and bias rows. A fixed pair
    /// accepts no base keys (the error says so).
    fn evaluate_moving(
        &self,
        _q: &[f64],
        _qd: &[f64],
        _base: &BaseInputs,
        _nu_dot: Option<&[f64]>,
        _eps: Option<&[f64]>,
        _tau: Option<&[f64]>,
    ) -> Result<MovingEval, String> {
        Err(format!(
            "pair {} has a fixed base: \"base_p\", \"base_R\", \"base_v\", \"f_b\" and \"base_acc_d\" are only for pairs with a moving [base]",
            self.kernels().model().name
        ))
    }
    /// De Pascali's quantities at `(q, q̇)` with the end effectors' inertias `M_i = Λ_i(q_i)`, in
    /// P's conventions (flat lists of `M` entries per end effector): with `h_sigma`, the internal
    /// wrenches `h^int` of P eq. 23a; with `h_x` and `h_int_d`, the allocator's term `h_w` of
    /// eq. 30 (alone, not `h_x + h_w`).
    fn evaluate_formation(
        &self,
        q: &[f64],
        qd: &[f64],
        h_sigma: Option<&[f64]>,
        h_x_and_int_d: Option<(&[f64], &[f64])>,
    ) -> Result<FormationEval, String>;
    /// Latency (ns) of each of `iterations` `track_tick` calls (tracking wrapper included),
    /// cycling through `states` (closure-consistent, e.g. from [`closed_state_ring`]) after a
    /// warm-up. The timed loop is monomorphised: no dynamic call per tick. Each value includes
    /// one [`std::time::Instant`] reading ([`timer_overhead_ns`]). Errors on states whose tick
    /// takes the fatal (safe-output) path.
    fn bench_tick(&self, states: &[ClosedState], iterations: usize) -> Result<Vec<f64>, String>;
    /// Total wall time of `iterations` calls of `part`, cycling through `states` (inputs and
    /// results through `black_box`; monomorphised loop).
    fn time_part(
        &self,
        part: TimedPart,
        states: &[ClosedState],
        iterations: u64,
    ) -> Result<Duration, String>;
}

/// The registry entry of pair `P` (task dimension `M`, `NA` arms) with its slice-based kernels.
pub struct Entry<P, const M: usize, const NA: usize> {
    kernels: &'static dyn PairKernels,
    _pair: core::marker::PhantomData<fn() -> P>,
}

impl<P, const M: usize, const NA: usize> Entry<P, M, NA> {
    /// The entry of `P`, whose per-arm kernels are `kernels`.
    pub const fn new(kernels: &'static dyn PairKernels) -> Self {
        Entry {
            kernels,
            _pair: core::marker::PhantomData,
        }
    }
}

/// A fixed-size vector from a slice, or a message naming the key and both lengths.
pub(crate) fn flat<V: Flat>(name: &str, v: &[f64]) -> Result<V, String> {
    if v.len() != V::LEN {
        return Err(format!(
            "\"{name}\" has {} entries, expected {}",
            v.len(),
            V::LEN
        ));
    }
    Ok(V::from_fn(|i| v[i]))
}

pub(crate) fn finite(name: &str, v: &[f64]) -> Result<(), String> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(k) => Err(format!("\"{name}\"[{k}] is not a finite number")),
        None => Ok(()),
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> SimDyn for Entry<P, M, NA> {
    fn model(&self) -> &'static PairModel {
        P::MODEL_REF
    }
    fn run(&self, sc: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Record, String> {
        run_scenario::<P, M, NA>(sc, progress)
    }
    fn run_de_pascali(
        &self,
        sc: &DpScenario,
        gains: &coopdyn_runtime::closed_chain::ImpedanceGains,
    ) -> Result<DpRecord, String> {
        crate::sim::de_pascali::run_arms::<P, M, NA>(sc, gains)
    }
    fn run_de_pascali_decoupled(&self, sc: &DpScenario) -> Result<(f64, DpRecord), String> {
        crate::sim::de_pascali::run_arms_decoupled::<P, M, NA>(sc)
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> PairEntry for Entry<P, M, NA> {
    fn kernels(&self) -> &'static dyn PairKernels {
        self.kernels
    }
    fn dofs(&self) -> Vec<usize> {
        <P::Arms as ArmSet<M, NA>>::DOFS.to_vec()
    }
    fn task_dim(&self) -> usize {
        M
    }
    fn evaluate(
        &self,
        q: &[f64],
        qd: &[f64],
        nu_dot: Option<&[f64]>,
        eps: Option<&[f64]>,
        tau: Option<&[f64]>,
    ) -> Result<ClosedChainEval, String> {
        type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
        let q: P::Joints = flat("q", q)?;
        let qd: P::Joints = flat("qd", qd)?;
        finite("q", q.as_flat())?;
        finite("qd", qd.as_flat())?;
        let cfg = Config {
            closure_fatal: false,
            ..Config::DEFAULT
        };
        let s = Cc::<P, M, NA>::state(&q, &qd, &cfg);
        let mx = Cc::<P, M, NA>::matrices(&s);
        let mut status: Status = s.status();
        let mut out = ClosedChainEval::of::<P, M, NA>(&s, &mx.view());
        match (nu_dot, eps) {
            (Some(nd), Some(e)) => {
                let nd: P::Nu = flat("nu_dot", nd)?;
                let e: P::Eps = flat("eps", e)?;
                finite("nu_dot", nd.as_flat())?;
                finite("eps", e.as_flat())?;
                let mut t = P::Joints::ZERO;
                status |= Cc::<P, M, NA>::tick_with_state(&s, &nd, &e, &cfg, &mut t);
                out.control_tau = Some(t.as_flat().to_vec());
            }
            (None, None) => {}
            _ => {
                return Err(String::from(
                    "\"nu_dot\" and \"eps\" go together (the control law needs both)",
                ));
            }
        }
        if let Some(t) = tau {
            let t: P::Joints = flat("tau", t)?;
            finite("tau", t.as_flat())?;
            let (qdd, e, st) = mx.forward_dynamics(&t);
            status |= st;
            out.fd_qdd = Some(qdd.as_flat().to_vec());
            out.fd_eps = Some(e.as_flat().to_vec());
        }
        out.status = status.names().collect();
        Ok(out)
    }
    fn evaluate_formation(
        &self,
        q: &[f64],
        qd: &[f64],
        h_sigma: Option<&[f64]>,
        h_x_and_int_d: Option<(&[f64], &[f64])>,
    ) -> Result<FormationEval, String> {
        type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
        let q: P::Joints = flat("q", q)?;
        let qd: P::Joints = flat("qd", qd)?;
        let cfg = Config {
            closure_fatal: false,
            ..Config::DEFAULT
        };
        let ts = Cc::<P, M, NA>::tick_state(&q, &qd, &cfg);
        let inertia = Cc::<P, M, NA>::ee_inertias(&ts).ok_or(
            "an arm's end-effector inertia J D⁻¹ Jᵀ is not positive definite (singular arm)",
        )?;
        let formation = Cc::<P, M, NA>::formation(&ts);
        let wrenches = |name: &str, v: &[f64]| -> Result<EeWrenches<M, NA>, String> {
            if v.len() != M * NA {
                return Err(format!(
                    "\"{name}\" has {} entries, expected {}",
                    v.len(),
                    M * NA
                ));
            }
            finite(name, v)?;
            Ok(EeWrenches::from_flat(v))
        };
        let flat_out = |h: &EeWrenches<M, NA>| {
            let mut v = vec![0.0; M * NA];
            h.flat(&mut v);
            v
        };
        let singular = "the formation's constraint system is not positive definite";
        let mut out = FormationEval::default();
        if let Some(hs) = h_sigma {
            let h = formation
                .internal_wrenches(&inertia, &wrenches("h_sigma", hs)?)
                .ok_or(singular)?;
            out.h_int = Some(flat_out(&h));
        }
        if let Some((hx, hd)) = h_x_and_int_d {
            let h = formation
                .allocate(&inertia, &wrenches("h_x", hx)?, &wrenches("h_int_d", hd)?)
                .ok_or(singular)?;
            out.h_w = Some(flat_out(&h));
        }
        Ok(out)
    }
    fn bench_tick(&self, states: &[ClosedState], iterations: usize) -> Result<Vec<f64>, String> {
        let ring = timing::tick_inputs::<P, M, NA>(states)?;
        Ok(timing::tick_latencies::<P, M, NA>(&ring, iterations))
    }
    fn time_part(
        &self,
        part: TimedPart,
        states: &[ClosedState],
        iterations: u64,
    ) -> Result<Duration, String> {
        let ring = timing::tick_inputs::<P, M, NA>(states)?;
        timing::time_part::<P, M, NA>(part, &ring, iterations)
    }
}
