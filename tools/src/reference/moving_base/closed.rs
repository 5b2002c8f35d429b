//! The closed chain on a moving base: forward dynamics and inverse-dynamics control, each as one
//! square linear system (full-pivoting LU) assembled from
//! - the tree's equations of motion ([`super::tree`]):
//!   `H [v̇_b; q̈] + c + Σ_i [X_iᵀ; J_iᵀ] f_ci = [f_b; τ]`;
//! - the object's Newton–Euler (U eq. 4–5): `Λ ẍ_c + [−m g; ω × K_c ω] = Σ_i L_i f_ci`;
//! - the rigid grasp at acceleration level, arm by arm. Tip i is the object point at `−r_i` from
//!   the CM (`r_i` = tip i → CM), so its classical acceleration is
//!   `a_i = v̇_c + ω̇ × (−r_i) + ω × (ω × (−r_i)) = v̇_c + r_i × ω̇ + (ω × r_i) × ω` and its angular
//!   acceleration `ω̇`: `[a_i; ω̇] = L_iᵀ ẍ_c + [(ω × r_i) × ω; 0]`. The tip's own kinematics give
//!   `[a_i; ω̇] = X_i v̇_b + J_i q̈_i + b_i` ([`TipOnBase`](super::TipOnBase)), hence
//!   `X_i v̇_b + J_i q̈_i − L_iᵀ ẍ_c = −b_i + [(ω × r_i) × ω; 0]`.
//!
//! `ω` is the object's angular velocity, arm 1's tip angular velocity (base rotation included).
//! Planar pairs use the task rows `(0, 1, 5)` of every equation and unknown.
//!
//! Base kinds: `FreeFlying` — `v̇_b` unknown, `f_b` given (forward) / `v̇_b` given, `f_b` unknown
//! (control); `FreeFloating` — `f_b = 0`, `v̇_b` unknown in both; `Fixed` — the base is welded
//! where it is: its twist is taken as zero whatever [`BaseState::twist`] holds, `v̇_b = 0`, and
//! the base rows give the wrench the weld applies (returned as `f_b`).

use super::super::distribution::{DistributionMatrices, distribution_matrices, l_block};
use super::super::util::pose_xyz;
use super::super::{ReferenceError, arm_offsets, check_vec, split_arms};
use super::tree::{
    build_tree, inverse_dynamics_spatial, mass_matrix_spatial, object_inertia, object_motion,
    tip_on_base,
};
use super::{BaseState, generalised_entries, require_base, task_dim, task_of};
use coopdyn_runtime::model::{BaseKind, PairModel};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use std::vec::Vec;

/// Everything the two systems are built from, in task coordinates (k = 6, or 3 planar).
struct Pieces {
    offs: Vec<usize>,
    /// `H` ((k + N_tot) square) and `c` (k + N_tot).
    h: DMatrix<f64>,
    c: DVector<f64>,
    /// Per arm: `X_i` (k×k), `J_i` (k×N_i), `b_i` (k), `[(ω × r_i) × ω; 0]` (k), `L_i` (k×k).
    x: Vec<DMatrix<f64>>,
    j: Vec<DMatrix<f64>>,
    b: Vec<DVector<f64>>,
    extra: Vec<DVector<f64>>,
    l: Vec<DMatrix<f64>>,
    /// `Λ` (k×k) and `[−m g; ω × K_c ω]` (k).
    lambda: DMatrix<f64>,
    obj_bias: DVector<f64>,
    dist: DistributionMatrices,
}

impl Pieces {
    fn n_tot(&self) -> usize {
        self.offs[self.offs.len() - 1]
    }
}

fn pieces(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
) -> Result<Pieces, ReferenceError> {
    require_base(pair)?;
    let planar = pair.planar;
    let k = task_dim(pair);
    let offs = arm_offsets(pair)?;
    let n_tot = offs[offs.len() - 1];
    let qs = split_arms(pair, "q", q)?;
    let qds = split_arms(pair, "qd", qd)?;
    check_vec("pair.gravity", &pair.gravity, 3)?;
    let g = Vector3::from(pair.gravity);

    let tree = build_tree(pair, base, q)?;
    let sel = generalised_entries(planar, n_tot);
    let h_full = mass_matrix_spatial(&tree);
    let c_full = inverse_dynamics_spatial(
        pair,
        &tree,
        base,
        qd,
        &Vector6::zeros(),
        &std::vec![0.0; n_tot],
    )?;
    let h = DMatrix::from_fn(sel.len(), sel.len(), |r, c| h_full[(sel[r], sel[c])]);
    let c = DVector::from_fn(sel.len(), |r, _| c_full[sel[r]]);

    let obj = object_motion(pair, base, q, qd)?;
    let w = obj.omega;
    let kc = object_inertia(pair, &obj.rot);
    let m = pair.object.mass;

    let (mut x, mut j, mut b, mut extra, mut l, mut r) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (i, arm) in pair.arms.iter().enumerate() {
        let tip = tip_on_base(pair, i, base, qs[i], qds[i])?;
        let ri = tip.rot * pose_xyz(&arm.grasp);
        let (ji, xi, bi) = tip.task(planar);
        let e = w.cross(&ri).cross(&w);
        let e6 = Vector6::new(e[0], e[1], e[2], 0.0, 0.0, 0.0);
        x.push(xi);
        j.push(ji);
        b.push(bi);
        extra.push(task_of(planar, &e6));
        l.push(l_block(&ri, planar, false));
        r.push(ri);
    }
    let dist = distribution_matrices(&pair.distribution, &r, planar)?;

    let mut lam6 = DMatrix::<f64>::zeros(6, 6);
    lam6.view_mut((0, 0), (3, 3))
        .copy_from(&(DMatrix::identity(3, 3) * m));
    lam6.view_mut((3, 3), (3, 3)).copy_from(&kc);
    let gyro = w.cross(&(kc * w));
    let ob6 = Vector6::new(-m * g[0], -m * g[1], -m * g[2], gyro[0], gyro[1], gyro[2]);
    let rows = super::task_entries(planar);
    let lambda = DMatrix::from_fn(k, k, |a, bb| lam6[(rows[a], rows[bb])]);
    Ok(Pieces {
        offs,
        h,
        c,
        x,
        j,
        b,
        extra,
        l,
        lambda,
        obj_bias: task_of(planar, &ob6),
        dist,
    })
}

/// The power of two nearest to `1 / x` (exact scaling: no rounding is introduced).
fn pow2_inverse(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        2f64.powi(-(x.log2().round() as i32))
    } else {
        1.0
    }
}

/// Solve `a x = b`: rows, then columns, equilibrated by powers of two (so that a base a
/// trillion times heavier than the arms leaves the system well scaled), then full-pivoting LU;
/// [`ReferenceError::Singular`] when a pivot of the equilibrated matrix is below 1e-13 times the
/// largest or the result is not finite.
fn solve(
    mut a: DMatrix<f64>,
    b: &DVector<f64>,
    what: &'static str,
) -> Result<DVector<f64>, ReferenceError> {
    let n = a.nrows();
    let mut b = b.clone();
    for r in 0..n {
        let s = pow2_inverse(a.row(r).amax());
        a.row_mut(r).scale_mut(s);
        b[r] *= s;
    }
    let col_scale: Vec<f64> = (0..n).map(|c| pow2_inverse(a.column(c).amax())).collect();
    for (c, s) in col_scale.iter().enumerate() {
        a.column_mut(c).scale_mut(*s);
    }
    let lu = a.full_piv_lu();
    let u = lu.u();
    let (mut umin, mut umax) = (f64::INFINITY, 0.0f64);
    for t in 0..n {
        let p = u[(t, t)].abs();
        umin = umin.min(p);
        umax = umax.max(p);
    }
    if umin.is_nan() || umax.is_nan() || umin <= 1e-13 * umax {
        return Err(ReferenceError::Singular { what });
    }
    let mut x = lu.solve(&b).ok_or(ReferenceError::Singular { what })?;
    for (c, s) in col_scale.iter().enumerate() {
        x[c] *= s;
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(ReferenceError::Singular { what });
    }
    Ok(x)
}

/// An input that must be empty or zero (length k when given).
fn empty_or_zero(what: &'static str, v: &[f64], k: usize) -> Result<(), ReferenceError> {
    if v.is_empty() {
        return Ok(());
    }
    check_vec(what, v, k)?;
    if v.iter().any(|x| *x != 0.0) {
        return Err(ReferenceError::BadModel {
            what: "f_b / base_acc must be empty or zero for this base kind",
        });
    }
    Ok(())
}

/// The base state the dynamics see: a `Fixed` base has no twist.
fn effective_base(kind: BaseKind, base: &BaseState) -> BaseState {
    match kind {
        BaseKind::Fixed => base.at_rest_here(),
        _ => *base,
    }
}

/// Result of [`moving_forward_dynamics`] (k = 6, or 3 planar).
#[derive(Clone, Debug)]
pub struct MovingSolution {
    /// Joint accelerations (N_tot).
    pub qdd: DVector<f64>,
    /// Classical base acceleration `v̇_b` (k; zero for `Fixed`).
    pub base_acc: DVector<f64>,
    /// Object CM acceleration `[v̇_c; ω̇]` (k).
    pub xdd_c: DVector<f64>,
    /// Contact wrenches by the arms on the object, about the tips (kN).
    pub f_c: DVector<f64>,
    /// `ε = M f_c` (k(N−1)), the pair's distribution.
    pub eps: DVector<f64>,
    /// The base wrench: the input (`FreeFlying`), zero (`FreeFloating`), the weld's reaction
    /// (`Fixed`).
    pub f_b: DVector<f64>,
}

/// Forward dynamics of the closed chain on a base of kind `kind`: given `q`, `q̇`
/// (closure-consistent with the base twist: `X_i v_b + J_i q̇_i = L_iᵀ ẋ_c`), joint torques `τ`
/// and, for `FreeFlying`, the base wrench `f_b` (k entries; for `FreeFloating` and `Fixed` it must
/// be empty or zero), one KKT system in `[v̇_b (k, absent for Fixed); q̈; ẍ_c; f_c]` with the
/// tree rows (base rows absent for Fixed), the object rows and the closure rows of the module
/// docs. `ε = M f_c`.
pub fn moving_forward_dynamics(
    pair: &PairModel,
    kind: BaseKind,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    f_b: &[f64],
) -> Result<MovingSolution, ReferenceError> {
    let k = task_dim(pair);
    let fb_in = match kind {
        BaseKind::FreeFlying => {
            check_vec("f_b", f_b, k)?;
            DVector::from_column_slice(f_b)
        }
        _ => {
            empty_or_zero("f_b", f_b, k)?;
            DVector::zeros(k)
        }
    };
    let base = effective_base(kind, base);
    let p = pieces(pair, &base, q, qd)?;
    let n_tot = p.n_tot();
    check_vec("tau", tau, n_tot)?;
    let n_arms = p.x.len();
    let nb = if kind == BaseKind::Fixed { 0 } else { k };
    let (c_q, c_x, c_f) = (nb, nb + n_tot, nb + n_tot + k);
    let (r_arm, r_obj, r_cl) = (nb, nb + n_tot, nb + n_tot + k);
    let size = nb + n_tot + k + k * n_arms;
    let mut a = DMatrix::<f64>::zeros(size, size);
    let mut rhs = DVector::<f64>::zeros(size);

    // Tree rows: base (moving kinds only), then the arms.
    // Row r of H (task coordinates) is generalised coordinate r: base 0..k, joints k..k+N_tot.
    let base_rows = if nb > 0 { 0..k } else { 0..0 };
    for hr in base_rows.chain(k..k + n_tot) {
        let row = if hr < k { hr } else { r_arm + hr - k };
        if nb > 0 {
            for cc in 0..k {
                a[(row, cc)] = p.h[(hr, cc)];
            }
        }
        for cc in 0..n_tot {
            a[(row, c_q + cc)] = p.h[(hr, k + cc)];
        }
        let gen_force = if hr < k { fb_in[hr] } else { tau[hr - k] };
        rhs[row] = gen_force - p.c[hr];
    }
    for i in 0..n_arms {
        let (o, ni) = (p.offs[i], p.offs[i + 1] - p.offs[i]);
        let cf = c_f + k * i;
        if nb > 0 {
            a.view_mut((0, cf), (k, k)).copy_from(&p.x[i].transpose());
        }
        a.view_mut((r_arm + o, cf), (ni, k))
            .copy_from(&p.j[i].transpose());
        // Object: Λ ẍ − Σ L_i f_ci = −[−m g; ω × K ω].
        a.view_mut((r_obj, cf), (k, k)).copy_from(&(-&p.l[i]));
        // Closure: X_i v̇_b + J_i q̈_i − L_iᵀ ẍ = −b_i + [(ω × r_i) × ω; 0].
        let rc = r_cl + k * i;
        if nb > 0 {
            a.view_mut((rc, 0), (k, k)).copy_from(&p.x[i]);
        }
        a.view_mut((rc, c_q + o), (k, ni)).copy_from(&p.j[i]);
        a.view_mut((rc, c_x), (k, k))
            .copy_from(&(-p.l[i].transpose()));
        rhs.rows_mut(rc, k).copy_from(&(&p.extra[i] - &p.b[i]));
    }
    a.view_mut((r_obj, c_x), (k, k)).copy_from(&p.lambda);
    rhs.rows_mut(r_obj, k).copy_from(&(-&p.obj_bias));

    let sol = solve(a, &rhs, "moving-base closed-chain KKT matrix")?;
    let qdd = sol.rows(c_q, n_tot).into_owned();
    let base_acc = if nb > 0 {
        sol.rows(0, k).into_owned()
    } else {
        DVector::zeros(k)
    };
    let f_c = sol.rows(c_f, k * n_arms).into_owned();
    let f_b_out = match kind {
        BaseKind::Fixed => {
            // The weld's wrench: the base rows of the equations of motion.
            let mut fb = p.h.view((0, k), (k, n_tot)) * &qdd + p.c.rows(0, k);
            for i in 0..n_arms {
                fb += p.x[i].transpose() * f_c.rows(k * i, k);
            }
            fb
        }
        _ => fb_in,
    };
    Ok(MovingSolution {
        eps: &p.dist.m * &f_c,
        qdd,
        base_acc,
        xdd_c: sol.rows(c_x, k).into_owned(),
        f_c,
        f_b: f_b_out,
    })
}

/// What [`moving_control`] is asked to realise (k = 6, or 3 planar).
#[derive(Clone, Copy, Debug)]
pub struct ControlCommand<'a> {
    /// Object CM acceleration `[v̇_c; ω̇]` (classical, world; k).
    pub object_acc: &'a [f64],
    /// Internal wrench `ε` (k(N−1)), the pair's distribution.
    pub eps: &'a [f64],
    /// Classical base acceleration (k) for `FreeFlying`; empty or zero otherwise.
    pub base_acc: &'a [f64],
    /// Per arm a `(N_i − k) × N_i` matrix `W_i` fixing the null-space part of `q̈_i` by
    /// `W_i q̈_i = null_rhs[i]` (0 rows for non-redundant arms). Both slices may be empty when
    /// every arm has `N_i = k`.
    pub null_rows: &'a [DMatrix<f64>],
    /// Per arm the `N_i − k` right-hand sides.
    pub null_rhs: &'a [DVector<f64>],
}

/// Result of [`moving_control`].
#[derive(Clone, Debug)]
pub struct MovingControl {
    /// Joint torques (N_tot).
    pub tau: DVector<f64>,
    /// Base wrench: the thrust to apply (`FreeFlying`), zero (`FreeFloating`), the weld's
    /// reaction (`Fixed`) (k).
    pub f_b: DVector<f64>,
    /// Classical base acceleration: the command (`FreeFlying`), the one that results
    /// (`FreeFloating`), zero (`Fixed`) (k).
    pub base_acc: DVector<f64>,
    /// Joint accelerations that result (N_tot).
    pub qdd: DVector<f64>,
    /// Contact wrenches (kN).
    pub f_c: DVector<f64>,
}

/// Inverse-dynamics control on a moving base: the joint torques (and, `FreeFlying`, the base
/// wrench) that realise the commanded object acceleration and internal wrench (and base
/// acceleration), from one square system in `[τ; u_b; q̈; f_c]`, `u_b = f_b` (`FreeFlying`,
/// `Fixed`) or `v̇_b` (`FreeFloating`, where `f_b = 0`). Rows: the tree's equations of motion
/// (k + N_tot), the object's Newton–Euler `L f_c = Λ ẍ + [−m g; ω × K ω]` (k), the internal
/// wrench `M f_c = ε` (k(N−1)), the acceleration-level closure of every arm (kN), and
/// `W_i q̈_i = rhs_i` (N_i − k per arm). Needs a closure-consistent `q̇`.
pub fn moving_control(
    pair: &PairModel,
    kind: BaseKind,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
    cmd: &ControlCommand<'_>,
) -> Result<MovingControl, ReferenceError> {
    let k = task_dim(pair);
    let n_arms = pair.arms.len();
    check_vec("object_acc", cmd.object_acc, k)?;
    let offs = arm_offsets(pair)?;
    check_vec("eps", cmd.eps, k * (n_arms - 1))?;
    let vb_known = match kind {
        BaseKind::FreeFlying => {
            check_vec("base_acc", cmd.base_acc, k)?;
            DVector::from_column_slice(cmd.base_acc)
        }
        _ => {
            empty_or_zero("base_acc", cmd.base_acc, k)?;
            DVector::zeros(k)
        }
    };
    // Null-space rows.
    let all_square = pair.arms.iter().all(|a| a.dof() == k);
    let no_null = cmd.null_rows.is_empty() && cmd.null_rhs.is_empty() && all_square;
    if !no_null {
        if cmd.null_rows.len() != n_arms {
            return Err(ReferenceError::Dimension {
                what: "null_rows (one matrix per arm)",
                expected: n_arms,
                got: cmd.null_rows.len(),
            });
        }
        if cmd.null_rhs.len() != n_arms {
            return Err(ReferenceError::Dimension {
                what: "null_rhs (one vector per arm)",
                expected: n_arms,
                got: cmd.null_rhs.len(),
            });
        }
    }
    for (i, arm) in pair.arms.iter().enumerate() {
        let ni = arm.dof();
        if ni < k {
            return Err(ReferenceError::BadModel {
                what: "an arm with fewer joints than task dimensions cannot hold the object",
            });
        }
        if no_null {
            continue;
        }
        let w = &cmd.null_rows[i];
        if w.nrows() != ni - k || w.ncols() != ni {
            return Err(ReferenceError::Dimension {
                what: "null_rows[i] (rows N_i − k, columns N_i)",
                expected: (ni - k) * ni,
                got: w.nrows() * w.ncols(),
            });
        }
        check_vec("null_rows[i]", w.as_slice(), (ni - k) * ni)?;
        check_vec("null_rhs[i]", cmd.null_rhs[i].as_slice(), ni - k)?;
    }

    let base = effective_base(kind, base);
    let p = pieces(pair, &base, q, qd)?;
    let n_tot = offs[n_arms];
    let floating = kind == BaseKind::FreeFloating;
    let (c_tau, c_u, c_q, c_f) = (0, n_tot, n_tot + k, 2 * n_tot + k);
    let (r_obj, r_int) = (k + n_tot, 2 * k + n_tot);
    let r_cl = r_int + k * (n_arms - 1);
    let r_null = r_cl + k * n_arms;
    let size = 2 * n_tot + k + k * n_arms;
    let mut a = DMatrix::<f64>::zeros(size, size);
    let mut rhs = DVector::<f64>::zeros(size);
    let xdd = DVector::from_column_slice(cmd.object_acc);

    // Tree rows: H_·q q̈ + Σ [X_iᵀ; J_iᵀ] f_ci − [f_b; τ] + H_·b v̇_b = −c.
    for r in 0..k + n_tot {
        for cc in 0..n_tot {
            a[(r, c_q + cc)] = p.h[(r, k + cc)];
        }
        let hb = p.h.view((r, 0), (1, k));
        if floating {
            for cc in 0..k {
                a[(r, c_u + cc)] = hb[(0, cc)];
            }
            rhs[r] = -p.c[r];
        } else {
            if r < k {
                a[(r, c_u + r)] = -1.0;
            }
            rhs[r] = -p.c[r] - (hb * &vb_known)[(0, 0)];
        }
        if r >= k {
            a[(r, c_tau + r - k)] = -1.0;
        }
    }
    for i in 0..n_arms {
        let (o, ni) = (p.offs[i], p.offs[i + 1] - p.offs[i]);
        let cf = c_f + k * i;
        a.view_mut((0, cf), (k, k)).copy_from(&p.x[i].transpose());
        a.view_mut((k + o, cf), (ni, k))
            .copy_from(&p.j[i].transpose());
        // Object: Σ L_i f_ci = Λ ẍ + [−m g; ω × K ω].
        a.view_mut((r_obj, cf), (k, k)).copy_from(&p.l[i]);
        // Internal wrench: M f_c = ε.
        a.view_mut((r_int, cf), (k * (n_arms - 1), k))
            .copy_from(&p.dist.m.columns(k * i, k));
        // Closure: X_i v̇_b + J_i q̈_i = L_iᵀ ẍ + [(ω × r_i) × ω; 0] − b_i.
        let rc = r_cl + k * i;
        a.view_mut((rc, c_q + o), (k, ni)).copy_from(&p.j[i]);
        let mut cl_rhs = p.l[i].transpose() * &xdd + &p.extra[i] - &p.b[i];
        if floating {
            a.view_mut((rc, c_u), (k, k)).copy_from(&p.x[i]);
        } else {
            cl_rhs -= &p.x[i] * &vb_known;
        }
        rhs.rows_mut(rc, k).copy_from(&cl_rhs);
    }
    rhs.rows_mut(r_obj, k)
        .copy_from(&(&p.lambda * &xdd + &p.obj_bias));
    rhs.rows_mut(r_int, k * (n_arms - 1))
        .copy_from(&DVector::from_column_slice(cmd.eps));
    let mut rn = r_null;
    if !no_null {
        for i in 0..n_arms {
            let w = &cmd.null_rows[i];
            let o = p.offs[i];
            a.view_mut((rn, c_q + o), (w.nrows(), w.ncols()))
                .copy_from(w);
            rhs.rows_mut(rn, w.nrows()).copy_from(&cmd.null_rhs[i]);
            rn += w.nrows();
        }
    }
    if rn != size {
        return Err(ReferenceError::BadModel {
            what: "control system not square (null_rows must have N_i − k rows per arm)",
        });
    }

    let sol = solve(a, &rhs, "moving-base control system")?;
    let u = sol.rows(c_u, k).into_owned();
    let (f_b, base_acc) = if floating {
        (DVector::zeros(k), u)
    } else {
        (u, vb_known)
    };
    Ok(MovingControl {
        tau: sol.rows(c_tau, n_tot).into_owned(),
        f_b,
        base_acc,
        qdd: sol.rows(c_q, n_tot).into_owned(),
        f_c: sol.rows(c_f, k * n_arms).into_owned(),
    })
}
