//! Timing of the C tick next to the Rust tick (feature `bench`, used by `coopdyn bench`): the
//! same inputs as the registry's timed `track_tick` (`coopdyn_tools::registry::tick_inputs`: the
//! same states, reference, desired and measured `ε`, gains, config, `dt`), cycled through in one
//! compact ring, with every call's inputs and results through `black_box`. [`Via::C`] calls
//! `coopdyn_<pair>_track_tick` through its function pointer (as a C caller does: no inlining
//! across the boundary), [`Via::Rust`] calls `ClosedChain::track_tick` on the same ring entries.

use crate::types::{Config, Gains, Reference, TrackingState};
use coopdyn_runtime::closed_chain::{ClosedChain, Flat, ObjectReference, Pair};
use coopdyn_tools::reference::ClosedState;
use coopdyn_tools::registry::tick_inputs;
use coopdyn_tools::registry::timing::{BENCH_CONFIG, BENCH_DT, bench_gains};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// The type of `coopdyn_<pair>_track_tick` for task dimension `M` and `E` entries of `ε`.
pub type TrackTickFn<const M: usize, const E: usize> = unsafe extern "C" fn(
    *const f64,
    *const f64,
    *const Reference<M>,
    *const f64,
    *const f64,
    *const Gains<M>,
    f64,
    *mut TrackingState<E>,
    *const Config,
    *mut f64,
) -> u64;

/// Which entry point a timed run calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Via {
    /// `coopdyn_<pair>_track_tick`, through its pointer.
    C,
    /// `ClosedChain::track_tick`.
    Rust,
}

/// One ring entry: the registry's inputs, with the reference in both forms.
struct Entry<P: Pair<M, NA>, const M: usize, const NA: usize> {
    q: P::Joints,
    qd: P::Joints,
    reference: ObjectReference<M>,
    c_reference: Reference<M>,
    eps_d: P::Eps,
    eps_meas: P::Eps,
}

/// Wall time of `iterations` `track_tick` calls via `via`, cycling through the ring made from
/// `states` (closure-consistent, e.g. `closed_state_ring`); `f` is the pair's C tick.
pub fn time_track_tick<P: Pair<M, NA>, const M: usize, const NA: usize, const E: usize>(
    f: TrackTickFn<M, E>,
    states: &[ClosedState],
    iterations: u64,
    via: Via,
) -> Result<Duration, String> {
    const { assert!(E == <P::Eps as Flat>::LEN, "E must be the pair's M(N − 1)") };
    let ring: Vec<Entry<P, M, NA>> = tick_inputs::<P, M, NA>(states)?
        .iter()
        .map(|s| Entry {
            q: s.q,
            qd: s.qd,
            reference: s.reference,
            c_reference: Reference::from_rust(&s.reference),
            eps_d: s.eps_d,
            eps_meas: s.eps_meas,
        })
        .collect();
    let n = usize::try_from(iterations).unwrap_or(usize::MAX);
    let gains = bench_gains::<M>();
    let c_gains = Gains::from_rust(&gains);
    let c_cfg = Config::from_rust(&BENCH_CONFIG);
    let mut tau = P::Joints::ZERO;
    Ok(match via {
        Via::C => {
            let mut tracking = TrackingState::<E>::ZERO;
            let start = Instant::now();
            for s in ring.iter().cycle().take(n) {
                let s = black_box(s);
                let f = black_box(f);
                // SAFETY: every pointer is to a live local of the length the C function expects
                // (the pair's `Σ N_i` joints, `E` entries of `ε`, one struct each).
                let st = unsafe {
                    f(
                        s.q.as_flat().as_ptr(),
                        s.qd.as_flat().as_ptr(),
                        &s.c_reference,
                        s.eps_d.as_flat().as_ptr(),
                        s.eps_meas.as_flat().as_ptr(),
                        &c_gains,
                        BENCH_DT,
                        &mut tracking,
                        &c_cfg,
                        tau.as_flat_mut().as_mut_ptr(),
                    )
                };
                black_box((st, &tau));
            }
            start.elapsed()
        }
        Via::Rust => {
            let mut tracking = Default::default();
            let start = Instant::now();
            for s in ring.iter().cycle().take(n) {
                let s = black_box(s);
                let st = ClosedChain::<P, M, NA>::track_tick(
                    &s.q,
                    &s.qd,
                    &s.reference,
                    &s.eps_d,
                    Some(&s.eps_meas),
                    &gains,
                    BENCH_DT,
                    &mut tracking,
                    &BENCH_CONFIG,
                    &mut tau,
                );
                let _ = black_box((st, &tau));
            }
            start.elapsed()
        }
    })
}

/// `(pair name, timing function)` of every compiled-in pair: the function times `iterations`
/// ticks via C or Rust on the ring made from the states.
pub type TimeFn = fn(&[ClosedState], u64, Via) -> Result<Duration, String>;

/// The timing function of pair `name`, if compiled in with a C ABI (a fixed base).
pub fn find(name: &str) -> Option<TimeFn> {
    macro_rules! entry {
        // No C ABI on a moving base (see `c_abi_pair!`).
        (pair: $pair:ident, task_dim: $m:literal, arms: $na:literal, joints: $nj:literal,
         nu: $nu:literal, eps: $e:literal, base: moving, $($rest:tt)*) => {};
        (pair: $pair:ident, $($rest:tt)*) => {
            if name == stringify!($pair) {
                return Some(crate::$pair::time_track_tick);
            }
        };
    }
    coopdyn_generated::for_each_pair!(entry);
    None
}
