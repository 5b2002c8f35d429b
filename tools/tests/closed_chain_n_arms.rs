//! Closed chains of three and four arms (spatial non-redundant 6R ×3; spatial with redundant arms
//! and mixed joint counts, 6 + 7 + 7 and 6 + 7 + 6 + 7 with a prismatic joint; planar 4 + 3 + 3
//! and 4 + 3 + 3 + 4), every distribution kind (master_slave, weighted uniform / uneven / with a
//! zero weight, orthogonal, no_squeeze), against the independent reference KKT of N arms and the
//! object (`reference::kkt_forward_dynamics`, built without the layer's `Ψ`, `Φ`, `Γ`):
//! - the layer's forward dynamics (`forward_dynamics` on `matrices`) for random torques: `q̈` and
//!   `ε = M f_c` (reference `M` at the reference grasp vectors);
//! - the control law: `check_closed_loop` (inverse-dynamics form applied to the KKT gives
//!   `ν̇ = τ_p`, `ε = τ_f`; paper form, forward dynamics, reduced-order model, distribution);
//! - `tick` itself: its torque applied to the KKT gives `ν̇ = τ_p` and `ε = τ_f`, and equals
//!   `control_id` / `tick_with_state` and `control_paper`.
//!
//! Tolerances, relative (`|a − b|∞ / max(1, |b|∞)`): 1e-9 for the closed loop (the two-arm
//! tests' tolerance: the KKT is solved by a full-pivoting LU of a matrix of condition number up to
//! ~1e5 on these states, `reference_n_arms_kkt`, and `ν̇ − τ_p`, `ε − τ_f` are measured against
//! commands of size 2 and 5 while the torques that produce them are ~100; observed ≤ 2.5e-11 on
//! 1000 states per group and kind); 1e-11 for the forward dynamics (`FD_TOL`); 1e-12 for the
//! tick against `control_id` (`FORMS_TOL`). The observed worst errors are printed
//! (`--nocapture`).
//!
//! States per group and kind: `COOPDYN_CC_STATES` (default 500 in release builds, 100 in debug);
//! the same states for every kind (the sampler does not look at the distribution).
mod closed_chain_support;

use closed_chain_support::n_arm_checks::{n_states, nu_dot, reference_eps, rel};
use closed_chain_support::n_arms::*;
use coopdyn_runtime::closed_chain::{ClosedChain, Config, Flat, Pair};
use coopdyn_tools::checks::{ChainChecks, ClosedLoopReport};
use coopdyn_tools::reference::{self, SampleOptions, XorShift64};

const TOL: f64 = 1e-9;
/// The forward dynamics for random torques against the KKT: both solve the same well-conditioned
/// system (the layer by Cholesky of `D` and `A D⁻¹ Aᵀ`), relative to `|q̈|∞` and `|ε|∞`, which
/// random torques make large (no cancellation as in the closed loop, whose `ν̇ − τ_p` is measured
/// against commands of size 2); observed ≤ 1e-13.
const FD_TOL: f64 = 1e-11;
/// `tick`'s torque against `control_id` on the full state: the same formulas, evaluated by the
/// generic object kernels instead of the dense distribution blocks (rounding only).
const FORMS_TOL: f64 = 1e-12;

fn states() -> usize {
    n_states(500)
}

/// Worst `[q̈, ε]` errors of the layer's forward dynamics against the KKT, random torques.
fn forward_dynamics<P: Pair<M, NA>, const M: usize, const NA: usize>(seed: u64) -> [f64; 2] {
    let model = P::MODEL;
    let cfg = Config::DEFAULT;
    let opts = SampleOptions::default();
    let mut rng = XorShift64::new(seed);
    let mut worst = [0.0f64; 2];
    for _ in 0..states() {
        let (q, qd) = ClosedChain::<P, M, NA>::random_state(&mut rng, &opts).expect("closed state");
        let tau = P::Joints::from_fn(|_| rng.uniform(-20.0, 20.0));
        let s = ClosedChain::<P, M, NA>::state(&q, &qd, &cfg);
        assert!(s.status().is_ok(), "{}: {}", model.name, s.status());
        let mats = ClosedChain::<P, M, NA>::matrices(&s);
        let (qdd, eps, st) = ClosedChain::<P, M, NA>::forward_dynamics(&mats, &tau);
        assert!(st.is_ok(), "{}: {st}", model.name);
        let sol = reference::kkt_forward_dynamics(&model, q.as_flat(), qd.as_flat(), tau.as_flat())
            .expect("reference KKT");
        let eps_ref = reference_eps(&model, q.as_flat(), &sol);
        let e = [
            rel(qdd.as_flat(), sol.qdd.as_slice()),
            rel(eps.as_flat(), eps_ref.as_slice()),
        ];
        assert!(
            e[0] < FD_TOL && e[1] < FD_TOL,
            "{} {:?}: q̈ {:e}, ε {:e}\nq = {q:?}\nqd = {qd:?}\ntau = {tau:?}",
            model.name,
            model.distribution,
            e[0],
            e[1]
        );
        worst = [worst[0].max(e[0]), worst[1].max(e[1])];
    }
    worst
}

fn fold(a: ClosedLoopReport, b: ClosedLoopReport) -> ClosedLoopReport {
    ClosedLoopReport {
        forms: a.forms.max(b.forms),
        nu_dot: a.nu_dot.max(b.nu_dot),
        eps: a.eps.max(b.eps),
        fd_qdd: a.fd_qdd.max(b.fd_qdd),
        fd_eps: a.fd_eps.max(b.fd_eps),
        reduced: a.reduced.max(b.reduced),
        distribution: a.distribution.max(b.distribution),
    }
}

/// Worst report of `check_closed_loop` over random commands.
fn closed_loop<P: Pair<M, NA>, const M: usize, const NA: usize>(seed: u64) -> ClosedLoopReport {
    let model = P::MODEL;
    let cfg = Config::DEFAULT;
    let opts = SampleOptions::default();
    let mut rng = XorShift64::new(seed);
    let mut worst = ClosedLoopReport::default();
    for _ in 0..states() {
        let (q, qd) = ClosedChain::<P, M, NA>::random_state(&mut rng, &opts).expect("closed state");
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let r = ClosedChain::<P, M, NA>::check_closed_loop(&q, &qd, &tau_p, &tau_f, &cfg)
            .expect("reference KKT");
        assert!(
            r.max() < TOL,
            "{} {:?}: {r:?}\nq = {q:?}\nqd = {qd:?}",
            model.name,
            model.distribution
        );
        worst = fold(worst, r);
    }
    worst
}

/// Worst `[ν̇ − τ_p, ε − τ_f, τ − τ_id, τ − τ_paper]` of the tick's torque applied to the KKT.
fn tick<P: Pair<M, NA>, const M: usize, const NA: usize>(seed: u64) -> [f64; 4] {
    let model = P::MODEL;
    let cfg = Config::DEFAULT;
    let opts = SampleOptions::default();
    let mut rng = XorShift64::new(seed);
    let mut worst = [0.0f64; 4];
    for _ in 0..states() {
        let (q, qd) = ClosedChain::<P, M, NA>::random_state(&mut rng, &opts).expect("closed state");
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let mut tau = P::Joints::from_fn(|_| f64::NAN);
        let st = ClosedChain::<P, M, NA>::tick(&q, &qd, &tau_p, &tau_f, &cfg, &mut tau);
        assert!(st.is_ok(), "{}: {st}", model.name);
        let s = ClosedChain::<P, M, NA>::state(&q, &qd, &cfg);
        let tau_id = ClosedChain::<P, M, NA>::control_id(&s, &tau_p, &tau_f);
        let mut tau_ws = P::Joints::ZERO;
        let st = ClosedChain::<P, M, NA>::tick_with_state(&s, &tau_p, &tau_f, &cfg, &mut tau_ws);
        assert!(
            st.is_ok() && tau_ws == tau_id,
            "{}: tick_with_state {st}",
            model.name
        );
        let mats = ClosedChain::<P, M, NA>::matrices(&s);
        let tau_paper = ClosedChain::<P, M, NA>::control_paper(&mats, &tau_p, &tau_f);
        let sol = reference::kkt_forward_dynamics(&model, q.as_flat(), qd.as_flat(), tau.as_flat())
            .expect("reference KKT");
        let nd = nu_dot(&s, sol.xdd_c.as_slice(), sol.qdd.as_slice());
        let eps = reference_eps(&model, q.as_flat(), &sol);
        let e = [
            rel(&nd, tau_p.as_flat()),
            rel(eps.as_slice(), tau_f.as_flat()),
            rel(tau.as_flat(), tau_id.as_flat()),
            rel(tau.as_flat(), tau_paper.as_flat()),
        ];
        assert!(
            e[0] < TOL && e[1] < TOL && e[2] < FORMS_TOL && e[3] < TOL,
            "{} {:?}: ν̇ {:e}, ε {:e}, vs control_id {:e}, vs control_paper {:e}\nq = {q:?}\n\
             qd = {qd:?}",
            model.name,
            model.distribution,
            e[0],
            e[1],
            e[2],
            e[3]
        );
        for (w, x) in worst.iter_mut().zip(e) {
            *w = w.max(x);
        }
    }
    worst
}

macro_rules! group_tests {
    ($g:ident, $m:literal, $na:literal, $seed:literal, $fd:ident, $cl:ident, $tick:ident) => {
        #[test]
        fn $fd() {
            let w = every_kind!(forward_dynamics, $g, $m, $na, $seed);
            eprintln!(
                "{}: forward dynamics vs KKT, worst [q̈, ε] per kind {w:?}",
                stringify!($g)
            );
        }
        #[test]
        fn $cl() {
            let w = every_kind!(closed_loop, $g, $m, $na, $seed + 1);
            let max: Vec<f64> = w.iter().map(|r| r.max()).collect();
            let all = w.into_iter().fold(ClosedLoopReport::default(), fold);
            eprintln!(
                "{}: check_closed_loop, worst per kind {max:?}\n  worst per check {all:?}",
                stringify!($g)
            );
        }
        #[test]
        fn $tick() {
            let w = every_kind!(tick, $g, $m, $na, $seed + 2);
            eprintln!(
                "{}: tick vs KKT, worst [ν̇, ε, vs control_id, vs control_paper] per kind {w:?}",
                stringify!($g)
            );
        }
    };
}

group_tests!(
    G3r,
    6,
    3,
    1100,
    fd_3_arms_6r,
    closed_loop_3_arms_6r,
    tick_3_arms_6r
);
group_tests!(
    G3s,
    6,
    3,
    1200,
    fd_3_arms_spatial,
    closed_loop_3_arms_spatial,
    tick_3_arms_spatial
);
group_tests!(
    G4s,
    6,
    4,
    1300,
    fd_4_arms_spatial,
    closed_loop_4_arms_spatial,
    tick_4_arms_spatial
);
group_tests!(
    G3p,
    3,
    3,
    1400,
    fd_3_arms_planar,
    closed_loop_3_arms_planar,
    tick_3_arms_planar
);
group_tests!(
    G4p,
    3,
    4,
    1500,
    fd_4_arms_planar,
    closed_loop_4_arms_planar,
    tick_4_arms_planar
);
