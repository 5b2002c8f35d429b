//! What the firmware binaries share: the loop's [`scenario`] (also run on the host by
//! `examples/firmware_reference.rs`), the size and stack [`probe`] inputs, and the semihosting
//! plumbing ([`io`]: output lines, the exit, the panic handler).
#![no_std]
#![forbid(unsafe_code)]

pub mod io;
pub mod probe;
pub mod scenario;
