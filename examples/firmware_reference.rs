//! The host's run of the firmware loop (`firmware/`): the same `scenario.rs` the Cortex-M firmware
//! runs, printing the same lines (step, status bits, the twelve torques as the hex of their bits)
//! so `scripts/firmware_qemu.sh` can compare the two bit for bit.
//! `cargo run --release --example firmware_reference` (`COOPDYN_FIRMWARE_TICKS` at build time
//! sets the number of ticks, as for the firmware; default 500).

#[path = "../firmware/src/scenario.rs"]
mod scenario;

use scenario::{Scenario, Stop, TICKS};
use std::io::Write;

fn main() {
    if let Err(e) = run() {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut line = String::new();
    let mut sc = Scenario::new().map_err(describe)?;
    for step in 0..TICKS {
        let status = sc.step(step).map_err(describe)?;
        line.clear();
        scenario::write_line(&mut line, step, status, &sc.tau).map_err(|e| e.to_string())?;
        out.write_all(line.as_bytes())
            .map_err(|e| format!("error: {e}"))?;
    }
    writeln!(out, "done {TICKS} ticks")
        .and_then(|()| out.flush())
        .map_err(|e| format!("error: {e}"))
}

fn describe(stop: Stop) -> String {
    match stop {
        Stop::NoHome => "fatal: the pair has no 12-joint `home`".into(),
        Stop::Tick { step, status } => format!("fatal: step {step}: tick status {status}"),
        Stop::Plant { step, status } => format!("fatal: step {step}: plant status {status}"),
    }
}
