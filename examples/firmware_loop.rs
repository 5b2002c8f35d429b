//! A firmware-style control loop on the generated UR5 pair: fixed step, preallocated state, the
//! tick's status checked every step. `cargo run --release --example firmware_loop`.
//! (Here the "robot" is the pair's own closed-chain forward dynamics, integrated by Euler steps.)

use coopdyn_generated::ur5_pair::{ClosedChain, MODEL, TickState};
use coopdyn_runtime::closed_chain::{Config, Gains, ObjectReference, Status, TrackingState};
use nalgebra::SVector;

fn main() {
    const DT: f64 = 1e-3; // 1 kHz
    let cfg = Config::DEFAULT;
    let gains = Gains::<6> {
        kp: SVector::repeat(100.0),
        kd: SVector::repeat(20.0),
        k_null: 0.0,
        ki_eps: SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let mut tracking = TrackingState::default();
    // The tick's state, kept from tick to tick (`track_tick_in` overwrites all of it).
    let mut tick_state = TickState::EMPTY;
    // Preallocated state: joint positions and velocities of both arms, the torque output.
    let Some(home) = MODEL.home else {
        eprintln!("the pair has no `home` in its pair.toml");
        return;
    };
    let mut q: [f64; 12] = core::array::from_fn(|i| home[i]);
    let mut qd = [0.0; 12];
    let mut tau = [0.0; 12];
    // Hold the object where it is at home, squeezing it with 10 N along the grasp line.
    let s0 = ClosedChain::state(&q, &qd, &cfg);
    let mut reference = ObjectReference::<6> {
        p: [s0.p_o[0], s0.p_o[1], s0.p_o[2]],
        rot: core::array::from_fn(|r| core::array::from_fn(|c| s0.rot_o[(r, c)])),
        twist: SVector::zeros(),
        accel: SVector::zeros(),
    };
    let eps_desired = SVector::<f64, 6>::from_column_slice(&[10.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for step in 0..2000 {
        // Lift the object by 5 cm over the first second (smooth cosine profile).
        let t = step as f64 * DT;
        let s = (t.min(1.0) * std::f64::consts::PI).cos();
        reference.p[2] = s0.p_o[2] + 0.025 * (1.0 - s);
        reference.twist[2] = if t < 1.0 {
            0.025 * std::f64::consts::PI * (t * std::f64::consts::PI).sin()
        } else {
            0.0
        };
        reference.accel[2] = if t < 1.0 {
            0.025 * std::f64::consts::PI.powi(2) * (t * std::f64::consts::PI).cos()
        } else {
            0.0
        };
        let status: Status = ClosedChain::track_tick_in(
            &q,
            &qd,
            &reference,
            &eps_desired,
            None,
            &gains,
            DT,
            &mut tracking,
            &cfg,
            &mut tau,
            &mut tick_state,
        );
        if status.is_fatal() {
            eprintln!(
                "step {step}: fatal status {status}; torques set to the safe value, stopping"
            );
            return;
        }
        // The plant: closed-chain forward dynamics (in firmware, send `tau` to the drives instead).
        let s = ClosedChain::state(&q, &qd, &cfg);
        let m = ClosedChain::matrices(&s);
        let (qdd, _eps, fd_status) = ClosedChain::forward_dynamics(&m, &tau);
        if fd_status.is_fatal() {
            eprintln!("step {step}: plant: {fd_status}");
            return;
        }
        for i in 0..12 {
            qd[i] += DT * qdd[i];
            q[i] += DT * qd[i];
        }
    }
    let s = ClosedChain::state(&q, &qd, &cfg);
    println!(
        "after 2 s: object z error {:.2e} m, closure error {:.2e} m",
        reference.p[2] - s.p_o[2],
        s.tick.closure.position
    );
}
