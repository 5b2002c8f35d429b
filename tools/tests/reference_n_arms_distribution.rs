//! Load distribution for N = 2, 3, 4 arms (SPEC.md §5): the identities of Unseren eq. 12 for
//! every kind, spatial and planar; the block structure of Ψ and Φ; what ε means (the internal
//! wrench between arm 1 and arm k, at the CM); the weights' checks.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::Distribution;
use coopdyn_tools::reference::{
    ReferenceError, SampleOptions, XorShift64, distribution_matrices, l_block, pair_distribution,
    random_closed_state,
};
use nalgebra::{DMatrix, DVector, Vector3};
use reference_fixtures::n_arms::*;

fn rand_r(rng: &mut XorShift64) -> Vector3<f64> {
    Vector3::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    )
}

/// Largest residual of the five identities LΦ = I, LΨ = 0, MΦ = 0, MΨ = I, ΦL + ΨM = I.
fn identity_residual(kind: &Distribution, r: &[Vector3<f64>], planar: bool) -> f64 {
    let d = distribution_matrices(kind, r, planar).unwrap();
    let (k, n) = (d.dim, r.len());
    assert_eq!(d.l.shape(), (k, k * n));
    assert_eq!(d.phi.shape(), (k * n, k));
    assert_eq!(d.psi.shape(), (k * n, k * (n - 1)));
    assert_eq!(d.m.shape(), (k * (n - 1), k * n));
    assert_eq!(d.l_blocks.len(), n);
    let ik = DMatrix::<f64>::identity(k, k);
    let ie = DMatrix::<f64>::identity(k * (n - 1), k * (n - 1));
    let ia = DMatrix::<f64>::identity(k * n, k * n);
    [
        (&d.l * &d.phi - ik).amax(),
        (&d.l * &d.psi).amax(),
        (&d.m * &d.phi).amax(),
        (&d.m * &d.psi - ie).amax(),
        (&d.phi * &d.l + &d.psi * &d.m - ia).amax(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn identities_for_every_kind_and_two_to_four_arms() {
    let mut rng = XorShift64::new(31);
    for n in 2..=4 {
        for planar in [false, true] {
            let mut worst = 0.0f64;
            for kind in kinds_for(n) {
                for _ in 0..300 {
                    let r: Vec<Vector3<f64>> = (0..n).map(|_| rand_r(&mut rng)).collect();
                    let e = identity_residual(&kind, &r, planar);
                    assert!(e < 1e-14, "N = {n} planar {planar} {kind:?}: {e:e}");
                    worst = worst.max(e);
                }
            }
            println!("N = {n}, planar {planar}: identities within {worst:e}");
        }
    }
}

#[test]
fn identities_on_the_fixture_states() {
    // r from closure-consistent states of every 2-, 3- and 4-arm fixture, every kind.
    let opts = SampleOptions::default();
    let mut worst = 0.0f64;
    for pair in every_pair() {
        let n = pair.arms.len();
        let mut xs = XorShift64::new(8);
        let mut rng = || xs.next_f64();
        for _ in 0..100 {
            let s = random_closed_state(pair, &mut rng, &opts).unwrap();
            let r = coopdyn_tools::reference::grasp_vectors(pair, s.q.as_slice()).unwrap();
            assert_eq!(r.len(), n);
            for kind in kinds_for(n) {
                let e = identity_residual(&kind, &r, pair.planar);
                assert!(e < 1e-14, "{} {kind:?}: {e:e}", pair.name);
                worst = worst.max(e);
            }
        }
    }
    println!("fixture states: identities within {worst:e}");
}

#[test]
fn psi_and_phi_have_the_block_structure_of_spec_5() {
    let mut rng = XorShift64::new(32);
    for n in 3..=4 {
        for planar in [false, true] {
            let r: Vec<Vector3<f64>> = (0..n).map(|_| rand_r(&mut rng)).collect();
            let k = if planar { 3 } else { 6 };
            let li: Vec<DMatrix<f64>> = r.iter().map(|x| l_block(x, planar, true)).collect();
            let block =
                |m: &DMatrix<f64>, a: usize, b: usize| m.view((k * a, k * b), (k, k)).into_owned();
            let zero = DMatrix::<f64>::zeros(k, k);
            for kind in kinds_for(n) {
                let d = distribution_matrices(&kind, &r, planar).unwrap();
                // Ψ: column block k−1 has −L_1⁻¹ in block row 1, L_k⁻¹ in block row k.
                for col in 1..n {
                    for row in 0..n {
                        let want = if row == 0 {
                            -&li[0]
                        } else if row == col {
                            li[col].clone()
                        } else {
                            zero.clone()
                        };
                        assert_eq!(block(&d.psi, row, col - 1), want, "{kind:?} Ψ");
                    }
                }
                // Φ per kind.
                let c: Vec<f64> = match kind {
                    Distribution::Weighted { c } => c.to_vec(),
                    Distribution::NoSqueeze => vec![1.0 / n as f64; n],
                    Distribution::MasterSlave => {
                        let mut c = vec![0.0; n];
                        c[0] = 1.0;
                        c
                    }
                    Distribution::Orthogonal => {
                        let want =
                            d.l.transpose() * (&d.l * d.l.transpose()).try_inverse().unwrap();
                        assert!((&d.phi - want).amax() < 1e-13);
                        // Φ ⟂ Ψ, and then M = (ΨᵀΨ)⁻¹Ψᵀ.
                        assert!((d.phi.transpose() * &d.psi).amax() < 1e-13);
                        let ptp = (d.psi.transpose() * &d.psi).try_inverse().unwrap();
                        let m = ptp * d.psi.transpose();
                        assert!((&d.m - m).amax() < 1e-13, "orthogonal M");
                        continue;
                    }
                };
                for i in 0..n {
                    assert_eq!(block(&d.phi, i, 0), &li[i] * c[i], "{kind:?} Φ");
                }
            }
        }
    }
}

#[test]
fn eps_is_the_internal_wrench_between_arm_1_and_arm_k() {
    // f_c = Φ Y + Ψ ε with Ψ's blocks −L_1⁻¹ / L_k⁻¹: arm k's wrench moved to the CM is its share
    // L_k Φ_k Y plus ε_k (arm 1 takes −Σ ε_k), so ε_k = L_k (f_ck − Φ_k L f_c), k ≥ 2.
    // Master-slave: ε_k = L_k f_ck. (N > 2; for N = 2 also every kind but master_slave.)
    let mut rng = XorShift64::new(33);
    let mut worst = 0.0f64;
    for n in 2..=4 {
        for planar in [false, true] {
            let k = if planar { 3 } else { 6 };
            for kind in kinds_for(n) {
                if n == 2 && kind == Distribution::MasterSlave {
                    continue;
                }
                for _ in 0..100 {
                    let r: Vec<Vector3<f64>> = (0..n).map(|_| rand_r(&mut rng)).collect();
                    let d = distribution_matrices(&kind, &r, planar).unwrap();
                    let f = DVector::from_fn(k * n, |_, _| rng.uniform(-5.0, 5.0));
                    let eps = &d.m * &f;
                    let y = &d.l * &f;
                    for a in 1..n {
                        let fa = f.rows(k * a, k).into_owned();
                        let share = d.phi.rows(k * a, k) * &y;
                        let want = &d.l_blocks[a] * (fa - share);
                        let e = (eps.rows(k * (a - 1), k) - &want).amax() / want.amax().max(1.0);
                        assert!(e < 1e-13, "N = {n} {kind:?} arm {a}: {e:e}");
                        worst = worst.max(e);
                        if kind == Distribution::MasterSlave {
                            let lf = &d.l_blocks[a] * f.rows(k * a, k);
                            assert!((eps.rows(k * (a - 1), k) - lf).amax() < 1e-13);
                        }
                    }
                }
            }
        }
    }
    println!("ε_k = L_k (f_ck − Φ_k L f_c) within {worst:e}");
}

#[test]
fn no_squeeze_is_weighted_one_over_n() {
    let mut rng = XorShift64::new(34);
    for n in 2..=4 {
        let r: Vec<Vector3<f64>> = (0..n).map(|_| rand_r(&mut rng)).collect();
        let a = distribution_matrices(&Distribution::NoSqueeze, &r, false).unwrap();
        let c: &'static [f64] = Box::leak(vec![1.0 / n as f64; n].into_boxed_slice());
        let b = distribution_matrices(&Distribution::Weighted { c }, &r, false).unwrap();
        assert_eq!(a.m, b.m);
        assert_eq!(a.phi, b.phi);
        assert_eq!(a.psi, b.psi);
    }
}

#[test]
fn weights_and_arm_counts_are_checked() {
    let r3 = [
        Vector3::new(0.1, 0.0, 0.0),
        Vector3::new(-0.1, 0.0, 0.0),
        Vector3::new(0.0, 0.2, 0.0),
    ];
    let bad: [&'static [f64]; 6] = [
        &[0.5, 0.5],               // two weights for three arms
        &[0.25, 0.25, 0.25, 0.25], // four
        &[0.6, 0.6, -0.2],         // negative
        &[0.3, 0.3, 0.3],          // sum 0.9
        &[f64::NAN, 0.5, 0.5],
        &[f64::INFINITY, 0.0, 0.0],
    ];
    for c in bad {
        let e = distribution_matrices(&Distribution::Weighted { c }, &r3, false).unwrap_err();
        assert!(matches!(e, ReferenceError::BadModel { .. }), "{c:?}: {e}");
    }
    // A zero weight is allowed.
    assert!(
        distribution_matrices(
            &Distribution::Weighted {
                c: &[0.0, 0.5, 0.5]
            },
            &r3,
            true
        )
        .is_ok()
    );
    // Fewer than two arms.
    for r in [&r3[..1], &r3[..0]] {
        assert!(matches!(
            distribution_matrices(&Distribution::Orthogonal, r, false),
            Err(ReferenceError::BadModel { .. })
        ));
    }
    let mut r_nan = r3;
    r_nan[2][1] = f64::NAN;
    assert!(matches!(
        distribution_matrices(&Distribution::NoSqueeze, &r_nan, false),
        Err(ReferenceError::NonFinite { what: "r" })
    ));
}

#[test]
fn pair_distribution_of_the_groups() {
    for pair in every_pair() {
        let d = pair_distribution(pair, pair.home.unwrap()).unwrap();
        let n = pair.arms.len();
        assert_eq!(d.l_blocks.len(), n);
        assert_eq!(d.psi.ncols(), d.dim * (n - 1));
        // Wrong q length is an error, not a panic.
        assert!(matches!(
            pair_distribution(pair, &[0.0; 3]),
            Err(ReferenceError::Dimension { what: "q", .. })
        ));
    }
}
