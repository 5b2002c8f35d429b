//! A human-readable dump of the resolved model (`coopdyn gen --emit-model`), so URDF surprises
//! (a lumped gripper, a folded fixed joint, a flipped axis) are visible before any code is read.

use crate::model::{JointKind, Pair, Pose};
use std::fmt::Write;

fn pose(p: &Pose) -> String {
    format!("xyz {:?} rot {:?}", p.xyz, p.rot)
}

/// The dump, one block per arm (any number of arms), each with its share of `home`.
pub fn model_dump(pair: &Pair) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "pair {} ({}), gravity {:?}",
        pair.name,
        if pair.planar { "planar" } else { "spatial" },
        pair.gravity
    );
    let _ = writeln!(
        s,
        "object: mass {} kg, inertia {:?}",
        pair.object.mass, pair.object.inertia
    );
    let _ = writeln!(s, "distribution: {:?}", pair.distribution);
    let dofs: Vec<String> = pair
        .arms
        .iter()
        .map(|a| a.joints.len().to_string())
        .collect();
    let _ = writeln!(s, "{} arms ({} joints)", pair.arms.len(), dofs.join(" + "));
    let mut at = 0;
    for (i, arm) in pair.arms.iter().enumerate() {
        let _ = writeln!(
            s,
            "arm {}: {} -> {} ({}), {} joints",
            i + 1,
            arm.base_link,
            arm.tip_link,
            arm.urdf.display(),
            arm.joints.len()
        );
        let _ = writeln!(s, "  base_pose {}", pose(&arm.base_pose));
        let _ = writeln!(
            s,
            "  gravity in the base frame {:?}",
            crate::algo::rnea::gravity_in_base(pair.gravity, &arm.base_pose)
        );
        for j in &arm.joints {
            let kind = match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            };
            let _ = writeln!(
                s,
                "  joint {} ({kind}) axis {:?} limits {:?} effort {:?}",
                j.name, j.axis, j.limits, j.effort
            );
            let _ = writeln!(s, "    origin {}", pose(&j.origin));
            let _ = writeln!(
                s,
                "    body mass {} com {:?} inertia {:?}",
                j.body.mass, j.body.com, j.body.inertia
            );
        }
        let _ = writeln!(s, "  tip {}", pose(&arm.tip));
        let _ = writeln!(s, "  grasp {}", pose(&arm.grasp));
        let n = arm.joints.len();
        if let Some(h) = pair.home.as_ref().and_then(|h| h.get(at..at + n)) {
            let _ = writeln!(s, "  home {h:?}");
        }
        at += n;
    }
    if let Some(h) = &pair.home {
        let _ = writeln!(s, "home {h:?}");
    }
    s
}
