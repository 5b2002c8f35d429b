//! Timing of the moving-base tick ([`TimedPart::Moving`](super::TimedPart::Moving)): the ring of
//! the fixed layer (closure-consistent arm states) on a base at the pair's `[base] pose`, moving
//! with a fixed small twist (a rigid motion of the whole chain, so the states stay
//! closure-consistent on it), the base commanded to hold that pose when free-flying. The same
//! set-up serves [`MovingEntry::bench_tick`](crate::registry::MovingEntry)'s latency run.

use super::inputs::{BENCH_CONFIG, BENCH_DT, TickInputs, bench_gains};
use super::run;
use coopdyn_runtime::closed_chain::moving_base::{
    BaseCommand, BaseKind, BaseState, MovingChain, MovingPair, MovingTickState,
};
use coopdyn_runtime::closed_chain::{Flat, Gains, ObjectReference, TrackingState};
use nalgebra::SVector;
use std::hint::black_box;
use std::time::Duration;

/// The base kinds a moving pair's tick is timed with (its own and the others: the kinematics and
/// the tree are the same, only the control law differs).
pub const BASE_KINDS: [BaseKind; 3] = [
    BaseKind::Fixed,
    BaseKind::FreeFloating,
    BaseKind::FreeFlying,
];

/// Which part of the moving-base tick a [`TimedPart::Moving`](super::TimedPart::Moving) times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MovingPart {
    /// `MovingChain::tick_state` (the arms' states with the tips placed on the base).
    State,
    /// `MovingChain::control_tick` on a precomputed tick state (the cheap control law; the
    /// free-floating one solves for the base's reaction).
    Control,
    /// `MovingChain::track_tick`: the firmware tick on a moving base (state, the object's and,
    /// free-flying, the base's tracking law, the control law, status and output checks).
    TrackTick,
}

impl MovingPart {
    /// A short name (`tick_state`, `control_tick`, `track_tick`).
    pub fn name(self) -> &'static str {
        match self {
            MovingPart::State => "tick_state",
            MovingPart::Control => "control_tick",
            MovingPart::TrackTick => "track_tick",
        }
    }
}

/// The base's state, command and gains every moving-base timing run uses.
pub struct MovingBench<const M: usize> {
    pub base: BaseState<M>,
    pub command: BaseCommand<M>,
    pub gains: Gains<M>,
}

impl<const M: usize> MovingBench<M> {
    /// At pair `P`'s `[base] pose`, twist `0.01 (i + 1)` in entry `i`; free-flying, commanded to
    /// hold that pose at rest.
    pub fn of<P: MovingPair<M, NA>, const NA: usize>() -> Self {
        let pose = P::BASE.pose;
        let gains = bench_gains::<M>();
        MovingBench {
            base: BaseState {
                p: pose.xyz,
                rot: pose.rot,
                twist: SVector::from_fn(|i, _| 0.01 * (i as f64 + 1.0)),
            },
            command: BaseCommand {
                reference: ObjectReference {
                    p: pose.xyz,
                    rot: pose.rot,
                    twist: SVector::zeros(),
                    accel: SVector::zeros(),
                },
                gains,
            },
            gains,
        }
    }
}

/// What a timed moving tick writes between calls.
pub struct MovingScratch<P: MovingPair<M, NA>, const M: usize, const NA: usize> {
    pub tau: P::Joints,
    pub f_b: SVector<f64, M>,
    pub tracking: TrackingState<P::Eps>,
    /// The tick's state, kept from call to call as a firmware loop keeps it (`track_tick_in`).
    pub tick: MovingTickState<P, M, NA>,
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> Default for MovingScratch<P, M, NA> {
    fn default() -> Self {
        MovingScratch {
            tau: P::Joints::ZERO,
            f_b: SVector::zeros(),
            tracking: TrackingState::default(),
            tick: MovingTickState::EMPTY,
        }
    }
}

/// One `MovingChain::track_tick_in` (the tick's state kept in `scratch`) on the ring entry `s`
/// with the base moving as `kind`.
#[inline(always)]
pub fn moving_track_tick<P: MovingPair<M, NA>, const M: usize, const NA: usize>(
    b: &MovingBench<M>,
    kind: BaseKind,
    s: &TickInputs<P, M, NA>,
    scratch: &mut MovingScratch<P, M, NA>,
) -> coopdyn_runtime::closed_chain::Status {
    MovingChain::<P, M, NA>::track_tick_in(
        black_box(&s.q),
        black_box(&s.qd),
        black_box(&b.base),
        kind,
        black_box(&s.reference),
        &b.command,
        black_box(&s.eps_d),
        &b.gains,
        BENCH_DT,
        &mut scratch.tracking,
        &BENCH_CONFIG,
        &mut scratch.tau,
        &mut scratch.f_b,
        &mut scratch.tick,
    )
}

/// Wall time of `iterations` calls of `part` with the base moving as `kind`. Errors when a ring
/// state takes the fatal path with that kind (timing the safe-output return would flatter it).
pub fn time_moving_part<P: MovingPair<M, NA>, const M: usize, const NA: usize>(
    part: MovingPart,
    kind: BaseKind,
    ring: &[TickInputs<P, M, NA>],
    iterations: u64,
) -> Result<Duration, String> {
    type Mc<P, const M: usize, const NA: usize> = MovingChain<P, M, NA>;
    let b = MovingBench::<M>::of::<P, NA>();
    let mut scratch = MovingScratch::<P, M, NA>::default();
    for s in ring {
        let st = moving_track_tick(&b, kind, s, &mut scratch);
        if st.is_fatal() {
            return Err(format!(
                "a benchmark state takes the fatal path on a {} base: {st}",
                kind.name()
            ));
        }
    }
    let zero = SVector::<f64, M>::zeros();
    Ok(match part {
        MovingPart::State => run(ring, iterations, |s| {
            Mc::<P, M, NA>::tick_state(&s.q, &s.qd, &b.base, kind, &BENCH_CONFIG)
        }),
        MovingPart::Control => {
            let states: Vec<_> = ring
                .iter()
                .map(|s| {
                    (
                        Mc::<P, M, NA>::tick_state(&s.q, &s.qd, &b.base, kind, &BENCH_CONFIG),
                        s.tau_p,
                        s.tau_f,
                    )
                })
                .collect();
            run(&states, iterations, |(ts, tau_p, tau_f)| {
                Mc::<P, M, NA>::control_tick(ts, tau_p, tau_f, &zero)
            })
        }
        MovingPart::TrackTick => run(ring, iterations, |s| {
            let st = moving_track_tick(&b, kind, s, &mut scratch);
            (st, scratch.tau, scratch.f_b)
        }),
    })
}
