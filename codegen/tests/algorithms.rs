//! The symbolic algorithms, evaluated by the DAG interpreter, against the runtime's independent
//! numeric reference on random chains (random joint types, axes, origins, inertias, 1–9 joints).

use coopdyn_codegen::algo::{
    JointVars, SLOT_Q, SLOT_QD, SLOT_QDD, crba, jacobian, kinematics, rnea,
};
use coopdyn_codegen::model::{Arm, Inertia, Joint, JointKind, Pose};
use coopdyn_codegen::sym::eval::evaluate;
use coopdyn_codegen::sym::{Expr, Input, Scope, c};
#[path = "support/arm_model.rs"]
mod arm_model;
use arm_model::leak;
use coopdyn_tools::reference;
use coopdyn_tools::reference::closure::XorShift64;

fn rot_rpy(r: f64, p: f64, y: f64) -> [[f64; 3]; 3] {
    let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn random_pose(rng: &mut XorShift64) -> Pose {
    let u = |rng: &mut XorShift64| rng.uniform(-1.0, 1.0);
    Pose {
        rot: rot_rpy(3.0 * u(rng), 1.5 * u(rng), 3.0 * u(rng)),
        xyz: [0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)],
    }
}

/// A random valid chain: axis-aligned or oblique axes, revolute or prismatic, positive-definite
/// inertias that satisfy the triangle inequality.
pub fn random_chain(n: usize, rng: &mut XorShift64) -> Arm {
    let joints = (0..n)
        .map(|k| {
            let axis = match rng.next_u64() % 3 {
                0 => [0.0, 0.0, 1.0],
                1 => [0.0, -1.0, 0.0],
                _ => {
                    let v = [
                        rng.uniform(-1.0, 1.0),
                        rng.uniform(-1.0, 1.0),
                        rng.uniform(-1.0, 1.0) + 2.0,
                    ];
                    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                    v.map(|x| x / l)
                }
            };
            let (a, b) = (rng.uniform(0.01, 0.1), rng.uniform(0.01, 0.1));
            let cc = rng.uniform((a - b).abs() + 0.001, a + b);
            let r = rot_rpy(
                rng.uniform(-3.0, 3.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.0, 3.0),
            );
            let d = [a, b, cc];
            let mut inertia = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    inertia[i][j] = (0..3).map(|l| r[i][l] * d[l] * r[j][l]).sum();
                }
            }
            Joint {
                name: format!("j{k}"),
                kind: if rng.next_u64() % 4 == 0 {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                origin: random_pose(rng),
                axis,
                limits: None,
                effort: None,
                velocity: None,
                body: Inertia {
                    mass: rng.uniform(0.2, 3.0),
                    com: [
                        rng.uniform(-0.2, 0.2),
                        rng.uniform(-0.2, 0.2),
                        rng.uniform(-0.2, 0.2),
                    ],
                    inertia,
                },
            }
        })
        .collect();
    Arm {
        urdf: "random.urdf".into(),
        base_link: "base".into(),
        tip_link: "tip".into(),
        base_pose: random_pose(rng),
        joints,
        tip: random_pose(rng),
        grasp: Pose::IDENTITY,
    }
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let s = b.iter().map(|y| y.abs()).fold(0.0, f64::max);
    if s == 0.0 { d } else { d / s }
}

fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}

fn jacobian_rows(cols: &[[Expr; 6]]) -> Vec<Expr> {
    (0..6)
        .flat_map(|r| cols.iter().map(move |col| col[r]))
        .collect()
}

#[test]
fn symbolic_algorithms_match_the_numeric_reference_on_random_chains() {
    let mut rng = XorShift64::new(42);
    let g = [0.3, -1.2, -9.81];
    for case in 0..200 {
        let n = 1 + case % 9;
        let arm = random_chain(n, &mut rng);
        let model = leak(&arm);
        let _scope = Scope::new();
        let v = JointVars::new(n);
        let kin = kinematics::forward(&arm, &v);
        let j_rows = jacobian_rows(&jacobian::jacobian(&arm, &kin));
        let jdqd = jacobian::jacobian_dot_qd(&arm, &kin, &v.qd);
        let d: Vec<Expr> = crba::mass_matrix(&arm, &kin)
            .into_iter()
            .flatten()
            .collect();
        let tau = rnea::inverse_dynamics(&arm, &kin, g, &v.qd, &v.qdd);
        let bias = rnea::inverse_dynamics(&arm, &kin, g, &v.qd, &vec![c(0.0); n]);
        let tip: Vec<Expr> = kin
            .tip_pos
            .0
            .iter()
            .copied()
            .chain(kin.tip_rot.0.iter().flatten().copied())
            .collect();
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let qdd: Vec<f64> = (0..n).map(|_| rng.uniform(-5.0, 5.0)).collect();
            let inputs = |i: Input| match i.slot {
                SLOT_Q => q[i.index as usize],
                SLOT_QD => qd[i.index as usize],
                SLOT_QDD => qdd[i.index as usize],
                _ => f64::NAN,
            };
            let (p_ref, r_ref) = reference::tip_pose(model, &q).unwrap();
            let tip_ref: Vec<f64> = p_ref
                .iter()
                .copied()
                .chain((0..3).flat_map(|r| (0..3).map(move |c| r_ref[(r, c)])))
                .collect();
            let checks = [
                ("tip pose", evaluate(&tip, &inputs), tip_ref),
                (
                    "J",
                    evaluate(&j_rows, &inputs),
                    row_major(&reference::jacobian(model, &q).unwrap()),
                ),
                (
                    "Jdot qd",
                    evaluate(&jdqd, &inputs),
                    reference::jacobian_dot_qd(model, &q, &qd)
                        .unwrap()
                        .as_slice()
                        .to_vec(),
                ),
                (
                    "D",
                    evaluate(&d, &inputs),
                    row_major(&reference::crba(model, &q).unwrap()),
                ),
                (
                    "tau",
                    evaluate(&tau, &inputs),
                    reference::rnea(model, &g, &q, &qd, &qdd)
                        .unwrap()
                        .as_slice()
                        .to_vec(),
                ),
                (
                    "C",
                    evaluate(&bias, &inputs),
                    reference::bias(model, &g, &q, &qd)
                        .unwrap()
                        .as_slice()
                        .to_vec(),
                ),
            ];
            for (name, got, want) in checks {
                let e = rel(&got, &want);
                assert!(
                    e < 1e-11,
                    "case {case} (n = {n}): {name} relative error {e:e}"
                );
            }
        }
    }
}

#[test]
fn jacobian_dot_is_the_time_derivative_of_the_jacobian() {
    let mut rng = XorShift64::new(7);
    for case in 0..50 {
        let n = 1 + case % 8;
        let arm = random_chain(n, &mut rng);
        let _scope = Scope::new();
        let v = JointVars::new(n);
        let kin = kinematics::forward(&arm, &v);
        let j_rows = jacobian_rows(&jacobian::jacobian(&arm, &kin));
        let jdot = jacobian::jacobian_dot(&j_rows, &v);
        let jdqd = jacobian::jacobian_dot_qd(&arm, &kin, &v.qd);
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let at = |q: &[f64], e: &[Expr]| {
            evaluate(e, &|i: Input| {
                if i.slot == SLOT_Q {
                    q[i.index as usize]
                } else {
                    qd[i.index as usize]
                }
            })
        };
        // J̇ q̇ from the derivative matrix equals the recursive classical acceleration.
        let jd = at(&q, &jdot);
        let prod: Vec<f64> = (0..6)
            .map(|r| (0..n).map(|k| jd[r * n + k] * qd[k]).sum())
            .collect();
        assert!(rel(&prod, &at(&q, &jdqd)) < 1e-11, "case {case}");
        // And central differences of J along q̇.
        let h = 1e-6;
        let plus: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let minus: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let (jp, jm) = (at(&plus, &j_rows), at(&minus, &j_rows));
        let fd: Vec<f64> = jp
            .iter()
            .zip(&jm)
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect();
        assert!(rel(&jd, &fd) < 1e-7, "case {case}");
    }
}

/// What arms sharing a chain rely on: the base-frame kinematics (`forward_from(.., IDENTITY, ..)`)
/// followed by the mount step (`algo::mount`), and the dynamics with gravity turned into the base
/// frame (`rnea::gravity_in_base`), equal the world-frame algorithms, on random chains and random
/// mounts (oblique rotations, not only the bundled pairs' half turns).
#[test]
fn base_frame_kernels_and_the_mount_step_equal_the_world_frame_ones() {
    use coopdyn_codegen::algo::mount;
    let mut rng = XorShift64::new(11);
    let g = [0.3, -1.2, -9.81];
    for case in 0..100 {
        let n = 1 + case % 9;
        let mut arm = random_chain(n, &mut rng);
        arm.base_pose = random_pose(&mut rng);
        let _scope = Scope::new();
        let v = JointVars::new(n);
        let world = kinematics::forward(&arm, &v);
        let base = kinematics::forward_from(&arm, &Pose::IDENTITY, &v);
        let flat = |p: &coopdyn_codegen::sym::V3, r: &coopdyn_codegen::sym::M3| -> Vec<Expr> {
            p.0.iter().chain(r.0.iter().flatten()).copied().collect()
        };
        let (p_w, r_w) = mount::pose(&arm.base_pose, &base.tip_pos, &base.tip_rot);
        let j_world = jacobian_rows(&jacobian::jacobian(&arm, &world));
        let j_base = jacobian_rows(&jacobian::jacobian(&arm, &base));
        let jdot_world = jacobian::jacobian_dot(&j_world, &v);
        let jdot_base = jacobian::jacobian_dot(&j_base, &v);
        let a_base = jacobian::jacobian_dot_qd(&arm, &base, &v.qd);
        let g_base = rnea::gravity_in_base(g, &arm.base_pose);
        let pairs: [(&str, Vec<Expr>, Vec<Expr>); 5] = [
            (
                "tip pose",
                flat(&world.tip_pos, &world.tip_rot),
                flat(&p_w, &r_w),
            ),
            ("J", j_world, mount::rows(&arm.base_pose, &j_base, n)),
            (
                "Jdot",
                jdot_world,
                mount::rows(&arm.base_pose, &jdot_base, n),
            ),
            (
                "Jdot qd",
                jacobian::jacobian_dot_qd(&arm, &world, &v.qd).to_vec(),
                mount::motion(&arm.base_pose, &a_base).to_vec(),
            ),
            (
                "tau",
                rnea::inverse_dynamics(&arm, &world, g, &v.qd, &v.qdd),
                rnea::inverse_dynamics(&arm, &base, g_base, &v.qd, &v.qdd),
            ),
        ];
        for _ in 0..3 {
            let q: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let qdd: Vec<f64> = (0..n).map(|_| rng.uniform(-5.0, 5.0)).collect();
            let inputs = |i: Input| match i.slot {
                SLOT_Q => q[i.index as usize],
                SLOT_QD => qd[i.index as usize],
                SLOT_QDD => qdd[i.index as usize],
                _ => f64::NAN,
            };
            for (name, want, got) in &pairs {
                let e = rel(&evaluate(got, &inputs), &evaluate(want, &inputs));
                assert!(
                    e < 1e-13,
                    "case {case} (n = {n}): {name} relative error {e:e}"
                );
            }
        }
    }
}
