//! `coopdyn bench`: latency of the full control tick (`track_tick`, tracking wrapper included)
//! over a long run on varied closure-consistent states, as `p50`/`p99`/`max` lines, and the
//! time of every kernel and part of the tick next to the generator's operation counts.
//! `--table` prints the README's performance table instead (see `scripts/bench_table.sh`).
//!
//! Timing loops run inside the pair's monomorphised closed-chain code
//! ([`PairEntry::bench_tick`], [`PairEntry::time_part`]): the registry is dynamic, the timed loop
//! is not. Keep timings out of unit tests: they are noisy.

use super::print_line;
use coopdyn_runtime::kernels::PairKernels;
use coopdyn_tools::reference::ClosedState;
use coopdyn_tools::registry::{
    ArmKernel, PairEntry, TimedPart, closed_state_ring, timer_overhead_ns,
};

/// Seed of the state ring (fixed, so runs are comparable).
pub const SEED: u64 = 0xC00D_D1A5;

/// Options of `coopdyn bench --pair`.
pub struct Options {
    /// Ticks timed one by one for the latency percentiles.
    pub iterations: usize,
    /// Closure-consistent states cycled through.
    pub states: usize,
}

/// Percentiles of a latency sample (ns).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Latency {
    pub p50: f64,
    pub p99: f64,
    pub max: f64,
    pub mean: f64,
}

impl Latency {
    /// Nearest-rank percentiles of `samples` (empty → all NaN).
    pub fn of(samples: &[f64]) -> Latency {
        let mut v = samples.to_vec();
        v.sort_by(f64::total_cmp);
        let rank = |p: f64| -> f64 {
            if v.is_empty() {
                return f64::NAN;
            }
            let k = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len());
            v[k - 1]
        };
        let mean = if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        };
        Latency {
            p50: rank(0.50),
            p99: rank(0.99),
            max: v.last().copied().unwrap_or(f64::NAN),
            mean,
        }
    }
}

/// Mean time (ns) per call of `part`: a batch calibrated to last ~5 ms, best of 15 batches (the
/// best-of-batches method of the Pinocchio baseline; shorter, more batches, so a busy shared
/// machine's preemptions are filtered out rather than averaged in).
pub fn ns_per_call(
    cc: &dyn PairEntry,
    part: TimedPart,
    states: &[ClosedState],
) -> Result<f64, String> {
    ns_per_call_of(|n| cc.time_part(part, states, n))
}

/// [`ns_per_call`] of any timed run: `time(n)` is the wall time of `n` calls.
pub fn ns_per_call_of(
    mut time: impl FnMut(u64) -> Result<std::time::Duration, String>,
) -> Result<f64, String> {
    let probe_n = 2_000u64;
    let probe = time(probe_n)?.as_secs_f64() / probe_n as f64;
    let n = ((0.005 / probe.max(1e-9)) as u64).clamp(probe_n, 5_000_000);
    let mut best = f64::INFINITY;
    for _ in 0..15 {
        let d = time(n)?;
        best = best.min(d.as_secs_f64() * 1e9 / n as f64);
    }
    Ok(best)
}

/// The full tick through the C ABI (`coopdyn_<pair>_track_tick`, called through its pointer) and
/// the Rust tick on the same compact ring, ns per call each: batches of ~5 ms as
/// [`ns_per_call_of`], alternating C and Rust, best of 15 each (so that a shared machine's drift
/// hits both alike); `None` when the pair has no C ABI in this build.
pub fn c_tick_ns(name: &str, states: &[ClosedState]) -> Result<Option<(f64, f64)>, String> {
    use coopdyn_capi::bench::{Via, find};
    let Some(time) = find(name) else {
        return Ok(None);
    };
    let probe_n = 2_000u64;
    let probe = time(states, probe_n, Via::C)?.as_secs_f64() / probe_n as f64;
    let n = ((0.005 / probe.max(1e-9)) as u64).clamp(probe_n, 5_000_000);
    let (mut c, mut rust) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..15 {
        c = c.min(time(states, n, Via::C)?.as_secs_f64() * 1e9 / n as f64);
        rust = rust.min(time(states, n, Via::Rust)?.as_secs_f64() * 1e9 / n as f64);
    }
    Ok(Some((c, rust)))
}

/// The generator's operation count of `kernel` for arm `arm` (None for non-generated parts).
pub fn ops(pair: &dyn PairKernels, arm: usize, kernel: ArmKernel) -> Option<usize> {
    let counts = pair.arm(arm)?.op_counts();
    counts
        .iter()
        .find(|(name, _)| *name == kernel.name())
        .map(|&(_, n)| n)
}

/// `coopdyn bench --pair NAME`.
pub fn run(name: &str, opts: &Options) -> Result<(), String> {
    let cc = super::find_pair(name)?;
    let pair = cc.kernels();
    let states = closed_state_ring(cc.model(), opts.states.max(1), SEED)?;
    let dofs: Vec<String> = cc.dofs().iter().map(|d| d.to_string()).collect();
    let samples = cc.bench_tick(&states, opts.iterations.max(1))?;
    let lat = Latency::of(&samples);
    let overhead = timer_overhead_ns();
    print_line(&format!(
        "# pair {name} ({} joints): track_tick (tracking wrapper included) timed one by one \
         over {} ticks cycling through {} closure-consistent states",
        dofs.join("+"),
        samples.len(),
        states.len()
    ))?;
    print_line(&format!("p50 {:.1} ns", lat.p50))?;
    print_line(&format!("p99 {:.1} ns", lat.p99))?;
    print_line(&format!("max {:.1} ns", lat.max))?;
    print_line(&format!("mean {:.1} ns", lat.mean))?;
    print_line(&format!(
        "# each sample includes one clock reading, {overhead:.0} ns (median) on this machine"
    ))?;
    print_line("")?;
    print_line("# per-arm kernels (mean of a batch, best of 15; ops = generator operation count)")?;
    let arms = cc.dofs().len();
    let mut head = format!("{:<18}", "kernel");
    for i in 1..=arms {
        head.push_str(&format!(
            " {:>7} {:>10}",
            format!("ops{i}"),
            format!("ns{i}")
        ));
    }
    print_line(&head)?;
    let fmt_ops = |o: Option<usize>| o.map_or_else(|| "-".to_string(), |n| n.to_string());
    for kernel in ArmKernel::ALL {
        let mut line = format!("{:<18}", kernel.name());
        for arm in 0..arms {
            let t = ns_per_call(cc, TimedPart::Arm { arm, kernel }, &states)?;
            line.push_str(&format!(
                " {:>7} {:>10.1}",
                fmt_ops(ops(pair, arm, kernel)),
                t
            ));
        }
        print_line(&line)?;
    }
    print_line("")?;
    print_line("# parts of the tick (mean of a batch, best of 15)")?;
    for part in TimedPart::PAIR_PARTS {
        let t = ns_per_call(cc, part, &states)?;
        print_line(&format!("{:<30} {:>10.1} ns", part.name(), t))?;
    }
    if let Some(kind) = cc.base_kind() {
        print_line("")?;
        print_line(&format!(
            "# the moving-base tick (MovingChain; the pair's base is {}, every kind timed: the \
             base at its [base] pose with a small twist; mean of a batch, best of 15)",
            kind.name()
        ))?;
        for part in TimedPart::moving_parts() {
            let t = ns_per_call(cc, part, &states)?;
            print_line(&format!("{:<38} {:>10.1} ns", part.name(), t))?;
        }
    }
    if let Some((c, rust)) = c_tick_ns(name, &states)? {
        print_line("")?;
        print_line(&format!(
            "# track_tick through the C ABI (coopdyn_{name}_track_tick via its pointer) and in \
             Rust, same inputs (mean of a batch, best of 15)"
        ))?;
        print_line(&format!("{:<30} {c:>10.1} ns", "track_tick (C ABI)"))?;
        print_line(&format!(
            "{:<30} {rust:>10.1} ns",
            "track_tick (Rust, same ring)"
        ))?;
        print_line(&format!("{:<30} {:>10.3}", "C / Rust", c / rust))?;
    }
    Ok(())
}

/// `coopdyn bench`: `--table` prints the README table, otherwise `--pair NAME` is required.
pub fn dispatch(
    pair: Option<&str>,
    opts: &Options,
    table: bool,
    pinocchio: &[String],
    sitting: &super::bench_table::Sitting,
) -> Result<(), String> {
    match (table, pair) {
        (true, None) => super::bench_table::run(opts, pinocchio, sitting),
        (true, Some(_)) => Err("--table covers every compiled-in pair; drop --pair".into()),
        (false, Some(name)) => run(name, opts),
        (false, None) => Err("bench needs --pair NAME (see `coopdyn pairs`) or --table".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::Latency;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=100).rev().map(f64::from).collect();
        let l = Latency::of(&v);
        assert_eq!((l.p50, l.p99, l.max), (50.0, 99.0, 100.0));
        assert!((l.mean - 50.5).abs() < 1e-12);
        let one = Latency::of(&[7.0]);
        assert_eq!((one.p50, one.p99, one.max), (7.0, 7.0, 7.0));
        assert!(Latency::of(&[]).p50.is_nan());
    }
}
