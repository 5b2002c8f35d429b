// One control tick (`ClosedChain::tick`) and one tracking tick (`ClosedChain::track_tick`) of a
// pair at its home pose, every torque printed with its bits. `coopdyn gen` writes this into the
// crate's examples/tick.rs; the coopdyn workspace's tests/standalone_crate.rs includes the same
// text, so both sides run the same code on the same inputs and their outputs must be identical.

use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, ObjectReference, Pair, Status, TrackingState,
};
use core::fmt::Write;

/// The two ticks of pair `P` at its `home` (pair.toml), at rest: the control law with
/// `τ_p[i] = 0.1 (i + 1)` and `τ_f[i] = 1 + i`, and the tracking wrapper holding the object where
/// it is at home, squeezing with 10 N along the first task axis of every block of `ε`.
pub fn tick_report<P: Pair<M, NA>, const M: usize, const NA: usize>() -> String {
    let cfg = Config::DEFAULT;
    let home = P::MODEL.home.expect("the pair has a home pose in its pair.toml");
    let q = P::Joints::from_fn(|i| home[i]);
    let qd = P::Joints::ZERO;
    let tau_p = P::Nu::from_fn(|i| 0.1 * (i + 1) as f64);
    let tau_f = P::Eps::from_fn(|i| 1.0 + i as f64);
    let mut out = String::new();
    let _ = writeln!(out, "pair {}", P::MODEL.name);

    let mut tau = P::Joints::ZERO;
    let status: Status = ClosedChain::<P, M, NA>::tick(&q, &qd, &tau_p, &tau_f, &cfg, &mut tau);
    lines(&mut out, "tick", status, tau.as_flat());

    let s = ClosedChain::<P, M, NA>::state(&q, &qd, &cfg);
    let reference = ObjectReference::<M> {
        p: [s.p_o[0], s.p_o[1], s.p_o[2]],
        rot: core::array::from_fn(|r| core::array::from_fn(|c| s.rot_o[(r, c)])),
        twist: nalgebra::SVector::zeros(),
        accel: nalgebra::SVector::zeros(),
    };
    let gains = Gains::<M> {
        kp: nalgebra::SVector::repeat(100.0),
        kd: nalgebra::SVector::repeat(20.0),
        k_null: 1.0,
        ki_eps: nalgebra::SVector::zeros(),
        eps_integral_limit: 0.0,
    };
    let eps_desired = P::Eps::from_fn(|i| if i % M == 0 { 10.0 } else { 0.0 });
    let mut tracking = TrackingState {
        eps_integral: P::Eps::ZERO,
    };
    let mut tau = P::Joints::ZERO;
    let status = ClosedChain::<P, M, NA>::track_tick(
        &q,
        &qd,
        &reference,
        &eps_desired,
        None,
        &gains,
        1e-3,
        &mut tracking,
        &cfg,
        &mut tau,
    );
    lines(&mut out, "track_tick", status, tau.as_flat());
    out
}

fn lines(out: &mut String, what: &str, status: Status, tau: &[f64]) {
    let _ = writeln!(out, "{what} status {status}");
    for (i, t) in tau.iter().enumerate() {
        let _ = writeln!(out, "{what} tau[{i}] = {t:e} ({:#018x})", t.to_bits());
    }
}
