//! Reading and validating a URDF: the whole kinematic tree of one file.
//!
//! Two readers, each doing what it is good at:
//! 1. roxmltree reads the raw text (`raw`): every number of every `<link>` and `<joint>` is
//!    checked (exactly 3 finite numbers in `xyz`/`rpy`/`axis`, finite scalars, mass ≥ 0, inertia
//!    positive semi-definite and satisfying the triangle inequality, `lower <= upper`, non-zero
//!    axes), with line numbers; then the tree structure (duplicate names, dangling parent/child,
//!    links with two parents, cycles, several roots). All problems are collected.
//! 2. urdf-rs reads the values from the kinematic/inertial part of the document (visual,
//!    collision, transmission, gazebo and any other elements are dropped before, so meshes and
//!    `package://` paths are never looked at, and cannot make the reading fail).
//!
//! Decisions: a link without `<inertial>` is massless; `mass = 0` is accepted only with an
//! all-zero inertia (a massless frame); joints of type `floating`, `planar` (and urdf-rs'
//! `spherical`) and `<mimic>` joints are read here and rejected only when they lie on an arm's
//! path (`chain`), since joints off the path are frozen at q = 0 anyway (a mimic joint off the
//! path is frozen at 0 too: its multiplier and offset are ignored). Axes are normalised; an axis
//! of zero length is an error for revolute, continuous and prismatic joints anywhere in the file.

mod raw;
mod subset;
mod tree;

use crate::chain::frames::{M3, norm, pose_xyz_rpy, snap_pose, snap_zero};
use crate::config::did_you_mean;
use crate::error::Errors;
use crate::model::Pose;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// URDF joint types (urdf-rs' set).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl JointType {
    fn parse(s: &str) -> Option<JointType> {
        Some(match s {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            "spherical" => JointType::Spherical,
            _ => return None,
        })
    }

    /// The URDF spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
            JointType::Spherical => "spherical",
        }
    }

    fn from_urdf_rs(t: &urdf_rs::JointType) -> JointType {
        match t {
            urdf_rs::JointType::Revolute => JointType::Revolute,
            urdf_rs::JointType::Continuous => JointType::Continuous,
            urdf_rs::JointType::Prismatic => JointType::Prismatic,
            urdf_rs::JointType::Fixed => JointType::Fixed,
            urdf_rs::JointType::Floating => JointType::Floating,
            urdf_rs::JointType::Planar => JointType::Planar,
            urdf_rs::JointType::Spherical => JointType::Spherical,
        }
    }
}

/// The attributes of `<limit>` that were present.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
}

/// `<inertial>` of a link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    pub mass: f64,
    /// Link frame `<-` inertial frame (the centre of mass is its origin).
    pub origin: Pose,
    /// About the centre of mass, axes of the inertial frame.
    pub inertia: M3,
}

/// One `<link>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub name: String,
    /// 1-based line of the `<link>` tag.
    pub line: u32,
    /// `None`: no `<inertial>`, a massless link.
    pub inertial: Option<Inertial>,
}

/// One `<joint>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub line: u32,
    pub kind: JointType,
    /// Link indices.
    pub parent: usize,
    pub child: usize,
    /// Parent link frame `<-` joint frame (= child link frame at q = 0), snapped.
    pub origin: Pose,
    /// Unit axis in the joint frame (`[1, 0, 0]` when absent, as URDF says).
    pub axis: [f64; 3],
    pub axis_line: u32,
    pub limit: Option<Limit>,
    pub limit_line: u32,
    /// Line of `<mimic>`, if the joint has one.
    pub mimic_line: Option<u32>,
}

impl Joint {
    /// `42: joint 'elbow'`, the element prefix for diagnostics.
    pub fn element(&self) -> String {
        format!("{}: joint '{}'", self.line, self.name)
    }
}

/// A validated URDF: one tree of links connected by joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Urdf {
    pub file: PathBuf,
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// The root link (no parent joint).
    pub root: usize,
    /// Per link: the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// Per link: the joints whose parent it is, in document order.
    pub child_joints: Vec<Vec<usize>>,
    link_index: HashMap<String, usize>,
}

impl Urdf {
    /// Index of the link called `name`.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.link_index.get(name).copied()
    }

    /// Link names close to `name` (for "did you mean").
    pub fn suggest_link(&self, name: &str) -> Option<String> {
        did_you_mean(name, self.links.iter().map(|l| l.name.as_str()))
    }

    /// All links below `link` (not including it), depth first, document order.
    pub fn descendants(&self, link: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack: Vec<usize> = self.child_joints[link].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            let c = self.joints[j].child;
            out.push(c);
            stack.extend(self.child_joints[c].iter().rev().copied());
        }
        out
    }
}

/// Line numbers from byte offsets.
pub(crate) struct Lines(Vec<usize>);

impl Lines {
    pub(crate) fn new(text: &str) -> Lines {
        let mut v = vec![0];
        v.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines(v)
    }
    /// 1-based line of byte `pos`.
    pub(crate) fn line(&self, pos: usize) -> u32 {
        self.0.partition_point(|&s| s <= pos) as u32
    }
    /// 1-based (line, column) of byte `pos` (column counted in bytes).
    pub(crate) fn line_col(&self, pos: usize) -> (u32, usize) {
        let l = self.line(pos);
        let start = self.0[(l as usize).saturating_sub(1)];
        (l, pos.saturating_sub(start) + 1)
    }
}

/// Reads and validates the URDF at `path`.
pub fn read_urdf(path: &Path) -> Result<Urdf, Errors> {
    match std::fs::read(path) {
        Ok(bytes) => match String::from_utf8(bytes) {
            Ok(text) => parse_urdf(path, &text),
            Err(e) => {
                let mut errs = Errors::default();
                let pos = e.utf8_error().valid_up_to();
                let msg = format!("is not UTF-8 text (invalid byte at offset {pos})");
                errs.push(path, "file", msg, "save the URDF as UTF-8 XML");
                Err(errs)
            }
        },
        Err(e) => {
            let mut errs = Errors::default();
            let msg = format!("cannot be read: {e}");
            errs.push(
                path,
                "file",
                msg,
                "check the path and the file's permissions",
            );
            Err(errs)
        }
    }
}

/// Validates URDF text; `file` is used in the diagnostics only.
pub fn parse_urdf(file: &Path, text: &str) -> Result<Urdf, Errors> {
    let mut ctx = raw::Ctx {
        file,
        lines: Lines::new(text),
        errs: Errors::default(),
        quat_ok: false,
    };
    if text.trim().is_empty() {
        let fix = "write a <robot> with <link> and <joint> elements, or point pair.toml at the \
                   right file";
        ctx.errs.push(file, "file", "is empty", fix);
        return Err(ctx.errs);
    }
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = match roxmltree::Document::parse_with_options(text, opts) {
        Ok(d) => d,
        Err(e) => {
            let p = e.pos();
            let element = format!("{}:{}: document", p.row, p.col);
            let msg = format!("is not well-formed XML: {e}");
            let fix = format!("fix the XML syntax near line {}, column {}", p.row, p.col);
            ctx.errs.push(file, element, msg, fix);
            return Err(ctx.errs);
        }
    };
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        let el = format!("1: <{}>", robot.tag_name().name());
        let msg = "the root element is not <robot>";
        ctx.errs.push(
            file,
            el,
            msg,
            "a URDF is a <robot> element with <link>s and <joint>s",
        );
        return Err(ctx.errs);
    }
    ctx.quat_ok = robot
        .attribute("version")
        .and_then(|v| v.trim().split_once('.'))
        .and_then(|(a, b)| Some((a.parse::<u32>().ok()?, b.parse::<u32>().ok()?)))
        .is_some_and(|v| v >= (1, 1));

    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut incomplete = false;
    for node in robot.children().filter(|n| n.is_element()) {
        let tag = node.tag_name();
        if tag.namespace().is_some_and(|ns| ns.contains("xacro")) {
            let el = format!("<xacro:{}>", tag.name());
            let msg = "is an unexpanded xacro macro".to_string();
            let fix = "run `xacro file.urdf.xacro > file.urdf` and point pair.toml at the result";
            ctx.err(node.range().start, &el, msg, fix.into());
            incomplete = true;
            continue;
        }
        match tag.name() {
            "link" => match raw::link(&mut ctx, node) {
                Some(l) => links.push((l, node)),
                None => incomplete = true,
            },
            "joint" => match raw::joint(&mut ctx, node) {
                Some(j) => joints.push((j, node)),
                None => incomplete = true,
            },
            _ => {}
        }
    }
    let structure = tree::check_structure(&mut ctx, &links, &joints, incomplete);
    let all_valid = links.iter().all(|(l, _)| l.valid) && joints.iter().all(|(j, _)| j.valid);
    let (Some(st), true, true) = (structure, all_valid, ctx.errs.is_empty()) else {
        return Err(ctx.errs);
    };

    // urdf-rs reads the values from the kinematic/inertial subset of the validated document.
    let subset = subset::kinematic_subset(robot, &links, &joints);
    let robot_rs = match urdf_rs::read_from_string(&subset) {
        Ok(r) if r.links.len() == links.len() && r.joints.len() == joints.len() => r,
        Ok(_) | Err(_) => {
            let why = urdf_rs::read_from_string(&subset)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_else(|| "it read a different number of links or joints".into());
            let msg = format!("urdf-rs could not read the validated document: {why}");
            let fix = "report this as a coopdyn bug, with the URDF";
            ctx.errs.push(file, "1: <robot>", msg, fix);
            return Err(ctx.errs);
        }
    };
    build(file, robot, links, joints, robot_rs, st, &ctx.lines)
}

fn to_pose(p: &urdf_rs::Pose, quat: Option<M3>) -> Pose {
    match quat {
        // urdf-rs turned quat_xyzw into rpy; the exact matrix from the quaternion is used instead.
        Some(rot) => snap_pose(&Pose { rot, xyz: p.xyz.0 }),
        None => pose_xyz_rpy(p.xyz.0, p.rpy.0),
    }
}

#[allow(clippy::too_many_arguments)]
fn build(
    file: &Path,
    robot: roxmltree::Node,
    raw_links: Vec<(raw::RawLink, roxmltree::Node)>,
    raw_joints: Vec<(raw::RawJoint, roxmltree::Node)>,
    rs: urdf_rs::Robot,
    st: tree::Structure,
    lines: &Lines,
) -> Result<Urdf, Errors> {
    let links: Vec<Link> = raw_links
        .iter()
        .zip(&rs.links)
        .map(|((r, _), l)| Link {
            name: r.name.clone(),
            line: lines.line(r.pos),
            inertial: r.has_inertial.then(|| {
                let i = &l.inertial.inertia;
                Inertial {
                    mass: l.inertial.mass.value,
                    origin: to_pose(&l.inertial.origin, r.inertial_quat),
                    inertia: [
                        [i.ixx, i.ixy, i.ixz],
                        [i.ixy, i.iyy, i.iyz],
                        [i.ixz, i.iyz, i.izz],
                    ],
                }
            }),
        })
        .collect();
    let mut child_joints = vec![Vec::new(); links.len()];
    let joints: Vec<Joint> = raw_joints
        .iter()
        .zip(&rs.joints)
        .enumerate()
        .map(|(k, ((r, _), j))| {
            let (parent, child) = st.ends[k];
            child_joints[parent].push(k);
            let a = j.axis.xyz.0;
            let n = norm(a);
            let axis = if n > 0.0 {
                a.map(|v| snap_zero(v / n))
            } else {
                [1.0, 0.0, 0.0]
            };
            Joint {
                name: r.name.clone(),
                line: lines.line(r.pos),
                kind: JointType::from_urdf_rs(&j.joint_type),
                parent,
                child,
                origin: to_pose(&j.origin, r.origin_quat),
                axis,
                axis_line: lines.line(r.axis_pos),
                // Values as urdf-rs read them; which attributes were present, from the raw pass.
                limit: r.limit.map(|l| Limit {
                    lower: l.lower.map(|_| j.limit.lower),
                    upper: l.upper.map(|_| j.limit.upper),
                    effort: l.effort.map(|_| j.limit.effort),
                    velocity: l.velocity.map(|_| j.limit.velocity),
                }),
                limit_line: lines.line(r.limit_pos),
                mimic_line: r.mimic_pos.map(|p| lines.line(p)),
            }
        })
        .collect();
    Ok(Urdf {
        file: file.to_path_buf(),
        name: robot.attribute("name").unwrap_or("").to_string(),
        links,
        joints,
        root: st.root,
        parent_joint: st.parent_joint,
        child_joints,
        link_index: st.link_index,
    })
}
