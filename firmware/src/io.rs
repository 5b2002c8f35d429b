//! Semihosting output and exit, shared by the firmware binaries.

use core::fmt::Write;
use cortex_m_semihosting::{debug, hio};

/// A line built in place (one semihosting write per line instead of one per fragment).
pub struct Line {
    buf: [u8; 512],
    len: usize,
}

impl Line {
    pub const fn new() -> Line {
        Line {
            buf: [0; 512],
            len: 0,
        }
    }

    /// Formats one line with `f` and writes it to the host; false if either failed.
    pub fn emit(
        &mut self,
        out: &mut hio::HostStream,
        f: impl FnOnce(&mut Line) -> core::fmt::Result,
    ) -> bool {
        self.len = 0;
        f(self).is_ok() && out.write_all(&self.buf[..self.len]).is_ok()
    }
}

impl Default for Line {
    fn default() -> Line {
        Line::new()
    }
}

impl Write for Line {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let end = self.len + s.len();
        let dst = self.buf.get_mut(self.len..end).ok_or(core::fmt::Error)?;
        dst.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// Runs `body` with the host's stdout, then ends the run ([`exit_after_loop`]) with success if
/// it returned true.
pub fn run(body: impl FnOnce(&mut hio::HostStream) -> bool) -> ! {
    let ok = match hio::hstdout() {
        Ok(mut out) => body(&mut out),
        Err(()) => false,
    };
    exit_after_loop(ok)
}

/// Ends the QEMU run through semihosting (exit code 0 or 1). Kept out of line:
/// `scripts/firmware_qemu.py` stops here, after the loop, to read the painted stack.
#[inline(never)]
pub fn exit_after_loop(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    // Not reached under QEMU; on a board without a debugger attached, idle.
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    // The loops have no panicking paths by design (statuses are checked); should one appear,
    // say where and fail the run.
    if let Ok(mut out) = hio::hstdout() {
        let _ = writeln!(out, "panic: {info}");
    }
    exit_after_loop(false)
}
