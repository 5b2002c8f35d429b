//! Closure of the chain through the held object, and a generator of closure-consistent random
//! states, for N ≥ 2 arms: positions by Newton / damped-least-squares inverse kinematics of every
//! arm k ≥ 2 towards arm 1's object pose, velocities from a random object twist.

use super::distribution::{grasp_vectors, l_block};
use super::jacobian::task_jacobian;
use super::kinematics::{object_pose, tip_pose};
use super::util::{PLANAR_ROWS, log_so3, pinv, pose_rot, pose_xyz};
use super::{ReferenceError, arm_offsets, check_vec, split_arms};
use coopdyn_runtime::model::PairModel;
use nalgebra::{DMatrix, DVector, Vector3};
use std::vec::Vec;

/// A tiny xorshift64* generator, so that the runtime needs no `rand` dependency.
#[derive(Clone, Debug)]
pub struct XorShift64 {
    state: u64,
}

impl XorShift64 {
    /// New generator; a zero seed is replaced by a fixed non-zero constant.
    pub fn new(seed: u64) -> Self {
        XorShift64 {
            state: if seed == 0 {
                0x9E37_79B9_7F4A_7C15
            } else {
                seed
            },
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.state;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.state = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// Closure error of one arm k ≥ 2 against arm 1: `(dp, dr)`, position and rotation (world).
pub type ArmClosureError = (Vector3<f64>, Vector3<f64>);

/// Closure error at joint positions `q` (arm 1's joints, then arm 2's, …): for every arm k ≥ 2,
/// the object CM pose predicted by arm k relative to the one predicted by arm 1,
/// `(p_ok − p_o1, log(R_ok R_o1ᵀ))`, world frame. Entry `k − 2` of the result belongs to arm k
/// (N − 1 entries; for two arms the single entry is the two-arm closure error).
pub fn closure_error(pair: &PairModel, q: &[f64]) -> Result<Vec<ArmClosureError>, ReferenceError> {
    let qs = split_arms(pair, "q", q)?;
    let (p1, r1) = object_pose(&pair.arms[0], qs[0])?;
    let mut out = Vec::with_capacity(qs.len() - 1);
    for (arm, qk) in pair.arms.iter().zip(&qs).skip(1) {
        let (pk, rk) = object_pose(arm, qk)?;
        out.push((pk - p1, log_so3(&(rk * r1.transpose()))));
    }
    Ok(out)
}

/// The worst closure error over the arms k ≥ 2 (max-abs of [`closure_error`]) in task
/// coordinates: all six components, or `(p_x, p_y, θ_z)` for planar pairs.
pub fn closure_residual(pair: &PairModel, q: &[f64]) -> Result<f64, ReferenceError> {
    let mut res = 0.0f64;
    for (dp, dr) in closure_error(pair, q)? {
        let e = if pair.planar {
            dp[0].abs().max(dp[1].abs()).max(dr[2].abs())
        } else {
            dp.amax().max(dr.amax())
        };
        // NaN propagates (max would drop it).
        res = if e.is_nan() { f64::NAN } else { res.max(e) };
    }
    Ok(res)
}

/// Tip-k pose error `[p_target − p; log(R_target Rᵀ)]` (6), target = where arm k's tip must be
/// for its object pose to coincide with arm 1's (at arm 1's joints `q1`).
fn tip_error(
    pair: &PairModel,
    q1: &[f64],
    k: usize,
    qk: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let (po, ro) = object_pose(&pair.arms[0], q1)?;
    let gk = &pair.arms[k].grasp;
    let rt = ro * pose_rot(gk).transpose();
    let pt = po - rt * pose_xyz(gk);
    let (pk, rk) = tip_pose(&pair.arms[k], qk)?;
    let dp = pt - pk;
    let dr = log_so3(&(rt * rk.transpose()));
    Ok(DVector::from_column_slice(&[
        dp[0], dp[1], dp[2], dr[0], dr[1], dr[2],
    ]))
}

fn task_entries(e: &DVector<f64>, planar: bool) -> DVector<f64> {
    if planar {
        DVector::from_fn(3, |i, _| e[PLANAR_ROWS[i]])
    } else {
        e.clone()
    }
}

/// Options of the closure solver and of [`random_closed_state`].
#[derive(Clone, Debug)]
pub struct SampleOptions {
    /// Half-width of the uniform perturbation of arm 1's joints (rad or m).
    pub joint_perturbation: f64,
    /// Half-width of the uniform random object twist entries.
    pub twist_scale: f64,
    /// Half-width of the uniform random null-space velocity (redundant arms only).
    pub null_scale: f64,
    /// Required closure error (position in m, rotation in rad), task coordinates.
    pub tol: f64,
    /// Newton iterations per attempt (per arm).
    pub max_iter: usize,
    /// Attempts (each with a new perturbation, halved every time) before giving up.
    pub attempts: usize,
    /// Reject (and retry) states where an arm's task Jacobian has a condition number (largest
    /// over smallest non-trivial singular value, the first `k` of them) above this: near
    /// singularities joint velocities blow up and comparisons lose their meaning.
    pub max_condition: f64,
}

impl Default for SampleOptions {
    fn default() -> Self {
        SampleOptions {
            joint_perturbation: 0.3,
            twist_scale: 1.0,
            null_scale: 0.5,
            tol: 1e-12,
            max_iter: 200,
            attempts: 8,
            max_condition: 100.0,
        }
    }
}

/// Newton / damped-least-squares iterations on arm k's joints `qk` (in place) towards the tip
/// pose that makes its object pose coincide with arm 1's (at `q1`).
fn close_arm(
    pair: &PairModel,
    q1: &[f64],
    k: usize,
    qk: &mut Vec<f64>,
    opts: &SampleOptions,
) -> Result<(), ReferenceError> {
    let dim = if pair.planar { 3 } else { 6 };
    let mut e = task_entries(&tip_error(pair, q1, k, qk)?, pair.planar);
    let mut err = e.amax();
    // Give up early when the error stagnates (target out of reach, local minimum).
    let (mut best, mut best_iter) = (err, 0usize);
    for iter in 0..opts.max_iter {
        if !err.is_finite() || err <= opts.tol * 1e-3 {
            break;
        }
        if err < 0.9 * best {
            (best, best_iter) = (err, iter);
        } else if iter - best_iter > 15 {
            break;
        }
        let j = task_jacobian(&pair.arms[k], qk, pair.planar)?;
        // Damping vanishes with the error: Levenberg–Marquardt-like, quadratic near the solution.
        let lambda2 = (1e-2 * e.norm()).powi(2).min(1e-2);
        let a = &j * j.transpose() + DMatrix::identity(dim, dim) * lambda2;
        let y = match a.lu().solve(&e) {
            Some(y) => y,
            None => break,
        };
        let mut dq = j.transpose() * y;
        let norm = dq.norm();
        if !norm.is_finite() {
            break;
        }
        if norm > 0.5 {
            dq *= 0.5 / norm;
        }
        let mut trial = qk.clone();
        for (qi, d) in trial.iter_mut().zip(dq.iter()) {
            *qi += d;
        }
        let e_new = task_entries(&tip_error(pair, q1, k, &trial)?, pair.planar);
        let err_new = e_new.amax();
        // Below the tolerance, stop as soon as rounding stops the progress.
        if err <= opts.tol && (err_new.is_nan() || err_new >= 0.5 * err) {
            if err_new < err {
                *qk = trial;
            }
            break;
        }
        *qk = trial;
        e = e_new;
        err = err_new;
    }
    Ok(())
}

/// Close the chain: keep arm 1's joints of `q` and move every other arm's (from their values in
/// `q`, each arm on its own joints, independently) by Newton steps with damped least squares
/// until its object pose coincides with arm 1's (task coordinates: the 6 spatial ones, or
/// `[x, y, θ_z]` for planar pairs) to `opts.tol`. Returns the closed `q`; errors with
/// [`ReferenceError::ClosureFailed`] (the worst remaining error) when an arm does not get there.
pub fn solve_closure(
    pair: &PairModel,
    q: &[f64],
    opts: &SampleOptions,
) -> Result<DVector<f64>, ReferenceError> {
    let offs = arm_offsets(pair)?;
    check_vec("q", q, offs[offs.len() - 1])?;
    let q1 = &q[..offs[1]];
    let mut out: Vec<f64> = q1.to_vec();
    for k in 1..pair.arms.len() {
        let mut qk = q[offs[k]..offs[k + 1]].to_vec();
        close_arm(pair, q1, k, &mut qk, opts)?;
        out.extend(qk);
    }
    // Verify with the independent definition of the closure error.
    let res = closure_residual(pair, &out)?;
    if res.is_finite() && res <= opts.tol {
        Ok(DVector::from_vec(out))
    } else {
        Err(ReferenceError::ClosureFailed { residual: res })
    }
}

/// A closure-consistent state of the pair.
#[derive(Clone, Debug)]
pub struct ClosedState {
    /// Joint positions, arm 1's, then arm 2's, …, arm N's (N_tot).
    pub q: DVector<f64>,
    /// Joint velocities with `J_i q̇_i = L_iᵀ ν` for every arm (N_tot).
    pub qd: DVector<f64>,
    /// Object twist `[v_c; ω]` at the CM (6), or `[v_x, v_y, ω_z]` for planar pairs (3).
    pub nu: DVector<f64>,
}

/// Draw a closure-consistent random state.
///
/// `rng` yields uniform numbers in `[0, 1)` (e.g. `|| xs.next_f64()` with an [`XorShift64`]).
/// Start from `pair.home` (or `q = 0` when the pair has none), perturb arm 1's joints by up to
/// `opts.joint_perturbation`, close the chain with [`solve_closure`] (every arm k ≥ 2); then draw
/// an object twist `ν` and set, arm by arm, `q̇_i = J_i⁺ L_iᵀ ν + (I − J_i⁺ J_i) z_i` with a random
/// `z_i` (the null-space part is zero unless arm i is redundant). Each failure (no convergence,
/// an arm's Jacobian conditioned worse than `opts.max_condition`) is retried with a new, halved
/// perturbation, up to `opts.attempts` times.
pub fn random_closed_state(
    pair: &PairModel,
    rng: &mut impl FnMut() -> f64,
    opts: &SampleOptions,
) -> Result<ClosedState, ReferenceError> {
    let offs = arm_offsets(pair)?;
    let n_tot = offs[offs.len() - 1];
    let start: Vec<f64> = match pair.home {
        Some(h) => {
            check_vec("pair.home", h, n_tot)?;
            h.to_vec()
        }
        None => std::vec![0.0; n_tot],
    };
    let sym = |rng: &mut dyn FnMut() -> f64, s: f64| (2.0 * rng() - 1.0) * s;
    let mut last = ReferenceError::ClosureFailed {
        residual: f64::INFINITY,
    };
    let mut scale = opts.joint_perturbation;
    for _ in 0..opts.attempts.max(1) {
        let mut q = start.clone();
        for qi in q[..offs[1]].iter_mut() {
            *qi += sym(rng, scale);
        }
        scale *= 0.5;
        let q = match solve_closure(pair, &q, opts) {
            Ok(q) => q,
            Err(e) => {
                last = e;
                continue;
            }
        };
        let k = if pair.planar { 3 } else { 6 };
        let nu = DVector::from_fn(k, |_, _| sym(rng, opts.twist_scale));
        match closed_velocity(pair, q.as_slice(), &nu, &mut |s| sym(rng, s), opts) {
            Ok(qd) => return Ok(ClosedState { q, qd, nu }),
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// Joint velocities realising object twist `nu` (every arm's tip twist `L_iᵀ ν` through its task
/// Jacobian), plus random null-space motion.
fn closed_velocity(
    pair: &PairModel,
    q: &[f64],
    nu: &DVector<f64>,
    rnd: &mut dyn FnMut(f64) -> f64,
    opts: &SampleOptions,
) -> Result<DVector<f64>, ReferenceError> {
    let r = grasp_vectors(pair, q)?;
    let qs = split_arms(pair, "q", q)?;
    let mut qd = Vec::with_capacity(q.len());
    for (i, qi) in qs.into_iter().enumerate() {
        let j = task_jacobian(&pair.arms[i], qi, pair.planar)?;
        let tip_twist = l_block(&r[i], pair.planar, false).transpose() * nu;
        let sv = j.clone().singular_values();
        let k = j.nrows();
        let smax = sv.iter().cloned().fold(0.0, f64::max);
        let mut sorted: Vec<f64> = sv.iter().cloned().collect();
        sorted.sort_by(|a, b| b.total_cmp(a));
        let smin = sorted.get(k.saturating_sub(1)).copied().unwrap_or(0.0);
        if smin.is_nan() || smax.is_nan() || smin * opts.max_condition < smax {
            return Err(ReferenceError::Singular {
                what: "J_i (condition number above SampleOptions::max_condition)",
            });
        }
        let jp = pinv(&j).ok_or(ReferenceError::Singular { what: "J_i (SVD)" })?;
        let n = j.ncols();
        let z = DVector::from_fn(n, |_, _| rnd(opts.null_scale));
        let proj = DMatrix::identity(n, n) - &jp * &j;
        let qdi = &jp * &tip_twist + proj * z;
        // Reject singular configurations: the twist must be reproduced.
        let miss = (&j * &qdi - &tip_twist).amax();
        if miss.is_nan() || miss > 1e-10 * (1.0 + tip_twist.amax()) {
            return Err(ReferenceError::Singular {
                what: "J_i (twist not reachable)",
            });
        }
        qd.extend(qdi.iter());
    }
    Ok(DVector::from_vec(qd))
}
