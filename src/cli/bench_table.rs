//! `coopdyn bench --table`: the README's performance table (markdown) for every compiled-in
//! pair — kernel, generator ops, ns, Pinocchio ns, ratio — from timings taken now and the output
//! of the Pinocchio baseline run in the same sitting (`--pinocchio PAIR=FILE`, see
//! `scripts/bench_table.sh`).

use super::bench::{Latency, Options, SEED, c_tick_ns, ns_per_call, ops};
use super::print_line;
use coopdyn_runtime::model::BaseKind;
use coopdyn_tools::registry::timing::moving::{BASE_KINDS, MovingPart};
use coopdyn_tools::registry::{ArmKernel, TimedPart, closed_state_ring};
use std::collections::BTreeMap;

/// Rounds of the interleaved full-tick measurement (each one `ns_per_call`, best of 15 batches).
const TICK_ROUNDS: usize = 5;

/// Timings of the Pinocchio baseline (`pin_tick` output: `name   value ns` lines).
#[derive(Clone, Debug, Default)]
pub struct Baseline {
    values: BTreeMap<String, f64>,
}

impl Baseline {
    /// Parse `pin_tick`'s output; lines that are not `<name> <value> ns` are ignored.
    pub fn parse(text: &str) -> Baseline {
        let mut values = BTreeMap::new();
        for line in text.lines() {
            let mut it = line.trim_end().rsplitn(3, char::is_whitespace);
            let (Some("ns"), Some(v), Some(name)) = (it.next(), it.next(), it.next()) else {
                continue;
            };
            if let Ok(v) = v.parse::<f64>() {
                values.insert(name.trim().to_string(), v);
            }
        }
        Baseline { values }
    }

    /// A timing by name, e.g. `crba x2 arms`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.values.get(name).copied()
    }

    /// Per-arm CRBA (ns): `pin_kernels`' own line, or half the tick baseline's two-arm one.
    pub fn crba(&self) -> Option<f64> {
        (self.get("crba per arm")).or_else(|| self.get("crba x2 arms").map(|v| v / 2.0))
    }

    /// Per-arm nonLinearEffects (ns).
    pub fn nle(&self) -> Option<f64> {
        (self.get("nle (rnea) per arm")).or_else(|| self.get("nle (rnea) x2 arms").map(|v| v / 2.0))
    }

    /// Per-arm Jacobian + classical acceleration (ns): the baseline's per-arm kernels (CRBA,
    /// NLE, forward kinematics with velocities, joint Jacobians, frame Jacobian, classical
    /// acceleration, frame velocity) minus its CRBA and NLE; or `pin_kernels`' direct timing.
    pub fn jac_acc(&self) -> Option<f64> {
        if let Some(v) = self.get("jacobian + classical acc") {
            return Some(v);
        }
        let all = self.get("per-arm kernels x2")?;
        Some((all - self.get("crba x2 arms")? - self.get("nle (rnea) x2 arms")?) / 2.0)
    }
}

fn parse_pinocchio(args: &[String]) -> Result<BTreeMap<String, Baseline>, String> {
    let mut out = BTreeMap::new();
    for a in args {
        let (pair, file) = a
            .split_once('=')
            .ok_or_else(|| format!("--pinocchio expects PAIR=FILE, got '{a}'"))?;
        let text = std::fs::read_to_string(file)
            .map_err(|e| format!("cannot read Pinocchio output '{file}': {e}"))?;
        let b = Baseline::parse(&text);
        if b.values.is_empty() {
            return Err(format!("'{file}' holds no '<name> <value> ns' lines"));
        }
        out.insert(pair.to_string(), b);
    }
    Ok(out)
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| format!("{x:.0}"))
}

fn ratio(ours: f64, theirs: Option<f64>, target: Option<f64>) -> String {
    match theirs {
        Some(t) if ours > 0.0 => {
            let r = t / ours;
            match target {
                Some(g) => format!(
                    "{r:.2}× ({} ≥ {g}×)",
                    if r >= g { "meets" } else { "misses" }
                ),
                None => format!("{r:.2}×"),
            }
        }
        _ => String::new(),
    }
}

/// Where and how the table was measured (its first line).
pub struct Sitting<'a> {
    pub date: Option<&'a str>,
    pub machine: Option<&'a str>,
    /// How both sides were built; `None`: [`DEFAULT_BUILD`].
    pub build: Option<&'a str>,
}

/// The table's build line by default.
pub const DEFAULT_BUILD: &str = "`cargo build --release` (no target-cpu flags); coopdyn and the \
     Pinocchio baseline (C++ -O3, `pin_tick`)";

/// `coopdyn bench --table`. `pinocchio` holds `PAIR=FILE` (the tick baseline `pin_tick`'s output)
/// and `PAIR.armK=FILE` (`scripts/pin_kernels.cpp`'s per-arm kernels; preferred for the kernels).
pub fn run(opts: &Options, pinocchio: &[String], sitting: &Sitting) -> Result<(), String> {
    let baselines = parse_pinocchio(pinocchio)?;
    print_line(&format!(
        "Measured {} on {}, {} run back to back. ns = mean per call of a \
         batch cycling through {} closure-consistent states, best of 15 batches of ~5 ms (the full \
         tick: best of {TICK_ROUNDS} such measurements, interleaved across the pairs; Pinocchio: \
         best of 5 batches of 200000 calls); ratio = Pinocchio ns / coopdyn ns. Regenerate with \
         `scripts/bench_table.sh`.",
        sitting.date.unwrap_or("(date not given)"),
        sitting.machine.unwrap_or("(machine not given)"),
        sitting.build.unwrap_or(DEFAULT_BUILD),
        opts.states
    ))?;
    let mut ticks: Vec<(String, f64)> = Vec::new();
    // The default 6-joint pair first: the others are compared with it.
    let mut order: Vec<_> = coopdyn_generated::PAIRS.to_vec();
    order.sort_by_key(|p| p.model().name != "ur5_pair");
    let rings = order
        .iter()
        .map(|cc| closed_state_ring(cc.model(), opts.states.max(1), SEED))
        .collect::<Result<Vec<_>, _>>()?;
    // The full tick of every pair in interleaved rounds, best per pair: a shared machine's speed
    // drifts over seconds, and the pairs' ticks are compared with each other.
    // The C ABI's tick (and the Rust tick on its compact ring) in the same rounds.
    let mut best_tick = vec![f64::INFINITY; order.len()];
    let mut best_c: Vec<Option<(f64, f64)>> = vec![None; order.len()];
    // The moving-base firmware tick of the pairs with a moving [base], every kind, same rounds.
    let mut best_moving: Vec<BTreeMap<&'static str, f64>> = vec![BTreeMap::new(); order.len()];
    for _ in 0..TICK_ROUNDS {
        for (i, cc) in order.iter().enumerate() {
            best_tick[i] = best_tick[i].min(ns_per_call(*cc, TimedPart::TrackTick, &rings[i])?);
            if cc.base_kind().is_some() {
                for kind in BASE_KINDS {
                    let part = TimedPart::Moving {
                        kind,
                        part: MovingPart::TrackTick,
                    };
                    let t = ns_per_call(*cc, part, &rings[i])?;
                    let e = best_moving[i].entry(kind.name()).or_insert(f64::INFINITY);
                    *e = e.min(t);
                }
            }
            if let Some((c, rust)) = c_tick_ns(cc.model().name, &rings[i])? {
                let (bc, br) = best_c[i].unwrap_or((f64::INFINITY, f64::INFINITY));
                best_c[i] = Some((bc.min(c), br.min(rust)));
            }
        }
    }
    let mut c_ratios = Vec::new();
    let mut moving_rows = Vec::new();
    for ((((cc, states), &best), &c_tick), moving) in order
        .into_iter()
        .zip(&rings)
        .zip(&best_tick)
        .zip(&best_c)
        .zip(&best_moving)
    {
        let pair = cc.kernels();
        let name = cc.model().name;
        let base = baselines.get(name);
        let dofs: Vec<String> = cc.dofs().iter().map(|d| d.to_string()).collect();
        print_line("")?;
        print_line(&format!(
            "#### {name} ({} joints{})",
            dofs.join("+"),
            if base.is_some() {
                ", Pinocchio tick baseline on the same URDF"
            } else if baselines
                .keys()
                .any(|k| k.starts_with(&format!("{name}.arm")))
            {
                "; Pinocchio per-arm kernels only: the tick baseline needs two identical 6-joint arms"
            } else {
                "; no Pinocchio baseline"
            }
        ))?;
        print_line("")?;
        print_line("| kernel | ops | ns | Pinocchio ns | ratio |")?;
        print_line("|---|---:|---:|---:|---:|")?;
        for arm in 0..cc.dofs().len() {
            let arm_base = baselines.get(&format!("{name}.arm{}", arm + 1)).or(base);
            let t = |k: ArmKernel| ns_per_call(cc, TimedPart::Arm { arm, kernel: k }, states);
            let o = |k: ArmKernel| ops(pair, arm, k);
            let ocell = |v: Option<usize>| v.map_or_else(|| "–".to_string(), |n| n.to_string());
            let mut times = BTreeMap::new();
            for k in ArmKernel::ALL {
                times.insert(k.name(), t(k)?);
            }
            let tk = |k: ArmKernel| times.get(k.name()).copied().unwrap_or(f64::NAN);
            for k in ArmKernel::ALL {
                let (pin, target) = match k {
                    ArmKernel::MassMatrix => (arm_base.and_then(Baseline::crba), Some(2.0)),
                    ArmKernel::Bias => (arm_base.and_then(Baseline::nle), Some(3.0)),
                    ArmKernel::TipKinematics => (arm_base.and_then(Baseline::jac_acc), Some(2.0)),
                    _ => (None, None),
                };
                let label = match k {
                    ArmKernel::MassMatrix => "mass_matrix (D) vs CRBA".to_string(),
                    ArmKernel::Bias => "bias (C) vs nonLinearEffects".to_string(),
                    ArmKernel::TipKinematics => {
                        "tip_kinematics (pose, J, J̇q̇) vs J + classical acc.".to_string()
                    }
                    ArmKernel::ArmState => "arm_state (tip_kinematics + J⁻¹ + null space)".into(),
                    _ => k.name().to_string(),
                };
                print_line(&format!(
                    "| arm{} {label} | {} | {:.1} | {} | {} |",
                    arm + 1,
                    ocell(o(k)),
                    tk(k),
                    cell(pin),
                    ratio(tk(k), pin, target)
                ))?;
                if k == ArmKernel::JacobianDotQd {
                    let sum = tk(ArmKernel::Jacobian) + tk(ArmKernel::JacobianDotQd);
                    let so = o(ArmKernel::Jacobian)
                        .zip(o(ArmKernel::JacobianDotQd))
                        .map(|(a, b)| a + b);
                    let pin = arm_base.and_then(Baseline::jac_acc);
                    print_line(&format!(
                        "| arm{} jacobian + jacobian_dot_qd vs J + classical acc. | {} | {sum:.1} | {} | {} |",
                        arm + 1,
                        ocell(so),
                        cell(pin),
                        ratio(sum, pin, Some(2.0))
                    ))?;
                }
            }
        }
        let mut parts = BTreeMap::new();
        for p in TimedPart::PAIR_PARTS {
            parts.insert(p.name(), ns_per_call(cc, p, states)?);
        }
        let tp = |p: TimedPart| parts.get(&p.name()).copied().unwrap_or(f64::NAN);
        // The parts' own track_tick measurement is one more round.
        let tt = best.min(tp(TimedPart::TrackTick));
        for p in [
            TimedPart::State,
            TimedPart::TrackingCommand,
            TimedPart::ControlId,
            TimedPart::Tick,
            TimedPart::ImpedanceTick,
            TimedPart::Matrices,
            TimedPart::ControlPaper,
        ] {
            print_line(&format!("| {} | – | {:.1} | | |", p.name(), tp(p)))?;
        }
        let id = base.and_then(|b| b.get("tick via rnea (smart)"));
        let paper = base.and_then(|b| b.get("full closed-chain tick"));
        let pt = tp(TimedPart::PaperTick);
        print_line(&format!(
            "| paper-form tick (state + matrices + control_paper) vs paper form | – | {pt:.1} | {} | {} |",
            cell(paper),
            ratio(pt, paper, None)
        ))?;
        if base.is_none() {
            print_line(&format!(
                "| **full tick (track_tick_in)** | – | **{tt:.1}** | | |"
            ))?;
        }
        if base.is_some() {
            print_line(&format!(
                "| **full tick (track_tick_in)** vs inverse-dynamics form | – | **{tt:.1}** | {} | {} |",
                cell(id),
                ratio(tt, id, Some(5.0))
            ))?;
            print_line(&format!(
                "| **full tick (track_tick_in)** vs paper form | – | **{tt:.1}** | {} | {} |",
                cell(paper),
                ratio(tt, paper, Some(9.0))
            ))?;
        }
        if let Some((c, rust)) = c_tick {
            print_line(&format!(
                "| full tick through the C ABI (`coopdyn_{name}_track_tick`, called through its pointer) | – | {c:.1} | | {:.3}× the Rust tick on the same inputs ({rust:.1} ns) |",
                c / rust
            ))?;
            c_ratios.push(format!("{name} {:.3}×", c / rust));
        }
        let lat = Latency::of(&cc.bench_tick(states, opts.iterations.max(1))?);
        print_line(&format!(
            "| full tick latency p50 / p99 / max over {} ticks (one clock reading each) | – | {:.0} / {:.0} / {:.0} | | |",
            opts.iterations, lat.p50, lat.p99, lat.max
        ))?;
        ticks.push((name.to_string(), tt));
        if cc.base_kind().is_some() {
            for kind in BASE_KINDS {
                for part in [MovingPart::State, MovingPart::Control] {
                    let p = TimedPart::Moving { kind, part };
                    let t = ns_per_call(cc, p, states)?;
                    print_line(&format!("| {} | – | {t:.1} | | |", p.name()))?;
                }
            }
            for kind in BASE_KINDS {
                let t = moving.get(kind.name()).copied().unwrap_or(f64::NAN);
                print_line(&format!(
                    "| **moving-base tick (MovingChain::track_tick_in), {} base** | – | **{t:.1}** | | |",
                    kind.name()
                ))?;
                moving_rows.push((name, kind, t, cc.dofs()));
            }
        }
    }
    if !c_ratios.is_empty() {
        print_line("")?;
        print_line(&format!(
            "Full tick through the C ABI relative to the Rust tick (same inputs, same rounds): {}.",
            c_ratios.join(", ")
        ))?;
    }
    if let Some(&(_, six)) = ticks.iter().find(|(n, _)| n == "ur5_pair") {
        print_line("")?;
        let rel: Vec<String> = ticks
            .iter()
            .filter(|(n, _)| n != "ur5_pair")
            .map(|(n, t)| format!("{n} {:.2}×", t / six))
            .collect();
        if !rel.is_empty() {
            print_line(&format!(
                "Full tick relative to ur5_pair's (target for the 7-joint pair: ≤ 1.6×): {}.",
                rel.join(", ")
            ))?;
        }
        let moving: Vec<String> = moving_rows
            .iter()
            .map(|(n, kind, t, dofs)| {
                // Issue 13's targets are for two 6-joint arms: free-floating ≤ 1.6×,
                // free-flying ≤ 1.8× the fixed ur5_pair tick.
                let target = match kind {
                    BaseKind::FreeFloating => Some(1.6),
                    BaseKind::FreeFlying => Some(1.8),
                    BaseKind::Fixed => None,
                }
                .filter(|_| dofs.as_slice() == [6, 6]);
                let r = t / six;
                let verdict = target.map_or_else(String::new, |x| {
                    format!(" ({} ≤ {x}×)", if r <= x { "meets" } else { "misses" })
                });
                format!("{n} {} {r:.2}×{verdict}", kind.name())
            })
            .collect();
        if !moving.is_empty() {
            print_line("")?;
            print_line(&format!(
                "Moving-base tick relative to ur5_pair's full tick: {}.",
                moving.join(", ")
            ))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::Baseline;

    const PIN_TICK: &str = "crba x2 arms                    1121.6 ns\n\
        nle (rnea) x2 arms              1407.9 ns\n\
        per-arm kernels x2              3964.6 ns\n\
        full closed-chain tick          6713.3 ns\n\
        tick via rnea (smart)           3742.0 ns\n\
        max |tau_paper - tau_rnea| over 256 states: 1.907e-06\n";

    #[test]
    fn parses_the_tick_baseline() {
        let b = Baseline::parse(PIN_TICK);
        assert_eq!(b.get("tick via rnea (smart)"), Some(3742.0));
        assert_eq!(b.get("full closed-chain tick"), Some(6713.3));
        assert_eq!(b.crba(), Some(560.8));
        assert_eq!(b.nle(), Some(703.95));
        let j = b.jac_acc().unwrap();
        assert!((j - (3964.6 - 1121.6 - 1407.9) / 2.0).abs() < 1e-9);
        assert_eq!(b.get("max |tau_paper - tau_rnea| over 256 states:"), None);
    }

    #[test]
    fn per_arm_kernel_lines_take_precedence() {
        let b = Baseline::parse(
            "# arm to tool0: 6 joints\ncrba per arm  379.2 ns\nnle (rnea) per arm 877.8 ns\n\
             jacobian + classical acc 788.9 ns\n",
        );
        assert_eq!(
            (b.crba(), b.nle(), b.jac_acc()),
            (Some(379.2), Some(877.8), Some(788.9))
        );
        assert!(
            Baseline::parse("no timings here\n")
                .get("crba per arm")
                .is_none()
        );
    }
}
