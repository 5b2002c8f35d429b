//! Composite-rigid-body algorithm for the joint-space inertia matrix `D(q)` (Featherstone, RBDA
//! §6.2), in body frames; and, on a moving base (SPEC.md §6), the arm's coupling with the base:
//! the momentum columns `H_bq` and the arm's composite inertia about the base origin.

use super::kinematics::Kinematics;
use super::spatial::BodyInertia;
use crate::model::{Arm, JointKind};
use crate::sym::{Expr, V3, c};

/// The composite inertia of the bodies `k..N` in joint `k`'s frame, for every `k`.
fn composites(arm: &Arm, kin: &Kinematics) -> Vec<BodyInertia> {
    let n = arm.joints.len();
    let mut composite: Vec<BodyInertia> = arm
        .joints
        .iter()
        .map(|j| BodyInertia::from_model(&j.body))
        .collect();
    for k in (0..n).rev() {
        if k + 1 < n {
            let next = &kin.frames[k + 1];
            let moved = composite[k + 1].to_parent(&next.local_rot, &next.local_pos);
            composite[k] = composite[k].add(&moved);
        }
    }
    composite
}

/// Joint `j`'s motion subspace `(v, ω)` in its own frame.
fn motion(arm: &Arm, j: usize) -> (V3, V3) {
    let axis = V3::from_f64(arm.joints[j].axis);
    match arm.joints[j].kind {
        JointKind::Revolute => (V3::zero(), axis),
        JointKind::Prismatic => (axis, V3::zero()),
    }
}

/// `D(q)` (N×N, symmetric; both triangles returned).
pub fn mass_matrix(arm: &Arm, kin: &Kinematics) -> Vec<Vec<Expr>> {
    let n = arm.joints.len();
    let mut d = vec![vec![c(0.0); n]; n];
    let composite = composites(arm, kin);
    let project = |j: usize, f: &V3, m: &V3| -> Expr {
        let (v, w) = motion(arm, j);
        f.dot(&v) + m.dot(&w)
    };
    for k in 0..n {
        let (v, w) = motion(arm, k);
        let (mut f, mut m) = composite[k].momentum(&v, &w);
        d[k][k] = project(k, &f, &m);
        for j in (0..k).rev() {
            let frame = &kin.frames[j + 1];
            let fp = frame.local_rot * f;
            m = frame.local_rot * m + frame.local_pos.cross(&fp);
            f = fp;
            let e = project(j, &f, &m);
            d[k][j] = e;
            d[j][k] = e;
        }
    }
    d
}

/// An arm's coupling with its moving base, in the base frame at the base origin (`kin` =
/// `kinematics::forward(arm, ..)` with `base_pose` = base `<-` base_link).
pub struct BaseCoupling {
    /// `H_bq` column `k` (6 each, `[p; L]`): the momentum of bodies `k..N` per unit `q̇_k`, about
    /// the base origin, base axes: the base row block of the base + arm inertia (S eq. 2, 4).
    pub momentum: Vec<[Expr; 6]>,
    /// The composite inertia of all the arm's moving bodies about the base origin (its `m` is a
    /// constant): the arm's share of the base block `H_bb`.
    pub inertia: BodyInertia,
    /// The arm's joint-space inertia `D(q)` ([`mass_matrix`], the same composites): the joint
    /// block `H_qq`, with which the moving-base law turns a base acceleration into torques.
    pub mass_matrix: Vec<Vec<Expr>>,
}

/// [`BaseCoupling`]: the composite inertias of [`mass_matrix`], each momentum taken straight
/// from joint `k`'s frame to the base, `[R p; R L + o × R p]` with `(R, o)` = base `<-` frame `k`.
pub fn base_coupling(arm: &Arm, kin: &Kinematics) -> BaseCoupling {
    let composite = composites(arm, kin);
    let momentum = (0..arm.joints.len())
        .map(|k| {
            let (v, w) = motion(arm, k);
            let (f, m) = composite[k].momentum(&v, &w);
            let frame = &kin.frames[k];
            let fb = frame.rot * f;
            let mb = frame.rot * m + frame.pos.cross(&fb);
            [fb.0[0], fb.0[1], fb.0[2], mb.0[0], mb.0[1], mb.0[2]]
        })
        .collect();
    let first = &kin.frames[0];
    BaseCoupling {
        momentum,
        inertia: composite[0].to_parent(&first.rot, &first.pos),
        mass_matrix: mass_matrix(arm, kin),
    }
}
