//! The subcommands.

pub mod bench;
pub mod bench_table;
pub mod de_pascali;
pub mod demo;
pub mod eval;
pub mod gen_crate;
pub mod moving_report;
pub mod pairs;
pub mod plots;
pub mod scenario;
pub mod scenario_report;
pub mod simulate;

use coopdyn_tools::registry::PairEntry;

/// The registry entry of the compiled-in pair called `name`, or an error listing the available
/// ones.
pub fn find_pair(name: &str) -> Result<&'static dyn PairEntry, String> {
    let pairs = coopdyn_generated::PAIRS;
    pairs.iter().copied().find(|p| p.model().name == name).ok_or_else(|| {
        let names: Vec<&str> = pairs.iter().map(|p| p.model().name).collect();
        format!("unknown pair '{name}' (compiled-in pairs: {}; add one with a `pair-<name>` feature or COOPDYN_PAIR)", names.join(", "))
    })
}

/// Writes `text` and a newline to stdout; a closed pipe is an error, not a panic.
pub fn print_line(text: &str) -> Result<(), String> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|_| out.flush())
        .map_err(|e| format!("cannot write to stdout: {e}"))
}
