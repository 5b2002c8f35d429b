//! `[distribution]` (SPEC.md §2, §5): the kind, and for `weighted` one weight per arm.

use super::{DistributionToml, did_you_mean};
use crate::model::Distribution;

/// `c1 + c2 + … + cN` (`c1, c2` for two arms), for messages.
fn weight_names(n: usize, sep: &str) -> String {
    (1..=n)
        .map(|i| format!("c{i}"))
        .collect::<Vec<_>>()
        .join(sep)
}

/// The fix of a `c` problem for `n` arms: today's text for two arms.
fn weights_fix(n: usize) -> String {
    if n == 2 {
        return "give c = [c1, c2] with c1, c2 >= 0 and c1 + c2 = 1, e.g. c = [0.5, 0.5]".into();
    }
    let equal = vec![format!("{}", 1.0 / n as f64); n].join(", ");
    format!(
        "give c = [{}] (one weight per arm) with every c_i >= 0 and {} = 1, e.g. c = [{equal}]",
        weight_names(n, ", "),
        weight_names(n, " + ")
    )
}

/// `[distribution]` for a pair of `arms` arms (the weights of `weighted` are checked against that
/// count when there are at least two arms; fewer is reported on its own).
pub(super) fn distribution(
    d: &DistributionToml,
    arms: usize,
    bad: &mut dyn FnMut(&str, String, &str),
) -> Distribution {
    const KINDS: [&str; 4] = ["master_slave", "weighted", "orthogonal", "no_squeeze"];
    let kind = d.kind.as_str();
    if !KINDS.contains(&kind) {
        let fix = match did_you_mean(kind, KINDS.iter().copied()) {
            Some(s) => format!("did you mean '{s}'? (one of {})", KINDS.join(" | ")),
            None => format!("use one of {}", KINDS.join(" | ")),
        };
        bad(
            "distribution.kind",
            format!("unknown distribution kind '{kind}'"),
            &fix,
        );
        return Distribution::MasterSlave;
    }
    if kind != "weighted" {
        if d.c.is_some() {
            let msg = format!("c is used by kind = \"weighted\" only, not by '{kind}'");
            bad(
                "distribution.c",
                msg,
                "remove c, or set kind = \"weighted\"",
            );
        }
        return match kind {
            "master_slave" => Distribution::MasterSlave,
            "orthogonal" => Distribution::Orthogonal,
            _ => Distribution::NoSqueeze,
        };
    }
    // The weights' count is the pair's (or, when the arm count is itself wrong, what c gives).
    let n = if arms >= 2 {
        arms
    } else {
        d.c.as_ref().map_or(2, |c| c.len().max(2))
    };
    let fix = weights_fix(n);
    let Some(c) = &d.c else {
        let fix = if n == 2 {
            "add c = [c1, c2] with c1 + c2 = 1, e.g. c = [0.5, 0.5]".to_string()
        } else {
            format!("add {}", weights_fix(n).trim_start_matches("give "))
        };
        bad("distribution", "kind = \"weighted\" needs c".into(), &fix);
        return Distribution::MasterSlave;
    };
    if c.len() != n {
        let entries = if c.len() == 1 { "entry" } else { "entries" };
        let msg = format!(
            "c has {} {entries}; the pair has {n} arms (one weight per arm)",
            c.len()
        );
        bad("distribution.c", msg, &fix);
        return Distribution::MasterSlave;
    }
    let list = c.iter().map(|v| format!("{v}")).collect::<Vec<_>>();
    if c.iter().any(|v| !v.is_finite() || *v < 0.0) {
        let msg = format!(
            "c = [{}] has an entry that is negative or not finite",
            list.join(", ")
        );
        bad("distribution.c", msg, &fix);
    } else {
        let sum: f64 = c.iter().sum();
        if (sum - 1.0).abs() > 1e-9 {
            let msg = format!(
                "{} = {} = {sum}, not 1",
                weight_names(n, " + "),
                list.join(" + ")
            );
            bad("distribution.c", msg, &fix);
        }
    }
    Distribution::Weighted { c: c.clone() }
}
