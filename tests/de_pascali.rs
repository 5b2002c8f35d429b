//! De Pascali et al.'s controller on the generated pairs' URDF arms (`ClosedChain::impedance_*`,
//! SPEC.md §5) and the paper's experiment (P §IV):
//! - every arm's end-effector inertia `Λ_i = (J_i D_i⁻¹ J_iᵀ)⁻¹` against the reference's;
//! - the torques make each arm P's end-effector body: with `τ_i = C_i + J_iᵀ(h_i^Σ − Λ_i J̇_i q̇_i)`
//!   (+ null-space damping) the reference dynamics give `Λ_i ẍ_i = h_i^Σ + h_i` for any interaction
//!   wrench `h_i` (and the null-space damping moves no tip);
//! - `coopdyn eval`'s `h_int` / `h_w` (the registry) are the runtime's;
//! - Theorem 4 in simulation: with the allocator the internal wrenches measured on the plant's
//!   interaction wrenches equal `h^{int,d}` at every step and the object's trajectory is the same
//!   with and without the load cycle — on P's own bar set-up and on two-, three- and four-arm
//!   URDF pairs (redundant arms included).
//!
//! Run with `cargo test --release --features all-pairs --test de_pascali`.

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::{
    ArmSet, ClosedChain, Config, Flat, ImpedanceCommand, ImpedanceGains, Pair,
};
use coopdyn_runtime::formation::{EeWrenches, Impedance};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{self, SampleOptions, XorShift64};
use coopdyn_tools::sim::de_pascali::{Bar, DpScenario, run_arms, run_bar};
use nalgebra::{DMatrix, DVector, SVector};
use support::{arm_ranges, task_dim};

const GAINS: ImpedanceGains = ImpedanceGains {
    impedance: Impedance {
        d: 180.0,
        delta: 10.0,
        k: 300.0,
        kappa: 50.0,
    },
    k_null: 10.0,
};

fn rel(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

fn arms<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;
    let model = &P::MODEL;
    let mut rng = XorShift64::new(0xDE9A_5C41);
    let opts = SampleOptions::default();
    let ranges = arm_ranges(model);
    let (mut lam_err, mut body_err, mut null_err) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..150 {
        let (q, qd) = Cc::<P, M, NA>::random_state(&mut rng, &opts).expect("closed state");
        let ts = Cc::<P, M, NA>::tick_state(&q, &qd, &Config::DEFAULT);
        let inertia = Cc::<P, M, NA>::ee_inertias(&ts).expect("positive definite Λ_i");
        // Random non-interaction and interaction wrenches.
        let mut u = || rng.uniform(-20.0, 20.0);
        let h_sigma = EeWrenches::<M, NA>(core::array::from_fn(|_| SVector::from_fn(|_, _| u())));
        let h = EeWrenches::<M, NA>(core::array::from_fn(|_| SVector::from_fn(|_, _| u())));
        let cmd = ImpedanceCommand {
            formation: Cc::<P, M, NA>::formation(&ts),
            inertia,
            h_x: EeWrenches::ZERO,
            h_d: EeWrenches::ZERO,
            h_w: EeWrenches::ZERO,
            h_sigma,
        };
        let tau = Cc::<P, M, NA>::impedance_torques(&ts, &cmd, GAINS.k_null);
        for (i, r) in ranges.iter().enumerate() {
            let arm = &model.arms[i];
            let (qi, qdi) = (&q.as_flat()[r.clone()], &qd.as_flat()[r.clone()]);
            let lam = reference::de_pascali::end_effector_inertia(arm, qi, model.planar).unwrap();
            let mine = DMatrix::from_fn(M, M, |a, b| inertia.m[i][(a, b)]);
            lam_err = lam_err.max((&mine - &lam).amax() / lam.amax());
            // Reference dynamics: D q̈ + C = τ + Jᵀ h (P's h acts on the end effector).
            let d = reference::crba(arm, qi).unwrap();
            let c = reference::bias(arm, &model.gravity, qi, qdi).unwrap();
            let j = reference::task_jacobian(arm, qi, model.planar).unwrap();
            let jdqd = reference::task_jacobian_dot_qd(arm, qi, qdi, model.planar).unwrap();
            let hi = DVector::from_column_slice(h.0[i].as_slice());
            let tau_i = DVector::from_column_slice(&tau.as_flat()[r.clone()]);
            let qdd = d
                .clone()
                .lu()
                .solve(&(tau_i - c + j.transpose() * &hi))
                .unwrap();
            let xdd = &j * &qdd + jdqd;
            let want = DVector::from_column_slice(h_sigma.0[i].as_slice()) + &hi;
            body_err = body_err.max(rel(&(&lam * xdd), &want));
            // The null-space damping alone (h^Σ = 0, h = 0, no bias) accelerates no tip.
            if arm.joints.len() > M {
                let zero = ImpedanceCommand {
                    h_sigma: EeWrenches::ZERO,
                    ..cmd
                };
                let t0 = Cc::<P, M, NA>::impedance_torques(&ts, &zero, GAINS.k_null);
                let t_bias = Cc::<P, M, NA>::impedance_torques(&ts, &zero, 0.0);
                let diff = DVector::from_iterator(
                    r.len(),
                    t0.as_flat()[r.clone()]
                        .iter()
                        .zip(&t_bias.as_flat()[r.clone()])
                        .map(|(a, b)| a - b),
                );
                let moved = &j * d.clone().lu().solve(&diff).unwrap();
                null_err = null_err.max(moved.amax() / diff.amax().max(1e-12));
            }
        }
        // eval's h_int / h_w through the registry equal the runtime's formation.
        let entry = coopdyn_generated::PAIRS
            .iter()
            .find(|p| p.model().name == model.name)
            .expect("registered");
        let mut flat = vec![0.0; M * NA];
        h_sigma.flat(&mut flat);
        let h_int_d = cmd.formation.kernel_part(&h).unwrap();
        let mut d_flat = vec![0.0; M * NA];
        h_int_d.flat(&mut d_flat);
        let e = entry
            .evaluate_formation(
                q.as_flat(),
                qd.as_flat(),
                Some(&flat),
                Some((&flat, &d_flat)),
            )
            .unwrap();
        let mut want = vec![0.0; M * NA];
        cmd.formation
            .internal_wrenches(&cmd.inertia, &h_sigma)
            .unwrap()
            .flat(&mut want);
        assert_eq!(
            e.h_int.as_deref(),
            Some(&want[..]),
            "{}: eval h_int",
            model.name
        );
        cmd.formation
            .allocate(&cmd.inertia, &h_sigma, &h_int_d)
            .unwrap()
            .flat(&mut want);
        assert_eq!(
            e.h_w.as_deref(),
            Some(&want[..]),
            "{}: eval h_w",
            model.name
        );
    }
    let name = model.name;
    assert!(
        lam_err <= 1e-9,
        "{name}: Λ_i differs from the reference by {lam_err:e}"
    );
    assert!(body_err <= 1e-9, "{name}: Λ ẍ ≠ h^Σ + h by {body_err:e}");
    assert!(
        null_err <= 1e-9,
        "{name}: the null-space damping moves the tip: {null_err:e}"
    );
    assert!(<P::Arms as ArmSet<M, NA>>::DOFS.len() == NA);
}

macro_rules! pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            arms::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>();
        }
    };
}

bundled_pairs!(pair);

/// The experiment shortened to its first 3 s (lift and turn under way, traction at its peak).
fn short(mut sc: DpScenario) -> DpScenario {
    sc.duration = 3.0;
    sc
}

#[test]
fn theorem_4_on_the_bar() {
    let (bar, sc) = (Bar::paper(), DpScenario::bar());
    let loaded = run_bar(&bar, &sc).unwrap();
    let free = run_bar(&bar, &sc.without_load()).unwrap();
    let (x, y) = (loaded.internal_error(), loaded.position_difference(&free));
    assert!(x <= 1e-10, "h^int − h^int,d = {x:e} N");
    assert!(
        y <= 1e-12,
        "trajectories with and without the load cycle differ by {y:e} m"
    );
    // The load cycle did act (20 N of traction and compression), and the bar followed its path
    // up to the disturbance's static offset (10 N over 2 × 300 N/m per axis).
    let peak = loaded
        .samples
        .iter()
        .flat_map(|s| s.h_int_d.iter())
        .map(|h| h[0].abs().max(h[1].abs()).max(h[2].abs()))
        .fold(0.0, f64::max);
    assert!((peak - 20.0).abs() <= 1e-9, "load peak {peak}");
    let offset = 10.0 / 600.0 * 2f64.sqrt();
    assert!(
        loaded.tracking_error() <= 1.1 * offset,
        "tracking error {}",
        loaded.tracking_error()
    );
}

fn theorem_4_on_arms<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let sc = short(DpScenario::arms());
    let loaded = run_arms::<P, M, NA>(&sc, &GAINS).unwrap();
    let free = run_arms::<P, M, NA>(&sc.without_load(), &GAINS).unwrap();
    let (x, y) = (loaded.internal_error(), loaded.position_difference(&free));
    let name = P::MODEL.name;
    assert!(x <= 1e-9, "{name}: h^int − h^int,d = {x:e} N");
    assert!(y <= 1e-12, "{name}: trajectories differ by {y:e} m");
    assert!(
        loaded.tracking_error() <= 1e-9,
        "{name}: tracking error {}",
        loaded.tracking_error()
    );
}

#[cfg(feature = "pair-ur5_pair")]
#[test]
fn theorem_4_on_ur5_pair() {
    use coopdyn_generated::ur5_pair as g;
    theorem_4_on_arms::<g::Kernels, 6, 2>();
}

#[cfg(feature = "pair-tri_ur5")]
#[test]
fn theorem_4_on_three_arms() {
    use coopdyn_generated::tri_ur5 as g;
    theorem_4_on_arms::<g::Kernels, 6, 3>();
}

#[cfg(feature = "pair-quad_mixed")]
#[test]
fn theorem_4_on_four_mixed_arms() {
    use coopdyn_generated::quad_mixed as g;
    theorem_4_on_arms::<g::Kernels, 6, 4>();
}
