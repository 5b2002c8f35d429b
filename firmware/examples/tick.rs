//! Size and stack probe: `track_tick` alone, once per period on [`Inputs::fixed`] (through
//! `black_box`), status checked, torques printed. Its flash size minus `no_tick`'s is what the
//! tick adds to a firmware; its stack high-water mark is the tick's (plus the printing).
//! `scripts/firmware_qemu.sh --probes` builds and measures both.
#![no_std]
#![no_main]
#![forbid(unsafe_code)]

use coopdyn_firmware::io::{self, Line};
use coopdyn_firmware::probe::Inputs;
use coopdyn_firmware::scenario::{self, TICKS};
use coopdyn_generated::ur5_pair::ClosedChain;
use core::fmt::Write;
use core::hint::black_box;
use cortex_m_rt::entry;

#[entry]
fn main() -> ! {
    io::run(|out| {
        let mut line = Line::new();
        let mut inputs = Inputs::fixed();
        let mut tau = [0.0; 12];
        for step in 0..TICKS {
            let i = black_box(&mut inputs);
            let status = ClosedChain::track_tick(
                &i.q,
                &i.qd,
                &i.reference,
                &i.eps_desired,
                None,
                &i.gains,
                i.dt,
                &mut i.tracking,
                &i.cfg,
                &mut tau,
            );
            if status.is_fatal() {
                let _ = line.emit(out, |l| {
                    writeln!(l, "fatal: step {step}: tick status {status}")
                });
                return false;
            }
            if !line.emit(out, |l| scenario::write_line(l, step, status, &tau)) {
                return false;
            }
        }
        line.emit(out, |l| writeln!(l, "done {TICKS} ticks"))
    })
}
