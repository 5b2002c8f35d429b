//! From pair.toml and URDFs to the frozen model ([`crate::model::Pair`]): path extraction, fixed
//! joint folding, inertia lumping, and the `home` closure check.
//!
//! Per arm (SPEC.md §1):
//! - the path `base_link -> tip_link` (base default: the URDF root) must go down the tree;
//! - joints on the path, root to tip; `revolute`/`continuous`/`prismatic` are actuated, `fixed`
//!   joints are folded into the next actuated joint's origin (or into `tip` after the last one);
//!   `floating`, `planar`, `spherical` and `<mimic>` joints on the path are errors;
//! - links before the first actuated joint are fixed to the base and dropped (so is everything
//!   not below the first actuated joint, e.g. the other arm of a dual-arm URDF); on a moving base
//!   (SPEC.md §6) base_link's subtree short of the first actuated joint is lumped into the base;
//! - everything hanging off the path (any joint type, frozen at q = 0, mimic multipliers and
//!   offsets ignored), and everything beyond the tip, is lumped into the path body it hangs from:
//!   each `<inertial>` (origin xyz + rpy) is moved into the body frame and combined with the
//!   parallel-axis theorem ([`lump`]);
//! - at least as many actuated joints as the task dimension (6, or 3 when planar).
//!
//! Rotation entries within 1e-15 of 0/±1 are snapped ([`frames`]).

pub mod frames;
pub mod lump;

use crate::config::{PairConfig, read_pair_config};
use crate::error::Errors;
use crate::model::{Arm, Base, Inertia, Joint, JointKind, Pair, Pose};
use crate::urdf::{JointType, Urdf, read_urdf};
use frames::{axis_angle, compose, fmt_num, norm, rotation_distance, snap_pose};
use lump::Lump;
use std::path::{Path, PathBuf};

mod home;

/// Position (m) and rotation (rad) tolerance of the `home` closure check.
pub const CLOSURE_TOL: f64 = 1e-6;

/// Reads `pair.toml` and its URDFs and builds the frozen model. Every problem found is reported
/// (a config problem stops before the URDFs are read).
pub fn load_pair(path: &Path) -> Result<Pair, Errors> {
    let cfg = read_pair_config(path)?;
    build_pair(cfg)
}

/// As [`load_pair`], from pair.toml text; `path` names it in messages and its folder is where the
/// URDFs are looked up.
pub fn load_pair_str(path: &Path, text: &str) -> Result<Pair, Errors> {
    let cfg = crate::config::parse_pair_config(path, text)?;
    build_pair(cfg)
}

/// The resolved chain of one arm.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub joints: Vec<Joint>,
    /// Last joint frame `<-` tip frame.
    pub tip: Pose,
    /// Mass properties of what is fixed to base_link (its subtree short of the first actuated
    /// path joint), base_link frame: part of a moving base (SPEC.md §6), ignored on a fixed one.
    pub fixed: Inertia,
}

/// Where an arm's choices come from, for diagnostics: the pair.toml and its elements.
pub struct ArmSource<'a> {
    pub file: &'a Path,
    /// e.g. `7:1: [[arm]] #1`.
    pub arm: String,
    pub base_key: String,
    pub tip_key: String,
}

fn build_pair(cfg: PairConfig) -> Result<Pair, Errors> {
    let mut errs = Errors::default();
    let dir = cfg.path.parent().unwrap_or(Path::new("")).to_path_buf();
    let mut inputs = vec![cfg.path.clone()];
    // (path as resolved, canonical form, result), read once each.
    let mut urdfs: Vec<(PathBuf, Option<PathBuf>, Option<Urdf>)> = Vec::new();
    let mut arm_urdf = Vec::new();
    for (i, a) in cfg.arms.iter().enumerate() {
        let p = dir.join(&a.urdf);
        let canon = std::fs::canonicalize(&p).ok();
        let same = |(q, c, _): &(PathBuf, Option<PathBuf>, Option<Urdf>)| {
            *q == p || (canon.is_some() && *c == canon)
        };
        if let Some(k) = urdfs.iter().position(same) {
            arm_urdf.push(k);
            continue;
        }
        let loaded = if !p.is_file() {
            let msg = format!("URDF file '{}' does not exist", p.display());
            let fix = format!(
                "give the path relative to the folder of pair.toml ('{}')",
                dir.display()
            );
            errs.push(
                &cfg.path,
                cfg.element(&format!("arm#{}.urdf", i + 1)),
                msg,
                fix,
            );
            None
        } else {
            match read_urdf(&p) {
                Ok(u) => Some(u),
                Err(e) => {
                    errs.0.extend(e.0);
                    None
                }
            }
        };
        inputs.push(p.clone());
        arm_urdf.push(urdfs.len());
        urdfs.push((p, canon, loaded));
    }
    let task_dim = if cfg.planar { 3 } else { 6 };
    if cfg.base.is_some() {
        shared_urdf_on_moving_base(&cfg, &arm_urdf, &mut errs);
    }
    let mut arms = Vec::new();
    let mut base_lump = Lump::default();
    if let Some(b) = &cfg.base {
        base_lump.add_body(&Pose::IDENTITY, &b.body);
    }
    for (i, a) in cfg.arms.iter().enumerate() {
        let (path, _, urdf) = &urdfs[arm_urdf[i]];
        let Some(urdf) = urdf else { continue };
        let t = format!("arm#{}", i + 1);
        let src = ArmSource {
            file: &cfg.path,
            arm: cfg.element(&t),
            base_key: cfg.element(&format!("{t}.base_link")),
            tip_key: cfg.element(&format!("{t}.tip_link")),
        };
        match resolve_chain(urdf, a.base_link.as_deref(), &a.tip_link, task_dim, &src) {
            Ok(chain) => {
                base_lump.add_body(&a.base_pose, &chain.fixed);
                let base_link = match &a.base_link {
                    Some(b) => b.clone(),
                    None => urdf.links[urdf.root].name.clone(),
                };
                arms.push(Arm {
                    urdf: path.clone(),
                    base_link,
                    tip_link: a.tip_link.clone(),
                    base_pose: a.base_pose,
                    joints: chain.joints,
                    tip: chain.tip,
                    grasp: a.grasp,
                });
            }
            Err(e) => errs.0.extend(e.0),
        }
    }
    if !errs.is_empty() {
        return Err(errs);
    }
    if let Some(h) = &cfg.home {
        home::check_home(&cfg, &arms, h, &mut errs);
    }
    errs.into_result(Pair {
        name: cfg.name,
        gravity: cfg.gravity,
        planar: cfg.planar,
        arms,
        object: cfg.object,
        distribution: cfg.distribution,
        home: cfg.home,
        base: cfg.base.map(|b| Base {
            kind: b.kind,
            body: b.body,
            lumped: base_lump.total(),
            pose: b.pose,
        }),
        config_path: cfg.path,
        inputs,
    })
}

/// On a moving base every arm is its own body: two arms read from one URDF file must be two
/// copies of one chain (same base_link and tip_link, e.g. two UR5 from `ur5.urdf`), not two arms of
/// one robot description (a dual-arm URDF's torso would be counted twice and its second arm
/// lumped into the base).
fn shared_urdf_on_moving_base(cfg: &PairConfig, arm_urdf: &[usize], errs: &mut Errors) {
    for (j, b) in cfg.arms.iter().enumerate() {
        let Some(i) = (0..j).find(|&i| arm_urdf[i] == arm_urdf[j]) else {
            continue;
        };
        let a = &cfg.arms[i];
        if a.base_link == b.base_link && a.tip_link == b.tip_link {
            continue;
        }
        let msg = format!(
            "arms {} and {} both come from '{}' as different chains (tips '{}' and '{}'): on a \
             moving base one URDF cannot serve two arms",
            i + 1,
            j + 1,
            b.urdf,
            a.tip_link,
            b.tip_link
        );
        let fix = "describe the platform in [base] (mass, inertia) and give each arm its own \
                   URDF, whose base_link is the arm's mounting flange";
        errs.push(
            &cfg.path,
            cfg.element(&format!("arm#{}.urdf", j + 1)),
            msg,
            fix,
        );
    }
}

/// A few tip candidates below `base`: leaf links, deepest paths first.
fn tip_candidates(urdf: &Urdf, base: usize) -> String {
    let leaves: Vec<&str> = urdf
        .descendants(base)
        .into_iter()
        .filter(|&l| urdf.child_joints[l].is_empty())
        .map(|l| urdf.links[l].name.as_str())
        .collect();
    if leaves.is_empty() {
        return "none: this link has no links below it".into();
    }
    let shown: Vec<String> = leaves.iter().take(5).map(|n| format!("'{n}'")).collect();
    let more = if leaves.len() > 5 { ", ..." } else { "" };
    format!("{}{more}", shown.join(", "))
}

/// Resolves the path `base_link -> tip_link` of one arm in `urdf` into actuated joints with
/// lumped bodies and the tip pose (see the module doc).
pub fn resolve_chain(
    urdf: &Urdf,
    base_link: Option<&str>,
    tip_link: &str,
    task_dim: usize,
    src: &ArmSource,
) -> Result<Chain, Errors> {
    let mut errs = Errors::default();
    let file = urdf.file.display().to_string();
    let find = |errs: &mut Errors, name: &str, key: &str| -> Option<usize> {
        let idx = urdf.link(name);
        if idx.is_none() {
            let msg = format!("link '{name}' does not exist in {file}");
            let fix = match urdf.suggest_link(name) {
                Some(s) => format!("did you mean '{s}'?"),
                None => "name a <link> of that URDF".into(),
            };
            errs.push(src.file, key, msg, fix);
        }
        idx
    };
    let base = match base_link {
        Some(b) => find(&mut errs, b, &src.base_key),
        None => Some(urdf.root),
    };
    let tip = find(&mut errs, tip_link, &src.tip_key);
    let (Some(base), Some(tip)) = (base, tip) else {
        return Err(errs);
    };
    let base_name = &urdf.links[base].name;

    // Path joints, tip to base, then reversed.
    let mut path = Vec::new();
    let mut l = tip;
    while l != base {
        match urdf.parent_joint[l] {
            Some(j) => {
                path.push(j);
                l = urdf.joints[j].parent;
            }
            None => {
                let msg =
                    format!("tip_link '{tip_link}' is not below base_link '{base_name}' in {file}");
                let fix = format!(
                    "choose a tip_link below '{base_name}' (e.g. {}), or another base_link",
                    tip_candidates(urdf, base)
                );
                errs.push(src.file, &src.tip_key, msg, fix);
                return Err(errs);
            }
        }
    }
    path.reverse();

    // Joint kinds on the path.
    let on_path = format!("on the path '{base_name}' -> '{tip_link}' of {}", src.arm);
    for &j in &path {
        let jt = &urdf.joints[j];
        if matches!(
            jt.kind,
            JointType::Floating | JointType::Planar | JointType::Spherical
        ) {
            let el = format!("{} type=\"{}\"", jt.element(), jt.kind.as_str());
            let msg = format!("a {} joint is not supported {on_path}", jt.kind.as_str());
            let fix = "make it revolute, continuous, prismatic or fixed, or choose a base_link \
                       below it";
            errs.push(&urdf.file, el, msg, fix);
        }
        if let Some(line) = jt.mimic_line {
            let el = format!("{line}: joint '{}' <mimic>", jt.name);
            let msg = format!("a mimic joint is not supported {on_path}");
            let fix = "remove <mimic> (the joint becomes independent), or end the arm before it";
            errs.push(&urdf.file, el, msg, fix);
        }
        if matches!(jt.kind, JointType::Revolute | JointType::Prismatic) {
            let has = jt
                .limit
                .is_some_and(|l| l.lower.is_some() && l.upper.is_some());
            if !has {
                let el = format!("{}: joint '{}' <limit>", jt.limit_line, jt.name);
                let msg = format!(
                    "a {} joint {on_path} needs <limit lower upper>",
                    jt.kind.as_str()
                );
                let fix = "add <limit lower=\"..\" upper=\"..\" effort=\"..\" velocity=\"..\"/>, \
                           or use type=\"continuous\" for a revolute joint without limits";
                errs.push(&urdf.file, el, msg, fix);
            }
        }
    }
    if !errs.is_empty() {
        return Err(errs);
    }

    // Frames and bodies along the path: body None = fixed to the base.
    let mut joints: Vec<Joint> = Vec::new();
    let mut acc = Pose::IDENTITY;
    // (link, body, body <- link)
    let mut path_links: Vec<(usize, Option<usize>, Pose)> = vec![(base, None, Pose::IDENTITY)];
    for &j in &path {
        let jt = &urdf.joints[j];
        let o = compose(&acc, &jt.origin);
        let kind = match jt.kind {
            JointType::Revolute | JointType::Continuous => Some(JointKind::Revolute),
            JointType::Prismatic => Some(JointKind::Prismatic),
            _ => None,
        };
        match kind {
            None => {
                acc = o;
                path_links.push((jt.child, path_links.last().and_then(|p| p.1), acc));
            }
            Some(kind) => {
                let lim = jt.limit;
                let limits = match jt.kind {
                    JointType::Continuous => None,
                    _ => lim.and_then(|l| Some((l.lower?, l.upper?))),
                };
                joints.push(Joint {
                    name: jt.name.clone(),
                    kind,
                    origin: snap_pose(&o),
                    axis: jt.axis,
                    limits,
                    effort: lim.and_then(|l| l.effort),
                    velocity: lim.and_then(|l| l.velocity),
                    body: lump::Lump::default().total(),
                });
                acc = Pose::IDENTITY;
                path_links.push((jt.child, Some(joints.len() - 1), acc));
            }
        }
    }
    if joints.len() < task_dim {
        let names: Vec<String> = joints.iter().map(|j| format!("'{}'", j.name)).collect();
        let msg = format!(
            "the path '{base_name}' -> '{tip_link}' in {file} has {} actuated joint(s) [{}]; \
             the task space needs at least {task_dim}",
            joints.len(),
            names.join(", ")
        );
        let fix = format!(
            "choose a tip_link further from the base (leaves below '{base_name}': {}){}",
            tip_candidates(urdf, base),
            if task_dim == 6 && joints.len() >= 3 {
                ", or set planar = true for a planar pair (3 joints)"
            } else {
                ""
            }
        );
        errs.push(src.file, &src.tip_key, msg, fix);
        return Err(errs);
    }

    // Lumping: each path link and everything hanging off it (or beyond the tip).
    let mut lumps = vec![Lump::default(); joints.len()];
    let mut fixed = Lump::default();
    let next_on_path: Vec<Option<usize>> = (0..path_links.len())
        .map(|k| path.get(k).copied())
        .collect();
    for (k, &(link, body, pose)) in path_links.iter().enumerate() {
        let lump = match body {
            Some(b) => &mut lumps[b],
            None => &mut fixed,
        };
        let mut stack = vec![(link, pose)];
        while let Some((l, t)) = stack.pop() {
            if let Some(inertial) = &urdf.links[l].inertial {
                lump.add(&t, inertial);
            }
            for &cj in &urdf.child_joints[l] {
                if l == link && next_on_path[k] == Some(cj) {
                    continue; // the path goes on: that link is handled as a path link
                }
                let c = &urdf.joints[cj];
                stack.push((c.child, compose(&t, &c.origin)));
            }
        }
    }
    for (j, l) in joints.iter_mut().zip(&lumps) {
        j.body = l.total();
    }
    // Finite inputs can still overflow when combined (masses or offsets near 1e308).
    let tip = snap_pose(&acc);
    for j in &joints {
        let b = &j.body;
        let nums = j
            .origin
            .rot
            .iter()
            .flatten()
            .chain(&j.origin.xyz)
            .chain(&b.com);
        if !(nums
            .chain(b.inertia.iter().flatten())
            .all(|v| v.is_finite())
            && b.mass.is_finite())
        {
            let msg = format!(
                "joint '{}' of the path '{base_name}' -> '{tip_link}' in {file}: its frame or \
                 lumped mass properties overflow to a non-finite number",
                j.name
            );
            let fix = "check the URDF for absurdly large masses, inertias or origins";
            errs.push(src.file, &src.arm, msg, fix);
        }
    }
    if tip.xyz.iter().any(|v| !v.is_finite()) {
        let msg = format!("the tip frame of '{base_name}' -> '{tip_link}' overflows");
        errs.push(src.file, &src.arm, msg, "check the URDF's origins");
    }
    if !errs.is_empty() {
        return Err(errs);
    }
    let fixed = fixed.total();
    Ok(Chain { joints, tip, fixed })
}

/// World `<-` tip of `arm` at `q` (f64 forward kinematics).
pub fn tip_pose(arm: &Arm, q: &[f64]) -> Pose {
    let mut t = arm.base_pose;
    for (j, &qk) in arm.joints.iter().zip(q) {
        t = compose(&t, &j.origin);
        let motion = match j.kind {
            JointKind::Revolute => Pose {
                rot: axis_angle(j.axis, qk),
                xyz: [0.0; 3],
            },
            JointKind::Prismatic => Pose {
                rot: Pose::IDENTITY.rot,
                xyz: j.axis.map(|a| a * qk),
            },
        };
        t = compose(&t, &motion);
    }
    compose(&t, &arm.tip)
}

/// World `<-` object CM frame through `arm` at its joint positions `q`: `base * FK * grasp`.
pub fn object_pose(arm: &Arm, q: &[f64]) -> Pose {
    compose(&tip_pose(arm, q), &arm.grasp)
}

/// (position distance m, rotation angle rad) between two poses.
fn pose_distance(a: &Pose, b: &Pose) -> (f64, f64) {
    let d = [
        a.xyz[0] - b.xyz[0],
        a.xyz[1] - b.xyz[1],
        a.xyz[2] - b.xyz[2],
    ];
    (norm(d), rotation_distance(&a.rot, &b.rot))
}

/// Closure errors at `q` (arm 1's joints, then arm 2's, …): for every arm k ≥ 2, in order, the
/// (position error m, rotation error rad) between the object CM poses computed through arm 1
/// and through arm k, `world <- base * FK * grasp`.
///
/// `None` when there are fewer than two arms or `q` does not have Σ N_i entries.
pub fn closure_errors(arms: &[Arm], q: &[f64]) -> Option<Vec<(f64, f64)>> {
    let total: usize = arms.iter().map(|a| a.joints.len()).sum();
    if arms.len() < 2 || q.len() != total {
        return None;
    }
    let mut at = 0;
    let poses: Vec<Pose> = arms
        .iter()
        .map(|a| {
            let o = object_pose(a, &q[at..at + a.joints.len()]);
            at += a.joints.len();
            o
        })
        .collect();
    Some(
        poses[1..]
            .iter()
            .map(|o| pose_distance(&poses[0], o))
            .collect(),
    )
}

/// The worst closure error at `q` over the arms k ≥ 2 ([`closure_errors`]): (largest position
/// error m, largest rotation error rad); for two arms, arm 2's against arm 1's.
///
/// `(inf, inf)` when there are fewer than two arms or `q` does not have Σ N_i entries.
pub fn closure_error(arms: &[Arm], q: &[f64]) -> (f64, f64) {
    match closure_errors(arms, q) {
        Some(e) => e.iter().fold((0.0f64, 0.0f64), |(p, r), &(dp, dr)| {
            // NaN propagates (f64::max would drop it).
            let pick = |m: f64, x: f64| if x.is_nan() || x > m { x } else { m };
            (pick(p, dp), pick(r, dr))
        }),
        None => (f64::INFINITY, f64::INFINITY),
    }
}

pub(crate) fn fmt_point(p: [f64; 3]) -> String {
    format!("[{}, {}, {}]", fmt_num(p[0]), fmt_num(p[1]), fmt_num(p[2]))
}
