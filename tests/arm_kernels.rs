//! Every generated per-arm kernel of every compiled-in pair against the independent generic
//! implementation (`coopdyn_tools::reference`, dynamic nalgebra types) on 1000 random states,
//! and against finite differences and cross-kernel identities.

mod support;

use coopdyn_runtime::kernels::ArmKernels;
use coopdyn_tools::reference;
use coopdyn_tools::reference::closure::XorShift64;
use nalgebra::{DMatrix, DVector, Matrix3};
use support::{random_q, random_vec, rel_err, row_major};

const STATES: usize = 1000;
const TOL: f64 = 1e-10;

fn arms() -> Vec<(String, usize, &'static dyn ArmKernels, [f64; 3])> {
    let mut v = Vec::new();
    for p in coopdyn_generated::PAIRS {
        let k = p.kernels();
        for i in 0..p.model().arms.len() {
            v.push((
                k.name().to_string(),
                i,
                k.arm(i).expect("arm"),
                p.model().gravity,
            ));
        }
    }
    assert!(!v.is_empty(), "no pair compiled in");
    v
}

struct Eval {
    p: Vec<f64>,
    r: Vec<f64>,
    j: Vec<f64>,
    jdqd: Vec<f64>,
    d: Vec<f64>,
    c: Vec<f64>,
    tau: Vec<f64>,
}

fn eval(arm: &dyn ArmKernels, q: &[f64], qd: &[f64], qdd: &[f64]) -> Eval {
    let n = arm.dof();
    let mut e = Eval {
        p: vec![0.0; 3],
        r: vec![0.0; 9],
        j: vec![0.0; 6 * n],
        jdqd: vec![0.0; 6],
        d: vec![0.0; n * n],
        c: vec![0.0; n],
        tau: vec![0.0; n],
    };
    arm.tip_pose(q, &mut e.p, &mut e.r).unwrap();
    arm.jacobian(q, &mut e.j).unwrap();
    arm.jacobian_dot_qd(q, qd, &mut e.jdqd).unwrap();
    arm.mass_matrix(q, &mut e.d).unwrap();
    arm.bias(q, qd, &mut e.c).unwrap();
    arm.inverse_dynamics(q, qd, qdd, &mut e.tau).unwrap();
    e
}

#[test]
fn generated_kernels_match_the_reference_implementation() {
    for (pair, i, arm, g) in arms() {
        let model = arm.model();
        let n = arm.dof();
        let mut rng = XorShift64::new(0xC00D + i as u64);
        let mut worst = [0.0f64; 6];
        for _ in 0..STATES {
            let q = random_q(model, &mut rng);
            let qd = random_vec(n, 2.0, &mut rng);
            let qdd = random_vec(n, 5.0, &mut rng);
            let e = eval(arm, &q, &qd, &qdd);
            let (p_ref, r_ref) = reference::tip_pose(model, &q).unwrap();
            let r_ref: Vec<f64> = row_major(&DMatrix::from_iterator(3, 3, r_ref.iter().copied()));
            let errs = [
                rel_err(&e.p, p_ref.as_slice()).max(rel_err(&e.r, &r_ref)),
                rel_err(&e.j, &row_major(&reference::jacobian(model, &q).unwrap())),
                rel_err(
                    &e.jdqd,
                    reference::jacobian_dot_qd(model, &q, &qd)
                        .unwrap()
                        .as_slice(),
                ),
                rel_err(&e.d, &row_major(&reference::crba(model, &q).unwrap())),
                rel_err(
                    &e.c,
                    reference::bias(model, &g, &q, &qd).unwrap().as_slice(),
                ),
                rel_err(
                    &e.tau,
                    reference::rnea(model, &g, &q, &qd, &qdd)
                        .unwrap()
                        .as_slice(),
                ),
            ];
            for (w, e) in worst.iter_mut().zip(errs) {
                *w = w.max(e);
            }
        }
        let names = ["tip pose", "J", "Jdot qd", "D", "C", "tau"];
        for (name, w) in names.iter().zip(worst) {
            assert!(
                w <= TOL,
                "{pair} arm {}: {name} relative error {w:e} > {TOL:e}",
                i + 1
            );
        }
    }
}

#[test]
fn mass_matrix_is_the_derivative_of_tau_in_qdd_and_bias_is_tau_at_zero_qdd() {
    for (pair, i, arm, _) in arms() {
        let n = arm.dof();
        let mut rng = XorShift64::new(0xD00D + i as u64);
        for _ in 0..STATES {
            let q = random_q(arm.model(), &mut rng);
            let qd = random_vec(n, 2.0, &mut rng);
            let qdd = random_vec(n, 5.0, &mut rng);
            let e = eval(arm, &q, &qd, &qdd);
            // τ is affine in q̈, so a central difference with h = 1 is exact up to rounding.
            let mut fd = vec![0.0; n * n];
            for col in 0..n {
                let (mut plus, mut minus) = (qdd.clone(), qdd.clone());
                plus[col] += 1.0;
                minus[col] -= 1.0;
                let (mut tp, mut tm) = (vec![0.0; n], vec![0.0; n]);
                arm.inverse_dynamics(&q, &qd, &plus, &mut tp).unwrap();
                arm.inverse_dynamics(&q, &qd, &minus, &mut tm).unwrap();
                for row in 0..n {
                    fd[row * n + col] = (tp[row] - tm[row]) / 2.0;
                }
            }
            let scale = e
                .tau
                .iter()
                .chain(&e.c)
                .map(|x| x.abs())
                .fold(1.0, f64::max);
            let d_err = fd
                .iter()
                .zip(&e.d)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / scale;
            assert!(
                d_err <= TOL,
                "{pair} arm {}: D vs ∂τ/∂q̈ error {d_err:e}",
                i + 1
            );
            let mut t0 = vec![0.0; n];
            arm.inverse_dynamics(&q, &qd, &vec![0.0; n], &mut t0)
                .unwrap();
            assert!(
                rel_err(&e.c, &t0) <= TOL,
                "{pair} arm {}: C vs τ(q, q̇, 0)",
                i + 1
            );
            // And τ = D q̈ + C.
            let d = DMatrix::from_row_slice(n, n, &e.d);
            let dq = &d * DVector::from_column_slice(&qdd) + DVector::from_column_slice(&e.c);
            assert!(
                rel_err(&e.tau, dq.as_slice()) <= TOL,
                "{pair} arm {}: τ vs D q̈ + C",
                i + 1
            );
        }
    }
}

fn log_so3(r: &Matrix3<f64>) -> [f64; 3] {
    let v = reference::util::log_so3(r);
    [v[0], v[1], v[2]]
}

#[test]
fn jacobian_and_bias_acceleration_match_finite_differences_of_the_tip_pose() {
    let h = 1e-6;
    for (pair, i, arm, _) in arms() {
        let n = arm.dof();
        let mut rng = XorShift64::new(0xF00D + i as u64);
        for _ in 0..STATES {
            let q = random_q(arm.model(), &mut rng);
            let qd = random_vec(n, 2.0, &mut rng);
            let e = eval(arm, &q, &qd, &vec![0.0; n]);
            let pose = |q: &[f64]| {
                let (mut p, mut r) = (vec![0.0; 3], vec![0.0; 9]);
                arm.tip_pose(q, &mut p, &mut r).unwrap();
                (p, Matrix3::from_row_slice(&r))
            };
            let jac = |q: &[f64]| {
                let mut j = vec![0.0; 6 * n];
                arm.jacobian(q, &mut j).unwrap();
                DMatrix::from_row_slice(6, n, &j)
            };
            let mut fd = vec![0.0; 6 * n];
            for col in 0..n {
                let (mut plus, mut minus) = (q.clone(), q.clone());
                plus[col] += h;
                minus[col] -= h;
                let ((pp, rp), (pm, rm)) = (pose(&plus), pose(&minus));
                let w = log_so3(&(rp * rm.transpose()));
                for k in 0..3 {
                    fd[k * n + col] = (pp[k] - pm[k]) / (2.0 * h);
                    fd[(k + 3) * n + col] = w[k] / (2.0 * h);
                }
            }
            let err = rel_err(&e.j, &fd);
            assert!(
                err < 1e-7,
                "{pair} arm {}: J vs finite differences {err:e}",
                i + 1
            );
            // J̇ q̇ = d/dt (J q̇) along q(t) = q + t q̇ at q̈ = 0.
            let qdv = DVector::from_column_slice(&qd);
            let plus: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
            let minus: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
            let fd_a = (jac(&plus) * &qdv - jac(&minus) * &qdv) / (2.0 * h);
            let err = rel_err(&e.jdqd, fd_a.as_slice());
            assert!(
                err < 1e-6,
                "{pair} arm {}: J̇q̇ vs finite differences {err:e}",
                i + 1
            );
        }
    }
}
