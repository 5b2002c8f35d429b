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
    let minus_g = V3::from_f64(gravity.map(|x| -x));
    let root = RootMotion {
        w: V3::zero(),
        wd: V3::zero(),
        a: kin.base.0.tr_mul(&minus_g),
    };
    newton_euler(arm, kin, &root, qd, qdd).0
}

/// The motion of a chain's root frame (`base_link`), in its own axes: angular velocity `w`,
/// angular acceleration `wd`, classical acceleration `a` of its origin minus gravity (gravity
/// enters as an upward acceleration of the root, Featherstone RBDA §5.3).
#[derive(Clone, Copy, Debug)]
pub struct RootMotion {
    pub w: V3,
    pub wd: V3,
    pub a: V3,
}

/// The motion of a moving base, in the base body frame at its origin (SPEC.md §6): the base's
/// angular velocity `w`, angular acceleration `wd` and the classical acceleration of its origin
/// minus gravity, `a = v̇_b − g` (all base axes; the runtime rotates the world quantities in).
pub type BaseMotion = RootMotion;

/// Floating-root inverse dynamics of one arm on a moving base (SPEC.md §6, S eq. 2 and 4): for the
/// base motion `base` (base axes, [`BaseMotion`]) and `q̇`, `q̈`, the joint torques `τ` and the
/// wrench `[f; n]` the base applies to the arm's moving links at the base origin, base axes (the
/// arm's share of the base equation; the links fixed to base_link are part of the base body).
/// `kin` is `kinematics::forward(arm, ..)` with the arm's `base_pose` = base body `<-` base_link.
/// The root's motion is the base's carried to base_link: `ω`, `ω̇` rotated, `a + ω̇ × t + ω × (ω
/// × t)` for the mount offset `t`.
pub fn floating_inverse_dynamics(
    arm: &Arm,
    kin: &Kinematics,
    base: &BaseMotion,
    qd: &[Expr],
    qdd: &[Expr],
) -> (Vec<Expr>, (V3, V3)) {
    let (r, t) = &kin.base;
    let a = base.a + base.wd.cross(t) + base.w.cross(&base.w.cross(t));
    let root = RootMotion {
        w: r.tr_mul(&base.w),
        wd: r.tr_mul(&base.wd),
        a: r.tr_mul(&a),
    };
    let (tau, (f, m)) = newton_euler(arm, kin, &root, qd, qdd);
    // Joint 1's frame to the base frame: `[R f; R m + p × R f]` with `(R, p)` = base <- frame 1.
    let first = &kin.frames[0];
    let fb = first.rot * f;
    (tau, (fb, first.rot * m + first.pos.cross(&fb)))
}

/// Recursive Newton–Euler from the root motion `root`: the joint torques and the wrench `[f; m]`
/// transmitted through the first joint, in joint 1's frame about its origin.
pub fn newton_euler(
    arm: &Arm,
    kin: &Kinematics,
    root: &RootMotion,
    qd: &[Expr],
    qdd: &[Expr],
) -> (Vec<Expr>, (V3, V3)) {
    let n = arm.joints.len();
    // Outward pass: twist rates in each body's own frame.
    let mut w = root.w;
    let mut wd = root.wd;
    let mut a = root.a;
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
    (tau, child.unwrap_or((V3::zero(), V3::zero())))
}
