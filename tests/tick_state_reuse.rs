//! The tick fills its state in place (`ClosedChain::tick_state_in`: `ArmState::update_factors`, then
//! `ArmState::update_null_rate`): a state reused from an earlier tick must come out exactly as a
//! freshly built one, whatever the earlier tick left in it (a normal state, a damped or singular
//! one, a non-finite input). Compared through the `Debug` text of the whole `TickState` (every
//! field, every bit that prints). The firmware-loop entry points that keep the tick's state in the
//! caller's memory (`tick_in`, `track_tick_in`, and the moving-base layer's) must write the same
//! torques, base wrench, integrator and status, bit for bit, as the ones that start from a
//! placeholder (`tick`, `track_tick`).
//!
//! Run with `cargo test --release --features all-pairs --test tick_state_reuse`.

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::moving_base::{
    BaseCommand, BaseKind, MovingChain, MovingPair, MovingTickState,
};
use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, ObjectReference, Pair, TickState, TrackingState,
};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::SVector;
use support::task_dim;

/// Forces the damped fallback on every state (conditioning threshold above any pivot ratio).
const DAMPED: Config = Config {
    cond_threshold: 2.0,
    damping: 0.05,
    ..Config::DEFAULT
};
/// Marks every state ill-conditioned without the fallback (fatal, factors left singular).
const SINGULAR: Config = Config {
    cond_threshold: 2.0,
    damping: 0.0,
    ..Config::DEFAULT
};
const CONFIGS: [Config; 3] = [Config::DEFAULT, DAMPED, SINGULAR];

/// Every bit of a flat value (NaN payloads included).
fn bits<F: Flat>(v: &F) -> Vec<u64> {
    v.as_flat().iter().map(|x| x.to_bits()).collect()
}

/// Tracking gains with every term in use (the integrator too).
fn gains<const M: usize>() -> Gains<M> {
    Gains {
        kp: SVector::repeat(100.0),
        kd: SVector::repeat(20.0),
        k_null: 0.5,
        ki_eps: SVector::repeat(2.0),
        eps_integral_limit: 10.0,
    }
}

/// A reference near the object's pose of `ts`, moving.
fn reference_near<const M: usize>(
    p: [f64; 3],
    rot: [[f64; 3]; 3],
    rng: &mut XorShift64,
) -> ObjectReference<M> {
    ObjectReference {
        p: p.map(|x| x + rng.uniform(-0.01, 0.01)),
        rot,
        twist: SVector::from_fn(|_, _| rng.uniform(-0.1, 0.1)),
        accel: SVector::from_fn(|_, _| rng.uniform(-0.5, 0.5)),
    }
}

/// `n` closure-consistent random states, every seventh with a NaN joint.
fn states<P: Pair<M, NA>, const M: usize, const NA: usize>(
    rng: &mut XorShift64,
    n: usize,
) -> Vec<(P::Joints, P::Joints)> {
    let opts = SampleOptions::default();
    (0..n)
        .map(|k| {
            let (mut q, qd) = ClosedChain::<P, M, NA>::random_state(rng, &opts)
                .expect("closure-consistent state");
            if k % 7 == 3 {
                let q = q.as_flat_mut();
                let len = q.len();
                q[k % len] = f64::NAN;
            }
            (q, qd)
        })
        .collect()
}

fn check<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let mut rng = XorShift64::new(0x2E05_E000);
    let name = P::MODEL.name;
    let g = gains::<M>();
    let mut ts = Cc::<P, M, NA>::tick_state(&P::Joints::ZERO, &P::Joints::ZERO, &Config::DEFAULT);
    let mut kept = TickState::EMPTY;
    // Ticks that ran the control law (not the safe output): the comparisons must cover them.
    let mut controlled = 0;
    for (k, (q, qd)) in states::<P, M, NA>(&mut rng, 300).iter().enumerate() {
        let cfg = &CONFIGS[k % CONFIGS.len()];
        let fresh = Cc::<P, M, NA>::tick_state(q, qd, cfg);
        Cc::<P, M, NA>::tick_state_in(q, qd, cfg, &mut ts);
        let config = k % CONFIGS.len();
        assert_eq!(
            format!("{ts:?}"),
            format!("{fresh:?}"),
            "{name}: state {k} (config {config}) differs when reused",
        );
        // The plain tick, then the tick on the state kept from the previous iteration.
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-0.1, 0.1));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-0.1, 0.1));
        let (mut tau, mut tau_in) = (P::Joints::ZERO, P::Joints::ZERO);
        let st = Cc::<P, M, NA>::tick(q, qd, &tau_p, &tau_f, cfg, &mut tau);
        let st_in = Cc::<P, M, NA>::tick_in(q, qd, &tau_p, &tau_f, cfg, &mut tau_in, &mut kept);
        assert_eq!(
            (st, bits(&tau)),
            (st_in, bits(&tau_in)),
            "{name}: tick_in, state {k}"
        );
        assert_eq!(
            format!("{kept:?}"),
            format!("{fresh:?}"),
            "{name}: tick_in state {k}"
        );
        // Tracking: the same integrator going in, the same coming out.
        let r = reference_near::<M>(fresh.object.p_o, fresh.object.rot_o, &mut rng);
        let eps_d = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let eps_m = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let start = TrackingState {
            eps_integral: P::Eps::from_fn(|_| rng.uniform(-1.0, 1.0)),
        };
        let (mut tr, mut tr_in) = (start, start);
        let st = Cc::<P, M, NA>::track_tick(
            q,
            qd,
            &r,
            &eps_d,
            Some(&eps_m),
            &g,
            1e-3,
            &mut tr,
            cfg,
            &mut tau,
        );
        let st_in = Cc::<P, M, NA>::track_tick_in(
            q,
            qd,
            &r,
            &eps_d,
            Some(&eps_m),
            &g,
            1e-3,
            &mut tr_in,
            cfg,
            &mut tau_in,
            &mut kept,
        );
        assert_eq!(
            (st, bits(&tau), bits(&tr.eps_integral)),
            (st_in, bits(&tau_in), bits(&tr_in.eps_integral)),
            "{name}: track_tick_in, state {k}"
        );
        controlled += usize::from(!st.is_fatal());
    }
    eprintln!("{name}: {controlled} of 300 tracking ticks ran the control law");
    assert!(
        controlled >= 100,
        "{name}: only {controlled} of 300 ticks ran the control law"
    );
}

macro_rules! pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            check::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>();
        }
    };
}

bundled_pairs!(pair);

/// The moving-base layer: `tick_in` / `track_tick_in` on a state kept across ticks of every base
/// kind (fixed, free-floating, free-flying in turn) against `tick` / `track_tick`.
fn check_moving<P: MovingPair<M, NA>, const M: usize, const NA: usize>() {
    type Mc<P, const M: usize, const NA: usize> = MovingChain<P, M, NA>;
    let kinds = [
        BaseKind::Fixed,
        BaseKind::FreeFloating,
        BaseKind::FreeFlying,
    ];
    let mut rng = XorShift64::new(0x2E05_E001);
    let name = P::MODEL.name;
    let g = gains::<M>();
    let mut kept = MovingTickState::EMPTY;
    let mut controlled = 0;
    for (k, (q, qd)) in states::<P, M, NA>(&mut rng, 200).iter().enumerate() {
        let cfg = &CONFIGS[k % CONFIGS.len()];
        let kind = kinds[(k / CONFIGS.len()) % kinds.len()];
        let base = support::random_base::<M>(&mut rng, P::MODEL.planar);
        let fresh = Mc::<P, M, NA>::tick_state(q, qd, &base, kind, cfg);
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-0.1, 0.1));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-0.1, 0.1));
        let base_acc = SVector::<f64, M>::from_fn(|_, _| rng.uniform(-0.5, 0.5));
        let (mut tau, mut tau_in) = (P::Joints::ZERO, P::Joints::ZERO);
        let (mut f_b, mut f_b_in) = (SVector::<f64, M>::zeros(), SVector::<f64, M>::zeros());
        let st = Mc::<P, M, NA>::tick(
            q, qd, &base, kind, &tau_p, &tau_f, &base_acc, cfg, &mut tau, &mut f_b,
        );
        let st_in = Mc::<P, M, NA>::tick_in(
            q,
            qd,
            &base,
            kind,
            &tau_p,
            &tau_f,
            &base_acc,
            cfg,
            &mut tau_in,
            &mut f_b_in,
            &mut kept,
        );
        assert_eq!(
            (st, bits(&tau), bits(&f_b)),
            (st_in, bits(&tau_in), bits(&f_b_in)),
            "{name}: moving tick_in, state {k} ({kind:?})"
        );
        assert_eq!(
            format!("{:?} {:?} {:?}", kept.tick, kept.base, kept.kind),
            format!("{:?} {:?} {:?}", fresh.tick, fresh.base, fresh.kind),
            "{name}: moving tick_in state {k} ({kind:?})"
        );
        let r = reference_near::<M>(fresh.tick.object.p_o, fresh.tick.object.rot_o, &mut rng);
        let command = BaseCommand {
            reference: reference_near::<M>(base.p, base.rot, &mut rng),
            gains: g,
        };
        let eps_d = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let (mut tr, mut tr_in) = (TrackingState::default(), TrackingState::default());
        let st = Mc::<P, M, NA>::track_tick(
            q, qd, &base, kind, &r, &command, &eps_d, &g, 1e-3, &mut tr, cfg, &mut tau, &mut f_b,
        );
        let st_in = Mc::<P, M, NA>::track_tick_in(
            q,
            qd,
            &base,
            kind,
            &r,
            &command,
            &eps_d,
            &g,
            1e-3,
            &mut tr_in,
            cfg,
            &mut tau_in,
            &mut f_b_in,
            &mut kept,
        );
        assert_eq!(
            (st, bits(&tau), bits(&f_b), bits(&tr.eps_integral)),
            (
                st_in,
                bits(&tau_in),
                bits(&f_b_in),
                bits(&tr_in.eps_integral)
            ),
            "{name}: moving track_tick_in, state {k} ({kind:?})"
        );
        controlled += usize::from(!st.is_fatal());
    }
    eprintln!("{name}: {controlled} of 200 moving tracking ticks ran the control law");
    assert!(
        controlled >= 60,
        "{name}: only {controlled} of 200 ticks ran the control law"
    );
}

macro_rules! moving_pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            check_moving::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>();
        }
    };
}

mod moving {
    use super::*;
    moving_pair!("pair-swain_morris", swain_morris);
    moving_pair!("pair-space_ur5", space_ur5);
    moving_pair!("pair-planar_tri_base", planar_tri_base);
    moving_pair!("pair-space_ur5_panda", space_ur5_panda);
}
