//! Closure-consistent random states of a pair on a moving base. All arms ride the same base, so
//! the closure does not depend on the base pose: the chain is closed in the base frame (by
//! [`random_closed_state`], which reads `base_pose` as the mount, i.e. the base at the identity),
//! then the base is placed at a random pose; velocities solve the closure for a random base twist
//! and object twist: `J_i q̇_i = L_iᵀ ẋ_c − X_i v_b` (plus a random null-space part for redundant
//! arms).

use super::super::closure::{SampleOptions, random_closed_state};
use super::super::distribution::l_block;
use super::super::util::{pinv, pose_xyz, rpy_to_rot};
use super::super::{ReferenceError, split_arms};
use super::tree::tip_on_base;
use super::{BaseState, task_dim};
use coopdyn_runtime::model::PairModel;
use nalgebra::{DMatrix, DVector};
use std::vec::Vec;

/// Options of [`random_moving_state`].
#[derive(Clone, Debug)]
pub struct MovingSampleOptions {
    /// Options of the closure in the base frame (joint perturbation, object twist scale
    /// `twist_scale`, null-space scale, conditioning limit, attempts).
    pub closure: SampleOptions,
    /// Half-width of the uniform random base position entries (m; planar: x, y only).
    pub base_offset: f64,
    /// Half-width of the uniform random base twist entries (0: the base at rest, e.g. for a
    /// `Fixed` base).
    pub base_twist_scale: f64,
}

impl Default for MovingSampleOptions {
    fn default() -> Self {
        MovingSampleOptions {
            closure: SampleOptions::default(),
            base_offset: 1.0,
            base_twist_scale: 0.5,
        }
    }
}

/// A closure-consistent state on a moving base.
#[derive(Clone, Debug)]
pub struct MovingState {
    pub base: BaseState,
    /// Joint positions (N_tot).
    pub q: DVector<f64>,
    /// Joint velocities with `X_i v_b + J_i q̇_i = L_iᵀ ν` for every arm (N_tot).
    pub qd: DVector<f64>,
    /// Object twist `[v_c; ω]` at the CM, world (k).
    pub nu: DVector<f64>,
}

/// Draw a closure-consistent state: `q` from [`random_closed_state`] (closure in the base frame),
/// a random base pose (spatial: position in `[−s, s]³`, any orientation from random rpy; planar:
/// `[x, y, 0]`, `Rz(θ)`), a random base twist (planar: `[v_x, v_y, ω_z]`) and object twist `ν`
/// (`opts.closure.twist_scale`), and per arm `q̇_i = J_i⁺ (L_iᵀ ν − X_i v_b) + (I − J_i⁺ J_i) z_i`.
/// Retried (up to `opts.closure.attempts` times) when an arm's Jacobian is conditioned worse than
/// `opts.closure.max_condition` or the twist is not reproduced.
pub fn random_moving_state(
    pair: &PairModel,
    rng: &mut impl FnMut() -> f64,
    opts: &MovingSampleOptions,
) -> Result<MovingState, ReferenceError> {
    let k = task_dim(pair);
    let mut last = ReferenceError::ClosureFailed {
        residual: f64::INFINITY,
    };
    for _ in 0..opts.closure.attempts.max(1) {
        let cs = random_closed_state(pair, rng, &opts.closure)?;
        let mut sym = |s: f64| (2.0 * rng() - 1.0) * s;
        let (so, st) = (opts.base_offset, opts.base_twist_scale);
        let base = if pair.planar {
            BaseState::planar(
                sym(so),
                sym(so),
                sym(std::f64::consts::PI),
                [sym(st), sym(st), sym(st)],
            )
        } else {
            let pi = std::f64::consts::PI;
            let r = rpy_to_rot(sym(pi), sym(0.5 * pi), sym(pi));
            let mut rot = [[0.0; 3]; 3];
            for (i, row) in rot.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    *e = r[(i, j)];
                }
            }
            BaseState {
                p: [sym(so), sym(so), sym(so)],
                rot,
                twist: [sym(st), sym(st), sym(st), sym(st), sym(st), sym(st)],
            }
        };
        let nu = DVector::from_fn(k, |_, _| sym(opts.closure.twist_scale));
        match velocities(pair, &base, cs.q.as_slice(), &nu, &mut sym, &opts.closure) {
            Ok(qd) => {
                return Ok(MovingState {
                    base,
                    q: cs.q,
                    qd,
                    nu,
                });
            }
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// `q̇` realising object twist `nu` on base `base` (see [`random_moving_state`]).
fn velocities(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    nu: &DVector<f64>,
    rnd: &mut dyn FnMut(f64) -> f64,
    opts: &SampleOptions,
) -> Result<DVector<f64>, ReferenceError> {
    let qs = split_arms(pair, "q", q)?;
    let k = task_dim(pair);
    let vb_task = DVector::from_iterator(
        k,
        super::task_entries(pair.planar)
            .iter()
            .map(|&r| base.twist[r]),
    );
    let mut qd = Vec::with_capacity(q.len());
    for (i, qi) in qs.into_iter().enumerate() {
        let n = qi.len();
        let tip = tip_on_base(pair, i, base, qi, &std::vec![0.0; n])?;
        let (j, x, _) = tip.task(pair.planar);
        let ri = tip.rot * pose_xyz(&pair.arms[i].grasp);
        let target = l_block(&ri, pair.planar, false).transpose() * nu - x * &vb_task;
        let sv = j.clone().singular_values();
        let mut sorted: Vec<f64> = sv.iter().cloned().collect();
        sorted.sort_by(|a, b| b.total_cmp(a));
        let smax = sorted.first().copied().unwrap_or(0.0);
        let smin = sorted.get(k.saturating_sub(1)).copied().unwrap_or(0.0);
        if smin.is_nan() || smax.is_nan() || smin * opts.max_condition < smax {
            return Err(ReferenceError::Singular {
                what: "J_i (condition number above SampleOptions::max_condition)",
            });
        }
        let jp = pinv(&j).ok_or(ReferenceError::Singular { what: "J_i (SVD)" })?;
        let z = DVector::from_fn(n, |_, _| rnd(opts.null_scale));
        let qdi = &jp * &target + (DMatrix::identity(n, n) - &jp * &j) * z;
        let miss = (&j * &qdi - &target).amax();
        if miss.is_nan() || miss > 1e-10 * (1.0 + target.amax()) {
            return Err(ReferenceError::Singular {
                what: "J_i (twist not reachable)",
            });
        }
        qd.extend(qdi.iter());
    }
    Ok(DVector::from_vec(qd))
}
