//! Issue 6, end to end: random but valid URDF chains (revolute, continuous and prismatic joints
//! with random axes, origins, rpy and inertias, fixed joints and off-path fixed links to lump,
//! 1–9 actuated joints) written as URDF TEXT, read and resolved by the frontend
//! (`parse_urdf` + `resolve_chain`), run through the symbolic algorithms (evaluated by the DAG
//! interpreter), and checked
//! - against the runtime's numeric reference on the resolved model (`coopdyn_tools::reference`),
//! - and against an independent link-by-link computation on the UNLUMPED URDF description
//!   (nalgebra forward kinematics of every URDF link, its CM Jacobian, `D = Σ m JᵥᵀJᵥ + JωᵀIJω`,
//!   the gravity torque `−Σ m Jᵥᵀ g`, the tip pose and geometric Jacobian),
//!
//! so the URDF reader, the path extraction, the lumping and the algorithms are property-tested
//! together.

use coopdyn_codegen::algo::{
    JointVars, SLOT_Q, SLOT_QD, SLOT_QDD, crba, jacobian, kinematics, rnea,
};
use coopdyn_codegen::chain::{ArmSource, resolve_chain};
use coopdyn_codegen::model::{Arm, Pose};
use coopdyn_codegen::sym::eval::evaluate;
use coopdyn_codegen::sym::{Expr, Input, Scope, c};
use coopdyn_codegen::urdf::parse_urdf;
#[path = "support/arm_model.rs"]
mod arm_model;
use arm_model::leak;
use coopdyn_tools::reference;
use nalgebra::{DMatrix, Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use std::path::Path;

#[derive(Clone, Debug)]
struct RandInertial {
    mass: f64,
    xyz: [f64; 3],
    rpy: [f64; 3],
    /// Principal moments `diag(b + c, a + c, a + b)`: positive, triangle inequality holds.
    abc: [f64; 3],
}

/// One actuated joint with what hangs around it.
#[derive(Clone, Debug)]
struct Seg {
    /// 0 revolute, 1 continuous, 2 prismatic.
    kind: usize,
    xyz: [f64; 3],
    rpy: [f64; 3],
    /// Not normalised (the reader normalises).
    axis: [f64; 3],
    inertial: Option<RandInertial>,
    /// A fixed joint (origin, and the intermediate link's inertial) before this joint.
    fixed_before: Option<([f64; 3], [f64; 3], Option<RandInertial>)>,
    /// A fixed off-path child link of this joint's link.
    side: Option<([f64; 3], [f64; 3], RandInertial)>,
}

#[derive(Clone, Debug)]
struct RandChain {
    base: ([f64; 3], [f64; 3]),
    segs: Vec<Seg>,
    /// Fixed joints after the last actuated one, to the tip.
    tip: Vec<([f64; 3], [f64; 3])>,
    gravity: [f64; 3],
}

fn v3(r: f64) -> impl Strategy<Value = [f64; 3]> {
    [-r..r, -r..r, -r..r]
}

fn inertial() -> impl Strategy<Value = RandInertial> {
    (
        0.05f64..5.0,
        v3(0.3),
        v3(3.0),
        [0.001f64..0.1, 0.001f64..0.1, 0.001f64..0.1],
    )
        .prop_map(|(mass, xyz, rpy, abc)| RandInertial {
            mass,
            xyz,
            rpy,
            abc,
        })
}

fn seg() -> impl Strategy<Value = Seg> {
    (
        0usize..3,
        v3(0.5),
        v3(3.0),
        v3(1.0).prop_filter("axis of non-trivial length", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 1e-2
        }),
        proptest::option::weighted(0.85, inertial()),
        proptest::option::weighted(0.3, (v3(0.3), v3(3.0), proptest::option::of(inertial()))),
        proptest::option::weighted(0.3, (v3(0.3), v3(3.0), inertial())),
    )
        .prop_map(|(kind, xyz, rpy, axis, inertial, fixed_before, side)| Seg {
            kind,
            xyz,
            rpy,
            axis,
            inertial,
            fixed_before,
            side,
        })
}

fn chain() -> impl Strategy<Value = RandChain> {
    (
        (v3(1.0), v3(3.0)),
        proptest::collection::vec(seg(), 1..10),
        proptest::collection::vec((v3(0.3), v3(3.0)), 0..3),
        v3(10.0),
    )
        .prop_map(|(base, segs, tip, gravity)| RandChain {
            base,
            segs,
            tip,
            gravity,
        })
}

fn f3(v: [f64; 3]) -> String {
    format!("{:?} {:?} {:?}", v[0], v[1], v[2])
}

fn inertial_xml(i: &RandInertial) -> String {
    let [a, b, cc] = i.abc;
    format!(
        "<inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{:?}\"/>\
         <inertia ixx=\"{:?}\" ixy=\"0\" ixz=\"0\" iyy=\"{:?}\" iyz=\"0\" izz=\"{:?}\"/></inertial>",
        f3(i.xyz),
        f3(i.rpy),
        i.mass,
        b + cc,
        a + cc,
        a + b
    )
}

fn link_xml(name: &str, i: Option<&RandInertial>) -> String {
    format!(
        "<link name=\"{name}\">{}</link>\n",
        i.map(inertial_xml).unwrap_or_default()
    )
}

fn fixed_xml(name: &str, parent: &str, child: &str, xyz: [f64; 3], rpy: [f64; 3]) -> String {
    format!(
        "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{}\" rpy=\"{}\"/></joint>\n",
        f3(xyz),
        f3(rpy)
    )
}

/// The URDF text. Links: `base`, per segment `f{k}` (fixed_before), `l{k}`, `s{k}` (side), then
/// `t{k}` (tip chain); the tip link is the last one.
fn urdf(ch: &RandChain) -> (String, String) {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"rand\">\n<link name=\"base\"/>\n");
    let mut parent = "base".to_string();
    for (k, g) in ch.segs.iter().enumerate() {
        if let Some((xyz, rpy, i)) = &g.fixed_before {
            let f = format!("f{k}");
            s += &fixed_xml(&format!("fj{k}"), &parent, &f, *xyz, *rpy);
            s += &link_xml(&f, i.as_ref());
            parent = f;
        }
        let kind = ["revolute", "continuous", "prismatic"][g.kind];
        let l = format!("l{k}");
        s += &format!(
            "<joint name=\"j{k}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{l}\"/>\
             <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>\n",
            f3(g.xyz),
            f3(g.rpy),
            f3(g.axis)
        );
        s += &link_xml(&l, g.inertial.as_ref());
        if let Some((xyz, rpy, i)) = &g.side {
            s += &fixed_xml(&format!("sj{k}"), &l, &format!("s{k}"), *xyz, *rpy);
            s += &link_xml(&format!("s{k}"), Some(i));
        }
        parent = l;
    }
    for (k, (xyz, rpy)) in ch.tip.iter().enumerate() {
        let t = format!("t{k}");
        s += &fixed_xml(&format!("tj{k}"), &parent, &t, *xyz, *rpy);
        s += &link_xml(&t, None);
        parent = t;
    }
    s += "</robot>\n";
    (s, parent)
}

fn iso(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    // nalgebra's from_euler_angles(r, p, y) is Rz(y) Ry(p) Rx(r), the URDF convention.
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// A body of the unlumped URDF at one `q`: world CM, world inertia about the CM, and how many
/// actuated joints move it.
struct Body {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
    moved_by: usize,
}

/// Independent evaluation on the URDF description at `q`: per actuated joint its world origin
/// and axis (and whether it is prismatic), the bodies, and the tip pose.
struct Independent {
    joints: Vec<(bool, Vector3<f64>, Vector3<f64>)>,
    bodies: Vec<Body>,
    tip: Isometry3<f64>,
}

fn body(frame: &Isometry3<f64>, i: &RandInertial, moved_by: usize) -> Body {
    let f = frame * iso(i.xyz, i.rpy);
    let [a, b, cc] = i.abc;
    let r = f.rotation.to_rotation_matrix().into_inner();
    Body {
        mass: i.mass,
        com: f.translation.vector,
        inertia: r * Matrix3::from_diagonal(&Vector3::new(b + cc, a + cc, a + b)) * r.transpose(),
        moved_by,
    }
}

fn independent(ch: &RandChain, q: &[f64]) -> Independent {
    let mut t = iso(ch.base.0, ch.base.1);
    let (mut joints, mut bodies) = (Vec::new(), Vec::new());
    for (k, g) in ch.segs.iter().enumerate() {
        if let Some((xyz, rpy, i)) = &g.fixed_before {
            t *= iso(*xyz, *rpy);
            if let Some(i) = i {
                bodies.push(body(&t, i, k));
            }
        }
        t *= iso(g.xyz, g.rpy);
        let axis = Vector3::from(g.axis).normalize();
        let prismatic = g.kind == 2;
        joints.push((prismatic, t.translation.vector, t.rotation * axis));
        t *= if prismatic {
            Isometry3::from_parts(Translation3::from(axis * q[k]), UnitQuaternion::identity())
        } else {
            Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_scaled_axis(axis * q[k]),
            )
        };
        if let Some(i) = &g.inertial {
            bodies.push(body(&t, i, k + 1));
        }
        if let Some((xyz, rpy, i)) = &g.side {
            bodies.push(body(&(t * iso(*xyz, *rpy)), i, k + 1));
        }
    }
    for (xyz, rpy) in &ch.tip {
        t *= iso(*xyz, *rpy);
    }
    Independent {
        joints,
        bodies,
        tip: t,
    }
}

impl Independent {
    /// Linear and angular Jacobians (3×n each) of a point `p` moved by the first `m` joints.
    fn point_jacobian(&self, p: &Vector3<f64>, m: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.joints.len();
        let (mut jv, mut jw) = (DMatrix::zeros(3, n), DMatrix::zeros(3, n));
        for (k, (prismatic, o, z)) in self.joints.iter().enumerate().take(m) {
            if *prismatic {
                jv.fixed_view_mut::<3, 1>(0, k).copy_from(z);
            } else {
                jv.fixed_view_mut::<3, 1>(0, k)
                    .copy_from(&z.cross(&(p - o)));
                jw.fixed_view_mut::<3, 1>(0, k).copy_from(z);
            }
        }
        (jv, jw)
    }

    fn mass_matrix(&self) -> DMatrix<f64> {
        let n = self.joints.len();
        let mut d = DMatrix::zeros(n, n);
        for b in &self.bodies {
            let (jv, jw) = self.point_jacobian(&b.com, b.moved_by);
            d += b.mass * jv.transpose() * &jv + jw.transpose() * b.inertia * &jw;
        }
        d
    }

    fn gravity_torque(&self, g: [f64; 3]) -> Vec<f64> {
        let n = self.joints.len();
        let mut t = vec![0.0; n];
        for b in &self.bodies {
            let (jv, _) = self.point_jacobian(&b.com, b.moved_by);
            let f = jv.transpose() * (Vector3::from(g) * -b.mass);
            for k in 0..n {
                t[k] += f[k];
            }
        }
        t
    }

    /// Row-major 6×n tip Jacobian `[v; ω]`.
    fn tip_jacobian(&self) -> Vec<f64> {
        let n = self.joints.len();
        let (jv, jw) = self.point_jacobian(&self.tip.translation.vector, n);
        (0..6)
            .flat_map(|r| (0..n).map(move |k| (r, k)))
            .map(|(r, k)| if r < 3 { jv[(r, k)] } else { jw[(r - 3, k)] })
            .collect()
    }
}

fn pose_of(i: &Isometry3<f64>) -> Pose {
    let r = i.rotation.to_rotation_matrix().into_inner();
    Pose {
        rot: core::array::from_fn(|a| core::array::from_fn(|b| r[(a, b)])),
        xyz: i.translation.vector.into(),
    }
}

/// `max|a − b| / max(max|b|, 1e-3)`: relative, with a floor for entries that vanish.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let s = b.iter().map(|y| y.abs()).fold(1e-3, f64::max);
    d / s
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn urdf_text_to_symbolic_dynamics_matches_reference_and_unlumped_links(
        ch in chain(),
        qs in proptest::collection::vec(
            (proptest::collection::vec(-3.0f64..3.0, 9), proptest::collection::vec(-2.0f64..2.0, 9),
             proptest::collection::vec(-5.0f64..5.0, 9)), 3),
    ) {
        let (text, tip) = urdf(&ch);
        let u = parse_urdf(Path::new("rand.urdf"), &text).expect("generated URDF is valid");
        let src = ArmSource {
            file: Path::new("pair.toml"),
            arm: "[[arm]] #1".into(),
            base_key: "base_link".into(),
            tip_key: "tip_link".into(),
        };
        let resolved = resolve_chain(&u, None, &tip, 0, &src).expect("chain resolves");
        let n = ch.segs.len();
        prop_assert_eq!(resolved.joints.len(), n);
        let arm = Arm {
            urdf: "rand.urdf".into(),
            base_link: "base".into(),
            tip_link: tip.clone(),
            base_pose: pose_of(&iso(ch.base.0, ch.base.1)),
            joints: resolved.joints,
            tip: resolved.tip,
            grasp: Pose::IDENTITY,
        };
        let model = leak(&arm);
        let g = ch.gravity;
        let _scope = Scope::new();
        let v = JointVars::new(n);
        let kin = kinematics::forward(&arm, &v);
        let j_rows: Vec<Expr> = {
            let cols = jacobian::jacobian(&arm, &kin);
            (0..6).flat_map(|r| cols.iter().map(move |col| col[r])).collect()
        };
        let jdqd = jacobian::jacobian_dot_qd(&arm, &kin, &v.qd);
        let d: Vec<Expr> = crba::mass_matrix(&arm, &kin).into_iter().flatten().collect();
        let tau = rnea::inverse_dynamics(&arm, &kin, g, &v.qd, &v.qdd);
        let grav = rnea::inverse_dynamics(&arm, &kin, g, &vec![c(0.0); n], &vec![c(0.0); n]);
        let tip_e: Vec<Expr> = kin.tip_pos.0.iter().copied()
            .chain(kin.tip_rot.0.iter().flatten().copied()).collect();
        for (q, qd, qdd) in &qs {
            // Prismatic joints move at most 0.5 m.
            let q: Vec<f64> = (0..n).map(|k| if ch.segs[k].kind == 2 { q[k] / 6.0 } else { q[k] }).collect();
            let (qd, qdd) = (&qd[..n], &qdd[..n]);
            let inputs = |i: Input| match i.slot {
                SLOT_Q => q[i.index as usize],
                SLOT_QD => qd[i.index as usize],
                SLOT_QDD => qdd[i.index as usize],
                _ => f64::NAN,
            };
            let ind = independent(&ch, &q);
            let r = ind.tip.rotation.to_rotation_matrix().into_inner();
            let tip_ind: Vec<f64> = ind.tip.translation.vector.iter().copied()
                .chain((0..3).flat_map(|a| (0..3).map(move |b| r[(a, b)]))).collect();
            let (p_ref, r_ref) = reference::tip_pose(model, &q).unwrap();
            let tip_ref: Vec<f64> = p_ref.iter().copied()
                .chain((0..3).flat_map(|a| (0..3).map(move |b| r_ref[(a, b)]))).collect();
            let sym_tip = evaluate(&tip_e, &inputs);
            let sym_j = evaluate(&j_rows, &inputs);
            let sym_d = evaluate(&d, &inputs);
            let sym_g = evaluate(&grav, &inputs);
            let checks = [
                // Symbolic algorithms vs the numeric reference on the resolved model.
                ("tip pose vs reference", sym_tip.clone(), tip_ref),
                ("J vs reference", sym_j.clone(), row_major(&reference::jacobian(model, &q).unwrap())),
                ("Jdot qd vs reference", evaluate(&jdqd, &inputs),
                    reference::jacobian_dot_qd(model, &q, qd).unwrap().as_slice().to_vec()),
                ("D vs reference", sym_d.clone(), row_major(&reference::crba(model, &q).unwrap())),
                ("tau vs reference", evaluate(&tau, &inputs),
                    reference::rnea(model, &g, &q, qd, qdd).unwrap().as_slice().to_vec()),
                // Symbolic algorithms on the lumped chain vs the unlumped URDF links.
                ("tip pose vs URDF", sym_tip, tip_ind),
                ("J vs URDF", sym_j, ind.tip_jacobian()),
                ("D vs URDF links", sym_d, row_major(&ind.mass_matrix())),
                ("gravity torque vs URDF links", sym_g, ind.gravity_torque(g)),
            ];
            for (name, got, want) in checks {
                let e = rel(&got, &want);
                prop_assert!(e < 1e-11, "n = {}: {} relative error {:e}\n{}", n, name, e, text);
            }
        }
    }
}
