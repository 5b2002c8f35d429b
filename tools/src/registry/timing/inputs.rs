//! The typed input ring of the timed runs: closure-consistent states and everything derived from
//! them that the timed parts take (commands, a tracking reference near the object, the full state
//! and matrices for parts timed on their own).

use crate::reference::{ClosedState, SampleOptions, XorShift64, random_closed_state};
use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, ImpedanceGains, ObjectReference, Pair, State, TrackingState,
};
use coopdyn_runtime::formation::{EeWrenches, Impedance};
use coopdyn_runtime::model::PairModel;
use nalgebra::{Matrix3, SVector};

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
            .map_err(|e| format!("closed state {k} of pair {}: {e}", pair.name))?;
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

/// Gains of the timed impedance + allocator tick (P §IV's impedance).
pub const BENCH_IMPEDANCE: ImpedanceGains = ImpedanceGains {
    impedance: Impedance {
        d: 180.0,
        delta: 10.0,
        k: 300.0,
        kappa: 50.0,
    },
    k_null: 10.0,
};

/// Control period of the timed tracking wrapper (s).
pub const BENCH_DT: f64 = 1e-3;

/// One entry of the typed input ring: a closure-consistent state and everything derived from
/// it that the timed parts take (commands, a tracking reference near the current object pose,
/// the state and matrices for parts timed on their own).
pub struct TickInputs<P: Pair<M, NA>, const M: usize, const NA: usize> {
    /// Joint positions (the arms' joints stacked).
    pub q: P::Joints,
    /// Joint velocities (closure-consistent).
    pub qd: P::Joints,
    /// A random `q̈` for the arms' inverse dynamics.
    pub qdd: P::Joints,
    /// Random pseudo-acceleration command.
    pub tau_p: P::Nu,
    /// Random internal-wrench command.
    pub tau_f: P::Eps,
    /// Tracking reference near the current object pose.
    pub reference: ObjectReference<M>,
    /// Desired internal wrench.
    pub eps_d: P::Eps,
    /// "Measured" internal wrench (drives the integrator).
    pub eps_meas: P::Eps,
    /// `ClosedChain::state` at `(q, q̇)`.
    pub state: State<P, M, NA>,
    /// `ClosedChain::matrices` of `state`.
    pub mats: P::Matrices,
    /// Desired internal wrenches of the impedance tick (a random pattern's part in `Ker G`).
    pub h_int_d: EeWrenches<M, NA>,
}

/// Typed ring from closure-consistent states; refuses states whose tick is not on the normal
/// (non-fatal) path, since timing the safe-output early return would flatter the numbers.
pub fn tick_inputs<P: Pair<M, NA>, const M: usize, const NA: usize>(
    states: &[ClosedState],
) -> Result<Vec<TickInputs<P, M, NA>>, String> {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    if states.is_empty() {
        return Err("no states to time".into());
    }
    let mut rng = XorShift64::new(0x5EED_F00D);
    let mut u = |s: f64| rng.uniform(-s, s);
    let gains = bench_gains::<M>();
    let mut out = Vec::with_capacity(states.len());
    for (k, cs) in states.iter().enumerate() {
        let q: P::Joints = super::super::flat("q", cs.q.as_slice())?;
        let qd: P::Joints = super::super::flat("qd", cs.qd.as_slice())?;
        let state = Cc::<P, M, NA>::state(&q, &qd, &BENCH_CONFIG);
        if state.status().is_fatal() {
            let names: Vec<&str> = state.status().names().collect();
            return Err(format!("state {k}: fatal status {names:?}"));
        }
        let mats = Cc::<P, M, NA>::matrices(&state);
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
        let eps_d = P::Eps::from_fn(|_| u(5.0));
        let eps_meas = P::Eps::from_fn(|i| eps_d.at(i) + u(0.5));
        let mut ts = TrackingState::default();
        let mut tau = P::Joints::ZERO;
        let st = Cc::<P, M, NA>::track_tick(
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
            return Err(format!("state {k}: track_tick fatal status {names:?}"));
        }
        let raw = EeWrenches(core::array::from_fn(|_| SVector::from_fn(|_, _| u(10.0))));
        let h_int_d = Cc::<P, M, NA>::formation(&state.tick)
            .kernel_part(&raw)
            .ok_or_else(|| format!("state {k}: G Gᵀ is singular"))?;
        out.push(TickInputs {
            q,
            qd,
            qdd: P::Joints::from_fn(|_| u(2.0)),
            tau_p: P::Nu::from_fn(|_| u(1.0)),
            tau_f: P::Eps::from_fn(|_| u(5.0)),
            reference,
            eps_d,
            eps_meas,
            state,
            mats,
            h_int_d,
        });
    }
    Ok(out)
}
