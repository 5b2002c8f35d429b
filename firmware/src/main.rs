//! The UR5 pair's firmware loop on a Cortex-M4F/M7 (`thumbv7em-none-eabihf`), run under QEMU
//! (`mps2-an386`): every control period one full `track_tick` with its status checked, then the
//! plant (the pair's closed-chain forward dynamics, an Euler step), as in
//! `examples/firmware_loop.rs`. Prints one line per tick over semihosting — the step, the status
//! bits and the twelve torques as the hex of their bits — which `scripts/firmware_qemu.sh`
//! compares with the host's (`examples/firmware_reference.rs`, the same `scenario.rs`). A fatal
//! status prints why and ends the run with exit code 1.
//!
//! `cargo run --release` in this folder (README, "Firmware (Cortex-M)", says how to get the
//! target).
#![no_std]
#![no_main]
#![forbid(unsafe_code)]

use coopdyn_firmware::io::{self, Line};
use coopdyn_firmware::scenario::{self, Scenario, Stop, TICKS};
use core::fmt::Write;
use cortex_m_rt::entry;

// cortex-m-rt's reset handler calls this after initialising RAM (and painting the stack).
#[entry]
fn main() -> ! {
    io::run(|out| {
        let mut line = Line::new();
        let mut sc = match Scenario::new() {
            Ok(sc) => sc,
            Err(stop) => return report(out, &mut line, stop),
        };
        for step in 0..TICKS {
            let status = match sc.step(step) {
                Ok(status) => status,
                Err(stop) => return report(out, &mut line, stop),
            };
            if !line.emit(out, |l| scenario::write_line(l, step, status, &sc.tau)) {
                return false;
            }
        }
        line.emit(out, |l| writeln!(l, "done {TICKS} ticks"))
    })
}

/// Prints why the loop stopped (on a fatal tick status the torques hold the safe value) and
/// returns false.
fn report(out: &mut cortex_m_semihosting::hio::HostStream, line: &mut Line, stop: Stop) -> bool {
    let _ = line.emit(out, |l| match stop {
        Stop::NoHome => writeln!(l, "fatal: the pair has no 12-joint `home`"),
        Stop::Tick { step, status } => writeln!(l, "fatal: step {step}: tick status {status}"),
        Stop::Plant { step, status } => writeln!(l, "fatal: step {step}: plant status {status}"),
    });
    false
}
