//! Reference dynamics: RNEA and CRBA against textbook closed forms, against each other, and
//! against energy identities.

mod reference_fixtures;
use coopdyn_runtime::model::{ArmModel, JointKind, Pose};
use coopdyn_tools::reference::{
    ReferenceError, XorShift64, bias, crba, gravity_torque, kinetic_energy, potential_energy, rnea,
};
use nalgebra::{DMatrix, DVector};
use reference_fixtures::*;

const G: [f64; 3] = [0.0, 0.0, -9.81];

#[test]
fn planar_2r_closed_form() {
    // Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control", §7.4 (two-link planar arm),
    // gravity along −y in the plane of motion.
    let (l1, l2, lc1, lc2, m1, m2, i1, i2) = (1.0, 0.8, 0.45, 0.3, 2.0, 1.5, 0.2, 0.1);
    let arm = planar_2r([l1, l2], [lc1, lc2], [m1, m2], [i1, i2]);
    let g = 9.81;
    let grav = [0.0, -g, 0.0];
    let mut rng = XorShift64::new(1);
    for _ in 0..500 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let qd = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let qdd = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
        let (c1, c2, c12, s2) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos(), q[1].sin());
        let m11 = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let h = m2 * l1 * lc2 * s2;
        let g1 = (m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12;
        let g2 = m2 * lc2 * g * c12;
        let cc1 = -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + g1;
        let cc2 = h * qd[0] * qd[0] + g2;
        let d = crba(&arm, &q).unwrap();
        let expect = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        assert!((&d - &expect).amax() < 1e-13, "{d} vs {expect}");
        let c = bias(&arm, &grav, &q, &qd).unwrap();
        assert!((c[0] - cc1).abs() < 1e-12 && (c[1] - cc2).abs() < 1e-12);
        let tau = rnea(&arm, &grav, &q, &qd, &qdd).unwrap();
        assert!((tau[0] - (m11 * qdd[0] + m12 * qdd[1] + cc1)).abs() < 1e-12);
        assert!((tau[1] - (m12 * qdd[0] + m22 * qdd[1] + cc2)).abs() < 1e-12);
    }
}

/// Polar (RP) arm: revolute about z, then prismatic along the rotated x axis.
fn polar_arm(m1: f64, a: f64, i1: f64, m2: f64, i2: f64) -> ArmModel {
    arm(
        Pose::IDENTITY,
        vec![
            joint(
                JointKind::Revolute,
                0,
                Pose::IDENTITY,
                [0.0, 0.0, 1.0],
                diag_inertia(m1, [a, 0.0, 0.0], [0.1, 0.2, i1]),
            ),
            joint(
                JointKind::Prismatic,
                1,
                Pose::IDENTITY,
                [1.0, 0.0, 0.0],
                diag_inertia(m2, [0.0; 3], [0.3, 0.1, i2]),
            ),
        ],
        Pose::IDENTITY,
    )
}

#[test]
fn polar_rp_arm_closed_form() {
    // Lagrange: T = ½ (I1 + m1 a² + I2 + m2 q2²) q̇1² + ½ m2 q̇2², V = g sin q1 (m1 a + m2 q2).
    let (m1, a, i1, m2, i2, g) = (1.3, 0.25, 0.05, 0.8, 0.02, 9.81);
    let arm = polar_arm(m1, a, i1, m2, i2);
    let grav = [0.0, -g, 0.0];
    let mut rng = XorShift64::new(2);
    for _ in 0..500 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-1.0, 1.0)];
        let qd = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let qdd = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
        let d11 = i1 + m1 * a * a + i2 + m2 * q[1] * q[1];
        let tau1 =
            d11 * qdd[0] + 2.0 * m2 * q[1] * qd[0] * qd[1] + g * q[0].cos() * (m1 * a + m2 * q[1]);
        let tau2 = m2 * qdd[1] - m2 * q[1] * qd[0] * qd[0] + m2 * g * q[0].sin();
        let tau = rnea(&arm, &grav, &q, &qd, &qdd).unwrap();
        assert!(
            (tau[0] - tau1).abs() < 1e-12 && (tau[1] - tau2).abs() < 1e-12,
            "{tau}"
        );
        let d = crba(&arm, &q).unwrap();
        let expect = DMatrix::from_row_slice(2, 2, &[d11, 0.0, 0.0, m2]);
        assert!((&d - &expect).amax() < 1e-13);
    }
}

#[test]
fn crba_equals_rnea_columns() {
    let mut rng = XorShift64::new(3);
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let d = crba(&arm, q.as_slice()).unwrap();
            let zero = vec![0.0; n];
            let t0 = rnea(&arm, &G, q.as_slice(), &zero, &zero).unwrap();
            let mut cols = DMatrix::zeros(n, n);
            for j in 0..n {
                let mut e = vec![0.0; n];
                e[j] = 1.0;
                let tj = rnea(&arm, &G, q.as_slice(), &zero, &e).unwrap();
                cols.set_column(j, &(tj - &t0));
            }
            let err = rel_err(&d, &cols);
            assert!(err < 1e-12, "err {err:e}");
            assert!((&d - d.transpose()).amax() < 1e-13);
            assert!(
                d.clone().cholesky().is_some(),
                "D must be positive definite"
            );
        }
    }
}

#[test]
fn rnea_is_d_qdd_plus_bias() {
    let mut rng = XorShift64::new(4);
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let qd = rand_vec(&mut rng, n, 2.0);
            let qdd = rand_vec(&mut rng, n, 4.0);
            let tau = rnea(&arm, &G, q.as_slice(), qd.as_slice(), qdd.as_slice()).unwrap();
            let d = crba(&arm, q.as_slice()).unwrap();
            let c = bias(&arm, &G, q.as_slice(), qd.as_slice()).unwrap();
            let err = rel_err_v(&tau, &(d * qdd + c));
            assert!(err < 1e-12, "err {err:e}");
        }
    }
}

#[test]
fn coriolis_energy_identity() {
    // q̇ᵀ (Ḋ − 2 C(q, q̇)) q̇ = 0  ⇔  q̇ᵀ (c(q, q̇) − g(q)) = ½ q̇ᵀ Ḋ q̇, Ḋ by central differences.
    let mut rng = XorShift64::new(5);
    let h = 1e-5;
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let qd = rand_vec(&mut rng, n, 2.0);
            let ddot = (crba(&arm, (&q + &qd * h).as_slice()).unwrap()
                - crba(&arm, (&q - &qd * h).as_slice()).unwrap())
                / (2.0 * h);
            let c = bias(&arm, &G, q.as_slice(), qd.as_slice()).unwrap()
                - gravity_torque(&arm, &G, q.as_slice()).unwrap();
            let lhs = qd.dot(&c);
            let rhs = 0.5 * qd.dot(&(ddot * &qd));
            let scale = 1.0 + qd.dot(&(crba(&arm, q.as_slice()).unwrap() * &qd));
            assert!((lhs - rhs).abs() < 1e-8 * scale, "{lhs} vs {rhs}");
        }
    }
}

#[test]
fn power_balance_without_external_force() {
    // Along the motion produced by τ (q̈ = D⁻¹(τ − C)), d/dt (T + V) = q̇ᵀ τ; T and V are computed
    // from the bodies' velocities and heights, not from D or RNEA.
    let mut rng = XorShift64::new(6);
    let h = 1e-5;
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..300 {
            let q = rand_vec(&mut rng, n, 3.0);
            let qd = rand_vec(&mut rng, n, 2.0);
            let tau = rand_vec(&mut rng, n, 10.0);
            let d = crba(&arm, q.as_slice()).unwrap();
            let c = bias(&arm, &G, q.as_slice(), qd.as_slice()).unwrap();
            let qdd = d.lu().solve(&(&tau - c)).unwrap();
            let energy = |t: f64| {
                let qt = &q + &qd * t + &qdd * (0.5 * t * t);
                let qdt = &qd + &qdd * t;
                kinetic_energy(&arm, qt.as_slice(), qdt.as_slice()).unwrap()
                    + potential_energy(&arm, &G, qt.as_slice()).unwrap()
            };
            let de = (energy(h) - energy(-h)) / (2.0 * h);
            let power = qd.dot(&tau);
            let scale = 1.0 + power.abs() + energy(0.0).abs();
            assert!((de - power).abs() < 1e-7 * scale, "{de} vs {power}");
            // The kinetic energy is ½ q̇ᵀ D q̇.
            let t = kinetic_energy(&arm, q.as_slice(), qd.as_slice()).unwrap();
            let t2 = 0.5 * qd.dot(&(crba(&arm, q.as_slice()).unwrap() * &qd));
            assert!((t - t2).abs() < 1e-12 * (1.0 + t2));
        }
    }
}

#[test]
fn gravity_is_the_gradient_of_potential_energy() {
    let mut rng = XorShift64::new(7);
    let h = 1e-6;
    for arm in all_arms() {
        let n = arm.dof();
        for _ in 0..100 {
            let q = rand_vec(&mut rng, n, 3.0);
            let g = gravity_torque(&arm, &G, q.as_slice()).unwrap();
            for k in 0..n {
                let mut e = DVector::zeros(n);
                e[k] = h;
                let dv = (potential_energy(&arm, &G, (&q + &e).as_slice()).unwrap()
                    - potential_energy(&arm, &G, (&q - &e).as_slice()).unwrap())
                    / (2.0 * h);
                assert!((dv - g[k]).abs() < 1e-7 * (1.0 + g[k].abs()));
            }
        }
    }
}

#[test]
fn bad_inputs_are_errors() {
    let arm = planar_2r([1.0, 0.8], [0.45, 0.3], [2.0, 1.5], [0.2, 0.1]);
    assert!(matches!(
        rnea(&arm, &G, &[0.0, 0.0], &[0.0], &[0.0, 0.0]),
        Err(ReferenceError::Dimension { what: "qd", .. })
    ));
    assert!(matches!(
        rnea(
            &arm,
            &[0.0, f64::INFINITY, 0.0],
            &[0.0, 0.0],
            &[0.0, 0.0],
            &[0.0, 0.0]
        ),
        Err(ReferenceError::NonFinite { what: "gravity" })
    ));
    assert!(matches!(
        crba(&arm, &[0.0]),
        Err(ReferenceError::Dimension { .. })
    ));
}
