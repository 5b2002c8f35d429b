//! The N-arm reference gives, for two arms, what the two-arm reference gave: against outputs
//! recorded from the two-arm code (`reference_fixtures/two_arm_golden.rs`) for the closure, the
//! state generator, the grasp vectors and the KKT forward dynamics; and against a copy of the
//! two-arm closed forms of SPEC.md §2 (below) for the distribution matrices.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::Distribution;
use coopdyn_tools::reference::{
    SampleOptions, XorShift64, closure_error, distribution_matrices, grasp_vectors,
    kkt_forward_dynamics, l_block, random_closed_state, solve_closure,
};
use nalgebra::{DMatrix, DVector, Vector3};
use reference_fixtures::two_arm_golden::GOLDEN;
use reference_fixtures::*;

/// Max-abs difference relative to max(1, |b|∞); also whether the two are bit for bit equal.
fn cmp(a: &[f64], b: &[f64]) -> (f64, bool) {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    (
        d / scale,
        a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
    )
}

#[test]
fn closure_states_and_kkt_match_the_two_arm_outputs() {
    let pairs = all_pairs(Distribution::Orthogonal);
    assert_eq!(pairs.len(), GOLDEN.len());
    let (mut worst, mut exact) = (0.0f64, true);
    for (pair, g) in pairs.into_iter().zip(GOLDEN) {
        assert_eq!(pair.name, g.name);
        let mut check = |what: &str, a: &[f64], b: &[f64], tol: f64| {
            let (e, same) = cmp(a, b);
            assert!(e <= tol, "{} {what}: {e:e}", g.name);
            worst = worst.max(e);
            exact &= same;
        };
        let mut xs = XorShift64::new(2024);
        let mut rng = || xs.next_f64();
        let s = random_closed_state(pair, &mut rng, &SampleOptions::default()).unwrap();
        check("q", s.q.as_slice(), g.q, 1e-12);
        check("qd", s.qd.as_slice(), g.qd, 1e-12);
        check("nu", s.nu.as_slice(), g.nu, 1e-12);
        let ce = closure_error(pair, g.q_open).unwrap();
        assert_eq!(ce.len(), 1);
        let (dp, dr) = ce[0];
        let ce6 = [dp[0], dp[1], dp[2], dr[0], dr[1], dr[2]];
        check("closure_error", &ce6, g.closure_error, 1e-13);
        let qs = solve_closure(pair, g.q_open, &SampleOptions::default()).unwrap();
        check("solve_closure", qs.as_slice(), g.q_solved, 1e-12);
        let r = grasp_vectors(pair, g.q).unwrap();
        assert_eq!(r.len(), 2);
        let r6 = [r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2]];
        check("grasp_vectors", &r6, g.r, 1e-13);
        let sol = kkt_forward_dynamics(pair, g.q, g.qd, g.tau).unwrap();
        check("qdd", sol.qdd.as_slice(), g.qdd, 1e-13);
        check("xdd_c", sol.xdd_c.as_slice(), g.xdd_c, 1e-13);
        check("f_c", sol.f_c.as_slice(), g.f_c, 1e-13);
    }
    println!("two-arm outputs: worst relative difference {worst:e}, bit for bit equal: {exact}");
}

/// The two-arm distribution matrices exactly as the two-arm reference computed them
/// (SPEC.md §2 table, closed forms): `(L, Ψ, M, Φ)`.
#[allow(clippy::type_complexity)]
fn two_arm_closed_forms(
    kind: &Distribution,
    r: &[Vector3<f64>; 2],
    planar: bool,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let stack_v = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
        let mut out = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols());
        out.view_mut((0, 0), a.shape()).copy_from(a);
        out.view_mut((a.nrows(), 0), b.shape()).copy_from(b);
        out
    };
    let stack_h = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
        let mut out = DMatrix::zeros(a.nrows(), a.ncols() + b.ncols());
        out.view_mut((0, 0), a.shape()).copy_from(a);
        out.view_mut((0, a.ncols()), b.shape()).copy_from(b);
        out
    };
    let k = if planar { 3 } else { 6 };
    let l1 = l_block(&r[0], planar, false);
    let l2 = l_block(&r[1], planar, false);
    let l1i = l_block(&r[0], planar, true);
    let l2i = l_block(&r[1], planar, true);
    let eye = DMatrix::<f64>::identity(k, k);
    let zero = DMatrix::<f64>::zeros(k, k);
    let l = stack_h(&l1, &l2);
    let weighted = |c1: f64, c2: f64| {
        (
            stack_v(&(-&l1i), &l2i),
            stack_h(&(&l1 * -c2), &(&l2 * c1)),
            stack_v(&(&l1i * c1), &(&l2i * c2)),
        )
    };
    let (psi, m, phi) = match *kind {
        Distribution::MasterSlave => (
            stack_v(&(-(&l1i * &l2)), &eye),
            stack_h(&zero, &eye),
            stack_v(&l1i, &zero),
        ),
        Distribution::Weighted { c } => weighted(c[0], c[1]),
        Distribution::NoSqueeze => weighted(0.5, 0.5),
        Distribution::Orthogonal => {
            let psi = stack_v(&(-&l1i), &l2i);
            let ptp_inv = (psi.transpose() * &psi).try_inverse().unwrap();
            let llt_inv = (&l * l.transpose()).try_inverse().unwrap();
            let m = ptp_inv * psi.transpose();
            let phi = l.transpose() * llt_inv;
            (psi, m, phi)
        }
    };
    (l, psi, m, phi)
}

#[test]
fn two_arm_distribution_matrices_are_the_closed_forms() {
    // L, Ψ, Φ: the same formulas, bit for bit. M: now the numerical inverse of [Φ Ψ], equal to
    // the closed forms to rounding.
    let mut rng = XorShift64::new(99);
    let mut rs: Vec<([Vector3<f64>; 2], bool)> = Vec::new();
    for planar in [false, true] {
        for _ in 0..300 {
            let mut v = || {
                Vector3::new(
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                )
            };
            rs.push(([v(), v()], planar));
        }
    }
    // And the grasp vectors of the two-arm fixtures at their homes.
    for pair in all_pairs(Distribution::Orthogonal) {
        let r = grasp_vectors(pair, pair.home.unwrap()).unwrap();
        rs.push(([r[0], r[1]], pair.planar));
    }
    let mut worst_m = 0.0f64;
    for kind in KINDS {
        for (r, planar) in &rs {
            let d = distribution_matrices(&kind, r, *planar).unwrap();
            let (l, psi, m, phi) = two_arm_closed_forms(&kind, r, *planar);
            assert_eq!(d.l, l, "{kind:?} L");
            assert_eq!(d.psi, psi, "{kind:?} Ψ");
            assert_eq!(d.phi, phi, "{kind:?} Φ");
            let e = (&d.m - &m).amax() / m.amax().max(1.0);
            assert!(e < 1e-15, "{kind:?} M: {e:e}");
            worst_m = worst_m.max(e);
            if kind == Distribution::MasterSlave {
                // The structural zeros and ones of M = [0, I] come out exact to ~1e-30.
                assert!((&d.m - &m).amax() < 1e-30, "{kind:?} M = [0, I]");
            }
            let k = d.dim;
            assert_eq!(d.l_blocks.len(), 2);
            assert_eq!(d.l_blocks[0], l.columns(0, k).into_owned());
            assert_eq!(d.l_blocks[1], l.columns(k, k).into_owned());
        }
    }
    println!("two-arm M vs closed forms: worst relative difference {worst_m:e}");
    // ε = M f_c for master_slave is f_c2 (to the last bit here).
    let d = distribution_matrices(&Distribution::MasterSlave, &rs[0].0, false).unwrap();
    let f = DVector::from_fn(12, |i, _| (i as f64 * 0.7).sin() * 5.0);
    assert!((&d.m * &f - f.rows(6, 6)).amax() < 1e-15);
}
