//! Chain resolution: fixed-joint folding, lumping against hand computations, dual-arm URDFs,
//! path errors, the `home` check.

#[path = "fixtures/util.rs"]
mod util;

use coopdyn_codegen::chain::{ArmSource, Chain, resolve_chain};
use coopdyn_codegen::load_pair;
use coopdyn_codegen::model::{Distribution, Inertia, JointKind, Pose};
use coopdyn_codegen::urdf::read_urdf;
use std::path::Path;
use util::*;

const TOL: f64 = 1e-14;

fn src() -> ArmSource<'static> {
    ArmSource {
        file: Path::new("pair.toml"),
        arm: "[[arm]] #1".into(),
        base_key: "[[arm]] #1 key 'base_link'".into(),
        tip_key: "[[arm]] #1 key 'tip_link'".into(),
    }
}

fn chain(file: &str, base: Option<&str>, tip: &str, dim: usize) -> Chain {
    let urdf = read_urdf(&fixtures().join(file)).expect("fixture reads");
    resolve_chain(&urdf, base, tip, dim, &src()).expect("chain resolves")
}

#[track_caller]
fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= TOL,
        "{what}: {a} vs {b} (diff {:e})",
        a - b
    );
}

#[track_caller]
fn close3(a: [f64; 3], b: [f64; 3], what: &str) {
    for k in 0..3 {
        close(a[k], b[k], &format!("{what}[{k}]"));
    }
}

#[track_caller]
fn close33(a: [[f64; 3]; 3], b: [[f64; 3]; 3], what: &str) {
    for r in 0..3 {
        close3(a[r], b[r], &format!("{what}[{r}]"));
    }
}

/// Inertia of point masses about their common CM, by `Σ m (|r|² I − r rᵀ) − M (|c|² I − c cᵀ)`
/// (about the origin, then shifted: a different route from the implementation's).
fn point_masses(pts: &[(f64, [f64; 3])]) -> Inertia {
    let about_origin = |m: f64, r: [f64; 3]| {
        let rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        let mut i = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                i[a][b] = m * (if a == b { rr } else { 0.0 } - r[a] * r[b]);
            }
        }
        i
    };
    let mass: f64 = pts.iter().map(|p| p.0).sum();
    let mut c = [0.0; 3];
    let mut i = [[0.0; 3]; 3];
    for &(m, r) in pts {
        let io = about_origin(m, r);
        for a in 0..3 {
            c[a] += m * r[a] / mass;
            for b in 0..3 {
                i[a][b] += io[a][b];
            }
        }
    }
    let ic = about_origin(mass, c);
    for a in 0..3 {
        for b in 0..3 {
            i[a][b] -= ic[a][b];
        }
    }
    Inertia {
        mass,
        com: c,
        inertia: i,
    }
}

const RZ90: [[f64; 3]; 3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];

#[test]
fn arm6_joints_origins_and_limits() {
    let c = chain("arm6.urdf", None, "tool0", 6);
    let names: Vec<&str> = c.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2", "j3", "j4", "j5", "j6"]);
    // world -> base_link (fixed, 0.05) folded into j1 (0.1).
    assert_eq!(c.joints[0].origin.rot, Pose::IDENTITY.rot);
    close3(c.joints[0].origin.xyz, [0.0, 0.0, 0.15], "j1 origin");
    // elbow_offset (0.5 0 0, yaw 90°) folded into j3 (0.1 0 0): xyz = (0.5,0,0) + Rz90 (0.1,0,0).
    assert_eq!(c.joints[2].origin.rot, RZ90, "snapped to exact 0/±1");
    close3(c.joints[2].origin.xyz, [0.5, 0.1, 0.0], "j3 origin");
    assert_eq!(c.joints[2].axis, [0.0, 0.0, 1.0], "axis 0 0 2 normalised");
    assert_eq!(c.joints[1].axis, [0.0, 1.0, 0.0]);
    assert_eq!(c.joints[3].axis, [1.0, 0.0, 0.0]);
    // Kinds and limits.
    assert_eq!(c.joints[0].kind, JointKind::Revolute);
    assert_eq!(
        c.joints[3].kind,
        JointKind::Revolute,
        "continuous is revolute"
    );
    assert_eq!(c.joints[4].kind, JointKind::Prismatic);
    assert_eq!(c.joints[0].limits, Some((-3.1, 3.1)));
    assert_eq!(c.joints[0].effort, Some(150.0));
    assert_eq!(c.joints[0].velocity, Some(3.15));
    assert_eq!(c.joints[3].limits, None, "continuous: no limits");
    assert_eq!(
        (c.joints[3].effort, c.joints[3].velocity),
        (Some(10.0), Some(3.0))
    );
    assert_eq!(c.joints[4].limits, Some((-0.1, 0.2)));
    // flange folded into the tip.
    assert_eq!(c.tip.rot, Pose::IDENTITY.rot);
    close3(c.tip.xyz, [0.0, 0.0, 0.05], "tip");
}

#[test]
fn arm6_lumping_matches_hand_computation() {
    let c = chain("arm6.urdf", None, "tool0", 6);
    // Body 1: 1 kg at (1,0,0) plus the off-path sensor, 3 kg 1 m along the sensor's x, which is
    // the body's y: mass 4, CM (0.25, 0.75, 0), inertia [[.75,.75,0],[.75,.75,0],[0,0,1.5]].
    let b = c.joints[0].body;
    close(b.mass, 4.0, "m1");
    close3(b.com, [0.25, 0.75, 0.0], "c1");
    let want = [[0.75, 0.75, 0.0], [0.75, 0.75, 0.0], [0.0, 0.0, 1.5]];
    close33(b.inertia, want, "I1");
    assert_eq!(
        point_masses(&[(1.0, [1.0, 0.0, 0.0]), (3.0, [0.0, 1.0, 0.0])]).inertia,
        want
    );
    // Body 2: l2 (2 kg, CM x = 0.25, diag(0.011, 0.02, 0.03) turned by pitch 90° -> diag(0.03,
    // 0.02, 0.011)) plus l2b (0.5 kg at x = 0.5): CM x = 0.3, parallel axis adds 0.025 to Iyy, Izz.
    let b = c.joints[1].body;
    close(b.mass, 2.5, "m2");
    close3(b.com, [0.3, 0.0, 0.0], "c2");
    close33(
        b.inertia,
        [[0.03, 0.0, 0.0], [0.0, 0.045, 0.0], [0.0, 0.0, 0.036]],
        "I2",
    );
    // Body 3: l3 has no <inertial>: massless.
    assert_eq!(c.joints[2].body.mass, 0.0);
    assert_eq!(c.joints[2].body.inertia, [[0.0; 3]; 3]);
    // Body 6: l6 0.2 at 0, camera 0.3 at (0.02,0,0), tool0 0.1 at z 0.06, finger (beyond the tip,
    // frozen) 0.05 at z 0.07.
    let want = point_masses(&[
        (0.2, [0.0; 3]),
        (0.3, [0.02, 0.0, 0.0]),
        (0.1, [0.0, 0.0, 0.06]),
        (0.05, [0.0, 0.0, 0.07]),
    ]);
    let b = c.joints[5].body;
    close(b.mass, 0.65, "m6");
    close3(b.com, want.com, "c6");
    close33(b.inertia, want.inertia, "I6");
    // The base (4 kg, before the first actuated joint) is in no body.
    let total: f64 = c.joints.iter().map(|j| j.body.mass).sum();
    close(total, 4.0 + 2.5 + 0.0 + 1.0 + 1.0 + 0.65, "total mass");
}

#[test]
fn base_below_the_root_and_inner_tip() {
    // From l2b to l6 (j6's child): 4 joints j3..j6, planar task (3) is enough.
    let c = chain("arm6.urdf", Some("l2b"), "l6", 3);
    let names: Vec<&str> = c.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j3", "j4", "j5", "j6"]);
    close3(
        c.joints[0].origin.xyz,
        [0.1, 0.0, 0.0],
        "j3 origin from l2b",
    );
    assert_eq!(c.tip, Pose::IDENTITY);
    // tool0, the camera and the finger still hang from l6.
    close(c.joints[3].body.mass, 0.65, "m6");
}

#[test]
fn dual_arm_urdf_serves_both_arms() {
    let pair = load_pair(&fixtures().join("dual_pair/pair.toml")).expect("loads");
    assert_eq!(pair.name, "dual_pair");
    assert_eq!(pair.gravity, [0.0, 0.0, -9.8]);
    assert_eq!(pair.distribution, Distribution::MasterSlave);
    assert_eq!(
        pair.inputs.len(),
        2,
        "pair.toml and the shared URDF once: {:?}",
        pair.inputs
    );
    assert!(pair.inputs[1].ends_with("dual.urdf"));
    let (l, r) = (&pair.arms[0], &pair.arms[1]);
    assert_eq!(
        (l.base_link.as_str(), r.base_link.as_str()),
        ("torso", "torso")
    );
    let ln: Vec<&str> = l.joints.iter().map(|j| j.name.as_str()).collect();
    let rn: Vec<&str> = r.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        ln,
        [
            "left_j1", "left_j2", "left_j3", "left_j4", "left_j5", "left_j6"
        ]
    );
    assert_eq!(
        rn,
        [
            "right_j1", "right_j2", "right_j3", "right_j4", "right_j5", "right_j6"
        ]
    );
    close3(l.joints[0].origin.xyz, [0.0, 0.2, 0.5], "left j1");
    close3(r.joints[0].origin.xyz, [0.0, -0.2, 0.5], "right j1");
    // The torso (fixed) and the other arm are in no body: every body of either arm is its link.
    for (k, j) in l.joints.iter().chain(&r.joints[..5]).enumerate() {
        close(j.body.mass, 1.0, &format!("body {k}"));
        close3(j.body.com, [0.0, 0.0, 0.05], "com");
    }
    // The gripper's fingers (prismatic, off the path, beyond the tip) are lumped into right_j6.
    let want = point_masses(&[
        (1.0, [0.0, 0.0, 0.05]),
        (0.1, [0.0, 0.02, 0.13]),
        (0.1, [0.0, -0.02, 0.13]),
    ]);
    let b = r.joints[5].body;
    close(b.mass, 1.2, "gripper body mass");
    close3(b.com, want.com, "gripper body com");
    let mut wi = want.inertia;
    for (k, d) in [0.001, 0.001, 0.0005].iter().enumerate() {
        wi[k][k] += d; // the link's own inertia (its CM frame is aligned with the body frame)
    }
    close33(b.inertia, wi, "gripper body inertia");
    close(l.joints[5].body.mass, 1.0, "left j6 has no gripper");
    // Object, grasps.
    assert_eq!(pair.object.inertia[0][1], 0.001);
    assert_eq!(pair.object.inertia[1][2], 0.0, "missing entries are 0");
    assert_eq!(
        r.grasp.rot,
        [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
    );
    assert_eq!(
        l.base_pose,
        Pose::IDENTITY,
        "base_pose defaults to identity"
    );
}

#[test]
fn straight_pair_closes_at_home() {
    let pair = load_pair(&fixtures().join("straight_pair/pair.toml")).expect("loads");
    assert_eq!(pair.home.as_deref(), Some(&[0.0; 12][..]));
    assert_eq!(pair.arms[0].joints.len(), 6);
    assert_eq!(pair.inputs.len(), 2);
    assert_eq!(
        pair.distribution,
        Distribution::Weighted { c: vec![0.5, 0.5] }
    );
    assert_eq!(pair.gravity, [0.0, 0.0, -9.81], "default gravity");
    assert!(!pair.planar);
    let (dp, dr) = coopdyn_codegen::chain::closure_error(&pair.arms, &[0.0; 12]);
    assert!(dp < 1e-15 && dr < 1e-15, "{dp} {dr}");
}

fn straight_pair_with(edit: impl Fn(String) -> String) -> (tempfile::TempDir, std::path::PathBuf) {
    let toml = std::fs::read_to_string(fixtures().join("straight_pair/pair.toml")).unwrap();
    let urdf = std::fs::read_to_string(fixtures().join("straight6.urdf")).unwrap();
    let dir = dir_with(&[("p/pair.toml", &edit(toml)), ("straight6.urdf", &urdf)]);
    let p = dir.path().join("p/pair.toml");
    (dir, p)
}

#[test]
fn home_that_does_not_close_reports_the_errors() {
    // Turning arm 1's first joint (about its base z, through the tip) by 0.1 rad swings the
    // object: position error 2 * 0.4 * sin(0.05) m, rotation error 0.1 rad.
    let (_d, p) = straight_pair_with(|t| t.replace("home = [0.0,", "home = [0.1,"));
    let e = err(load_pair(&p));
    let d = expect(
        &e,
        "pair.toml",
        "key 'home'",
        "does not close",
        "joint positions",
    );
    let dp = 2.0 * 0.4 * (0.05f64).sin();
    assert!(
        d.message.contains(&format!("position error {dp:.3e} m")),
        "{d}"
    );
    assert!(d.message.contains("rotation error 1.000e-1 rad"), "{d}");
    assert!(d.element.starts_with("5:1: "), "line of home: {d}");
}

#[test]
fn home_of_wrong_length_names_the_joint_counts() {
    let (_d, p) = straight_pair_with(|t| t.replace("home = [0.0, 0.0,", "home = [0.0,"));
    let e = err(load_pair(&p));
    expect(
        &e,
        "pair.toml",
        "key 'home'",
        "11 entries; N1 + N2 = 6 + 6 = 12",
        "give 12",
    );
}

#[test]
fn tip_not_below_base_lists_candidates() {
    let urdf = read_urdf(&fixtures().join("dual.urdf")).unwrap();
    let e = err(resolve_chain(
        &urdf,
        Some("left_l2"),
        "right_tool",
        6,
        &src(),
    ));
    let d = expect(
        &e,
        "pair.toml",
        "key 'tip_link'",
        "'right_tool' is not below base_link 'left_l2'",
        "'left_tool'",
    );
    assert!(d.message.contains("dual.urdf"), "{d}");
}

#[test]
fn unknown_tip_and_base_suggest_names() {
    let urdf = read_urdf(&fixtures().join("arm6.urdf")).unwrap();
    let e = err(resolve_chain(&urdf, Some("base_lnk"), "tool", 6, &src()));
    expect(
        &e,
        "pair.toml",
        "key 'base_link'",
        "'base_lnk' does not exist",
        "did you mean 'base_link'?",
    );
    expect(
        &e,
        "pair.toml",
        "key 'tip_link'",
        "'tool' does not exist",
        "did you mean 'tool0'?",
    );
}

#[test]
fn too_few_joints_for_the_task_space() {
    let urdf = read_urdf(&fixtures().join("arm6.urdf")).unwrap();
    let e = err(resolve_chain(&urdf, None, "l4", 6, &src()));
    let d = expect(
        &e,
        "pair.toml",
        "key 'tip_link'",
        "has 4 actuated joint(s)",
        "planar = true",
    );
    assert!(d.message.contains("needs at least 6"), "{d}");
    assert!(d.message.contains("'j1', 'j2', 'j3', 'j4'"), "{d}");
    // Planar: 3 are enough; 2 are not.
    assert!(resolve_chain(&urdf, None, "l4", 3, &src()).is_ok());
    let e = err(resolve_chain(&urdf, None, "l2", 3, &src()));
    expect(
        &e,
        "pair.toml",
        "tip_link",
        "needs at least 3",
        "further from the base",
    );
}

fn with_joint_edit(from: &str, to: &str) -> coopdyn_codegen::urdf::Urdf {
    let text = std::fs::read_to_string(fixtures().join("arm6.urdf")).unwrap();
    assert!(text.contains(from));
    coopdyn_codegen::urdf::parse_urdf(Path::new("arm6.urdf"), &text.replacen(from, to, 1))
        .expect("still a valid URDF")
}

#[test]
fn floating_planar_and_mimic_joints_on_the_path_are_errors() {
    for kind in ["floating", "planar"] {
        let u = with_joint_edit(
            "<joint name=\"j3\" type=\"revolute\">",
            &format!("<joint name=\"j3\" type=\"{kind}\">"),
        );
        let e = err(resolve_chain(&u, None, "tool0", 3, &src()));
        let d = expect(
            &e,
            "arm6.urdf",
            &format!("joint 'j3' type=\"{kind}\""),
            "not supported on the path 'world' -> 'tool0'",
            "make it revolute",
        );
        assert!(d.element.starts_with("77: "), "line number: {d}");
        // Off the path (above the chosen base) the same joint is fine.
        assert!(resolve_chain(&u, Some("l3"), "l6", 3, &src()).is_ok());
    }
    let u = with_joint_edit("<dynamics damping=\"0.1\"/>", "<mimic joint=\"j6\"/>");
    let e = err(resolve_chain(&u, None, "tool0", 6, &src()));
    expect(
        &e,
        "arm6.urdf",
        "joint 'j1' <mimic>",
        "mimic joint is not supported",
        "remove <mimic>",
    );
    // The fixture's mimic finger joint is beyond the tip: ignored (frozen at 0).
    assert!(resolve_chain(&u, Some("l1"), "l6", 3, &src()).is_ok());
}

#[test]
fn revolute_joint_on_the_path_needs_limits() {
    let u = with_joint_edit(
        "<limit lower=\"-2\" upper=\"2\" effort=\"150\" velocity=\"3.15\"/>",
        "",
    );
    let e = err(resolve_chain(&u, None, "tool0", 6, &src()));
    expect(
        &e,
        "arm6.urdf",
        "joint 'j2' <limit>",
        "needs <limit lower upper>",
        "type=\"continuous\"",
    );
}

#[test]
fn overflowing_lumped_masses_are_errors_not_infinities() {
    let huge = "<inertial><mass value=\"1e308\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial>";
    let text = chain_urdf(6).replacen(
        "<link name=\"tool0\"/>",
        &format!("<link name=\"tool0\">{huge}</link><joint name=\"x\" type=\"fixed\"><parent link=\"tool0\"/><child link=\"y\"/></joint><link name=\"y\">{huge}</link>"),
        1,
    );
    let u = coopdyn_codegen::urdf::parse_urdf(Path::new("big.urdf"), &text)
        .expect("each number is finite");
    let e = err(resolve_chain(&u, None, "tool0", 6, &src()));
    expect(
        &e,
        "pair.toml",
        "[[arm]] #1",
        "joint 'j6'",
        "absurdly large",
    );
}

/// The straight pair with arms 3 (base at y = −0.4, turned by +π/2) and, when `four`, 4 (y = +0.4,
/// turned by −π/2), each holding the object CM at (0, 0, 0.7) with q = 0, weighted equally; `home`
/// is set to `home`.
fn straight_n_arms(four: bool, home: &str) -> String {
    let toml = std::fs::read_to_string(fixtures().join("straight_pair/pair.toml")).unwrap();
    let arm = |y: f64, yaw: f64| {
        format!(
            "[[arm]]\nurdf = \"../straight6.urdf\"\ntip_link = \"tool0\"\n\
             base_pose = {{ xyz = [0.0, {y:?}, 0.0], rpy = [0.0, 0.0, {yaw:?}] }}\n\
             grasp = {{ xyz = [0.4, 0.0, 0.0], rpy = [0.0, 0.0, {:?}] }}\n\n",
            -yaw
        )
    };
    let half = std::f64::consts::FRAC_PI_2;
    let mut extra = arm(-0.4, half);
    if four {
        extra += &arm(0.4, -half);
    }
    let c = if four {
        "c = [0.25, 0.25, 0.25, 0.25]"
    } else {
        "c = [0.5, 0.25, 0.25]"
    };
    let at = toml.find("[object]").unwrap();
    let home_line = toml.lines().find(|l| l.starts_with("home = ")).unwrap();
    format!("{}{extra}{}", &toml[..at], &toml[at..])
        .replace("c = [0.5, 0.5]", c)
        .replace(home_line, &format!("home = {home}"))
}

fn zeros(n: usize) -> String {
    format!("[{}]", vec!["0.0"; n].join(", "))
}

#[test]
fn three_and_four_arm_pairs_load_and_close_at_home() {
    for (four, n) in [(false, 3), (true, 4)] {
        let (_d, p) = straight_pair_with(|_| straight_n_arms(four, &zeros(6 * n)));
        let pair = load_pair(&p).unwrap_or_else(|e| panic!("{n} arms: {e}"));
        assert_eq!(pair.arms.len(), n);
        assert_eq!(pair.inputs.len(), 2, "the URDF is read once");
        assert!(pair.arms.iter().all(|a| a.joints.len() == 6));
        let errs = coopdyn_codegen::chain::closure_errors(&pair.arms, &vec![0.0; 6 * n]).unwrap();
        assert_eq!(errs.len(), n - 1);
        for (dp, dr) in errs {
            assert!(dp < 1e-15 && dr < 1e-15, "{dp} {dr}");
        }
        // Arm 3's first joint turned: the worst error is arm 3's.
        let mut q = vec![0.0; 6 * n];
        q[12] = 0.1;
        let (dp, dr) = coopdyn_codegen::chain::closure_error(&pair.arms, &q);
        assert!((dp - 2.0 * 0.4 * (0.05f64).sin()).abs() < 1e-15, "{dp}");
        assert!((dr - 0.1).abs() < 1e-14, "{dr}");
        assert_eq!(
            coopdyn_codegen::chain::closure_errors(&pair.arms, &q[1..]),
            None,
            "wrong length"
        );
        // The dump lists every arm with its share of home.
        let dump = coopdyn_codegen::emit::describe::model_dump(&pair);
        assert!(dump.contains(&format!("{n} arms (6 + 6 + 6")), "{dump}");
        assert!(
            dump.contains(&format!("arm {n}: base_link -> tool0")),
            "{dump}"
        );
    }
}

#[test]
fn a_three_arm_home_that_does_not_close_names_the_arm() {
    let mut home = vec!["0.0"; 18];
    home[12] = "0.1";
    let home = format!("[{}]", home.join(", "));
    let (_d, p) = straight_pair_with(|_| straight_n_arms(false, &home));
    let e = err(load_pair(&p));
    assert_eq!(e.0.len(), 1, "arm 2 closes: {e}");
    let d = expect(
        &e,
        "pair.toml",
        "key 'home'",
        "the chain does not close at home through arm 3: the object CM is at",
        "check arm 3's base_pose and grasp",
    );
    assert!(d.message.contains("through arm 1 and at"), "{d}");
    let dp = 2.0 * 0.4 * (0.05f64).sin();
    assert!(
        d.message.contains(&format!("position error {dp:.3e} m")),
        "{d}"
    );
    assert!(d.message.contains("rotation error 1.000e-1 rad"), "{d}");
    assert!(
        d.fix.contains("arm 1's, arm 2's then arm 3's joints"),
        "{d}"
    );
    // Arms 2 and 3 both off: one message each.
    let mut home = vec!["0.0"; 18];
    home[6] = "0.1";
    home[12] = "0.1";
    let home = format!("[{}]", home.join(", "));
    let (_d, p) = straight_pair_with(|_| straight_n_arms(false, &home));
    let e = err(load_pair(&p));
    assert_eq!(e.0.len(), 2, "{e}");
    expect(
        &e,
        "pair.toml",
        "home",
        "through arm 2:",
        "arm 2's base_pose",
    );
    expect(
        &e,
        "pair.toml",
        "home",
        "through arm 3:",
        "arm 3's base_pose",
    );
}

#[test]
fn home_of_wrong_length_with_three_arms_lists_every_arm() {
    let text = pair_toml("a.urdf", "home = [0.0, 0.0, 0.0, 0.0, 0.0]")
        .replace(
            "[object]",
            "[[arm]]\nurdf = \"b.urdf\"\ntip_link = \"tool0\"\ngrasp = { xyz = [0.0, 0.0, 0.1] }\n[object]",
        )
        .replace("c = [0.5, 0.5]", "c = [0.5, 0.25, 0.25]");
    let dir = dir_with(&[
        ("a.urdf", &chain_urdf(6)),
        ("b.urdf", &chain_urdf(7)),
        ("pair.toml", &text),
    ]);
    let e = err(load_pair(&dir.path().join("pair.toml")));
    expect(
        &e,
        "pair.toml",
        "key 'home'",
        "home has 5 entries; N1 + N2 + N3 = 6 + 6 + 7 = 19 are needed (arm 1: 6 joints, arm 2: 6 \
         joints, arm 3: 7 joints)",
        "give 19 joint positions, arm 1's 6, arm 2's 6 then arm 3's 7",
    );
}

#[test]
fn a_three_arm_pair_is_generated_for_the_n_arm_layer() {
    let (_d, p) = straight_pair_with(|_| straight_n_arms(false, &zeros(18)));
    let pair = load_pair(&p).expect("the frontend takes three arms");
    let source = coopdyn_codegen::emit::generate(std::slice::from_ref(&pair)).source;
    syn::parse_file(&source).expect("the emitted code parses");
    for item in [
        "impl ::coopdyn_runtime::closed_chain::Pair<6, 3> for Kernels",
        "type Joints = [f64; 18];",
        "type Eps = ::nalgebra::SVector<f64, 12>;",
        "type Nu = ::nalgebra::SVector<f64, 6>;",
        "pub mod arm3",
    ] {
        assert!(source.contains(item), "missing `{item}`");
    }
    assert_eq!(source.matches("closed_chain::Member<").count(), 3);
}
