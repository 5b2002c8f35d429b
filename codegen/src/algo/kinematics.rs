//! Forward kinematics of one arm: every joint frame and the tip frame, relative to the parent
//! (for the body-frame recursions) and to the world, or to the chain's own base frame (for the
//! Jacobian and the tip pose).

use super::JointVars;
use crate::model::{Arm, JointKind, Pose};
use crate::sym::linalg::axis_rotation;
use crate::sym::{M3, V3};

/// Joint `k`'s frame.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Parent frame `<-` this frame (rotation), at the current `q`.
    pub local_rot: M3,
    /// This frame's origin in the parent frame (includes a prismatic displacement).
    pub local_pos: V3,
    /// World (or base, [`forward_from`]) `<-` this frame.
    pub rot: M3,
    /// Origin in the world (base) frame.
    pub pos: V3,
    /// Unit joint axis in world (base) coordinates.
    pub axis_world: V3,
}

/// All frames of an arm at symbolic `q`.
#[derive(Clone, Debug)]
pub struct Kinematics {
    pub base: (M3, V3),
    pub frames: Vec<Frame>,
    /// World (base) `<-` tip rotation and tip origin.
    pub tip_rot: M3,
    pub tip_pos: V3,
}

fn pose(p: &Pose) -> (M3, V3) {
    (M3::from_f64(p.rot), V3::from_f64(p.xyz))
}

/// Frames of `arm` at the joint variables `v` in the world frame (the arm's `base_pose` is the
/// base; SPEC.md §1: joint origin, then the joint's motion; revolute joints use `v.sin`, `v.cos`,
/// prismatic ones `v.q`).
pub fn forward(arm: &Arm, v: &JointVars) -> Kinematics {
    forward_from(arm, &arm.base_pose, v)
}

/// As [`forward`], with `base` (frame `<-` base_link) in place of the arm's mount: with
/// `Pose::IDENTITY` every frame is expressed in the chain's own base frame (`base_link`), which is
/// what arms with the same chain share (`emit::chain`).
pub fn forward_from(arm: &Arm, base: &Pose, v: &JointVars) -> Kinematics {
    let base = pose(base);
    let (mut rot, mut pos) = base;
    let mut frames = Vec::with_capacity(arm.joints.len());
    for (k, joint) in arm.joints.iter().enumerate() {
        let (origin_rot, origin_pos) = pose(&joint.origin);
        let axis = V3::from_f64(joint.axis);
        let (local_rot, local_pos) = match joint.kind {
            JointKind::Revolute => (
                origin_rot * axis_rotation(joint.axis, v.sin[k], v.cos[k]),
                origin_pos,
            ),
            JointKind::Prismatic => (origin_rot, origin_pos + origin_rot * axis.scale(v.q[k])),
        };
        pos = pos + rot * local_pos;
        rot = rot * local_rot;
        let axis_world = rot * axis;
        frames.push(Frame {
            local_rot,
            local_pos,
            rot,
            pos,
            axis_world,
        });
    }
    let (tip_rot_local, tip_pos_local) = pose(&arm.tip);
    let tip_pos = pos + rot * tip_pos_local;
    let tip_rot = rot * tip_rot_local;
    Kinematics {
        base,
        frames,
        tip_rot,
        tip_pos,
    }
}
