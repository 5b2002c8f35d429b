//! The object side of the tick (SPEC.md §2–3): from both tips to the object pose, twist and
//! closure residuals ([`ObjectKinematics`]); from the commanded object acceleration and internal
//! wrench to each arm's task acceleration and contact wrench ([`ObjectWrenches`]).
//!
//! Generated pairs override [`PairConsts::object_kinematics`] / [`PairConsts::object_wrenches`]
//! with straight-line kernels in which the distribution kind, its weights, the object's mass and
//! inertia and the grasp offsets are literals (codegen `algo/closed_chain.rs`); the functions here
//! are the generic numeric versions every other `PairConsts` gets, written from the same
//! formulas on the runtime's distribution blocks.

use super::PairConsts;
use super::distribution::{dist6, effective_r};
use super::linalg::{expand_vec, mat3, restrict_vec};
use nalgebra::{Matrix3, SVector, Vector3, Vector6};

/// Object pose, twist and closure residuals of one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectKinematics<const M: usize> {
    /// `r_i = R_tip,i · grasp_i.xyz` (tip i → object CM, world).
    pub r: [[f64; 3]; 2],
    /// Object CM position predicted by arm 1 (m).
    pub p_o: [f64; 3],
    /// Object orientation `R_o = R_tip,1 · grasp_1.rot` (row-major).
    pub rot_o: [[f64; 3]; 3],
    /// Object twist `ν_obj = Φᵀ J q̇` (task coordinates).
    pub nu_obj: SVector<f64, M>,
    /// Velocity closure residual `A q̇ = Ψᵀ J q̇`.
    pub a_qd: SVector<f64, M>,
    /// Position closure residual `p_o2 − p_o1` (m).
    pub closure_dp: [f64; 3],
    /// Rotation closure residual `vee(R_o2 R_o1ᵀ − R_o1 R_o2ᵀ)/2` (`sin θ` times the axis).
    pub closure_rot: [f64; 3],
}

impl<const M: usize> ObjectKinematics<M> {
    /// All zero (a placeholder until the tick fills it).
    pub const ZERO: Self = ObjectKinematics {
        r: [[0.0; 3]; 2],
        p_o: [0.0; 3],
        rot_o: [[0.0; 3]; 3],
        nu_obj: super::linalg::zeros(),
        a_qd: super::linalg::zeros(),
        closure_dp: [0.0; 3],
        closure_rot: [0.0; 3],
    };
}

/// Per-arm task accelerations and contact wrenches commanded by the tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectWrenches<const M: usize> {
    /// `J_i q̈_i = L_iᵀ ẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i` (task coordinates).
    pub acc: [SVector<f64, M>; 2],
    /// `f_ci = Φ_i Y + Ψ_i ε` (by arm i on the object, about tip i's origin, world).
    pub f: [SVector<f64, M>; 2],
}

/// What [`PairConsts::object_kinematics`] takes: both tips' pose and task twist.
#[derive(Clone, Copy, Debug)]
pub struct TipStates<'a, const M: usize> {
    pub p: [&'a [f64; 3]; 2],
    pub rot: [&'a [[f64; 3]; 3]; 2],
    pub twist: [&'a SVector<f64, M>; 2],
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

/// Generic [`PairConsts::object_kinematics`].
pub fn generic_object_kinematics<P: PairConsts + ?Sized, const M: usize>(
    t: &TipStates<'_, M>,
) -> ObjectKinematics<M> {
    let model = &P::MODEL;
    let g = [&model.arms[0].grasp, &model.arms[1].grasp];
    let rt = [mat3(t.rot[0]), mat3(t.rot[1])];
    let r = [rt[0] * v3(&g[0].xyz), rt[1] * v3(&g[1].xyz)];
    let p_o = v3(t.p[0]) + r[0];
    let rot_o = rt[0] * mat3(&g[0].rot);
    let p_o2 = v3(t.p[1]) + r[1];
    let rot_o2 = rt[1] * mat3(&g[1].rot);
    let d = dist6(&model.distribution, &effective_r(&r, model.planar));
    let tw = [expand_vec(t.twist[0]), expand_vec(t.twist[1])];
    let nu = d.phi[0].transpose() * tw[0] + d.phi[1].transpose() * tw[1];
    let aq = d.psi[0].transpose() * tw[0] + d.psi[1].transpose() * tw[1];
    let dr = rot_o2 * rot_o.transpose();
    ObjectKinematics {
        r: [arr3(&r[0]), arr3(&r[1])],
        p_o: arr3(&p_o),
        rot_o: rows(&rot_o),
        nu_obj: restrict_vec::<M>(&nu),
        a_qd: restrict_vec::<M>(&aq),
        closure_dp: arr3(&(p_o2 - p_o)),
        closure_rot: [
            0.5 * (dr[(2, 1)] - dr[(1, 2)]),
            0.5 * (dr[(0, 2)] - dr[(2, 0)]),
            0.5 * (dr[(1, 0)] - dr[(0, 1)]),
        ],
    }
}

/// Generic [`PairConsts::object_wrenches`].
pub fn generic_object_wrenches<P: PairConsts + ?Sized, const M: usize>(
    k: &ObjectKinematics<M>,
    xdd: &SVector<f64, M>,
    eps: &SVector<f64, M>,
    jdqd: [&SVector<f64, M>; 2],
) -> ObjectWrenches<M> {
    let model = &P::MODEL;
    let r = effective_r(&[v3(&k.r[0]), v3(&k.r[1])], model.planar);
    let d = dist6(&model.distribution, &r);
    let nu = expand_vec(&k.nu_obj);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let x = expand_vec(xdd);
    let e = expand_vec(eps);
    let rot_o = mat3(&k.rot_o);
    let k_c = rot_o * mat3(&model.object.inertia) * rot_o.transpose();
    let m = model.object.mass;
    let g = model.gravity;
    let wd = Vector3::new(x[3], x[4], x[5]);
    let ang = k_c * wd + w.cross(&(k_c * w));
    let mut y = Vector6::new(
        m * (x[0] - g[0]),
        m * (x[1] - g[1]),
        m * (x[2] - g[2]),
        ang[0],
        ang[1],
        ang[2],
    );
    if model.planar {
        y[2] = 0.0;
        y[3] = 0.0;
        y[4] = 0.0;
    }
    let arm = |i: usize| {
        let cen = w.cross(&r[i]).cross(&w);
        let acc = d.l[i].transpose() * x + Vector6::new(cen[0], cen[1], cen[2], 0.0, 0.0, 0.0)
            - expand_vec(jdqd[i]);
        let f = d.phi[i] * y + d.psi[i] * e;
        (restrict_vec::<M>(&acc), restrict_vec::<M>(&f))
    };
    let (a1, f1) = arm(0);
    let (a2, f2) = arm(1);
    ObjectWrenches {
        acc: [a1, a2],
        f: [f1, f2],
    }
}
