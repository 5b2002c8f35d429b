//! Object-safe, slice-based access to a pair's closed-chain layer (`std` only), so the CLI, the
//! tests and the simulator can serve any compiled-in pair by name. Generated code registers each
//! pair's [`ClosedChain`] instantiation as a `&'static dyn ClosedChainDyn`.

pub mod timing;

use super::checks::matrix_rows;
use super::{ClosedChain, Config, PairConsts, Status};
use crate::arm::Arm;
use crate::model::PairModel;
use crate::reference::ClosedState;
use nalgebra::SVector;
use std::string::String;
use std::time::Duration;
use std::vec::Vec;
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
    /// Closed-chain inertia (N12×N12).
    pub d: Vec<Vec<f64>>,
    pub nu: Vec<f64>,
    /// The control law's τ for the given `nu_dot` (τ_p) and `eps` (τ_f).
    pub control_tau: Option<Vec<f64>>,
    /// Forward dynamics for the given τ.
    pub fd_qdd: Option<Vec<f64>>,
    pub fd_eps: Option<Vec<f64>>,
    /// Status names of the state / tick / forward dynamics (empty when all is well).
    pub status: Vec<&'static str>,
}

/// A pair's closed-chain layer behind slices. Lengths are checked; errors are messages.
pub trait ClosedChainDyn: Sync {
    fn model(&self) -> &'static PairModel;
    /// `[N1, N2]`.
    fn dofs(&self) -> [usize; 2];
    /// Task dimension `M` (6, or 3 when planar).
    fn task_dim(&self) -> usize;
    /// Evaluate the closed-chain quantities at `(q, q̇)`; with `nu_dot` (length N12 − M) and
    /// `eps` (M) also the control torque; with `tau` (N12) also the forward dynamics.
    fn evaluate(
        &self,
        q: &[f64],
        qd: &[f64],
        nu_dot: Option<&[f64]>,
        eps: Option<&[f64]>,
        tau: Option<&[f64]>,
    ) -> Result<ClosedChainEval, String>;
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

fn array<const N: usize>(name: &str, v: &[f64]) -> Result<[f64; N], String> {
    v.try_into()
        .map_err(|_| std::format!("\"{name}\" has {} entries, expected {N}", v.len()))
}

fn finite(name: &str, v: &[f64]) -> Result<(), String> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(k) => Err(std::format!("\"{name}\"[{k}] is not a finite number")),
        None => Ok(()),
    }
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
> ClosedChainDyn for ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>
where
    P: PairConsts + Sync,
    A1: Arm<N1> + Sync,
    A2: Arm<N2> + Sync,
{
    fn model(&self) -> &'static PairModel {
        P::MODEL_REF
    }
    fn dofs(&self) -> [usize; 2] {
        [N1, N2]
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
        let q: [f64; N12] = array("q", q)?;
        let qd: [f64; N12] = array("qd", qd)?;
        finite("q", &q)?;
        finite("qd", &qd)?;
        let cfg = Config {
            closure_fatal: false,
            ..Config::DEFAULT
        };
        let s = Self::state(&q, &qd, &cfg);
        let mx = Self::matrices(&s);
        let dense = s.dist.dense(&s.r);
        let mut status: Status = s.status;
        let mut out = ClosedChainEval {
            r: dense.r,
            l: dense.l,
            psi: dense.psi,
            m: dense.m,
            phi: dense.phi,
            a: matrix_rows(&mx.a),
            gamma: matrix_rows(&mx.gamma),
            upsilon: matrix_rows(&mx.upsilon),
            d: matrix_rows(&mx.d),
            nu: mx.nu.iter().copied().collect(),
            ..ClosedChainEval::default()
        };
        match (nu_dot, eps) {
            (Some(nd), Some(e)) => {
                let nd: [f64; NR] = array("nu_dot", nd)?;
                let e: [f64; M] = array("eps", e)?;
                finite("nu_dot", &nd)?;
                finite("eps", &e)?;
                let mut t = [0.0; N12];
                status |=
                    Self::tick_with_state(&s, &SVector::from(nd), &SVector::from(e), &cfg, &mut t);
                out.control_tau = Some(t.to_vec());
            }
            (None, None) => {}
            _ => {
                return Err(String::from(
                    "\"nu_dot\" and \"eps\" go together (the control law needs both)",
                ));
            }
        }
        if let Some(t) = tau {
            let t: [f64; N12] = array("tau", t)?;
            finite("tau", &t)?;
            let (qdd, e, st) = Self::forward_dynamics(&mx, &SVector::from(t));
            status |= st;
            out.fd_qdd = Some(qdd.iter().copied().collect());
            out.fd_eps = Some(e.iter().copied().collect());
        }
        out.status = status.names().collect();
        Ok(out)
    }
    fn bench_tick(&self, states: &[ClosedState], iterations: usize) -> Result<Vec<f64>, String> {
        let ring = timing::tick_inputs::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(states)?;
        Ok(timing::tick_latencies::<
            P,
            A1,
            A2,
            N1,
            N2,
            N12,
            M,
            NR,
            K1,
            K2,
        >(&ring, iterations))
    }
    fn time_part(
        &self,
        part: TimedPart,
        states: &[ClosedState],
        iterations: u64,
    ) -> Result<Duration, String> {
        let ring = timing::tick_inputs::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(states)?;
        timing::time_part::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(part, &ring, iterations)
    }
}
