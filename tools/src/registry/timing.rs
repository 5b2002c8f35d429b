//! Timing runs behind [`PairEntry::bench_tick`](super::PairEntry::bench_tick) and
//! [`PairEntry::time_part`](super::PairEntry::time_part): a ring of
//! closure-consistent inputs, and timed loops that are monomorphised per pair and per part (the
//! only dynamic dispatch is the one call that starts a run, never one per tick).
//!
//! Inputs are varied: every call of a run takes the next entry of the ring, and every argument
//! and result passes through [`black_box`], so nothing is hoisted or folded.

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::flat::segment;
use coopdyn_runtime::closed_chain::{
    ArmAt, ArmSet, ArmState, ClosedChain as Cc, Flat, KernelVisitor, Pair, TickState, TrackingState,
};
use std::hint::black_box;

pub(crate) mod inputs;
pub mod moving;
pub use inputs::{
    BENCH_CONFIG, BENCH_DT, BENCH_IMPEDANCE, TickInputs, bench_gains, closed_state_ring,
    tick_inputs,
};
use std::time::{Duration, Instant};

/// A per-arm kernel (names as in the generator's operation counts), plus the per-arm part of
/// the tick's state ([`ArmState::new`]: tip kinematics, LU inverse, null-space basis and rates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmKernel {
    /// `trig` (`sin`/`cos` of every joint, shared by the `_trig` kernels of one tick).
    Trig,
    /// `tip_pose`.
    TipPose,
    /// `jacobian`.
    Jacobian,
    /// `jacobian_dot` (full `J̇`).
    JacobianDot,
    /// `jacobian_dot_qd`.
    JacobianDotQd,
    /// `tip_kinematics` (pose, `J`, `J̇q̇` fused).
    TipKinematics,
    /// `mass_matrix` (`D`).
    MassMatrix,
    /// `bias` (`C`).
    Bias,
    /// `inverse_dynamics`.
    InverseDynamics,
    /// [`ArmState::new`] (tip kinematics + task-Jacobian inverse + null space).
    ArmState,
}

impl ArmKernel {
    /// Every kernel, generated ones first.
    pub const ALL: [ArmKernel; 10] = [
        ArmKernel::Trig,
        ArmKernel::TipPose,
        ArmKernel::Jacobian,
        ArmKernel::JacobianDot,
        ArmKernel::JacobianDotQd,
        ArmKernel::TipKinematics,
        ArmKernel::MassMatrix,
        ArmKernel::Bias,
        ArmKernel::InverseDynamics,
        ArmKernel::ArmState,
    ];

    /// The kernel's name (the generator's `op_counts` key; `arm_state` for [`ArmKernel::ArmState`]).
    pub fn name(self) -> &'static str {
        match self {
            ArmKernel::Trig => "trig",
            ArmKernel::TipPose => "tip_pose",
            ArmKernel::Jacobian => "jacobian",
            ArmKernel::JacobianDot => "jacobian_dot",
            ArmKernel::JacobianDotQd => "jacobian_dot_qd",
            ArmKernel::TipKinematics => "tip_kinematics",
            ArmKernel::MassMatrix => "mass_matrix",
            ArmKernel::Bias => "bias",
            ArmKernel::InverseDynamics => "inverse_dynamics",
            ArmKernel::ArmState => "arm_state",
        }
    }
}

/// A part of the control tick that [`PairEntry::time_part`](super::PairEntry::time_part)
/// can time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimedPart {
    /// One kernel of arm `arm` (0-based).
    Arm {
        /// 0-based arm index.
        arm: usize,
        /// Which kernel.
        kernel: ArmKernel,
    },
    /// `ClosedChain::state` (both arm states, distribution, object, closure checks).
    State,
    /// `ClosedChain::tracking_command` on a precomputed state.
    TrackingCommand,
    /// `ClosedChain::control_id` on a precomputed state (two inverse dynamics and the wrenches).
    ControlId,
    /// `ClosedChain::matrices` on a precomputed state.
    Matrices,
    /// `ClosedChain::control_paper` on precomputed matrices.
    ControlPaper,
    /// `state` + `matrices` + `control_paper`: the paper-form tick.
    PaperTick,
    /// `ClosedChain::tick` (state + inverse-dynamics control law).
    Tick,
    /// `ClosedChain::track_tick` (the firmware tick: state, tracking wrapper, control law).
    TrackTick,
    /// `ClosedChain::impedance_tick` (De Pascali's impedance + allocator on the arms).
    ImpedanceTick,
    /// A part of the moving-base tick with the base moving as `kind` (pairs with a moving
    /// `[base]` only; see [`moving`]).
    Moving {
        /// How the base moves (any kind on any moving pair: the kinematics and the tree are
        /// the same, only the control law differs).
        kind: coopdyn_runtime::model::BaseKind,
        /// Which part.
        part: moving::MovingPart,
    },
}

impl TimedPart {
    /// The pair-level parts, in tick order.
    pub const PAIR_PARTS: [TimedPart; 9] = [
        TimedPart::State,
        TimedPart::TrackingCommand,
        TimedPart::ControlId,
        TimedPart::Matrices,
        TimedPart::ControlPaper,
        TimedPart::PaperTick,
        TimedPart::Tick,
        TimedPart::TrackTick,
        TimedPart::ImpedanceTick,
    ];

    /// The moving-base parts (pairs with a moving `[base]`), every base kind, in tick order.
    pub fn moving_parts() -> Vec<TimedPart> {
        use moving::{BASE_KINDS, MovingPart};
        let mut out = Vec::new();
        for part in [
            MovingPart::State,
            MovingPart::Control,
            MovingPart::TrackTick,
        ] {
            for kind in BASE_KINDS {
                out.push(TimedPart::Moving { kind, part });
            }
        }
        out
    }

    /// A short name (`arm1.mass_matrix`, `state`, `track_tick`,
    /// `moving.track_tick.free_floating`, ...).
    pub fn name(self) -> String {
        match self {
            TimedPart::Arm { arm, kernel } => format!("arm{}.{}", arm + 1, kernel.name()),
            TimedPart::State => "state".into(),
            TimedPart::TrackingCommand => "tracking_command".into(),
            TimedPart::ControlId => "control_id".into(),
            TimedPart::Matrices => "matrices".into(),
            TimedPart::ControlPaper => "control_paper".into(),
            TimedPart::PaperTick => "state+matrices+control_paper".into(),
            TimedPart::Tick => "tick".into(),
            TimedPart::TrackTick => "track_tick".into(),
            TimedPart::ImpedanceTick => "impedance_tick".into(),
            TimedPart::Moving { kind, part } => format!("moving.{}.{}", part.name(), kind.name()),
        }
    }
}

/// Wall time of `iterations` calls of `f`, cycling through `ring`.
fn run<S, T>(ring: &[S], iterations: u64, mut f: impl FnMut(&S) -> T) -> Duration {
    let n = usize::try_from(iterations).unwrap_or(usize::MAX);
    let start = Instant::now();
    for s in ring.iter().cycle().take(n) {
        // By reference: the result (a State is kilobytes) is kept, not copied into black_box.
        let r = f(black_box(s));
        black_box(&r);
    }
    start.elapsed()
}

/// Times one kernel of arm `A` on `(q, q̇, q̈)` of each ring entry.
fn time_arm<A: Arm<N>, const N: usize, const M: usize, const K: usize>(
    kernel: ArmKernel,
    ring: &[([f64; N], [f64; N], [f64; N])],
    iterations: u64,
) -> Duration {
    match kernel {
        ArmKernel::Trig => run(ring, iterations, |(q, _, _)| A::trig(q)),
        ArmKernel::TipPose => run(ring, iterations, |(q, _, _)| A::tip_pose(q)),
        ArmKernel::Jacobian => run(ring, iterations, |(q, _, _)| A::jacobian(q)),
        ArmKernel::JacobianDot => run(ring, iterations, |(q, qd, _)| A::jacobian_dot(q, qd)),
        ArmKernel::JacobianDotQd => run(ring, iterations, |(q, qd, _)| A::jacobian_dot_qd(q, qd)),
        ArmKernel::TipKinematics => run(ring, iterations, |(q, qd, _)| A::tip_kinematics(q, qd)),
        ArmKernel::MassMatrix => run(ring, iterations, |(q, _, _)| A::mass_matrix(q)),
        ArmKernel::Bias => run(ring, iterations, |(q, qd, _)| A::bias(q, qd)),
        ArmKernel::InverseDynamics => run(ring, iterations, |(q, qd, qdd)| {
            A::inverse_dynamics(q, qd, qdd)
        }),
        ArmKernel::ArmState => run(ring, iterations, |(q, qd, _)| {
            ArmState::<N, M, K>::new::<A>(q, qd, &BENCH_CONFIG)
        }),
    }
}

/// [`time_arm`] for the arm with index `arm`, its inputs cut from the ring first (so the timed
/// loop does not copy them).
struct TimeArm<'a, P: Pair<M, NA>, const M: usize, const NA: usize> {
    arm: usize,
    kernel: ArmKernel,
    ring: &'a [TickInputs<P, M, NA>],
    iterations: u64,
    out: Option<Duration>,
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> KernelVisitor<M> for TimeArm<'_, P, M, NA> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt) {
        if at.index != self.arm {
            return;
        }
        let ring = arm_inputs::<P, M, NA, N>(self.ring, at);
        self.out = Some(time_arm::<A, N, M, K>(self.kernel, &ring, self.iterations));
    }
}

/// The `(q, q̇, q̈)` of the arm at `at` from every entry of `ring`, cut out once so that a timed
/// loop over one arm's kernel does not copy them.
pub fn arm_inputs<P: Pair<M, NA>, const M: usize, const NA: usize, const N: usize>(
    ring: &[TickInputs<P, M, NA>],
    at: ArmAt,
) -> Vec<([f64; N], [f64; N], [f64; N])> {
    ring.iter()
        .map(|s| {
            (
                segment::<N>(s.q.as_flat(), at.joints),
                segment::<N>(s.qd.as_flat(), at.joints),
                segment::<N>(s.qdd.as_flat(), at.joints),
            )
        })
        .collect()
}

/// Wall time of `iterations` calls of `part`.
pub(super) fn time_part<P: Pair<M, NA>, const M: usize, const NA: usize>(
    part: TimedPart,
    ring: &[TickInputs<P, M, NA>],
    iterations: u64,
) -> Result<Duration, String> {
    Ok(match part {
        TimedPart::Moving { kind, .. } => {
            return Err(format!(
                "the moving-base part {} is for pairs with a moving [base] (this one is fixed; a {} base needs one)",
                part.name(),
                kind.name()
            ));
        }
        TimedPart::Arm { arm, kernel } => {
            let mut v = TimeArm {
                arm,
                kernel,
                ring,
                iterations,
                out: None,
            };
            <P::Arms as ArmSet<M, NA>>::for_each_kernel(&mut v);
            v.out
                .ok_or_else(|| format!("arm index {arm} (the pair has {NA} arms)"))?
        }
        part => {
            let mut scratch = PartScratch::<P, M, NA>::default();
            run(ring, iterations, |s| call_tick_part(part, s, &mut scratch))
        }
    })
}

/// What the tick-level parts write between calls: the torque output and the tracking integrator.
pub struct PartScratch<P: Pair<M, NA>, const M: usize, const NA: usize> {
    pub tau: P::Joints,
    pub tracking: TrackingState<P::Eps>,
    /// The tick's state, kept from call to call as a firmware loop keeps it (`tick_in`).
    pub tick: TickState<P, M, NA>,
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Default for PartScratch<P, M, NA> {
    fn default() -> Self {
        PartScratch {
            tau: P::Joints::ZERO,
            tracking: TrackingState::default(),
            tick: TickState::EMPTY,
        }
    }
}

/// One call of a tick-level `part` (not the per-arm kernels) on the ring entry `s`, its whole
/// result passed to `black_box`: the one definition of what each part runs, shared by
/// `time_part` ([`PairEntry::time_part`](crate::registry::PairEntry::time_part)) and the criterion
/// benches. Per-arm and moving-base parts do nothing here.
#[inline(always)]
pub fn call_tick_part<P: Pair<M, NA>, const M: usize, const NA: usize>(
    part: TimedPart,
    s: &TickInputs<P, M, NA>,
    scratch: &mut PartScratch<P, M, NA>,
) {
    type C<P, const M: usize, const NA: usize> = Cc<P, M, NA>;
    let cfg = BENCH_CONFIG;
    match part {
        TimedPart::Arm { .. } | TimedPart::Moving { .. } => {}
        TimedPart::State => {
            black_box(&C::<P, M, NA>::state(&s.q, &s.qd, &cfg));
        }
        TimedPart::TrackingCommand => {
            black_box(&C::<P, M, NA>::tracking_command(
                &s.state,
                &s.reference,
                &s.eps_d,
                Some(&s.eps_meas),
                &bench_gains::<M>(),
                BENCH_DT,
                &mut scratch.tracking,
            ));
        }
        TimedPart::ControlId => {
            black_box(&C::<P, M, NA>::control_id(&s.state, &s.tau_p, &s.tau_f));
        }
        TimedPart::Matrices => {
            black_box(&C::<P, M, NA>::matrices(&s.state));
        }
        TimedPart::ControlPaper => {
            black_box(&C::<P, M, NA>::control_paper(&s.mats, &s.tau_p, &s.tau_f));
        }
        TimedPart::PaperTick => {
            let st = C::<P, M, NA>::state(&s.q, &s.qd, &cfg);
            let mx = C::<P, M, NA>::matrices(&st);
            black_box(&C::<P, M, NA>::control_paper(&mx, &s.tau_p, &s.tau_f));
        }
        TimedPart::Tick => {
            let st = C::<P, M, NA>::tick_in(
                &s.q,
                &s.qd,
                &s.tau_p,
                &s.tau_f,
                &cfg,
                &mut scratch.tau,
                &mut scratch.tick,
            );
            let _ = black_box((st, &scratch.tau));
        }
        TimedPart::ImpedanceTick => {
            let st = C::<P, M, NA>::impedance_tick(
                &s.q,
                &s.qd,
                &s.reference,
                &s.h_int_d,
                &BENCH_IMPEDANCE,
                &cfg,
                &mut scratch.tau,
            );
            let _ = black_box((st, &scratch.tau));
        }
        TimedPart::TrackTick => {
            let st = C::<P, M, NA>::track_tick_in(
                &s.q,
                &s.qd,
                &s.reference,
                &s.eps_d,
                Some(&s.eps_meas),
                &bench_gains::<M>(),
                BENCH_DT,
                &mut scratch.tracking,
                &cfg,
                &mut scratch.tau,
                &mut scratch.tick,
            );
            let _ = black_box((st, &scratch.tau));
        }
    }
}

/// Latency (ns) of each of `iterations` `track_tick` calls, cycling through `ring`, after a
/// warm-up of one pass (at least 1000 ticks). Each tick is timed on its own with
/// [`Instant`], so the values include the clock's own cost (see [`timer_overhead_ns`]).
pub(super) fn tick_latencies<P: Pair<M, NA>, const M: usize, const NA: usize>(
    ring: &[TickInputs<P, M, NA>],
    iterations: usize,
) -> Vec<f64> {
    let mut scratch = PartScratch::<P, M, NA>::default();
    let mut tick = |s| call_tick_part(TimedPart::TrackTick, black_box(s), &mut scratch);
    for s in ring.iter().cycle().take(ring.len().max(1000)) {
        tick(s);
    }
    let mut out = Vec::with_capacity(iterations);
    for s in ring.iter().cycle().take(iterations) {
        let t0 = Instant::now();
        tick(s);
        out.push(t0.elapsed().as_nanos() as f64);
    }
    out
}
/// Median cost (ns) of timing an empty region with [`Instant`] (what `tick_latencies` values
/// include on top of the tick).
pub fn timer_overhead_ns() -> f64 {
    let mut v: Vec<f64> = (0..20_000)
        .map(|_| {
            let t0 = Instant::now();
            black_box(());
            t0.elapsed().as_nanos() as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}
