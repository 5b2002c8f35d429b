//! The object side of the tick (SPEC.md §2–3, §5): from the arms' tips to the object pose, twist
//! and closure residuals ([`ObjectKinematics`]); from the commanded object acceleration and
//! internal wrench to each arm's task acceleration and contact wrench ([`ObjectWrenches`]).
//!
//! Generated pairs override [`Pair::object_kinematics`] / [`Pair::object_wrenches`] with
//! straight-line kernels in which the distribution kind, its weights, the object's mass and
//! inertia and the grasp offsets are literals (codegen `algo/closed_chain.rs`); the functions here
//! are the generic numeric versions every other [`Pair`] gets, written from the same formulas on
//! the runtime's distribution blocks.
//!
//! Per-arm arrays hold arm `i` at index `i`; the constraint quantities (`A q̇`, closure residuals)
//! pair arm `k ≥ 1` with arm 0 and hold it at index `k`; index 0 is zero.

use super::Pair;
use super::arm_state::TipState;
use super::distribution::{dist6, effective_r};
use super::flat::task_vec;
use super::linalg::{expand_vec, mat3, restrict_vec};
use nalgebra::{Matrix3, SVector, Vector3, Vector6};

/// Object pose, twist and closure residuals of one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectKinematics<const M: usize, const NA: usize> {
    /// `r_i = R_tip,i · grasp_i.xyz` (tip i → object CM, world).
    pub r: [[f64; 3]; NA],
    /// Object CM position predicted by arm 1 (m).
    pub p_o: [f64; 3],
    /// Object orientation `R_o = R_tip,1 · grasp_1.rot` (row-major).
    pub rot_o: [[f64; 3]; 3],
    /// Object twist `ν_obj = Φᵀ J q̇` (task coordinates).
    pub nu_obj: SVector<f64, M>,
    /// Velocity closure residual `A q̇ = Ψᵀ J q̇`, block `k` (arm `k` against arm 0) at index `k`.
    pub a_qd: [SVector<f64, M>; NA],
    /// Position closure residuals `p_ok − p_o` (m), arm `k` at index `k`.
    pub closure_dp: [[f64; 3]; NA],
    /// Rotation closure residuals `vee(R_ok R_oᵀ − R_o R_okᵀ)/2` (`sin θ` times the axis).
    pub closure_rot: [[f64; 3]; NA],
}

impl<const M: usize, const NA: usize> ObjectKinematics<M, NA> {
    /// All zero (a placeholder until the tick fills it).
    pub const ZERO: Self = ObjectKinematics {
        r: [[0.0; 3]; NA],
        p_o: [0.0; 3],
        rot_o: [[0.0; 3]; 3],
        nu_obj: super::linalg::zeros(),
        a_qd: [super::linalg::zeros(); NA],
        closure_dp: [[0.0; 3]; NA],
        closure_rot: [[0.0; 3]; NA],
    };
}

/// Per-arm task accelerations and contact wrenches commanded by the tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectWrenches<const M: usize, const NA: usize> {
    /// `J_i q̈_i = L_iᵀ ẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i` (task coordinates).
    pub acc: [SVector<f64, M>; NA],
    /// `f_ci = Φ_i Y + Σ_k Ψ_ik ε_k` (by arm i on the object, about tip i's origin, world).
    pub f: [SVector<f64, M>; NA],
}

/// What [`Pair::object_kinematics`] takes: every tip's pose and task twist.
pub type TipStates<'a, const M: usize, const NA: usize> = [&'a TipState<M>; NA];

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

/// Generic [`Pair::object_kinematics`].
pub fn generic_object_kinematics<P, const M: usize, const NA: usize>(
    tips: &TipStates<'_, M, NA>,
) -> ObjectKinematics<M, NA>
where
    P: Pair<M, NA> + ?Sized,
{
    let model = &P::MODEL;
    let grasp = |i: usize| {
        model
            .arms
            .get(i)
            .map_or(crate::model::Pose::IDENTITY, |a| a.grasp)
    };
    let rt: [Matrix3<f64>; NA] = core::array::from_fn(|i| mat3(&tips[i].rot));
    let r: [Vector3<f64>; NA] = core::array::from_fn(|i| rt[i] * v3(&grasp(i).xyz));
    let p_o = v3(&tips[0].p) + r[0];
    let rot_o = rt[0] * mat3(&grasp(0).rot);
    let d = dist6(&model.distribution, &effective_r(&r, model.planar));
    let tw: [Vector6<f64>; NA] = core::array::from_fn(|i| expand_vec(&tips[i].twist));
    let mut nu = Vector6::zeros();
    for i in 0..NA {
        nu += d.phi[i].transpose() * tw[i];
    }
    let mut out = ObjectKinematics::ZERO;
    for k in 1..NA {
        let mut aq = Vector6::zeros();
        for i in 0..NA {
            aq += d.psi[i][k].transpose() * tw[i];
        }
        out.a_qd[k] = restrict_vec::<M>(&aq);
        let p_ok = v3(&tips[k].p) + r[k];
        let dr = rt[k] * mat3(&grasp(k).rot) * rot_o.transpose();
        out.closure_dp[k] = arr3(&(p_ok - p_o));
        out.closure_rot[k] = [
            0.5 * (dr[(2, 1)] - dr[(1, 2)]),
            0.5 * (dr[(0, 2)] - dr[(2, 0)]),
            0.5 * (dr[(1, 0)] - dr[(0, 1)]),
        ];
    }
    out.r = r.map(|ri| arr3(&ri));
    out.p_o = arr3(&p_o);
    out.rot_o = rows(&rot_o);
    out.nu_obj = restrict_vec::<M>(&nu);
    out
}

/// Generic [`Pair::object_wrenches`]: `eps` holds the `M(N − 1)` entries of `ε`, block `k − 1`
/// pairing arm `k` with arm 0.
pub fn generic_object_wrenches<P, const M: usize, const NA: usize>(
    k: &ObjectKinematics<M, NA>,
    xdd: &SVector<f64, M>,
    eps: &[f64],
    jdqd: [&SVector<f64, M>; NA],
) -> ObjectWrenches<M, NA>
where
    P: Pair<M, NA> + ?Sized,
{
    let model = &P::MODEL;
    let r = effective_r(&k.r.map(|ri| v3(&ri)), model.planar);
    let d = dist6(&model.distribution, &r);
    let nu = expand_vec(&k.nu_obj);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let x = expand_vec(xdd);
    let e: [Vector6<f64>; NA] =
        core::array::from_fn(|b| expand_vec(&task_vec::<M>(eps, M * b.saturating_sub(1))));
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
    let acc = core::array::from_fn(|i| {
        let cen = w.cross(&r[i]).cross(&w);
        let a = d.l[i].transpose() * x + Vector6::new(cen[0], cen[1], cen[2], 0.0, 0.0, 0.0)
            - expand_vec(jdqd[i]);
        restrict_vec::<M>(&a)
    });
    let f = core::array::from_fn(|i| {
        let mut f = d.phi[i] * y;
        for (b, eb) in e.iter().enumerate().skip(1) {
            f += d.psi[i][b] * eb;
        }
        restrict_vec::<M>(&f)
    });
    ObjectWrenches { acc, f }
}
