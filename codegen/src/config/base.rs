//! `[base]` (SPEC.md §6): the platform the arms are mounted on, welded to the world (`fixed`) or
//! free (`free_floating`, `free_flying`).
//!
//! Checks: `kind` is one of the three (with a "did you mean"); a moving base needs a finite
//! `mass > 0` and an `inertia` that is a valid inertia tensor about its CM; a `fixed` base may
//! leave both out (what is given is still checked); `pose` entries are finite; a planar pair's
//! base moves in the plane, so its `pose` has `z = 0` and no roll or pitch.
//!
//! A `fixed` base is folded into the arms' mounts here (`pose ∘ base_pose`): the pair is then an
//! ordinary fixed pair and [`PairConfig::base`](super::PairConfig) is `None`.

use super::{InertiaToml, PoseToml, did_you_mean};
use crate::chain::frames::{compose, inertia_problem, pose_xyz_rpy};
use crate::model::{BaseKind, Inertia, Pose};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BaseToml {
    kind: String,
    mass: Option<f64>,
    inertia: Option<InertiaToml>,
    pose: Option<PoseToml>,
}

/// A moving `[base]`, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseConfig {
    pub kind: BaseKind,
    /// Mass and inertia about the base CM, base frame (`com` = 0).
    pub body: Inertia,
    /// World `<-` base at `home`.
    pub pose: Pose,
}

const KINDS: [&str; 3] = ["fixed", "free_floating", "free_flying"];

/// Checks `[base]`; `bad(key, message, fix)` reports a problem at `base.<key>`. Returns the base
/// pose for a `fixed` base (to fold into the mounts) or the moving base.
pub(super) fn base(
    b: &BaseToml,
    planar: bool,
    bad: &mut dyn FnMut(&str, String, &str),
) -> Result<(Pose, Option<BaseConfig>), ()> {
    let kind = match b.kind.as_str() {
        "fixed" => BaseKind::Fixed,
        "free_floating" => BaseKind::FreeFloating,
        "free_flying" => BaseKind::FreeFlying,
        other => {
            let fix = match did_you_mean(other, KINDS.iter().copied()) {
                Some(s) => format!("did you mean '{s}'? (one of {})", KINDS.join(" | ")),
                None => format!("use one of {}", KINDS.join(" | ")),
            };
            bad("base.kind", format!("unknown base kind '{other}'"), &fix);
            return Err(());
        }
    };
    let moving = kind != BaseKind::Fixed;
    let mut ok = true;
    let mass = match b.mass {
        Some(m) if m.is_finite() && m > 0.0 => m,
        Some(m) => {
            let msg = format!("base mass {m} is not positive");
            bad("base.mass", msg, "give the base body's mass in kg (> 0)");
            ok = false;
            0.0
        }
        None if moving => {
            let msg = format!("a '{}' base needs its mass", kind.name());
            let fix = "add mass = <kg> (> 0) to [base]; only kind = \"fixed\" may leave it out";
            bad("base", msg, fix);
            ok = false;
            0.0
        }
        None => 0.0,
    };
    let mut inertia = [[0.0; 3]; 3];
    match &b.inertia {
        Some(i) => {
            inertia = [
                [i.ixx, i.ixy, i.ixz],
                [i.ixy, i.iyy, i.iyz],
                [i.ixz, i.iyz, i.izz],
            ];
            let fix = "give the base body's inertia about its CM, base frame \
                       (ixx + iyy >= izz etc.)";
            if inertia.iter().flatten().any(|v| !v.is_finite()) {
                bad("base.inertia", "inertia has a non-finite entry".into(), fix);
                ok = false;
            } else if let Some(problem) = inertia_problem(&inertia) {
                bad("base.inertia", problem, fix);
                ok = false;
            } else if moving && planar && !(inertia[2][2] > 0.0) {
                let msg = "izz is not positive: the base of a planar pair turns about z".into();
                bad("base.inertia", msg, fix);
                ok = false;
            }
        }
        None if moving => {
            let msg = format!("a '{}' base needs its inertia", kind.name());
            let fix = "add inertia = { ixx = .., iyy = .., izz = .., ixy = .., ixz = .., iyz = .. } \
                       (about the base CM, base frame) to [base]";
            bad("base", msg, fix);
            ok = false;
        }
        None => {}
    }
    let pose = match &b.pose {
        None => Pose::IDENTITY,
        Some(p) => {
            if p.xyz.iter().chain(&p.rpy).any(|v| !v.is_finite()) {
                let msg = "pose has a non-finite entry".into();
                bad("base.pose", msg, "give finite numbers (m, rad)");
                ok = false;
            } else if planar && moving && (p.xyz[2] != 0.0 || p.rpy[0] != 0.0 || p.rpy[1] != 0.0) {
                let msg = format!(
                    "the base of a planar pair moves in the plane, but pose has z = {}, roll = {}, \
                     pitch = {}",
                    p.xyz[2], p.rpy[0], p.rpy[1]
                );
                let fix = "give pose = { xyz = [x, y, 0], rpy = [0, 0, yaw] }";
                bad("base.pose", msg, fix);
                ok = false;
            }
            pose_xyz_rpy(p.xyz, p.rpy)
        }
    };
    if !ok {
        return Err(());
    }
    let body = Inertia {
        mass,
        com: [0.0; 3],
        inertia,
    };
    Ok(match kind {
        BaseKind::Fixed => (pose, None),
        _ => (Pose::IDENTITY, Some(BaseConfig { kind, body, pose })),
    })
}

/// An arm's mount on a `fixed` base: `world <- base_link = pose ∘ (base <- base_link)`.
pub(super) fn welded(pose: &Pose, mount: &Pose) -> Pose {
    if *pose == Pose::IDENTITY {
        *mount
    } else {
        compose(pose, mount)
    }
}
