//! The typed input ring of the timed runs: closure-consistent states and everything derived from
//! them that the timed parts take (commands, a tracking reference near the object, the full state
//! and matrices for parts timed on their own).

use super::super::super::model::Matrices;
use super::super::super::state::State;
use super::super::super::{ClosedChain, Config, Gains, ObjectReference, PairConsts, TrackingState};
use crate::arm::Arm;
use crate::model::PairModel;
use crate::reference::{ClosedState, SampleOptions, XorShift64, random_closed_state};
use nalgebra::{Matrix3, SVector};
use std::string::String;
use std::vec::Vec;

/// `count` closure-consistent random states of `pair` (deterministic for a `seed`), from
/// [`random_closed_state`] with default options.
pub fn closed_state_ring(
    pair: &PairModel,
    count: usize,
    seed: u64,
) -> Result<Vec<ClosedState>, String> {
    let mut rng = XorShift64::new(seed);
    let opts = SampleOptions::default();
    let mut out = Vec::with_capacity(count);
    for k in 0..count {
        let s = random_closed_state(pair, &mut || rng.next_f64(), &opts)
            .map_err(|e| std::format!("closed state {k} of pair {}: {e}", pair.name))?;
        out.push(s);
    }
    Ok(out)
}

/// Gains of the timed tracking wrapper (every term active).
pub fn bench_gains<const M: usize>() -> Gains<M> {
    Gains {
        kp: SVector::repeat(100.0),
        kd: SVector::repeat(20.0),
        k_null: 1.0,
        ki_eps: SVector::repeat(0.5),
        eps_integral_limit: 10.0,
    }
}

/// The configuration of timed runs.
pub const BENCH_CONFIG: Config = Config::DEFAULT;

/// Control period of the timed tracking wrapper (s).
pub const BENCH_DT: f64 = 1e-3;

/// One entry of the typed input ring: a closure-consistent state and everything derived from
/// it that the timed parts take (commands, a tracking reference near the current object pose,
/// the state and matrices for parts timed on their own).
#[derive(Clone, Copy, Debug)]
pub struct TickInputs<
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
    /// Joint velocities (closure-consistent).
    pub qd: [f64; N12],
    /// Arm 1's `q`.
    pub q1: [f64; N1],
    /// Arm 1's `q̇`.
    pub qd1: [f64; N1],
    /// A random `q̈` for arm 1's inverse dynamics.
    pub qdd1: [f64; N1],
    /// Arm 2's `q`.
    pub q2: [f64; N2],
    /// Arm 2's `q̇`.
    pub qd2: [f64; N2],
    /// A random `q̈` for arm 2's inverse dynamics.
    pub qdd2: [f64; N2],
    /// Random pseudo-acceleration command.
    pub tau_p: SVector<f64, NR>,
    /// Random internal-wrench command.
    pub tau_f: SVector<f64, M>,
    /// Tracking reference near the current object pose.
    pub reference: ObjectReference<M>,
    /// Desired internal wrench.
    pub eps_d: SVector<f64, M>,
    /// "Measured" internal wrench (drives the integrator).
    pub eps_meas: SVector<f64, M>,
    /// `ClosedChain::state` at `(q, q̇)`.
    pub state: State<N1, N2, N12, M, NR, K1, K2>,
    /// `ClosedChain::matrices` of `state`.
    pub mats: Matrices<N12, M, NR>,
}

/// Short name of the closed chain in the timed code.
pub(super) type Cc<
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
> = ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>;

/// Typed ring from closure-consistent states; refuses states whose tick is not on the normal
/// (non-fatal) path, since timing the safe-output early return would flatter the numbers.
#[allow(clippy::type_complexity)]
pub fn tick_inputs<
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
>(
    states: &[ClosedState],
) -> Result<Vec<TickInputs<N1, N2, N12, M, NR, K1, K2>>, String>
where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    if states.is_empty() {
        return Err("no states to time".into());
    }
    let mut rng = XorShift64::new(0x5EED_F00D);
    let mut u = |s: f64| rng.uniform(-s, s);
    let gains = bench_gains::<M>();
    let mut out = Vec::with_capacity(states.len());
    for (k, cs) in states.iter().enumerate() {
        let q: [f64; N12] = super::super::array("q", cs.q.as_slice())?;
        let qd: [f64; N12] = super::super::array("qd", cs.qd.as_slice())?;
        let (q1, q2) = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::split(&q);
        let (qd1, qd2) = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::split(&qd);
        let state = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::state(&q, &qd, &BENCH_CONFIG);
        if state.status.is_fatal() {
            let names: Vec<&str> = state.status.names().collect();
            return Err(std::format!("state {k}: fatal status {names:?}"));
        }
        let mats = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::matrices(&state);
        // Desired object pose a little off the current one, so the PD terms work.
        let (a, b, c) = (u(0.05), u(0.05), u(0.05));
        let small = Matrix3::new(1.0, -c, b, c, 1.0, -a, -b, a, 1.0);
        let rd = small * state.rot_o;
        let reference = ObjectReference {
            p: [
                state.p_o[0] + u(0.01),
                state.p_o[1] + u(0.01),
                state.p_o[2] + u(0.01),
            ],
            rot: [
                [rd[(0, 0)], rd[(0, 1)], rd[(0, 2)]],
                [rd[(1, 0)], rd[(1, 1)], rd[(1, 2)]],
                [rd[(2, 0)], rd[(2, 1)], rd[(2, 2)]],
            ],
            twist: state.nu_obj + SVector::from_fn(|_, _| u(0.05)),
            accel: SVector::from_fn(|_, _| u(1.0)),
        };
        let eps_d = SVector::from_fn(|_, _| u(5.0));
        let eps_meas = eps_d + SVector::from_fn(|_, _| u(0.5));
        let mut ts = TrackingState::default();
        let mut tau = [0.0; N12];
        let st = Cc::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>::track_tick(
            &q,
            &qd,
            &reference,
            &eps_d,
            Some(&eps_meas),
            &gains,
            BENCH_DT,
            &mut ts,
            &BENCH_CONFIG,
            &mut tau,
        );
        if st.is_fatal() {
            let names: Vec<&str> = st.names().collect();
            return Err(std::format!("state {k}: track_tick fatal status {names:?}"));
        }
        out.push(TickInputs {
            q,
            qd,
            q1,
            qd1,
            qdd1: core::array::from_fn(|_| u(2.0)),
            q2,
            qd2,
            qdd2: core::array::from_fn(|_| u(2.0)),
            tau_p: SVector::from_fn(|_, _| u(1.0)),
            tau_f: SVector::from_fn(|_, _| u(5.0)),
            reference,
            eps_d,
            eps_meas,
            state,
            mats,
        });
    }
    Ok(out)
}
