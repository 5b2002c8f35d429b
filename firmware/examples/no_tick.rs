//! Size probe baseline: `examples/tick.rs` without the `track_tick` call (the same inputs through
//! `black_box`, their `q` printed in place of the torques).
#![no_std]
#![no_main]
#![forbid(unsafe_code)]

use coopdyn_firmware::io::{self, Line};
use coopdyn_firmware::probe::Inputs;
use coopdyn_firmware::scenario::{self, TICKS};
use coopdyn_runtime::closed_chain::Status;
use core::fmt::Write;
use core::hint::black_box;
use cortex_m_rt::entry;

#[entry]
fn main() -> ! {
    io::run(|out| {
        let mut line = Line::new();
        let mut inputs = Inputs::fixed();
        for step in 0..TICKS {
            let i = black_box(&mut inputs);
            if !line.emit(out, |l| scenario::write_line(l, step, Status::OK, &i.q)) {
                return false;
            }
        }
        line.emit(out, |l| writeln!(l, "done {TICKS} ticks"))
    })
}
