//! Inputs of the size and stack probes (`examples/tick.rs`, `examples/no_tick.rs`): the
//! tick's arguments at `home`, built from constants only (no closed-chain call), so that the two
//! probes differ by the `track_tick` call alone and the difference of their flash sizes is what
//! the tick adds to a firmware. The probes pass them through `core::hint::black_box`, so
//! nothing is folded at compile time.

use coopdyn_generated::ur5_pair::MODEL;
use coopdyn_runtime::closed_chain::{Config, Gains, ObjectReference, TrackingState};
use nalgebra::SVector;

use crate::scenario::{DT, JOINTS};

/// `track_tick`'s arguments.
pub struct Inputs {
    pub q: [f64; JOINTS],
    pub qd: [f64; JOINTS],
    pub reference: ObjectReference<6>,
    pub eps_desired: SVector<f64, 6>,
    pub gains: Gains<6>,
    pub dt: f64,
    pub tracking: TrackingState<SVector<f64, 6>>,
    pub cfg: Config,
}

impl Inputs {
    /// At `home` (zeros if the pair had none), at rest, an arbitrary fixed object reference.
    pub fn fixed() -> Inputs {
        let home = MODEL.home.unwrap_or(&[]);
        Inputs {
            q: core::array::from_fn(|i| home.get(i).copied().unwrap_or(0.0)),
            qd: [0.0; JOINTS],
            reference: ObjectReference {
                p: [0.0, 0.3, 0.5],
                rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                twist: SVector::zeros(),
                accel: SVector::zeros(),
            },
            eps_desired: SVector::from_column_slice(&[10.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            gains: Gains {
                kp: SVector::repeat(100.0),
                kd: SVector::repeat(20.0),
                k_null: 0.0,
                ki_eps: SVector::zeros(),
                eps_integral_limit: 0.0,
            },
            dt: DT,
            tracking: TrackingState::default(),
            cfg: Config::DEFAULT,
        }
    }
}
