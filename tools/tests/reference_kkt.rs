//! The independent closed-chain forward dynamics (KKT): its solution satisfies the arms' own
//! equations (checked with RNEA, not the matrices the KKT used), the object's Newton–Euler
//! equations (cross products, not `L`), the closure at acceleration level (finite differences of
//! the closure error), and the power balance of the whole closed chain; and it inverts the
//! inverse-dynamics form of SPEC.md §3 for every distribution.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::{ArmModel, Distribution, Inertia, JointModel, PairModel};
use coopdyn_tools::reference::util::{PLANAR_ROWS, pinv, pose_xyz};
use coopdyn_tools::reference::{
    ClosedState, ReferenceError, SampleOptions, XorShift64, closure_error, distribution_matrices,
    grasp_vectors, jacobian, jacobian_dot_qd, kinetic_energy, kkt_forward_dynamics, object_pose,
    potential_energy, rnea, tip_pose,
};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use reference_fixtures::*;

const STATES: usize = 40;

fn states(pair: &PairModel, seed: u64, n: usize) -> Vec<ClosedState> {
    let mut xs = XorShift64::new(seed);
    let mut rng = || xs.next_f64();
    (0..n)
        .map(|_| {
            coopdyn_tools::reference::random_closed_state(pair, &mut rng, &SampleOptions::default())
                .unwrap()
        })
        .collect()
}

fn split<'a>(pair: &PairModel, v: &'a DVector<f64>) -> [&'a [f64]; 2] {
    let n1 = pair.arms[0].dof();
    let s = v.as_slice();
    [&s[..n1], &s[n1..]]
}

fn v3(v: &DVector<f64>, o: usize) -> Vector3<f64> {
    Vector3::new(v[o], v[o + 1], v[o + 2])
}

/// Object twist [v_c; ω] (6) predicted by arm `i` from its tip twist.
fn object_twist(pair: &PairModel, i: usize, q: &[f64], qd: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let arm = &pair.arms[i];
    let tw = jacobian(arm, q).unwrap() * DVector::from_column_slice(qd);
    let (_, r) = tip_pose(arm, q).unwrap();
    let ri = r * pose_xyz(&arm.grasp);
    let w = v3(&tw, 3);
    (v3(&tw, 0) + w.cross(&ri), w)
}

fn object_inertia_world(pair: &PairModel, q1: &[f64]) -> Matrix3<f64> {
    let (_, ro) = object_pose(&pair.arms[0], q1).unwrap();
    let i = pair.object.inertia;
    let kb = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    ro * kb * ro.transpose()
}

/// Expand a task-space vector (k = 3 planar / 6) to the spatial 6.
fn spatial(pair: &PairModel, x: &[f64]) -> DVector<f64> {
    if pair.planar {
        let mut out = DVector::zeros(6);
        for (t, &row) in PLANAR_ROWS.iter().enumerate() {
            out[row] = x[t];
        }
        out
    } else {
        DVector::from_column_slice(x)
    }
}

fn k_of(pair: &PairModel) -> usize {
    if pair.planar { 3 } else { 6 }
}

#[test]
fn kkt_satisfies_arm_and_object_equations() {
    for pair in all_pairs(Distribution::Orthogonal) {
        let k = k_of(pair);
        let g = Vector3::from(pair.gravity);
        let mut rng = XorShift64::new(5);
        for s in states(pair, 1, STATES) {
            let n12 = s.q.len();
            let tau = rand_vec(&mut rng, n12, 20.0);
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), tau.as_slice())
                .unwrap();
            let q = split(pair, &s.q);
            let qd = split(pair, &s.qd);
            let qdd = split(pair, &sol.qdd);
            let taus = split(pair, &tau);
            let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
            let (mut f_tot, mut n_tot) = (Vector3::zeros(), Vector3::zeros());
            for i in 0..2 {
                let arm = &pair.arms[i];
                let fci = spatial(pair, &sol.f_c.as_slice()[i * k..(i + 1) * k]);
                let id = rnea(arm, &pair.gravity, q[i], qd[i], qdd[i]).unwrap();
                let lhs = id + jacobian(arm, q[i]).unwrap().transpose() * &fci;
                let err = rel_err_v(&lhs, &DVector::from_column_slice(taus[i]));
                assert!(err < 1e-9, "{} arm {i}: {err:e}", pair.name);
                f_tot += v3(&fci, 0);
                n_tot += v3(&fci, 3) + (-r[i]).cross(&v3(&fci, 0));
            }
            // Object Newton–Euler about its CM.
            let xdd = spatial(pair, sol.xdd_c.as_slice());
            let (_, w) = object_twist(pair, 0, q[0], qd[0]);
            let kc = object_inertia_world(pair, q[0]);
            let m = pair.object.mass;
            let lin = v3(&xdd, 0) * m - g * m;
            let ang = kc * v3(&xdd, 3) + w.cross(&(kc * w));
            let scale = 1.0 + f_tot.amax() + n_tot.amax();
            let rows: &[usize] = if pair.planar {
                &[0, 1, 5]
            } else {
                &[0, 1, 2, 3, 4, 5]
            };
            for &row in rows {
                let (a, b) = if row < 3 {
                    (lin[row], f_tot[row])
                } else {
                    (ang[row - 3], n_tot[row - 3])
                };
                assert!(
                    (a - b).abs() < 1e-9 * scale,
                    "{} object row {row}: {a} vs {b}",
                    pair.name
                );
            }
        }
    }
}

/// Closure error in task coordinates.
fn task_err(pair: &PairModel, q: &DVector<f64>) -> DVector<f64> {
    let (dp, dr) = closure_error(pair, q.as_slice()).unwrap()[0];
    let e = DVector::from_column_slice(&[dp[0], dp[1], dp[2], dr[0], dr[1], dr[2]]);
    if pair.planar {
        DVector::from_fn(3, |i, _| e[PLANAR_ROWS[i]])
    } else {
        e
    }
}

#[test]
fn kkt_keeps_the_chain_closed_and_moves_the_object_as_computed() {
    for pair in all_pairs(Distribution::MasterSlave) {
        let mut rng = XorShift64::new(6);
        for s in states(pair, 2, STATES) {
            let n12 = s.q.len();
            let tau = rand_vec(&mut rng, n12, 20.0);
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), tau.as_slice())
                .unwrap();
            let qt = |t: f64| &s.q + &s.qd * t + &sol.qdd * (0.5 * t * t);
            let qdt = |t: f64| &s.qd + &sol.qdd * t;
            // d²/dt² closure error = 0 (Richardson-extrapolated second differences).
            let d2 = |h: f64| {
                (task_err(pair, &qt(h)) - task_err(pair, &qt(0.0)) * 2.0 + task_err(pair, &qt(-h)))
                    / (h * h)
            };
            // Steps scaled by the joint speed, so that the chain moves ~h0 per step.
            let speed = 1.0 + s.qd.amax() + sol.qdd.amax().sqrt();
            let h = 1e-3 / speed;
            let acc = (d2(h / 2.0) * 4.0 - d2(h)) / 3.0;
            let scale = 1.0 + sol.qdd.amax() + s.qd.amax().powi(2);
            assert!(acc.amax() < 1e-6 * scale, "{}: {acc}", pair.name);
            // The object acceleration is d/dt of the object twist carried by each arm.
            for i in 0..2 {
                let tw = |t: f64| {
                    let (q, qd) = (qt(t), qdt(t));
                    let (v, w) = object_twist(pair, i, split(pair, &q)[i], split(pair, &qd)[i]);
                    DVector::from_column_slice(&[v[0], v[1], v[2], w[0], w[1], w[2]])
                };
                let d1 = |h: f64| (tw(h) - tw(-h)) / (2.0 * h);
                let h = 1e-4 / speed;
                let fd = (d1(h / 2.0) * 4.0 - d1(h)) / 3.0;
                let xdd = spatial(pair, sol.xdd_c.as_slice());
                let rows: &[usize] = if pair.planar {
                    &[0, 1, 5]
                } else {
                    &[0, 1, 2, 3, 4, 5]
                };
                for &row in rows {
                    assert!(
                        (fd[row] - xdd[row]).abs() < 1e-7 * (1.0 + xdd.amax()),
                        "{} arm {i} row {row}: {} vs {}",
                        pair.name,
                        fd[row],
                        xdd[row]
                    );
                }
            }
        }
    }
}

#[test]
fn closed_chain_power_balance() {
    // d/dt (T_arms + V_arms + T_object + V_object) = q̇ᵀ τ: the contact wrenches do no net work.
    for pair in all_pairs(Distribution::NoSqueeze) {
        let g = Vector3::from(pair.gravity);
        let mut rng = XorShift64::new(7);
        for s in states(pair, 3, STATES) {
            let n12 = s.q.len();
            let tau = rand_vec(&mut rng, n12, 20.0);
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), tau.as_slice())
                .unwrap();
            let energy = |t: f64| {
                let q = &s.q + &s.qd * t + &sol.qdd * (0.5 * t * t);
                let qd = &s.qd + &sol.qdd * t;
                let (qs, qds) = (split(pair, &q), split(pair, &qd));
                let mut e = 0.0;
                for i in 0..2 {
                    e += kinetic_energy(&pair.arms[i], qs[i], qds[i]).unwrap();
                    e += potential_energy(&pair.arms[i], &pair.gravity, qs[i]).unwrap();
                }
                let (v, w) = object_twist(pair, 0, qs[0], qds[0]);
                let kc = object_inertia_world(pair, qs[0]);
                let (pc, _) = object_pose(&pair.arms[0], qs[0]).unwrap();
                let m = pair.object.mass;
                e + 0.5 * m * v.norm_squared() + 0.5 * w.dot(&(kc * w)) - m * g.dot(&pc)
            };
            let d1 = |h: f64| (energy(h) - energy(-h)) / (2.0 * h);
            let h = 1e-4 / (1.0 + s.qd.amax() + sol.qdd.amax().sqrt());
            let de = (d1(h / 2.0) * 4.0 - d1(h)) / 3.0;
            let power = s.qd.dot(&tau);
            let scale = 1.0 + power.abs() + energy(0.0).abs();
            assert!(
                (de - power).abs() < 1e-8 * scale,
                "{}: {de} vs {power}",
                pair.name
            );
        }
    }
}

#[test]
fn kkt_inverts_the_inverse_dynamics_form_for_every_distribution() {
    // SPEC.md §3: q̈_i = J_i⁺(L_iᵀ ẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i) (+ null-space part),
    // Y = Λ ẍ + [−m g; ω × K_c ω], f_c = Φ Y + Ψ ε, τ_i = RNEA_i + J_iᵀ f_ci.
    // The states do not depend on the distribution: draw them once per pair.
    let drawn: Vec<Vec<ClosedState>> = all_pairs(Distribution::NoSqueeze)
        .into_iter()
        .map(|p| states(p, 4, STATES))
        .collect();
    for kind in KINDS {
        for (pair, pair_states) in all_pairs(kind).into_iter().zip(&drawn) {
            let k = k_of(pair);
            let g = Vector3::from(pair.gravity);
            let mut rng = XorShift64::new(8);
            for s in pair_states {
                let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
                let dist = distribution_matrices(&kind, &r, pair.planar).unwrap();
                let (q, qd) = (split(pair, &s.q), split(pair, &s.qd));
                let xdd_cmd = rand_vec(&mut rng, k, 2.0);
                let eps_cmd = rand_vec(&mut rng, k, 10.0);
                let (_, w) = object_twist(pair, 0, q[0], qd[0]);
                let kc = object_inertia_world(pair, q[0]);
                let m = pair.object.mass;
                let xdd6 = spatial(pair, xdd_cmd.as_slice());
                let lin = v3(&xdd6, 0) * m - g * m;
                let ang = kc * v3(&xdd6, 3) + w.cross(&(kc * w));
                let y6 =
                    DVector::from_column_slice(&[lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]]);
                let y = if pair.planar {
                    DVector::from_fn(3, |t, _| y6[PLANAR_ROWS[t]])
                } else {
                    y6
                };
                let f_c = &dist.phi * y + &dist.psi * &eps_cmd;
                let mut qdd_cmd = Vec::new();
                let mut tau = Vec::new();
                for i in 0..2 {
                    let arm: &ArmModel = &pair.arms[i];
                    let rows: Vec<usize> = if pair.planar {
                        PLANAR_ROWS.to_vec()
                    } else {
                        (0..6).collect()
                    };
                    let jf = jacobian(arm, q[i]).unwrap();
                    let j = DMatrix::from_fn(k, arm.dof(), |a, b| jf[(rows[a], b)]);
                    let jd = jacobian_dot_qd(arm, q[i], qd[i]).unwrap();
                    let extra = w.cross(&r[i]).cross(&w);
                    let tip_acc6 = &dist.l_blocks[i].transpose() * &xdd_cmd;
                    let rhs = DVector::from_fn(k, |a, _| {
                        let row = rows[a];
                        tip_acc6[a] + if row < 3 { extra[row] } else { 0.0 } - jd[row]
                    });
                    let jp = pinv(&j).unwrap();
                    let n = arm.dof();
                    let z = rand_vec(&mut rng, n, 1.0);
                    let qddi = &jp * rhs + (DMatrix::identity(n, n) - &jp * &j) * z;
                    let fci = spatial(pair, &f_c.as_slice()[i * k..(i + 1) * k]);
                    let taui = rnea(arm, &pair.gravity, q[i], qd[i], qddi.as_slice()).unwrap()
                        + jf.transpose() * fci;
                    qdd_cmd.extend(qddi.iter());
                    tau.extend(taui.iter());
                }
                let sol =
                    kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), &tau).unwrap();
                let name = pair.name;
                let e1 = rel_err_v(&sol.xdd_c, &xdd_cmd);
                let e2 = rel_err_v(&sol.eps(&dist), &eps_cmd);
                let e3 = rel_err_v(&sol.qdd, &DVector::from_vec(qdd_cmd));
                let e4 = rel_err_v(&sol.f_c, &f_c);
                assert!(
                    e1 < 1e-9 && e2 < 1e-9 && e3 < 1e-9 && e4 < 1e-9,
                    "{name} {kind:?}: ẍ {e1:e} ε {e2:e} q̈ {e3:e} f_c {e4:e}"
                );
            }
        }
    }
}

#[test]
fn massless_chain_is_singular_and_bad_inputs_are_errors() {
    let base = pair_6r_6r(Distribution::Orthogonal);
    let massless = |a: &ArmModel| {
        let joints: Vec<JointModel> = a
            .joints
            .iter()
            .map(|j| JointModel {
                body: Inertia {
                    mass: 0.0,
                    com: [0.0; 3],
                    inertia: [[0.0; 3]; 3],
                },
                ..*j
            })
            .collect();
        ArmModel {
            joints: Box::leak(joints.into_boxed_slice()),
            ..*a
        }
    };
    let pair = PairModel {
        arms: Box::leak(Box::new([massless(&base.arms[0]), massless(&base.arms[1])])),
        object: Inertia {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        },
        ..*base
    };
    let q = pair.home.unwrap();
    let e = kkt_forward_dynamics(&pair, q, &[0.0; 12], &[1.0; 12]).unwrap_err();
    assert!(matches!(e, ReferenceError::Singular { .. }), "{e}");
    assert!(e.to_string().contains("singular"));
    assert!(matches!(
        kkt_forward_dynamics(base, q, &[0.0; 12], &[1.0; 11]),
        Err(ReferenceError::Dimension { what: "tau", .. })
    ));
    assert!(matches!(
        kkt_forward_dynamics(base, q, &[f64::NAN; 12], &[1.0; 12]),
        Err(ReferenceError::NonFinite { what: "qd" })
    ));
}
