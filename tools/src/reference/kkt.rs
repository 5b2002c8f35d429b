//! Independent constrained forward dynamics of the closed chain of N ≥ 2 arms and the object
//! (one KKT system), written from the arms' own equations and Newton–Euler for the object —
//! deliberately *without* `Ψ`, `Φ`, `Γ` or any of the closed-chain matrices of SPEC.md §3 and §5,
//! so that those can be tested against it.
//!
//! Unknowns `x = [q̈_1; …; q̈_N; ẍ_c; f_c1; …; f_cN]` (`ẍ_c = [v̇_c; ω̇]` of the object CM, `f_ci`
//! the wrench `[f; n]` by arm i on the object about tip i's origin, world frame). Equations
//! (in this order, see [`KktLayout`]):
//! - arm i: `D_i q̈_i + J_iᵀ f_ci = τ_i − C_i` (SPEC.md §1);
//! - object (Unseren eq. 4–5): `Λ ẍ_c − Σ_i L_i f_ci = −[−m g; ω × K_c ω]`,
//!   `Λ = blkdiag(m I, K_c)`, `K_c = R_o K_body R_oᵀ`, `R_o = R_tip,1 · grasp_1.rot`;
//! - closure of every arm at acceleration level:
//!   `J_i q̈_i − L_iᵀ ẍ_c = −J̇_i q̇_i + [(ω × r_i) × ω; 0]`
//!   (the tip acceleration of a rigid body: `a_tip = v̇_c + r_i × ω̇ + (ω × r_i) × ω`).
//!
//! **Unique wrenches for every N.** The system is square: `N_tot + k + kN` unknowns and as many
//! equations (k = 6, or 3 planar). The object's equation alone leaves `k(N − 1)` internal wrench
//! components free (`Σ L_i f_ci = Y` has the null space `Ψ`), but the arms' equations fix them:
//! each `f_ci` is what arm i must exert for its own `D_i q̈_i + C_i = τ_i − J_iᵀ f_ci` with `q̈_i`
//! tied to the object's motion by the closure. Formally, let `x` solve the homogeneous system
//! (`D_i` positive definite, `Λ` positive semidefinite). The closure rows give
//! `q̈_iᵀ J_iᵀ f_ci = ẍ_cᵀ L_i f_ci`, so the arm rows and the object row give
//! `Σ q̈_iᵀ D_i q̈_i + ẍ_cᵀ Λ ẍ_c = −ẍ_cᵀ Σ L_i f_ci + ẍ_cᵀ Σ L_i f_ci = 0`: `q̈ = 0`, then
//! `L_iᵀ ẍ_c = 0`, `ẍ_c = 0`. What is left are wrenches with `J_iᵀ f_ci = 0` for every arm and
//! `Σ L_i f_ci = 0`. So the matrix is nonsingular iff no nonzero set of contact wrenches is both
//! carried by the arms' structure and balanced on the object; in particular whenever every task
//! Jacobian `J_i` has full row rank k — non-redundant (`N_i = k`) and redundant (`N_i > k`) arms
//! alike. One arm at a kinematic singularity still leaves it nonsingular (its structural wrench
//! would have to be balanced by nothing, `L_i` is invertible); two arms whose structural wrenches
//! balance each other on the object (e.g. two stretched arms pushing along one line) make it
//! singular: that squeeze is undetermined (an error here).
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
use super::{ReferenceError, arm_offsets, check_vec, split_arms};
use coopdyn_runtime::model::PairModel;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::vec::Vec;

/// Solution of the closed-chain forward dynamics.
#[derive(Clone, Debug)]
pub struct KktSolution {
    /// Joint accelerations, arm 1's, then arm 2's, …, arm N's (N_tot).
    pub qdd: DVector<f64>,
    /// Object CM acceleration `[v̇_c; ω̇]` (6), or `[v̇_x, v̇_y, ω̇_z]` (3) for planar pairs.
    pub xdd_c: DVector<f64>,
    /// Contact wrenches `[f_c1; …; f_cN]` by the arms on the object, about the tip origins (kN).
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
    let qs = split_arms(pair, "q", q)?;
    let (_, ro) = object_pose(&pair.arms[0], qs[0])?;
    let i = &pair.object.inertia;
    let kb = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    Ok(ro * kb * ro.transpose())
}

/// Where the blocks of the KKT system of [`kkt_system`] sit (k = 6, or 3 planar).
#[derive(Clone, Debug, PartialEq)]
pub struct KktLayout {
    /// Task dimension k.
    pub dim: usize,
    /// First row (= column) of arm i's equations / joint accelerations: `[0, N_1, …, N_tot]`
    /// (N + 1 entries; arm i owns `arm[i]..arm[i + 1]`).
    pub arm: Vec<usize>,
    /// First row of the object's equation (k rows) and first column of `ẍ_c` (k): `N_tot`.
    pub object: usize,
    /// First row of arm i's closure equations (k rows) and first column of `f_ci` (k):
    /// `N_tot + k + k i`.
    pub closure: Vec<usize>,
    /// Size of the square system, `N_tot + k + kN`.
    pub size: usize,
}

/// The KKT system `A x = b` of the module docs at `q`, `q̇` (closure-consistent), `τ` (all
/// N_tot), unsolved, with the layout of its blocks.
pub fn kkt_system(
    pair: &PairModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<(DMatrix<f64>, DVector<f64>, KktLayout), ReferenceError> {
    let offs = arm_offsets(pair)?;
    let qs = split_arms(pair, "q", q)?;
    let qds = split_arms(pair, "qd", qd)?;
    let taus = split_arms(pair, "tau", tau)?;
    check_vec("pair.gravity", &pair.gravity, 3)?;
    let n_arms = pair.arms.len();
    let n_tot = offs[n_arms];
    let planar = pair.planar;
    let k = if planar { 3 } else { 6 };
    let layout = KktLayout {
        dim: k,
        arm: offs.clone(),
        object: n_tot,
        closure: (0..n_arms).map(|i| n_tot + k + k * i).collect(),
        size: n_tot + k + k * n_arms,
    };
    let size = layout.size;
    let g = Vector3::new(pair.gravity[0], pair.gravity[1], pair.gravity[2]);
    let r = grasp_vectors(pair, q)?;
    let kc = object_inertia_world(pair, q)?;
    let m = pair.object.mass;

    // Object angular velocity from arm 1's tip.
    let j1_full = jacobian(&pair.arms[0], qs[0])?;
    let tw1 = &j1_full * DVector::from_column_slice(qds[0]);
    let w = Vector3::new(tw1[3], tw1[4], tw1[5]);

    let mut a = DMatrix::<f64>::zeros(size, size);
    let mut b = DVector::<f64>::zeros(size);
    let row_obj = layout.object;
    let col_x = layout.object;

    for (i, arm) in pair.arms.iter().enumerate() {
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
        let cl = layout.closure[i];
        // Arm equations.
        a.view_mut((o, o), (ni, ni)).copy_from(&d);
        a.view_mut((o, cl), (ni, k)).copy_from(&j.transpose());
        for t in 0..ni {
            b[o + t] = taus[i][t] - c[t];
        }
        // Object: − L_i f_ci.
        a.view_mut((row_obj, cl), (k, k)).copy_from(&(-&li));
        // Closure: J_i q̈_i − L_iᵀ ẍ_c = −J̇_i q̇_i + [(ω × r_i) × ω; 0].
        a.view_mut((cl, o), (k, ni)).copy_from(&j);
        a.view_mut((cl, col_x), (k, k))
            .copy_from(&(-li.transpose()));
        for t in 0..k {
            b[cl + t] = -jdqd[t] + extra[t];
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
    Ok((a, b, layout))
}

/// Constrained forward dynamics of the closed chain: given `q`, `q̇` (closure-consistent) and
/// joint torques `τ` (all N_tot, arm by arm), solve the KKT system of [`kkt_system`] with a
/// full-pivoting LU. Errors if the system is (numerically) singular: a pivot below 1e-13 times
/// the largest (e.g. an arm at a kinematic singularity, or a massless chain).
pub fn kkt_forward_dynamics(
    pair: &PairModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<KktSolution, ReferenceError> {
    let (a, b, layout) = kkt_system(pair, q, qd, tau)?;
    let size = layout.size;
    let lu = a.full_piv_lu();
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
    let (n_tot, k) = (layout.object, layout.dim);
    Ok(KktSolution {
        qdd: x.rows(0, n_tot).into_owned(),
        xdd_c: x.rows(n_tot, k).into_owned(),
        f_c: x
            .rows(layout.closure[0], size - layout.closure[0])
            .into_owned(),
    })
}
