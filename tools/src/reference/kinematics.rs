//! Forward kinematics of one arm (Craig ch. 3, Siciliano §2.8): world frames of every joint and of
//! the tip, straight from the joint origins and axes of the [`ArmModel`].

use super::util::{axis_angle, pose_rot, pose_xyz};
use super::{ReferenceError, check_vec};
use coopdyn_runtime::model::{ArmModel, JointKind, JointModel};
use nalgebra::{Matrix3, Vector3};
use std::vec::Vec;

/// World poses of every joint frame of an arm (after the joint motion) and of its tip.
#[derive(Clone, Debug)]
pub struct ArmFrames {
    /// World `<-` joint k frame, rotation part, k = 0..N.
    pub rot: Vec<Matrix3<f64>>,
    /// Origin of joint k frame in the world.
    pub pos: Vec<Vector3<f64>>,
    /// Unit joint axis of joint k in world coordinates (it passes through `pos[k]`).
    pub axis: Vec<Vector3<f64>>,
    /// World `<-` tip frame, rotation.
    pub tip_rot: Matrix3<f64>,
    /// Tip origin in the world.
    pub tip_pos: Vector3<f64>,
}

/// Joint transform `previous frame <- joint frame` at position `q`: the fixed origin followed by
/// the motion (rotation by `q` about the axis, or translation by `q` along it), both in the joint
/// frame.
pub fn joint_transform(j: &JointModel, q: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let r0 = pose_rot(&j.origin);
    let p0 = pose_xyz(&j.origin);
    let axis = Vector3::new(j.axis[0], j.axis[1], j.axis[2]);
    match j.kind {
        JointKind::Revolute => (r0 * axis_angle(&axis, q), p0),
        JointKind::Prismatic => (r0, p0 + r0 * axis * q),
    }
}

/// Forward kinematics: world frames of all joints and of the tip at joint positions `q`.
pub fn forward_kinematics(arm: &ArmModel, q: &[f64]) -> Result<ArmFrames, ReferenceError> {
    let n = arm.dof();
    check_vec("q", q, n)?;
    let mut rot_acc = pose_rot(&arm.base_pose);
    let mut pos_acc = pose_xyz(&arm.base_pose);
    let mut frames = ArmFrames {
        rot: Vec::with_capacity(n),
        pos: Vec::with_capacity(n),
        axis: Vec::with_capacity(n),
        tip_rot: Matrix3::identity(),
        tip_pos: Vector3::zeros(),
    };
    for (j, &qk) in arm.joints.iter().zip(q) {
        let (r, p) = joint_transform(j, qk);
        pos_acc += rot_acc * p;
        rot_acc *= r;
        let axis = Vector3::new(j.axis[0], j.axis[1], j.axis[2]);
        frames.rot.push(rot_acc);
        frames.pos.push(pos_acc);
        frames.axis.push(rot_acc * axis);
    }
    frames.tip_pos = pos_acc + rot_acc * pose_xyz(&arm.tip);
    frames.tip_rot = rot_acc * pose_rot(&arm.tip);
    Ok(frames)
}

/// Tip pose in the world: `(p, R)` with `p_world = R p_tip + p`.
pub fn tip_pose(arm: &ArmModel, q: &[f64]) -> Result<(Vector3<f64>, Matrix3<f64>), ReferenceError> {
    let f = forward_kinematics(arm, q)?;
    Ok((f.tip_pos, f.tip_rot))
}

/// Pose of the object CM frame predicted by this arm: tip pose composed with `arm.grasp`.
pub fn object_pose(
    arm: &ArmModel,
    q: &[f64],
) -> Result<(Vector3<f64>, Matrix3<f64>), ReferenceError> {
    let (p, r) = tip_pose(arm, q)?;
    Ok((p + r * pose_xyz(&arm.grasp), r * pose_rot(&arm.grasp)))
}
