//! Independent constrained forward dynamics of the closed chain (one KKT system), written from
//! the arms' own equations and Newton–Euler for the object — deliberately *without* `Ψ`, `Φ`,
//! `Γ` or any of the closed-chain matrices of SPEC.md §3, so that those can be tested against it.
//!
//! Unknowns `x = [q̈_1; q̈_2; ẍ_c; f_c1; f_c2]` (`ẍ_c = [v̇_c; ω̇]` of the object CM, `f_ci` the
//! wrench `[f; n]` by arm i on the object about tip i's origin, world frame). Equations:
//! - arm i: `D_i q̈_i + J_iᵀ f_ci = τ_i − C_i` (SPEC.md §1);
//! - object (Unseren eq. 4–5): `Λ ẍ_c − L_1 f_c1 − L_2 f_c2 = −[−m g; ω × K_c ω]`,
//!   `Λ = blkdiag(m I, K_c)`, `K_c = R_o K_body R_oᵀ`, `R_o = R_tip,1 · grasp_1.rot`;
//! - closure at acceleration level: `J_i q̈_i − L_iᵀ ẍ_c = −J̇_i q̇_i + [(ω × r_i) × ω; 0]`
//!   (the tip acceleration of a rigid body: `a_tip = v̇_c + r_i × ω̇ + (ω × r_i) × ω`).
//!
//! Planar pairs (SPEC.md §4) use the task coordinates `[x, y, θ_z]`: rows 0, 1, 5 of `J`, `J̇q̇`,
//! `Λ = diag(m, m, K_c,zz)`, gravity `(g_x, g_y)`. The object angular velocity `ω` is arm 1's tip
//! angular velocity.

use super::crba::crba;
use super::distribution::{DistributionMatrices, grasp_vectors, l_block};
use super::jacobian::{jacobian, jacobian_dot_qd};
use super::kinematics::object_pose;
use super::rnea::bias;
use super::util::{PLANAR_ROWS, select_entries, select_rows};
use super::{ReferenceError, check_vec};
use coopdyn_runtime::model::PairModel;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Solution of the closed-chain forward dynamics.
#[derive(Clone, Debug)]
pub struct KktSolution {
    /// Joint accelerations, arm 1 then arm 2 (N1 + N2).
    pub qdd: DVector<f64>,
    /// Object CM acceleration `[v̇_c; ω̇]` (6), or `[v̇_x, v̇_y, ω̇_z]` (3) for planar pairs.
    pub xdd_c: DVector<f64>,
    /// Contact wrenches `[f_c1; f_c2]` by the arms on the object, about the tip origins (2k).
    pub f_c: DVector<f64>,
}

impl KktSolution {
    /// The internal wrench `ε = M f_c` for a distribution.
    pub fn eps(&self, dist: &DistributionMatrices) -> DVector<f64> {
        &dist.m * &self.f_c
    }
}

/// Object inertia about its CM in world axes, `K_c = R_o K_body R_oᵀ`, at joint positions `q`.
pub fn object_inertia_world(pair: &PairModel, q: &[f64]) -> Result<Matrix3<f64>, ReferenceError> {
    let n1 = pair.arms[0].dof();
    check_vec("q", q, n1 + pair.arms[1].dof())?;
    let (_, ro) = object_pose(&pair.arms[0], &q[..n1])?;
    let i = &pair.object.inertia;
    let kb = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    Ok(ro * kb * ro.transpose())
}

/// Constrained forward dynamics of the closed chain: given `q`, `q̇` (closure-consistent) and
/// joint torques `τ` (all N1 + N2), solve the KKT system described in the module docs with a
/// full-pivoting LU. Errors if the system is (numerically) singular.
pub fn kkt_forward_dynamics(
    pair: &PairModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<KktSolution, ReferenceError> {
    let n1 = pair.arms[0].dof();
    let n2 = pair.arms[1].dof();
    let n12 = n1 + n2;
    check_vec("q", q, n12)?;
    check_vec("qd", qd, n12)?;
    check_vec("tau", tau, n12)?;
    check_vec("pair.gravity", &pair.gravity, 3)?;
    let planar = pair.planar;
    let k = if planar { 3 } else { 6 };
    let size = n12 + 3 * k;
    let g = Vector3::new(pair.gravity[0], pair.gravity[1], pair.gravity[2]);
    let r = grasp_vectors(pair, q)?;
    let kc = object_inertia_world(pair, q)?;
    let m = pair.object.mass;

    let qs = [&q[..n1], &q[n1..]];
    let qds = [&qd[..n1], &qd[n1..]];
    let taus = [&tau[..n1], &tau[n1..]];
    let offs = [0, n1];

    // Object angular velocity from arm 1's tip.
    let j1_full = jacobian(&pair.arms[0], qs[0])?;
    let tw1 = &j1_full * DVector::from_column_slice(qds[0]);
    let w = Vector3::new(tw1[3], tw1[4], tw1[5]);

    let mut a = DMatrix::<f64>::zeros(size, size);
    let mut b = DVector::<f64>::zeros(size);
    let row_obj = n12;
    let col_x = n12;
    let col_f = [n12 + k, n12 + 2 * k];
    let row_cl = [n12 + k, n12 + 2 * k];

    for i in 0..2 {
        let arm = &pair.arms[i];
        let ni = arm.dof();
        let d = crba(arm, qs[i])?;
        let c = bias(arm, &pair.gravity, qs[i], qds[i])?;
        let j_full = jacobian(arm, qs[i])?;
        let jdqd_full = jacobian_dot_qd(arm, qs[i], qds[i])?;
        let extra = (w.cross(&r[i])).cross(&w);
        let extra6 = DVector::from_column_slice(&[extra[0], extra[1], extra[2], 0.0, 0.0, 0.0]);
        let (j, jdqd, extra) = if planar {
            (
                select_rows(&j_full, &PLANAR_ROWS),
                select_entries(&jdqd_full, &PLANAR_ROWS),
                select_entries(&extra6, &PLANAR_ROWS),
            )
        } else {
            (j_full, jdqd_full, extra6)
        };
        let li = l_block(&r[i], planar, false);
        let o = offs[i];
        // Arm equations.
        a.view_mut((o, o), (ni, ni)).copy_from(&d);
        a.view_mut((o, col_f[i]), (ni, k)).copy_from(&j.transpose());
        for t in 0..ni {
            b[o + t] = taus[i][t] - c[t];
        }
        // Object: − L_i f_ci.
        a.view_mut((row_obj, col_f[i]), (k, k)).copy_from(&(-&li));
        // Closure: J_i q̈_i − L_iᵀ ẍ_c = −J̇_i q̇_i + [(ω × r_i) × ω; 0].
        a.view_mut((row_cl[i], o), (k, ni)).copy_from(&j);
        a.view_mut((row_cl[i], col_x), (k, k))
            .copy_from(&(-li.transpose()));
        for t in 0..k {
            b[row_cl[i] + t] = -jdqd[t] + extra[t];
        }
    }
    // Object: Λ ẍ_c − Σ L_i f_ci = −[−m g; ω × K_c ω].
    let gyro = w.cross(&(kc * w));
    if planar {
        a[(row_obj, col_x)] = m;
        a[(row_obj + 1, col_x + 1)] = m;
        a[(row_obj + 2, col_x + 2)] = kc[(2, 2)];
        b[row_obj] = m * g[0];
        b[row_obj + 1] = m * g[1];
        b[row_obj + 2] = -gyro[2];
    } else {
        for t in 0..3 {
            a[(row_obj + t, col_x + t)] = m;
            b[row_obj + t] = m * g[t];
            b[row_obj + 3 + t] = -gyro[t];
        }
        a.view_mut((row_obj + 3, col_x + 3), (3, 3)).copy_from(&kc);
    }

    let lu = a.clone().full_piv_lu();
    let u = lu.u();
    let (mut umin, mut umax) = (f64::INFINITY, 0.0f64);
    for t in 0..size {
        let p = u[(t, t)].abs();
        umin = umin.min(p);
        umax = umax.max(p);
    }
    if umin.is_nan() || umax.is_nan() || umin <= 1e-13 * umax {
        return Err(ReferenceError::Singular {
            what: "closed-chain KKT matrix",
        });
    }
    let x = lu.solve(&b).ok_or(ReferenceError::Singular {
        what: "closed-chain KKT matrix",
    })?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(ReferenceError::Singular {
            what: "closed-chain KKT matrix",
        });
    }
    Ok(KktSolution {
        qdd: x.rows(0, n12).into_owned(),
        xdd_c: x.rows(col_x, k).into_owned(),
        f_c: x.rows(col_f[0], 2 * k).into_owned(),
    })
}
