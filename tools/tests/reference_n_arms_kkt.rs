//! The KKT forward dynamics of N = 2, 3, 4 arms and the object: the residuals of its own
//! equations and its conditioning (nonsingular for non-redundant and redundant arms, singular
//! when an arm is at a kinematic singularity); the arms' own equations (RNEA, not the KKT's
//! matrices) and the object's Newton–Euler (cross products, not `L`) with the solved wrenches;
//! and that it inverts SPEC.md §3's inverse-dynamics form for every distribution with N arms.

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::{Distribution, JointKind, PairModel, Pose};
use coopdyn_tools::reference::util::pinv;
use coopdyn_tools::reference::{
    ClosedState, ReferenceError, XorShift64, distribution_matrices, grasp_vectors, jacobian,
    jacobian_dot_qd, kkt_forward_dynamics, kkt_system, rnea, task_jacobian,
};
use nalgebra::{DMatrix, DVector, Vector3};
use reference_fixtures::chain::*;
use reference_fixtures::n_arms::*;
use reference_fixtures::*;

const STATES: usize = 100;

#[test]
fn kkt_residuals_and_conditioning() {
    let mut worst_res = 0.0f64;
    let mut worst_cond = 0.0f64;
    for pair in every_pair() {
        let n_arms = pair.arms.len();
        let mut rng = XorShift64::new(5);
        for s in states(pair, 11, STATES) {
            let tau = rand_vec(&mut rng, s.q.len(), 20.0);
            let (q, qd) = (s.q.as_slice(), s.qd.as_slice());
            let (a, b, lay) = kkt_system(pair, q, qd, tau.as_slice()).unwrap();
            let k = lay.dim;
            assert_eq!(lay.size, s.q.len() + k + k * n_arms);
            assert_eq!(a.shape(), (lay.size, lay.size));
            let sol = kkt_forward_dynamics(pair, q, qd, tau.as_slice()).unwrap();
            assert_eq!(sol.f_c.len(), k * n_arms);
            let mut x = DVector::zeros(lay.size);
            x.rows_mut(0, s.q.len()).copy_from(&sol.qdd);
            x.rows_mut(lay.object, k).copy_from(&sol.xdd_c);
            x.rows_mut(lay.closure[0], k * n_arms).copy_from(&sol.f_c);
            // Each block of equations: |A x − b| relative to the size of its terms.
            let res = &a * &x - &b;
            let mut blocks: Vec<(String, usize, usize)> = (0..n_arms)
                .map(|i| (format!("arm {i}"), lay.arm[i], lay.arm[i + 1] - lay.arm[i]))
                .collect();
            blocks.push(("object".into(), lay.object, k));
            for i in 0..n_arms {
                blocks.push((format!("closure {i}"), lay.closure[i], k));
            }
            for (what, o, n) in blocks {
                let mut scale = 1.0f64;
                for row in o..o + n {
                    let terms = (0..lay.size).map(|c| (a[(row, c)] * x[c]).abs());
                    scale = scale.max(terms.fold(b[row].abs(), f64::max));
                }
                let e = res.rows(o, n).amax() / scale;
                assert!(e < 1e-13, "{} {what}: {e:e}", pair.name);
                worst_res = worst_res.max(e);
            }
            // Nonsingular: singular values of the KKT matrix.
            let sv = a.singular_values();
            let cond = sv.max() / sv.min();
            assert!(cond < 1e5, "{}: condition {cond:e}", pair.name);
            worst_cond = worst_cond.max(cond);
        }
    }
    println!("KKT: block residuals within {worst_res:e}; condition numbers up to {worst_cond:e}");
}

#[test]
fn kkt_satisfies_the_arm_and_object_equations() {
    let (mut worst_arm, mut worst_obj) = (0.0f64, 0.0f64);
    for pair in every_pair() {
        let k = k_of(pair);
        let g = Vector3::from(pair.gravity);
        let mut rng = XorShift64::new(6);
        for s in states(pair, 12, STATES) {
            let tau = rand_vec(&mut rng, s.q.len(), 20.0);
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), tau.as_slice())
                .unwrap();
            let (q, qd, qdd, taus) = (
                split(pair, &s.q),
                split(pair, &s.qd),
                split(pair, &sol.qdd),
                split(pair, &tau),
            );
            let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
            let (mut f_tot, mut n_tot) = (Vector3::zeros(), Vector3::zeros());
            for (i, arm) in pair.arms.iter().enumerate() {
                let fci = spatial(pair, &sol.f_c.as_slice()[i * k..(i + 1) * k]);
                let id = rnea(arm, &pair.gravity, q[i], qd[i], qdd[i]).unwrap();
                let lhs = id + jacobian(arm, q[i]).unwrap().transpose() * &fci;
                let e = rel_err_v(&lhs, &DVector::from_column_slice(taus[i]));
                assert!(e < 1e-11, "{} arm {i}: {e:e}", pair.name);
                worst_arm = worst_arm.max(e);
                // Moment about the CM of a force at tip i = CM − r_i.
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
            for &row in task_rows(pair) {
                let (a, b) = if row < 3 {
                    (lin[row], f_tot[row])
                } else {
                    (ang[row - 3], n_tot[row - 3])
                };
                let e = (a - b).abs() / scale;
                assert!(e < 1e-12, "{} object row {row}: {a} vs {b}", pair.name);
                worst_obj = worst_obj.max(e);
            }
        }
    }
    println!("arm equations within {worst_arm:e}, object Newton–Euler within {worst_obj:e}");
}

/// SPEC.md §3's inverse-dynamics form with N arms: `τ` for commanded `(ẍ, ε)`.
fn inverse_dynamics_form(
    pair: &PairModel,
    kind: &Distribution,
    s: &ClosedState,
    xdd_cmd: &DVector<f64>,
    eps_cmd: &DVector<f64>,
    rng: &mut XorShift64,
) -> (Vec<f64>, Vec<f64>, DVector<f64>) {
    let k = k_of(pair);
    let g = Vector3::from(pair.gravity);
    let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
    let dist = distribution_matrices(kind, &r, pair.planar).unwrap();
    let (q, qd) = (split(pair, &s.q), split(pair, &s.qd));
    let (_, w) = object_twist(pair, 0, q[0], qd[0]);
    let kc = object_inertia_world(pair, q[0]);
    let m = pair.object.mass;
    let xdd6 = spatial(pair, xdd_cmd.as_slice());
    let lin = v3(&xdd6, 0) * m - g * m;
    let ang = kc * v3(&xdd6, 3) + w.cross(&(kc * w));
    let y6 = DVector::from_column_slice(&[lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]]);
    let rows = task_rows(pair);
    let y = DVector::from_fn(k, |t, _| y6[rows[t]]);
    let f_c = &dist.phi * y + &dist.psi * eps_cmd;
    let (mut qdd, mut tau) = (Vec::new(), Vec::new());
    for (i, arm) in pair.arms.iter().enumerate() {
        let jf = jacobian(arm, q[i]).unwrap();
        let j = DMatrix::from_fn(k, arm.dof(), |a, b| jf[(rows[a], b)]);
        let jd = jacobian_dot_qd(arm, q[i], qd[i]).unwrap();
        let extra = w.cross(&r[i]).cross(&w);
        let tip_acc = dist.l_blocks[i].transpose() * xdd_cmd;
        let rhs = DVector::from_fn(k, |a, _| {
            let row = rows[a];
            tip_acc[a] + if row < 3 { extra[row] } else { 0.0 } - jd[row]
        });
        let jp = pinv(&j).unwrap();
        let n = arm.dof();
        let z = rand_vec(rng, n, 1.0);
        let qddi = &jp * rhs + (DMatrix::identity(n, n) - &jp * &j) * z;
        let fci = spatial(pair, &f_c.as_slice()[i * k..(i + 1) * k]);
        let taui =
            rnea(arm, &pair.gravity, q[i], qd[i], qddi.as_slice()).unwrap() + jf.transpose() * fci;
        qdd.extend(qddi.iter());
        tau.extend(taui.iter());
    }
    (tau, qdd, f_c)
}

#[test]
fn kkt_inverts_the_inverse_dynamics_form_for_every_distribution() {
    // q̈_i = J_i⁺(L_iᵀ ẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i) (+ null-space part),
    // f_c = Φ Y + Ψ ε, τ_i = RNEA_i + J_iᵀ f_ci: the KKT gives back ẍ, ε = M f_c, q̈, f_c.
    let mut worst = 0.0f64;
    for kind in 0..kinds_for(3).len() {
        for pair in groups_with(kind) {
            let k = k_of(pair);
            let n_arms = pair.arms.len();
            let mut rng = XorShift64::new(8);
            for s in states(pair, 13, STATES / 2) {
                let xdd_cmd = rand_vec(&mut rng, k, 2.0);
                let eps_cmd = rand_vec(&mut rng, k * (n_arms - 1), 10.0);
                let (tau, qdd, f_c) = inverse_dynamics_form(
                    pair,
                    &pair.distribution,
                    &s,
                    &xdd_cmd,
                    &eps_cmd,
                    &mut rng,
                );
                let sol =
                    kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), &tau).unwrap();
                let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
                let dist = distribution_matrices(&pair.distribution, &r, pair.planar).unwrap();
                let e = [
                    rel_err_v(&sol.xdd_c, &xdd_cmd),
                    rel_err_v(&sol.eps(&dist), &eps_cmd),
                    rel_err_v(&sol.qdd, &DVector::from_vec(qdd)),
                    rel_err_v(&sol.f_c, &f_c),
                ];
                let name = pair.name;
                let kd = pair.distribution;
                assert!(
                    e.iter().all(|x| *x < 1e-10),
                    "{name} {kd:?}: ẍ, ε, q̈, f_c {e:?}"
                );
                worst = e.iter().fold(worst, |m, x| m.max(*x));
            }
        }
    }
    println!("inverse-dynamics form inverted within {worst:e}");
}

/// A planar 3R arm with its links along its x axis (1 m each, fully stretched at q = 0), base at
/// `xy` with heading `yaw`.
fn straight_arm(xy: [f64; 2], yaw: f64) -> coopdyn_runtime::model::ArmModel {
    let link = diag_inertia(1.0, [0.5, 0.0, 0.0], [0.01, 0.33, 0.33]);
    let joints = (0..3)
        .map(|t| {
            let origin = if t == 0 {
                Pose::IDENTITY
            } else {
                pose([1.0, 0.0, 0.0], [0.0; 3])
            };
            joint(JointKind::Revolute, t, origin, [0.0, 0.0, 1.0], link)
        })
        .collect();
    arm(
        pose([xy[0], xy[1], 0.0], [0.0, 0.0, yaw]),
        joints,
        pose([1.0, 0.0, 0.0], [0.0; 3]),
    )
}

/// Arm 1 of `group_3_planar` plus two straight arms (arm 2 at `a2`, arm 3 at `a3`: base and
/// heading, joint angles at the home: 0 = stretched).
fn group_with_straight_arms(
    a2: ([f64; 2], f64, [f64; 3]),
    a3: ([f64; 2], f64, [f64; 3]),
) -> &'static PairModel {
    let p = group_3_planar(Distribution::Orthogonal);
    let arms = vec![
        p.arms[0],
        straight_arm(a2.0, a2.1),
        straight_arm(a3.0, a3.1),
    ];
    let mut home = p.home.unwrap()[..4].to_vec();
    home.extend(a2.2);
    home.extend(a3.2);
    let grasp1 = pose([0.3, 0.05, 0.0], [0.0, 0.0, 0.7]);
    let mut q = *closed_group(
        "stretched",
        arms,
        home,
        grasp1,
        p.object,
        p.distribution,
        true,
    );
    q.gravity = p.gravity;
    Box::leak(Box::new(q))
}

#[test]
fn singular_arms_and_the_kkt() {
    // The KKT is singular iff some wrenches f ≠ 0 have J_iᵀ f_ci = 0 for every arm (carried by the
    // arms' structure) and Σ L_i f_ci = 0 (balanced on the object). A stretched planar arm
    // carries a force along its line. One such arm: its force would have to be balanced by
    // nothing, so the system stays nonsingular. Two on one line (pushing against each other
    // through the object): the squeeze along that line is undetermined, the system singular.
    let pi = std::f64::consts::PI;
    let (s0, bend) = ([0.0; 3], [0.4, -0.8, 0.4]);
    // Arm 3 stretched, arm 2 bent.
    let one =
        group_with_straight_arms(([-3.0, -2.0], 0.4, [0.0, 0.5, 0.5]), ([0.0, -3.2], 1.2, s0));
    // Arms 2 and 3 stretched on the line y = −2, facing each other.
    let collinear = group_with_straight_arms(([-3.5, -2.0], 0.0, s0), ([3.5, -2.0], pi, s0));
    // The same, with the bases closer and the arms bent.
    let bent = group_with_straight_arms(([-3.2, -2.0], 0.0, bend), ([3.2, -2.0], pi, bend));
    for (pair, singular, stretched) in [(one, false, 1), (collinear, true, 2), (bent, false, 0)] {
        let q = pair.home.unwrap();
        assert!(coopdyn_tools::reference::closure_residual(pair, q).unwrap() < 1e-14);
        let qv = DVector::from_column_slice(q);
        let at_singularity = (1..3)
            .filter(|&i| {
                let j = task_jacobian(&pair.arms[i], split(pair, &qv)[i], true).unwrap();
                j.singular_values().min() < 1e-12
            })
            .count();
        assert_eq!(at_singularity, stretched);
        let (z, tau) = (vec![0.0; q.len()], vec![1.0; q.len()]);
        let res = kkt_forward_dynamics(pair, q, &z, &tau);
        if singular {
            let e = res.unwrap_err();
            assert!(matches!(e, ReferenceError::Singular { .. }), "{e}");
        } else {
            // Solved, and it satisfies the arms' own equations.
            let sol = res.unwrap();
            let (qs, qdd) = (split(pair, &qv), split(pair, &sol.qdd));
            for (i, arm) in pair.arms.iter().enumerate() {
                let fci = spatial(pair, &sol.f_c.as_slice()[3 * i..3 * i + 3]);
                let lhs = rnea(arm, &pair.gravity, qs[i], &z[..arm.dof()], qdd[i]).unwrap()
                    + jacobian(arm, qs[i]).unwrap().transpose() * fci;
                let want = DVector::from_element(arm.dof(), 1.0);
                assert!(rel_err_v(&lhs, &want) < 1e-11, "arm {i}");
            }
        }
    }
}

#[test]
fn bad_inputs_are_errors_for_n_arms() {
    let pair = group_4_spatial(Distribution::Orthogonal);
    let q = pair.home.unwrap();
    let n = q.len();
    assert!(matches!(
        kkt_forward_dynamics(pair, q, &vec![0.0; n], &vec![1.0; n - 1]),
        Err(ReferenceError::Dimension { what: "tau", .. })
    ));
    assert!(matches!(
        kkt_forward_dynamics(pair, q, &vec![f64::NAN; n], &vec![1.0; n]),
        Err(ReferenceError::NonFinite { what: "qd" })
    ));
    assert!(matches!(
        kkt_forward_dynamics(pair, &q[..n - 1], &vec![0.0; n], &vec![1.0; n]),
        Err(ReferenceError::Dimension { what: "q", .. })
    ));
}
