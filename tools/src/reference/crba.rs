//! Composite-rigid-body algorithm (Featherstone, *Rigid Body Dynamics Algorithms*, §6.2,
//! Table 6.2), with every spatial quantity expressed in world coordinates at the world origin
//! (Plücker coordinates, angular part first internally), so that all spatial transforms between
//! bodies are the identity.

use super::kinematics::forward_kinematics;
use super::rnea::body_world;
use super::util::skew;
use coopdyn_runtime::model::{ArmModel, JointKind};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};
use std::vec::Vec;

use super::ReferenceError;

/// Spatial inertia (Featherstone eq. 2.63) about the world origin of a body with mass `m`,
/// centre of mass `c` and rotational inertia `ic` about `c` (all world coordinates):
/// `[[I_c + m S(c) S(c)ᵀ, m S(c)], [m S(c)ᵀ, m 1]]`.
fn spatial_inertia(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Matrix6<f64> {
    let sc = skew(c);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(ic + sc * sc.transpose() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(sc * m));
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(sc.transpose() * m));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    out
}

/// Joint-space inertia matrix `D(q)` (N×N) by the composite-rigid-body algorithm.
///
/// Motion subspace of joint k in world Plücker coordinates: revolute `[z; p × z]`, prismatic
/// `[0; z]`. Composite inertias `I^c_k = Σ_{j ≥ k} I_j` (backward pass), then
/// `D_kk = S_kᵀ I^c_k S_k` and `D_jk = D_kj = S_jᵀ I^c_k S_k` for `j < k`.
pub fn crba(arm: &ArmModel, q: &[f64]) -> Result<DMatrix<f64>, ReferenceError> {
    let n = arm.dof();
    let f = forward_kinematics(arm, q)?;
    let s: Vec<Vector6<f64>> = (0..n)
        .map(|k| {
            let z = f.axis[k];
            let (ang, lin) = match arm.joints[k].kind {
                JointKind::Revolute => (z, f.pos[k].cross(&z)),
                JointKind::Prismatic => (Vector3::zeros(), z),
            };
            Vector6::new(ang[0], ang[1], ang[2], lin[0], lin[1], lin[2])
        })
        .collect();
    // Backward pass: composite inertias (parent of k is k-1 on a serial chain).
    let mut ic: Vec<Matrix6<f64>> = (0..n)
        .map(|k| {
            let (m, c, i) = body_world(&arm.joints[k].body, &f.rot[k], &f.pos[k]);
            spatial_inertia(m, &c, &i)
        })
        .collect();
    for k in (1..n).rev() {
        let child = ic[k];
        ic[k - 1] += child;
    }
    let mut d = DMatrix::zeros(n, n);
    for k in 0..n {
        let force = ic[k] * s[k];
        d[(k, k)] = s[k].dot(&force);
        for j in 0..k {
            let v = s[j].dot(&force);
            d[(j, k)] = v;
            d[(k, j)] = v;
        }
    }
    Ok(d)
}
