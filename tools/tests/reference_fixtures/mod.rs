//! Hand-built arm and pair fixtures shared by the `reference_*` tests.
#![allow(dead_code)]

use coopdyn_runtime::model::{
    ArmModel, Distribution, Inertia, JointKind, JointModel, PairModel, Pose,
};
use coopdyn_tools::reference::XorShift64;
use coopdyn_tools::reference::kinematics::tip_pose;
use coopdyn_tools::reference::util::{make_pose, pose_rot, pose_xyz, rpy_to_rot};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

pub mod chain;
pub mod n_arms;
pub mod two_arm_golden;

pub const NAMES: [&str; 8] = ["j1", "j2", "j3", "j4", "j5", "j6", "j7", "j8"];

fn leak<T>(v: Vec<T>) -> &'static [T] {
    Box::leak(v.into_boxed_slice())
}

pub fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    make_pose(
        &rpy_to_rot(rpy[0], rpy[1], rpy[2]),
        &Vector3::new(xyz[0], xyz[1], xyz[2]),
    )
}

pub fn diag_inertia(mass: f64, com: [f64; 3], d: [f64; 3]) -> Inertia {
    Inertia {
        mass,
        com,
        inertia: [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]],
    }
}

pub fn joint(kind: JointKind, k: usize, origin: Pose, axis: [f64; 3], body: Inertia) -> JointModel {
    JointModel {
        name: NAMES[k],
        kind,
        origin,
        axis,
        limits: None,
        effort: None,
        velocity: None,
        body,
    }
}

pub fn arm(base: Pose, joints: Vec<JointModel>, tip: Pose) -> ArmModel {
    ArmModel {
        base_link: "base",
        tip_link: "tip",
        base_pose: base,
        joints: leak(joints),
        tip,
        grasp: Pose::IDENTITY,
    }
}

/// Planar 2R arm in the x-y plane (axes z), link lengths l, CoM at lc along each link.
pub fn planar_2r(l: [f64; 2], lc: [f64; 2], m: [f64; 2], izz: [f64; 2]) -> ArmModel {
    let b1 = diag_inertia(m[0], [lc[0], 0.0, 0.0], [0.7, 0.4, izz[0]]);
    let b2 = diag_inertia(m[1], [lc[1], 0.0, 0.0], [0.3, 0.9, izz[1]]);
    arm(
        Pose::IDENTITY,
        vec![
            joint(JointKind::Revolute, 0, Pose::IDENTITY, [0.0, 0.0, 1.0], b1),
            joint(
                JointKind::Revolute,
                1,
                pose([l[0], 0.0, 0.0], [0.0; 3]),
                [0.0, 0.0, 1.0],
                b2,
            ),
        ],
        pose([l[1], 0.0, 0.0], [0.0; 3]),
    )
}

/// A random positive-definite rotational inertia satisfying the triangle inequalities.
fn random_inertia(rng: &mut XorShift64) -> [[f64; 3]; 3] {
    let a = rng.uniform(0.01, 0.2);
    let b = rng.uniform(0.01, 0.2);
    let c = rng.uniform((a - b).abs() + 0.005, a + b);
    let r = rpy_to_rot(
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
    );
    let i = r * Matrix3::from_diagonal(&Vector3::new(a, b, c)) * r.transpose();
    let mut out = [[0.0; 3]; 3];
    for (p, row) in out.iter_mut().enumerate() {
        for (q, e) in row.iter_mut().enumerate() {
            *e = 0.5 * (i[(p, q)] + i[(q, p)]);
        }
    }
    out
}

/// A random spatial arm with the given joint kinds: arbitrary origins, rpy, unit axes, inertias.
pub fn random_arm(seed: u64, kinds: &[JointKind], base: Pose) -> ArmModel {
    let mut rng = XorShift64::new(seed);
    let mut joints = Vec::new();
    for (k, &kind) in kinds.iter().enumerate() {
        let origin = pose(
            [
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(0.05, 0.35),
            ],
            [
                rng.uniform(-3.1, 3.1),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.1, 3.1),
            ],
        );
        let ax = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        )
        .normalize();
        let body = Inertia {
            mass: rng.uniform(0.5, 4.0),
            com: [
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.2),
            ],
            inertia: random_inertia(&mut rng),
        };
        joints.push(joint(kind, k, origin, [ax[0], ax[1], ax[2]], body));
    }
    let tip = pose(
        [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.15],
        [rng.uniform(-3.0, 3.0), rng.uniform(-1.0, 1.0), 0.4],
    );
    arm(base, joints, tip)
}

/// A random planar arm (axes z, origins in the plane, yaw only).
pub fn random_planar_arm(seed: u64, n: usize, base: Pose) -> ArmModel {
    let mut rng = XorShift64::new(seed);
    let mut joints = Vec::new();
    for k in 0..n {
        let origin = if k == 0 {
            Pose::IDENTITY
        } else {
            pose(
                [rng.uniform(0.4, 0.8), rng.uniform(-0.1, 0.1), 0.0],
                [0.0, 0.0, rng.uniform(-0.5, 0.5)],
            )
        };
        let body = Inertia {
            mass: rng.uniform(0.5, 2.0),
            com: [rng.uniform(0.1, 0.4), rng.uniform(-0.05, 0.05), 0.0],
            inertia: random_inertia(&mut rng),
        };
        joints.push(joint(JointKind::Revolute, k, origin, [0.0, 0.0, 1.0], body));
    }
    arm(base, joints, pose([0.5, 0.0, 0.0], [0.0; 3]))
}

#[allow(clippy::too_many_arguments)]
/// Build a pair whose chain closes at `q_home` (arm 1 then arm 2): arm 2's grasp is computed
/// from arm 1's grasp and the two tip poses there.
pub fn closed_pair(
    name: &'static str,
    a1: ArmModel,
    a2: ArmModel,
    q_home: Vec<f64>,
    grasp1: Pose,
    object: Inertia,
    distribution: Distribution,
    planar: bool,
) -> &'static PairModel {
    closed_group(
        name,
        vec![a1, a2],
        q_home,
        grasp1,
        object,
        distribution,
        planar,
    )
}

#[allow(clippy::too_many_arguments)]
/// Build a pair of N arms whose chain closes at `q_home` (arm 1's joints, then arm 2's, …): every
/// arm k ≥ 2 gets the grasp that puts the object where arm 1 holds it, from the tip poses there.
pub fn closed_group(
    name: &'static str,
    mut arms: Vec<ArmModel>,
    q_home: Vec<f64>,
    grasp1: Pose,
    object: Inertia,
    distribution: Distribution,
    planar: bool,
) -> &'static PairModel {
    let n1 = arms[0].dof();
    arms[0].grasp = grasp1;
    let (p1, r1) = tip_pose(&arms[0], &q_home[..n1]).unwrap();
    // object in world
    let ro = r1 * pose_rot(&grasp1);
    let po = p1 + r1 * pose_xyz(&grasp1);
    let mut o = n1;
    for a in arms.iter_mut().skip(1) {
        let n = a.dof();
        let (p2, r2) = tip_pose(a, &q_home[o..o + n]).unwrap();
        o += n;
        // grasp_k = T_tip_k^{-1} T_o
        let g_rot = r2.transpose() * ro;
        let g_xyz = r2.transpose() * (po - p2);
        a.grasp = make_pose(&g_rot, &g_xyz);
    }
    assert_eq!(o, q_home.len(), "{name}: home length");
    Box::leak(Box::new(PairModel {
        name,
        gravity: [0.0, 0.0, -9.81],
        planar,
        arms: leak(arms),
        object,
        distribution,
        home: Some(leak(q_home)),
        base: None,
    }))
}

pub fn object_inertia() -> Inertia {
    Inertia {
        mass: 2.0,
        com: [0.0; 3],
        inertia: [
            [0.03, 0.001, -0.002],
            [0.001, 0.025, 0.0015],
            [-0.002, 0.0015, 0.01],
        ],
    }
}

/// 6R + 6R spatial pair.
pub fn pair_6r_6r(distribution: Distribution) -> &'static PairModel {
    use JointKind::Revolute as R;
    let a1 = random_arm(11, &[R; 6], pose([-0.5, 0.0, 0.0], [0.0, 0.0, 0.3]));
    let a2 = random_arm(12, &[R; 6], pose([0.5, 0.1, 0.0], [0.1, 0.0, 2.9]));
    closed_pair(
        "pair_6r_6r",
        a1,
        a2,
        vec![
            -0.7, 1.4, 0.7, 1.3, 0.2, -0.8, -0.2, 0.7, -0.6, 0.5, 0.3, -0.8,
        ],
        pose([0.05, -0.02, 0.12], [0.2, -0.3, 0.5]),
        object_inertia(),
        distribution,
        false,
    )
}

/// Redundant pair with a prismatic joint: 7-dof (RRPRRRR) + 6R.
pub fn pair_7p_6r(distribution: Distribution) -> &'static PairModel {
    use JointKind::{Prismatic as P, Revolute as R};
    let a1 = random_arm(
        21,
        &[R, R, P, R, R, R, R],
        pose([-0.6, 0.0, 0.1], [0.0, 0.1, 0.0]),
    );
    let a2 = random_arm(22, &[R; 6], pose([0.6, 0.0, 0.0], [0.0, 0.0, 3.0]));
    closed_pair(
        "pair_7p_6r",
        a1,
        a2,
        vec![
            0.1, 0.4, 0.05, -0.3, 0.6, -0.2, 0.5, 0.4, -0.3, 0.2, 0.7, -0.5, 0.1,
        ],
        pose([0.0, 0.03, 0.1], [-0.4, 0.2, 0.1]),
        object_inertia(),
        distribution,
        false,
    )
}

/// 7R + 7R redundant pair.
pub fn pair_7r_7r(distribution: Distribution) -> &'static PairModel {
    use JointKind::Revolute as R;
    let a1 = random_arm(31, &[R; 7], pose([-0.5, 0.0, 0.0], [0.0, 0.0, 0.0]));
    let a2 = random_arm(32, &[R; 7], pose([0.5, 0.0, 0.0], [0.0, 0.0, 3.1]));
    closed_pair(
        "pair_7r_7r",
        a1,
        a2,
        vec![
            0.2, -0.3, 0.4, -0.5, 0.6, -0.7, 0.8, -0.1, 0.5, -0.4, 0.3, 0.2, -0.6, 0.4,
        ],
        pose([0.02, 0.0, 0.08], [0.0, 0.5, -0.2]),
        object_inertia(),
        distribution,
        false,
    )
}

/// The planar Swain–Morris pair of SPEC.md §4 (links 1 m, 1 kg, 0.33 kg·m², CoM mid-link;
/// bases at (±1.5, 0); object 2 kg, 0.5 kg·m² at (0, −√3)).
pub fn swain_morris(distribution: Distribution) -> &'static PairModel {
    let link = diag_inertia(1.0, [0.5, 0.0, 0.0], [0.01, 0.33, 0.33]);
    let mk = |x: f64| {
        arm(
            pose([x, 0.0, 0.0], [0.0; 3]),
            vec![
                joint(
                    JointKind::Revolute,
                    0,
                    Pose::IDENTITY,
                    [0.0, 0.0, 1.0],
                    link,
                ),
                joint(
                    JointKind::Revolute,
                    1,
                    pose([1.0, 0.0, 0.0], [0.0; 3]),
                    [0.0, 0.0, 1.0],
                    link,
                ),
                joint(
                    JointKind::Revolute,
                    2,
                    pose([1.0, 0.0, 0.0], [0.0; 3]),
                    [0.0, 0.0, 1.0],
                    link,
                ),
            ],
            pose([1.0, 0.0, 0.0], [0.0; 3]),
        )
    };
    let mut a1 = mk(1.5);
    let mut a2 = mk(-1.5);
    // Arm 1's last link points along −x at the start pose; the object frame is world-aligned.
    a1.grasp = pose([0.5, 0.0, 0.0], [0.0, 0.0, std::f64::consts::PI]);
    a2.grasp = pose([0.5, 0.0, 0.0], [0.0; 3]);
    let d = std::f64::consts::PI / 180.0;
    let home = vec![
        -60.0 * d,
        -60.0 * d,
        -60.0 * d,
        -120.0 * d,
        60.0 * d,
        60.0 * d,
    ];
    Box::leak(Box::new(PairModel {
        name: "swain_morris",
        gravity: [0.0, -9.81, 0.0],
        planar: true,
        arms: Box::leak(Box::new([a1, a2])),
        object: diag_inertia(2.0, [0.0; 3], [0.1, 0.1, 0.5]),
        distribution,
        home: Some(leak(home)),
        base: None,
    }))
}

/// Planar redundant pair: 4R + 3R.
pub fn planar_4r_3r(distribution: Distribution) -> &'static PairModel {
    let a1 = random_planar_arm(41, 4, pose([1.2, 0.0, 0.0], [0.0, 0.0, 0.0]));
    let a2 = random_planar_arm(42, 3, pose([-1.2, 0.0, 0.0], [0.0, 0.0, 0.0]));
    let p = closed_pair(
        "planar_4r_3r",
        a1,
        a2,
        vec![-1.2, -0.5, -0.6, -0.4, -2.0, 0.8, 0.6],
        pose([0.3, 0.05, 0.0], [0.0, 0.0, 0.7]),
        diag_inertia(1.5, [0.0; 3], [0.05, 0.05, 0.2]),
        distribution,
        true,
    );
    let mut q = *p;
    q.gravity = [0.0, -9.81, 0.0];
    Box::leak(Box::new(q))
}

pub const KINDS: [Distribution; 5] = [
    Distribution::MasterSlave,
    Distribution::Weighted { c: &[0.5, 0.5] },
    Distribution::Weighted { c: &[0.3, 0.7] },
    Distribution::Orthogonal,
    Distribution::NoSqueeze,
];

/// Every pair fixture with the given distribution.
pub fn all_pairs(d: Distribution) -> Vec<&'static PairModel> {
    vec![
        pair_6r_6r(d),
        pair_7p_6r(d),
        pair_7r_7r(d),
        swain_morris(d),
        planar_4r_3r(d),
    ]
}

/// Every single-arm fixture (spatial ones; planar ones included).
pub fn all_arms() -> Vec<ArmModel> {
    use JointKind::{Prismatic as P, Revolute as R};
    vec![
        planar_2r([1.0, 0.8], [0.45, 0.3], [2.0, 1.5], [0.2, 0.1]),
        random_arm(1, &[R; 6], pose([0.1, -0.2, 0.3], [0.3, -0.2, 1.0])),
        random_arm(2, &[R, P, R, R, R, R], pose([0.0, 0.0, 0.0], [0.0; 3])),
        random_arm(
            3,
            &[R, R, P, R, R, R, R],
            pose([0.4, 0.0, 0.0], [0.0, 0.0, 1.57]),
        ),
        random_arm(4, &[P, P, P], Pose::IDENTITY),
        random_arm(5, &[R; 7], pose([-0.2, 0.3, 0.1], [1.0, 0.5, -0.3])),
    ]
}

/// Random joint vector in [-s, s].
pub fn rand_vec(rng: &mut XorShift64, n: usize, s: f64) -> DVector<f64> {
    DVector::from_fn(n, |_, _| rng.uniform(-s, s))
}

/// Max-abs relative error of a against b (scale = max(1, |b|_inf)).
pub fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).amax() / b.amax().max(1.0)
}

pub fn rel_err_v(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    assert_eq!(a.len(), b.len());
    (a - b).amax() / b.amax().max(1.0)
}
