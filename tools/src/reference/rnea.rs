//! Recursive Newton–Euler inverse dynamics (Craig §6.5, Luh–Walker–Paul), with every vector in
//! world coordinates, plus the arm's kinetic and potential energy.

use super::kinematics::{ArmFrames, forward_kinematics};
use super::{ReferenceError, check_vec};
use coopdyn_runtime::model::{ArmModel, Inertia, JointKind};
use nalgebra::{DVector, Matrix3, Vector3};
use std::vec::Vec;

/// Mass properties of body k in world coordinates: `(m, c_world, I_about_com_world)`.
pub(crate) fn body_world(
    body: &Inertia,
    rot: &Matrix3<f64>,
    pos: &Vector3<f64>,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let c = Vector3::new(body.com[0], body.com[1], body.com[2]);
    let i = &body.inertia;
    let ib = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    (body.mass, pos + rot * c, rot * ib * rot.transpose())
}

/// Velocities and accelerations of every joint frame (outward recursion, Craig eq. 6.45–6.50 in
/// world coordinates): angular velocity, angular acceleration, classical acceleration of the
/// frame origin. `a0` is the acceleration given to the base (`−g` for the gravity trick).
struct Motion {
    w: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
    alpha: Vec<Vector3<f64>>,
    a: Vec<Vector3<f64>>,
}

fn outward(arm: &ArmModel, f: &ArmFrames, qd: &[f64], qdd: &[f64], a0: Vector3<f64>) -> Motion {
    let n = arm.dof();
    let mut m = Motion {
        w: Vec::with_capacity(n),
        v: Vec::with_capacity(n),
        alpha: Vec::with_capacity(n),
        a: Vec::with_capacity(n),
    };
    let mut w = Vector3::zeros();
    let mut v = Vector3::zeros();
    let mut alpha = Vector3::zeros();
    let mut a = a0;
    let mut p_prev = Vector3::new(
        arm.base_pose.xyz[0],
        arm.base_pose.xyz[1],
        arm.base_pose.xyz[2],
    );
    for k in 0..n {
        let z = f.axis[k];
        let d = f.pos[k] - p_prev;
        // The origin of frame k as a point of body k-1 (plus the sliding part when prismatic).
        let mut a_k = a + alpha.cross(&d) + w.cross(&w.cross(&d));
        let mut v_k = v + w.cross(&d);
        let (w_k, alpha_k) = match arm.joints[k].kind {
            JointKind::Revolute => (w + z * qd[k], alpha + z * qdd[k] + w.cross(&z) * qd[k]),
            JointKind::Prismatic => {
                a_k += w.cross(&z) * (2.0 * qd[k]) + z * qdd[k];
                v_k += z * qd[k];
                (w, alpha)
            }
        };
        w = w_k;
        v = v_k;
        alpha = alpha_k;
        a = a_k;
        p_prev = f.pos[k];
        m.w.push(w);
        m.v.push(v);
        m.alpha.push(alpha);
        m.a.push(a);
    }
    m
}

/// Inverse dynamics `τ = D(q) q̈ + C(q, q̇)` (C includes gravity), no external wrench.
///
/// `gravity` is the world-frame gravity vector (e.g. `[0, 0, −9.81]`). Outward: velocities and
/// accelerations with the base accelerated by `−g`; per body `F = m a_c`, `N = I α + ω × I ω`;
/// inward: `f_k = F_k + f_{k+1}`, `n_k = N_k + c_k × F_k + n_{k+1} + d_{k+1} × f_{k+1}` (moments
/// about the origin of frame k); `τ_k = z_k · n_k` (revolute) or `z_k · f_k` (prismatic).
pub fn rnea(
    arm: &ArmModel,
    gravity: &[f64; 3],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let n = arm.dof();
    check_vec("qd", qd, n)?;
    check_vec("qdd", qdd, n)?;
    check_vec("gravity", gravity, 3)?;
    let f = forward_kinematics(arm, q)?;
    let g = Vector3::new(gravity[0], gravity[1], gravity[2]);
    let mo = outward(arm, &f, qd, qdd, -g);
    let mut tau = DVector::zeros(n);
    let mut f_next = Vector3::zeros();
    let mut n_next = Vector3::zeros();
    let mut p_next = Vector3::zeros();
    for k in (0..n).rev() {
        let (mass, c, iw) = body_world(&arm.joints[k].body, &f.rot[k], &f.pos[k]);
        let rc = c - f.pos[k];
        let w = mo.w[k];
        let alpha = mo.alpha[k];
        let a_c = mo.a[k] + alpha.cross(&rc) + w.cross(&w.cross(&rc));
        let force = a_c * mass;
        let moment = iw * alpha + w.cross(&(iw * w));
        let d_next = p_next - f.pos[k];
        let f_k = force + f_next;
        let n_k = moment + rc.cross(&force) + n_next + d_next.cross(&f_next);
        tau[k] = match arm.joints[k].kind {
            JointKind::Revolute => f.axis[k].dot(&n_k),
            JointKind::Prismatic => f.axis[k].dot(&f_k),
        };
        f_next = f_k;
        n_next = n_k;
        p_next = f.pos[k];
    }
    Ok(tau)
}

/// `C(q, q̇)` of SPEC.md §1: Coriolis + centrifugal + gravity, i.e. `rnea(q, q̇, 0)`.
pub fn bias(
    arm: &ArmModel,
    gravity: &[f64; 3],
    q: &[f64],
    qd: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let zero = std::vec![0.0; arm.dof()];
    rnea(arm, gravity, q, qd, &zero)
}

/// Gravity torque `g(q) = rnea(q, 0, 0)`.
pub fn gravity_torque(
    arm: &ArmModel,
    gravity: &[f64; 3],
    q: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let zero = std::vec![0.0; arm.dof()];
    rnea(arm, gravity, q, &zero, &zero)
}

/// Kinetic energy `Σ ½ m |v_c|² + ½ ωᵀ I ω` of the arm's bodies, from their velocities.
pub fn kinetic_energy(arm: &ArmModel, q: &[f64], qd: &[f64]) -> Result<f64, ReferenceError> {
    let n = arm.dof();
    check_vec("qd", qd, n)?;
    let f = forward_kinematics(arm, q)?;
    let zero = std::vec![0.0; n];
    let mo = outward(arm, &f, qd, &zero, Vector3::zeros());
    let mut e = 0.0;
    for k in 0..n {
        let (mass, c, iw) = body_world(&arm.joints[k].body, &f.rot[k], &f.pos[k]);
        let v_c = mo.v[k] + mo.w[k].cross(&(c - f.pos[k]));
        e += 0.5 * mass * v_c.norm_squared() + 0.5 * mo.w[k].dot(&(iw * mo.w[k]));
    }
    Ok(e)
}

/// Potential energy `−Σ m g · c` of the arm's bodies (zero at the world origin).
pub fn potential_energy(
    arm: &ArmModel,
    gravity: &[f64; 3],
    q: &[f64],
) -> Result<f64, ReferenceError> {
    check_vec("gravity", gravity, 3)?;
    let f = forward_kinematics(arm, q)?;
    let g = Vector3::new(gravity[0], gravity[1], gravity[2]);
    Ok((0..arm.dof())
        .map(|k| {
            let (mass, c, _) = body_world(&arm.joints[k].body, &f.rot[k], &f.pos[k]);
            -mass * g.dot(&c)
        })
        .sum())
}
