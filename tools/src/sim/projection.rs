//! Constraint stabilisation by projection: after each integration step, the joints of every arm
//! k ≥ 2 are moved back onto the closure (Newton on arm k's tip pose towards where arm 1's object
//! pose puts it, like the reference `solve_closure`, but fixed-size and allocation-free), then arm
//! k's joint velocities are corrected so that its tip twist is the one the object twist (from
//! arm 1) imposes: `J_k q̇_k = L_kᵀ ẋ_c` (SPEC.md §3, velocity transport). Arm 1 is left untouched.
//! For a redundant arm both corrections are the minimum-norm ones (`J_kᵀ(J_kJ_kᵀ)⁻¹`), which leave
//! its null-space motion alone.

// `!(a <= b)` is deliberate: NaN counts as not converged / not improved.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::flat::{segment, sub_mut};
use coopdyn_runtime::closed_chain::linalg::{log_so3, mat3, restrict_vec, task_rows};
use coopdyn_runtime::closed_chain::{ArmAt, ArmSet, Flat, KernelVisitor, Pair};
use coopdyn_runtime::model::Pose;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// Options of the projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionOptions {
    /// Stop when an arm's tip pose error `|e|∞` (m, rad) is below this.
    pub tol: f64,
    /// Newton iterations at most.
    pub max_iter: usize,
}

impl Default for ProjectionOptions {
    fn default() -> Self {
        ProjectionOptions {
            tol: 1e-14,
            max_iter: 8,
        }
    }
}

/// What a projection did (the worst arm).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProjectionReport {
    /// Newton iterations used (the most of any arm).
    pub iterations: usize,
    /// Tip pose error `|e|∞` before the projection.
    pub position_before: f64,
    /// Tip pose error `|e|∞` after.
    pub position_after: f64,
    /// `|J_k q̇_k − L_kᵀ ẋ_c|∞` before the velocity correction.
    pub velocity_before: f64,
    /// The Newton iteration reached `tol` for every arm.
    pub converged: bool,
    /// A linear solve failed (an arm singular) or a value was not finite; that arm's `q`, `q̇`
    /// unchanged from that point on.
    pub failed: bool,
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Minimum-norm solve `J ᵀ (J Jᵀ)⁻¹ e`.
fn min_norm<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>,
    e: &SVector<f64, M>,
) -> Option<SVector<f64, N>> {
    let ch = (j * j.transpose()).cholesky()?;
    let dq = j.transpose() * ch.solve(e);
    dq.iter().all(|x| x.is_finite()).then_some(dq)
}

/// The object as arm 1 holds it: CM pose and twist `(v_c, ω)`.
struct Object {
    p: Vector3<f64>,
    rot: Matrix3<f64>,
    v: Vector3<f64>,
    w: Vector3<f64>,
}

/// Arm 1 fixes the object ([`Object`]); every other arm is projected onto it.
struct Project<'a> {
    grasps: &'a [Pose],
    q: &'a mut [f64],
    qd: &'a mut [f64],
    opts: &'a ProjectionOptions,
    object: Option<Object>,
    rep: ProjectionReport,
}

impl<const M: usize> KernelVisitor<M> for Project<'_> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt) {
        let g = self.grasps.get(at.index).copied().unwrap_or(Pose::IDENTITY);
        let mut q_i = segment::<N>(self.q, at.joints);
        let qd_i = segment::<N>(self.qd, at.joints);
        let Some(o) = &self.object else {
            // Arm 1: the object's pose and twist.
            let (p1, r1) = A::tip_pose(&q_i);
            let r1 = mat3(&r1);
            let rr = r1 * v3(&g.xyz);
            let j = A::jacobian(&q_i);
            let t = SMatrix::<f64, 6, N>::from_fn(|r, c| j[r][c]) * SVector::from(qd_i);
            let (v1, w) = (
                Vector3::new(t[0], t[1], t[2]),
                Vector3::new(t[3], t[4], t[5]),
            );
            self.object = Some(Object {
                p: v3(&p1) + rr,
                rot: r1 * mat3(&g.rot),
                v: v1 + w.cross(&rr),
                w,
            });
            self.rep.converged = true;
            return;
        };
        let rt = o.rot * mat3(&g.rot).transpose();
        let pt = o.p - rt * v3(&g.xyz);
        let err = |q: &[f64; N]| -> SVector<f64, M> {
            let (p, r) = A::tip_pose(q);
            let dp = pt - v3(&p);
            let dr = log_so3(&(rt * mat3(&r).transpose()));
            restrict_vec::<M>(&Vector6::new(dp[0], dp[1], dp[2], dr[0], dr[1], dr[2]))
        };
        let rep = &mut self.rep;
        let mut e = err(&q_i);
        rep.position_before = rep.position_before.max(e.amax());
        let mut iterations = 0;
        let mut failed = false;
        while !(e.amax() <= self.opts.tol) && iterations < self.opts.max_iter {
            let j: SMatrix<f64, M, N> = task_rows(&A::jacobian(&q_i));
            let Some(dq) = min_norm(&j, &e) else {
                failed = true;
                break;
            };
            let trial: [f64; N] = core::array::from_fn(|i| q_i[i] + dq[i]);
            let e_new = err(&trial);
            iterations += 1;
            if !(e_new.amax() < e.amax()) {
                // Rounding floor reached (or divergence): keep the better point.
                break;
            }
            q_i = trial;
            e = e_new;
        }
        rep.iterations = rep.iterations.max(iterations);
        rep.position_after = rep.position_after.max(e.amax());
        rep.converged &= e.amax() <= self.opts.tol;
        if !failed {
            sub_mut(self.q, at.joints, N).copy_from_slice(&q_i);
        }
        if failed || !e.iter().all(|x| x.is_finite()) {
            rep.failed = true;
            return;
        }
        // Velocity: the object twist transported to this arm's tip.
        let (_, r) = A::tip_pose(&q_i);
        let rr = mat3(&r) * v3(&g.xyz);
        let v = o.v - o.w.cross(&rr);
        let w = o.w;
        let target = restrict_vec::<M>(&Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2]));
        let j: SMatrix<f64, M, N> = task_rows(&A::jacobian(&q_i));
        let ev = target - j * SVector::from(qd_i);
        rep.velocity_before = rep.velocity_before.max(ev.amax());
        match min_norm(&j, &ev) {
            Some(dqd) => {
                for (out, d) in sub_mut(self.qd, at.joints, N).iter_mut().zip(dqd.iter()) {
                    *out += d;
                }
            }
            None => rep.failed = true,
        }
    }
}

/// Project `(q, q̇)` (the arms' joints stacked) onto the closure, in place. See the module docs.
pub fn project_closure<P: Pair<M, NA>, const M: usize, const NA: usize>(
    q: &mut P::Joints,
    qd: &mut P::Joints,
    opts: &ProjectionOptions,
) -> ProjectionReport {
    let grasps: [Pose; NA] =
        core::array::from_fn(|i| P::MODEL.arms.get(i).map_or(Pose::IDENTITY, |a| a.grasp));
    let mut v = Project {
        grasps: &grasps,
        q: q.as_flat_mut(),
        qd: qd.as_flat_mut(),
        opts,
        object: None,
        rep: ProjectionReport::default(),
    };
    <P::Arms as ArmSet<M, NA>>::for_each_kernel(&mut v);
    v.rep
}
