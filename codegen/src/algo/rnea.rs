//! Recursive Newton–Euler inverse dynamics in body frames (Featherstone, RBDA §5.3; Craig §6.5),
//! gravity entering as a base acceleration: `τ = D(q) q̈ + C(q, q̇)` (SPEC.md §1, U eq. 2, no
//! contact wrench).

use super::kinematics::Kinematics;
use super::spatial::BodyInertia;
use crate::model::{Arm, JointKind, Pose};
use crate::sym::{Expr, V3};

/// Gravity in an arm's base frame, `g_base = R_mountᵀ g` for the mount `world <- base_link`
/// (SPEC.md §1): what [`inverse_dynamics`] takes with kinematics in the base frame
/// (`kinematics::forward_from(arm, &Pose::IDENTITY, ..)`). The same numbers as `kin.base.0ᵀ g`
/// folded from the world-frame kinematics (the products of the structural zeros are zeros).
pub fn gravity_in_base(gravity: [f64; 3], mount: &Pose) -> [f64; 3] {
    let r = &mount.rot;
    core::array::from_fn(|j| {
        let g = r[0][j] * gravity[0] + r[1][j] * gravity[1] + r[2][j] * gravity[2];
        if g == 0.0 { 0.0 } else { g } // no -0.0 in the docs
    })
}

/// `τ(q, q̇, q̈)` for gravity `g`, expressed in the frame `kin` is in (world for
/// `kinematics::forward`, the base frame for `forward_from(arm, &Pose::IDENTITY, ..)` with
/// [`gravity_in_base`]). Pass literal zeros for `q̇` or `q̈` to get the specialised kernels (`C` is
/// `q̈ = 0`); the zeros fold away while the formulas are built.
pub fn inverse_dynamics(
    arm: &Arm,
    kin: &Kinematics,
    gravity: [f64; 3],
    qd: &[Expr],
    qdd: &[Expr],
) -> Vec<Expr> {
    let n = arm.joints.len();
    // Outward pass: twist rates in each body's own frame.
    let minus_g = V3::from_f64(gravity.map(|x| -x));
    let mut w = V3::zero();
    let mut wd = V3::zero();
    let mut a = kin.base.0.tr_mul(&minus_g);
    let mut forces = Vec::with_capacity(n);
    let mut axes = Vec::with_capacity(n);
    for k in 0..n {
        let joint = &arm.joints[k];
        let f = &kin.frames[k];
        let p = f.local_pos;
        let axis = V3::from_f64(joint.axis);
        let a_parent = a + wd.cross(&p) + w.cross(&w.cross(&p));
        a = f.local_rot.tr_mul(&a_parent);
        w = f.local_rot.tr_mul(&w);
        wd = f.local_rot.tr_mul(&wd);
        match joint.kind {
            JointKind::Revolute => {
                let aq = axis.scale(qd[k]);
                wd = wd + axis.scale(qdd[k]) + w.cross(&aq);
                w = w + aq;
            }
            JointKind::Prismatic => {
                let aq = axis.scale(qd[k]);
                let cor = w.cross(&aq);
                a = a + axis.scale(qdd[k]) + cor + cor;
            }
        }
        let body = BodyInertia::from_model(&joint.body);
        // Net spatial force on the body: d/dt of its momentum, `[m a + ω̇ × h + ω × (ω × h);
        // I_o ω̇ + ω × I_o ω + h × a]`.
        let force = a.scale(body.m) + wd.cross(&body.h) + w.cross(&w.cross(&body.h));
        let moment = body.io * wd + w.cross(&(body.io * w)) + body.h.cross(&a);
        forces.push((force, moment));
        axes.push(axis);
    }
    // Inward pass: accumulate the forces transmitted through each joint, project on its axis.
    let mut tau = vec![crate::sym::c(0.0); n];
    let mut child: Option<(V3, V3)> = None;
    for k in (0..n).rev() {
        let (mut f, mut m) = forces[k];
        if let Some((fc, mc)) = child {
            let next = &kin.frames[k + 1];
            let fp = next.local_rot * fc;
            f = f + fp;
            m = m + next.local_rot * mc + next.local_pos.cross(&fp);
        }
        tau[k] = match arm.joints[k].kind {
            JointKind::Revolute => m.dot(&axes[k]),
            JointKind::Prismatic => f.dot(&axes[k]),
        };
        child = Some((f, m));
    }
    tau
}
