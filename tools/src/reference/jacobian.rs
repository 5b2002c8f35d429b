//! Geometric Jacobian of the tip origin and its time derivative (Siciliano §3.1, §3.4; Craig
//! §5.8), world-aligned, rows `[v; ω]`.

use super::kinematics::{ArmFrames, forward_kinematics};
use super::util::{PLANAR_ROWS, select_entries, select_rows};
use super::{ReferenceError, check_vec};
use coopdyn_runtime::model::{ArmModel, JointKind};
use nalgebra::{DMatrix, DVector, Vector3};

/// Column `j` of the point Jacobian of world point `x` (linear part only).
fn point_column(arm: &ArmModel, f: &ArmFrames, j: usize, x: &Vector3<f64>) -> Vector3<f64> {
    match arm.joints[j].kind {
        JointKind::Revolute => f.axis[j].cross(&(x - f.pos[j])),
        JointKind::Prismatic => f.axis[j],
    }
}

/// Geometric Jacobian (6×N) of the tip origin, world-aligned (Pinocchio's LOCAL_WORLD_ALIGNED):
/// `[v_tip; ω] = J q̇`. Revolute column `[z × (p_tip − p_k); z]`, prismatic `[z; 0]`.
pub fn jacobian(arm: &ArmModel, q: &[f64]) -> Result<DMatrix<f64>, ReferenceError> {
    let f = forward_kinematics(arm, q)?;
    let n = arm.dof();
    let mut jac = DMatrix::zeros(6, n);
    for k in 0..n {
        let v = point_column(arm, &f, k, &f.tip_pos);
        let w = match arm.joints[k].kind {
            JointKind::Revolute => f.axis[k],
            JointKind::Prismatic => Vector3::zeros(),
        };
        for r in 0..3 {
            jac[(r, k)] = v[r];
            jac[(r + 3, k)] = w[r];
        }
    }
    Ok(jac)
}

/// `J̇ q̇` (6): the classical acceleration `[a_tip; α]` of the tip origin at `q̈ = 0`.
///
/// Computed column by column from the time derivative of the Jacobian (Siciliano eq. 3.1 and the
/// derivative of each column): for a revolute joint k,
/// `d/dt [z_k × (p_t − p_k); z_k] = [(ω_k × z_k) × (p_t − p_k) + z_k × (v_t − v_k); ω_k × z_k]`,
/// for a prismatic joint `[ω_k × z_k; 0]`, where `ω_k` is the angular velocity of frame k and
/// `v_t`, `v_k` are the velocities of the tip and of the joint origin.
pub fn jacobian_dot_qd(
    arm: &ArmModel,
    q: &[f64],
    qd: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let n = arm.dof();
    check_vec("qd", qd, n)?;
    let f = forward_kinematics(arm, q)?;
    // Point velocity of x, driven by joints 0..=last.
    let point_vel = |x: &Vector3<f64>, last: usize| -> Vector3<f64> {
        (0..=last).fold(Vector3::zeros(), |acc, j| {
            acc + point_column(arm, &f, j, x) * qd[j]
        })
    };
    let v_tip = if n > 0 {
        point_vel(&f.tip_pos, n - 1)
    } else {
        Vector3::zeros()
    };
    let mut out = DVector::zeros(6);
    let mut omega = Vector3::zeros();
    for (k, &qdk) in qd.iter().enumerate() {
        let z = f.axis[k];
        if arm.joints[k].kind == JointKind::Revolute {
            omega += z * qdk;
        }
        let zdot = omega.cross(&z);
        let (dv, dw) = match arm.joints[k].kind {
            JointKind::Revolute => {
                let v_k = point_vel(&f.pos[k], k);
                (
                    zdot.cross(&(f.tip_pos - f.pos[k])) + z.cross(&(v_tip - v_k)),
                    zdot,
                )
            }
            JointKind::Prismatic => (zdot, Vector3::zeros()),
        };
        for r in 0..3 {
            out[r] += dv[r] * qdk;
            out[r + 3] += dw[r] * qdk;
        }
    }
    Ok(out)
}

/// Task-space Jacobian: [`jacobian`] for spatial pairs, its rows `[v_x, v_y, ω_z]` (0, 1, 5)
/// for planar ones (SPEC.md §4).
pub fn task_jacobian(
    arm: &ArmModel,
    q: &[f64],
    planar: bool,
) -> Result<DMatrix<f64>, ReferenceError> {
    let j = jacobian(arm, q)?;
    Ok(if planar {
        select_rows(&j, &PLANAR_ROWS)
    } else {
        j
    })
}

/// Task-space `J̇ q̇`: [`jacobian_dot_qd`], or its entries 0, 1, 5 for planar pairs.
pub fn task_jacobian_dot_qd(
    arm: &ArmModel,
    q: &[f64],
    qd: &[f64],
    planar: bool,
) -> Result<DVector<f64>, ReferenceError> {
    let a = jacobian_dot_qd(arm, q, qd)?;
    Ok(if planar {
        select_entries(&a, &PLANAR_ROWS)
    } else {
        a
    })
}
