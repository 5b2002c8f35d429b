//! The firmware loop's scenario, shared to the character by the firmware (`firmware/src/main.rs`,
//! Cortex-M) and its host twin (`examples/firmware_reference.rs`, which includes this file with
//! `#[path]`): both sides run the same f64 operations in the same order, so their torques must
//! agree to the bit (`scripts/firmware_qemu.sh` compares them).
//!
//! It is `examples/firmware_loop.rs` without `std`: the UR5 pair holds the object at `home`,
//! squeezes it with 10 N and lifts it by 5 cm over the first second (cosine profile), each period
//! one full `track_tick_in` (the tick's state kept in the scenario) with its status checked, then the "robot" — the pair's own closed-chain
//! forward dynamics — integrated by an Euler step. Trigonometry through `libm` (as in the kernels)
//! and no `powi`, so no platform math library is involved on either side.

use coopdyn_generated::ur5_pair::{ClosedChain, MODEL, TickState};
use coopdyn_runtime::closed_chain::{Config, Gains, ObjectReference, Status, TrackingState};
use core::f64::consts::PI;
use nalgebra::SVector;

/// Control period (1 kHz).
pub const DT: f64 = 1e-3;
/// Joints of the pair (6 + 6).
pub const JOINTS: usize = 12;
/// Control periods run: `COOPDYN_FIRMWARE_TICKS` at build time, default 500.
pub const TICKS: u32 = match option_env!("COOPDYN_FIRMWARE_TICKS") {
    Some(s) => parse_count(s),
    None => 500,
};

const fn parse_count(s: &str) -> u32 {
    let b = s.as_bytes();
    assert!(!b.is_empty(), "COOPDYN_FIRMWARE_TICKS must be a count");
    let mut n: u32 = 0;
    let mut i = 0;
    while i < b.len() {
        assert!(
            b[i].is_ascii_digit(),
            "COOPDYN_FIRMWARE_TICKS must be a count"
        );
        n = n * 10 + (b[i] - b'0') as u32;
        i += 1;
    }
    n
}

/// Why the loop stopped early.
#[derive(Clone, Copy, Debug)]
pub enum Stop {
    /// The pair's `MODEL` has no `home`.
    NoHome,
    /// `track_tick` returned a fatal status (the torques hold the safe value).
    Tick { step: u32, status: Status },
    /// The plant's forward dynamics failed.
    Plant { step: u32, status: Status },
}

/// The loop's preallocated state.
pub struct Scenario {
    cfg: Config,
    gains: Gains<6>,
    tracking: TrackingState<SVector<f64, 6>>,
    reference: ObjectReference<6>,
    eps_desired: SVector<f64, 6>,
    z0: f64,
    q: [f64; JOINTS],
    qd: [f64; JOINTS],
    /// The torques of the last tick.
    pub tau: [f64; JOINTS],
    /// The tick's state, kept from period to period (`track_tick_in` overwrites all of it).
    tick: TickState,
}

impl Scenario {
    /// At `home`, at rest, the reference on the object's pose there.
    pub fn new() -> Result<Scenario, Stop> {
        let cfg = Config::DEFAULT;
        let home = MODEL.home.ok_or(Stop::NoHome)?;
        if home.len() != JOINTS {
            return Err(Stop::NoHome);
        }
        let q: [f64; JOINTS] = core::array::from_fn(|i| home[i]);
        let qd = [0.0; JOINTS];
        let s0 = ClosedChain::state(&q, &qd, &cfg);
        Ok(Scenario {
            cfg,
            gains: Gains {
                kp: SVector::repeat(100.0),
                kd: SVector::repeat(20.0),
                k_null: 0.0,
                ki_eps: SVector::zeros(),
                eps_integral_limit: 0.0,
            },
            tracking: TrackingState::default(),
            reference: ObjectReference {
                p: [s0.p_o[0], s0.p_o[1], s0.p_o[2]],
                rot: core::array::from_fn(|r| core::array::from_fn(|c| s0.rot_o[(r, c)])),
                twist: SVector::zeros(),
                accel: SVector::zeros(),
            },
            eps_desired: SVector::from_column_slice(&[10.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            z0: s0.p_o[2],
            q,
            qd,
            tau: [0.0; JOINTS],
            tick: TickState::EMPTY,
        })
    }

    /// Control period `step`: the reference at `t = step·DT`, one `track_tick` (torques in
    /// [`Scenario::tau`]), its status checked, then one Euler step of the plant. Returns the tick's
    /// (non-fatal) status.
    pub fn step(&mut self, step: u32) -> Result<Status, Stop> {
        let t = step as f64 * DT;
        let lifting = t < 1.0;
        let a = if lifting { t } else { 1.0 } * PI;
        self.reference.p[2] = self.z0 + 0.025 * (1.0 - libm::cos(a));
        self.reference.twist[2] = if lifting {
            0.025 * PI * libm::sin(a)
        } else {
            0.0
        };
        self.reference.accel[2] = if lifting {
            0.025 * (PI * PI) * libm::cos(a)
        } else {
            0.0
        };
        let status = ClosedChain::track_tick_in(
            &self.q,
            &self.qd,
            &self.reference,
            &self.eps_desired,
            None,
            &self.gains,
            DT,
            &mut self.tracking,
            &self.cfg,
            &mut self.tau,
            &mut self.tick,
        );
        if status.is_fatal() {
            return Err(Stop::Tick { step, status });
        }
        // The plant (in firmware proper, `tau` goes to the drives instead).
        let s = ClosedChain::state(&self.q, &self.qd, &self.cfg);
        let m = ClosedChain::matrices(&s);
        let (qdd, _eps, plant) = ClosedChain::forward_dynamics(&m, &self.tau);
        if plant.is_fatal() {
            return Err(Stop::Plant {
                step,
                status: plant,
            });
        }
        for i in 0..JOINTS {
            self.qd[i] += DT * qdd[i];
            self.q[i] += DT * self.qd[i];
        }
        Ok(status)
    }
}

/// One output line: the step, the status bits and the torques, each as the hex of its bits.
pub fn write_line(
    out: &mut impl core::fmt::Write,
    step: u32,
    status: Status,
    tau: &[f64; JOINTS],
) -> core::fmt::Result {
    write!(out, "tick {step} {:016x}", status.bits())?;
    for t in tau {
        write!(out, " {:016x}", t.to_bits())?;
    }
    writeln!(out)
}
