//! The base + arms tree: the base body is the floating root, every arm a serial chain hanging
//! from it. Positions come from the fixed-base reference kinematics with each arm mounted at
//! `world <- base ∘ base_pose`; velocities, accelerations, forces, the mass matrix and momenta are
//! computed here with spatial vectors about the world origin ([`super::spatial`]):
//!
//! - outward pass (RBDA eq. 5.7–5.9 in fixed world coordinates): `V_k = V_{k−1} + S_k q̇_k`,
//!   `A_k = A_{k−1} + S_k q̈_k + V_k ×ₘ S_k q̇_k` (`Ṡ_k = V_k ×ₘ S_k` for a subspace fixed in body
//!   k); the root starts from the base twist, `V_0 = [ω; v + p_b × ω]`, and from the base's
//!   *classical* acceleration, `A_0 = d/dt V_0 = [ω̇; v̇ − ω × v − ω̇ × p_b]`, minus `[0; g]`
//!   (the gravity trick: every body is given the fictitious acceleration −g);
//! - body forces `F_k = I_k A_k + V_k ×_f I_k V_k`, inward sums `F^sub_k = F_k + F^sub_{k+1}`,
//!   `τ_k = S_kᵀ F^sub_k`; the base's generalised force is `Tᵀ (F_0 + Σ_arms F^sub_first)` with
//!   `T` = [`twist_to_plucker`]`(p_b)` (the wrench about the base CM, linear first);
//! - mass matrix by the composite-rigid-body algorithm for a floating base (RBDA §6.2 and
//!   §9.3): `H_bb = Tᵀ I^c_0 T`, `H_b,k = Tᵀ I^c_k S_k`, `H_jk = S_jᵀ I^c_k S_k` for j an ancestor
//!   of k on the same arm, 0 between arms;
//! - momentum `h = I_0 V_0 + Σ_k I_k V_k = [L_O; P]`.

use super::super::kinematics::forward_kinematics;
use super::super::rnea::body_world;
use super::super::util::{PLANAR_ROWS, pose_rot, pose_xyz, select_entries, select_rows, skew};
use super::super::{ReferenceError, arm_offsets, check_vec, split_arms};
use super::spatial::{
    bottom, cross_force, cross_motion, point_acceleration, point_velocity, spatial_inertia, stack,
    top, twist_to_plucker,
};
use super::{
    BaseState, check_base_state, generalised_entries, require_base, spatial_of, task_dim, world_arm,
};
use coopdyn_runtime::model::{ArmModel, JointKind, PairModel};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};
use std::vec::Vec;

/// One arm's spatial quantities at the current base pose and joint positions.
#[derive(Clone, Debug)]
pub(crate) struct ArmTree {
    /// Motion subspace of joint k (world Plücker): revolute `[z; p × z]`, prismatic `[0; z]`.
    pub s: Vec<Vector6<f64>>,
    /// Spatial inertia of body k about the world origin.
    pub inertia: Vec<Matrix6<f64>>,
    /// Tip origin (world).
    pub tip_pos: Vector3<f64>,
    /// World <- tip.
    pub tip_rot: Matrix3<f64>,
}

/// The whole tree at one configuration.
#[derive(Clone, Debug)]
pub(crate) struct Tree {
    /// Spatial inertia of the lumped base body about the world origin.
    pub base_inertia: Matrix6<f64>,
    /// `T` = [`twist_to_plucker`]`(p_b)`.
    pub t: Matrix6<f64>,
    pub arms: Vec<ArmTree>,
    /// `[0, N_1, …, N_tot]`.
    pub offs: Vec<usize>,
}

/// Velocities and accelerations of every body of the tree (world Plücker).
#[derive(Clone, Debug)]
pub(crate) struct TreeMotion {
    pub base_v: Vector6<f64>,
    pub base_a: Vector6<f64>,
    /// `v[i][k]`, `a[i][k]`: body k of arm i.
    pub v: Vec<Vec<Vector6<f64>>>,
    pub a: Vec<Vec<Vector6<f64>>>,
}

/// The arm's spatial quantities at base pose `base`, joints `q` (length checked).
pub(crate) fn arm_tree(
    arm: &ArmModel,
    base: &BaseState,
    q: &[f64],
) -> Result<ArmTree, ReferenceError> {
    let f = forward_kinematics(&world_arm(arm, base), q)?;
    let mut s = Vec::with_capacity(arm.dof());
    let mut inertia = Vec::with_capacity(arm.dof());
    for (k, j) in arm.joints.iter().enumerate() {
        let z = f.axis[k];
        s.push(match j.kind {
            JointKind::Revolute => stack(&z, &f.pos[k].cross(&z)),
            JointKind::Prismatic => stack(&Vector3::zeros(), &z),
        });
        let (m, c, ic) = body_world(&j.body, &f.rot[k], &f.pos[k]);
        inertia.push(spatial_inertia(m, &c, &ic));
    }
    Ok(ArmTree {
        s,
        inertia,
        tip_pos: f.tip_pos,
        tip_rot: f.tip_rot,
    })
}

/// The tree at base pose `base` and joints `q` (all N_tot). Needs `pair.base`.
pub(crate) fn build_tree(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
) -> Result<Tree, ReferenceError> {
    let bm = require_base(pair)?;
    check_base_state(pair.planar, base)?;
    let qs = split_arms(pair, "q", q)?;
    let lumped = &bm.lumped;
    let rb = base.rot_matrix();
    let pb = base.position();
    let (m, c, ic) = body_world(lumped, &rb, &pb);
    if !(m.is_finite() && c.iter().all(|x| x.is_finite()) && ic.iter().all(|x| x.is_finite())) {
        return Err(ReferenceError::NonFinite {
            what: "pair.base.lumped",
        });
    }
    let arms = pair
        .arms
        .iter()
        .zip(qs)
        .map(|(arm, qi)| arm_tree(arm, base, qi))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Tree {
        base_inertia: spatial_inertia(m, &c, &ic),
        t: twist_to_plucker(&pb),
        arms,
        offs: arm_offsets(pair)?,
    })
}

/// Outward pass of one arm from the root's spatial velocity `v0` and acceleration `a0`.
fn arm_motion(
    at: &ArmTree,
    v0: &Vector6<f64>,
    a0: &Vector6<f64>,
    qd: &[f64],
    qdd: &[f64],
) -> (Vec<Vector6<f64>>, Vec<Vector6<f64>>) {
    let (mut v, mut a) = (*v0, *a0);
    let mut vs = Vec::with_capacity(at.s.len());
    let mut acc = Vec::with_capacity(at.s.len());
    for (k, s) in at.s.iter().enumerate() {
        let vj = s * qd[k];
        v += vj;
        a += s * qdd[k] + cross_motion(&v, &vj);
        vs.push(v);
        acc.push(a);
    }
    (vs, acc)
}

/// Root spatial velocity and acceleration from the base twist `[v; ω]`, its classical
/// acceleration `[v̇; ω̇]` and gravity (see the module docs).
fn root_motion(
    p_b: &Vector3<f64>,
    twist: &Vector6<f64>,
    acc: &Vector6<f64>,
    g: &Vector3<f64>,
) -> (Vector6<f64>, Vector6<f64>) {
    let (v, w) = (top(twist), bottom(twist));
    let (vd, wd) = (top(acc), bottom(acc));
    let v0 = stack(&w, &(v + p_b.cross(&w)));
    let a0 = stack(&wd, &(vd - w.cross(&v) - wd.cross(p_b) - g));
    (v0, a0)
}

/// Outward pass of the whole tree (`qd`, `qdd` split per arm, lengths checked by the caller).
pub(crate) fn tree_motion(
    tree: &Tree,
    base: &BaseState,
    acc: &Vector6<f64>,
    qd: &[&[f64]],
    qdd: &[&[f64]],
    g: &Vector3<f64>,
) -> TreeMotion {
    let twist = Vector6::from_column_slice(&base.twist);
    let (base_v, base_a) = root_motion(&base.position(), &twist, acc, g);
    let mut v = Vec::with_capacity(tree.arms.len());
    let mut a = Vec::with_capacity(tree.arms.len());
    for (i, at) in tree.arms.iter().enumerate() {
        let (vi, ai) = arm_motion(at, &base_v, &base_a, qd[i], qdd[i]);
        v.push(vi);
        a.push(ai);
    }
    TreeMotion {
        base_v,
        base_a,
        v,
        a,
    }
}

/// Inward pass: the spatial generalised forces `[f_b (6); τ]` for a motion (no contact).
pub(crate) fn tree_forces(tree: &Tree, mo: &TreeMotion) -> DVector<f64> {
    let n_tot = tree.offs[tree.offs.len() - 1];
    let mut out = DVector::zeros(6 + n_tot);
    let body =
        |i: &Matrix6<f64>, v: &Vector6<f64>, a: &Vector6<f64>| i * a + cross_force(v, &(i * v));
    let mut f_root = body(&tree.base_inertia, &mo.base_v, &mo.base_a);
    for (i, at) in tree.arms.iter().enumerate() {
        let mut f_sub = Vector6::zeros();
        for k in (0..at.s.len()).rev() {
            f_sub += body(&at.inertia[k], &mo.v[i][k], &mo.a[i][k]);
            out[6 + tree.offs[i] + k] = at.s[k].dot(&f_sub);
        }
        f_root += f_sub;
    }
    let fb = tree.t.transpose() * f_root;
    out.rows_mut(0, 6).copy_from(&fb);
    out
}

fn gravity(pair: &PairModel) -> Result<Vector3<f64>, ReferenceError> {
    check_vec("pair.gravity", &pair.gravity, 3)?;
    Ok(Vector3::from(pair.gravity))
}

/// Spatial inverse dynamics (6 + N_tot), classical base acceleration `acc` (6).
pub(crate) fn inverse_dynamics_spatial(
    pair: &PairModel,
    tree: &Tree,
    base: &BaseState,
    qd: &[f64],
    acc: &Vector6<f64>,
    qdd: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let g = gravity(pair)?;
    let qds = split_arms(pair, "qd", qd)?;
    let qdds = split_arms(pair, "qdd", qdd)?;
    let mo = tree_motion(tree, base, acc, &qds, &qdds, &g);
    Ok(tree_forces(tree, &mo))
}

/// Inverse dynamics of the base + arms tree without contact: `[f_b; τ]` (k + N_tot) needed for
/// the classical base acceleration `base_acc` (k = 6, or 3 planar: `[a_x, a_y, ω̇_z]`) and joint
/// accelerations `qdd`, gravity included (Newton–Euler, see the module docs). Equals
/// `H [v̇_b; q̈] + c`.
pub fn tree_inverse_dynamics(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
    base_acc: &[f64],
    qdd: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let k = task_dim(pair);
    check_vec("base_acc", base_acc, k)?;
    let tree = build_tree(pair, base, q)?;
    let acc = spatial_of(pair.planar, base_acc);
    let full = inverse_dynamics_spatial(pair, &tree, base, qd, &acc, qdd)?;
    let n_tot = tree.offs[tree.offs.len() - 1];
    Ok(select_entries(
        &full,
        &generalised_entries(pair.planar, n_tot),
    ))
}

/// The bias `c` (k + N_tot): [`tree_inverse_dynamics`] at zero classical accelerations
/// (Coriolis, centrifugal and gravity; it contains the `ω × v` term, see the module docs).
pub fn tree_bias(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
) -> Result<DVector<f64>, ReferenceError> {
    let k = task_dim(pair);
    let n_tot = arm_offsets(pair)?[pair.arms.len()];
    tree_inverse_dynamics(
        pair,
        base,
        q,
        qd,
        &std::vec![0.0; k],
        &std::vec![0.0; n_tot],
    )
}

/// Spatial CRBA (6 + N_tot square).
pub(crate) fn mass_matrix_spatial(tree: &Tree) -> DMatrix<f64> {
    let n_tot = tree.offs[tree.offs.len() - 1];
    let mut h = DMatrix::zeros(6 + n_tot, 6 + n_tot);
    let t = &tree.t;
    let mut ic_root = tree.base_inertia;
    for (i, at) in tree.arms.iter().enumerate() {
        let n = at.s.len();
        // Composite inertias, tip to root.
        let mut ic = at.inertia.clone();
        for k in (1..n).rev() {
            let child = ic[k];
            ic[k - 1] += child;
        }
        if n > 0 {
            ic_root += ic[0];
        }
        let o = 6 + tree.offs[i];
        for k in 0..n {
            let f = ic[k] * at.s[k];
            for j in 0..=k {
                let v = at.s[j].dot(&f);
                h[(o + j, o + k)] = v;
                h[(o + k, o + j)] = v;
            }
            let fb = t.transpose() * f;
            for r in 0..6 {
                h[(r, o + k)] = fb[r];
                h[(o + k, r)] = fb[r];
            }
        }
    }
    let hbb = t.transpose() * ic_root * t;
    for r in 0..6 {
        for c in 0..6 {
            h[(r, c)] = hbb[(r, c)];
        }
    }
    h
}

/// The tree's joint-space inertia `H` ((k + N_tot) square, generalised velocity
/// `[v_b; q̇]`), by the composite-rigid-body algorithm (not by columns of the inverse dynamics:
/// the tests compare the two).
pub fn tree_mass_matrix(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
) -> Result<DMatrix<f64>, ReferenceError> {
    let tree = build_tree(pair, base, q)?;
    let h = mass_matrix_spatial(&tree);
    let n_tot = tree.offs[tree.offs.len() - 1];
    let sel = generalised_entries(pair.planar, n_tot);
    Ok(DMatrix::from_fn(sel.len(), sel.len(), |r, c| {
        h[(sel[r], sel[c])]
    }))
}

/// Linear momentum and angular momentum about the world origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momentum {
    /// `P = Σ m v_c`.
    pub linear: Vector3<f64>,
    /// `L_O = Σ (c × m v_c + I_c ω)`, about the world origin.
    pub angular: Vector3<f64>,
}

impl Momentum {
    /// Angular momentum about the world point `p`: `L_O − p × P`.
    pub fn angular_about(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.angular - p.cross(&self.linear)
    }

    /// `[P; L_O]` (6).
    pub fn to_vector(&self) -> DVector<f64> {
        DVector::from_column_slice(&[
            self.linear[0],
            self.linear[1],
            self.linear[2],
            self.angular[0],
            self.angular[1],
            self.angular[2],
        ])
    }
}

/// Momentum of the base and the arm links (not the object): `Σ I_k V_k = [L_O; P]`.
pub fn tree_momentum(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
) -> Result<Momentum, ReferenceError> {
    let tree = build_tree(pair, base, q)?;
    let n_tot = tree.offs[tree.offs.len() - 1];
    let qds = split_arms(pair, "qd", qd)?;
    let zero = std::vec![0.0; n_tot];
    let zs: Vec<&[f64]> = tree.offs.windows(2).map(|w| &zero[w[0]..w[1]]).collect();
    let mo = tree_motion(&tree, base, &Vector6::zeros(), &qds, &zs, &Vector3::zeros());
    let mut h = tree.base_inertia * mo.base_v;
    for (i, at) in tree.arms.iter().enumerate() {
        for (ik, vk) in at.inertia.iter().zip(&mo.v[i]) {
            h += ik * vk;
        }
    }
    Ok(Momentum {
        linear: bottom(&h),
        angular: top(&h),
    })
}

/// Object state derived from arm 1 (SPEC.md §1): CM position, `R_o`, CM velocity, `ω`.
pub(crate) struct ObjectMotion {
    pub pos: Vector3<f64>,
    pub rot: Matrix3<f64>,
    pub vel: Vector3<f64>,
    pub omega: Vector3<f64>,
}

pub(crate) fn object_motion(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
) -> Result<ObjectMotion, ReferenceError> {
    let offs = arm_offsets(pair)?;
    check_vec("q", q, offs[offs.len() - 1])?;
    check_vec("qd", qd, offs[offs.len() - 1])?;
    let arm = &pair.arms[0];
    let tip = tip_on_base(pair, 0, base, &q[..offs[1]], &qd[..offs[1]])?;
    let r1 = tip.rot * pose_xyz(&arm.grasp);
    let omega = Vector3::new(tip.twist[3], tip.twist[4], tip.twist[5]);
    let v_tip = Vector3::new(tip.twist[0], tip.twist[1], tip.twist[2]);
    Ok(ObjectMotion {
        pos: tip.pos + r1,
        rot: tip.rot * pose_rot(&arm.grasp),
        vel: v_tip + omega.cross(&r1),
        omega,
    })
}

/// Object inertia about its CM in world axes, `R_o K_body R_oᵀ`.
pub(crate) fn object_inertia(pair: &PairModel, rot: &Matrix3<f64>) -> Matrix3<f64> {
    let i = &pair.object.inertia;
    let kb = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    rot * kb * rot.transpose()
}

/// Total momentum of base + arm links + object (linear, and angular about the world origin).
/// The object's CM twist follows from arm 1's tip twist `X_1 v_b + J_1 q̇_1` and its grasp:
/// `v_c = v_tip + ω × r_1`; its momentum is `m v_c`, `c × m v_c + K_c ω`.
pub fn total_momentum(
    pair: &PairModel,
    base: &BaseState,
    q: &[f64],
    qd: &[f64],
) -> Result<Momentum, ReferenceError> {
    let tm = tree_momentum(pair, base, q, qd)?;
    let o = object_motion(pair, base, q, qd)?;
    let m = pair.object.mass;
    let kc = object_inertia(pair, &o.rot);
    let p = o.vel * m;
    Ok(Momentum {
        linear: tm.linear + p,
        angular: tm.angular + o.pos.cross(&p) + kc * o.omega,
    })
}

/// Tip kinematics of one arm on the moving base.
#[derive(Clone, Debug)]
pub struct TipOnBase {
    /// Tip origin `p_i` (world).
    pub pos: Vector3<f64>,
    /// World <- tip.
    pub rot: Matrix3<f64>,
    /// `J_i` (6×N_i): world-aligned geometric Jacobian of the tip origin at the current base
    /// pose, mapping this arm's `q̇_i` only.
    pub jac: DMatrix<f64>,
    /// `X_i = [[I, −S(p_i − p_b)], [0, I]]` (6×6).
    pub x: DMatrix<f64>,
    /// Tip twist `X_i v_b + J_i q̇_i` (6).
    pub twist: DVector<f64>,
    /// `b_i`: the classical acceleration `[a; α]` of the tip origin at `q̈ = 0` and `v̇_b = 0`
    /// (base twist and joint rates held constant), base motion included (6).
    pub jdqd: DVector<f64>,
}

impl TipOnBase {
    /// Task-space restriction `(J_i, X_i, b_i)`: unchanged for spatial pairs; rows (and for `X_i`
    /// columns) 0, 1, 5 for planar ones.
    pub fn task(&self, planar: bool) -> (DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
        if !planar {
            return (self.jac.clone(), self.x.clone(), self.jdqd.clone());
        }
        let x = DMatrix::from_fn(3, 3, |r, c| self.x[(PLANAR_ROWS[r], PLANAR_ROWS[c])]);
        (
            select_rows(&self.jac, &PLANAR_ROWS),
            x,
            select_entries(&self.jdqd, &PLANAR_ROWS),
        )
    }
}

/// Tip position, rotation, `J_i`, `X_i`, twist and `b_i` ("`J̇q̇`" on a moving base) of arm
/// `arm_index` for base state `base` and that arm's `q_i`, `q̇_i`. `b_i` comes from the outward
/// spatial pass with zero joint and base (classical) accelerations and no gravity, turned into the
/// classical acceleration of the tip point ([`point_acceleration`]). Does not need `pair.base`
/// (only the base pose and twist).
pub fn tip_on_base(
    pair: &PairModel,
    arm_index: usize,
    base: &BaseState,
    q_i: &[f64],
    qd_i: &[f64],
) -> Result<TipOnBase, ReferenceError> {
    let arm = pair.arms.get(arm_index).ok_or(ReferenceError::Dimension {
        what: "arm_index",
        expected: pair.arms.len(),
        got: arm_index,
    })?;
    check_base_state(pair.planar, base)?;
    let n = arm.dof();
    check_vec("qd_i", qd_i, n)?;
    let at = arm_tree(arm, base, q_i)?;
    let twist = Vector6::from_column_slice(&base.twist);
    let pb = base.position();
    let (v0, a0) = root_motion(&pb, &twist, &Vector6::zeros(), &Vector3::zeros());
    let zero = std::vec![0.0; n];
    let (vs, as_) = arm_motion(&at, &v0, &a0, qd_i, &zero);
    let (v_last, a_last) = match (vs.last(), as_.last()) {
        (Some(v), Some(a)) => (*v, *a),
        _ => (v0, a0),
    };
    let p = at.tip_pos;
    let mut jac = DMatrix::zeros(6, n);
    for (k, s) in at.s.iter().enumerate() {
        let col = stack(&point_velocity(s, &p), &top(s));
        jac.set_column(k, &col);
    }
    let mut x = DMatrix::identity(6, 6);
    x.view_mut((0, 3), (3, 3)).copy_from(&(-skew(&(p - pb))));
    let tw = stack(&point_velocity(&v_last, &p), &top(&v_last));
    let acc = stack(&point_acceleration(&v_last, &a_last, &p), &top(&a_last));
    Ok(TipOnBase {
        pos: p,
        rot: at.tip_rot,
        jac,
        x,
        twist: DVector::from_column_slice(tw.as_slice()),
        jdqd: DVector::from_column_slice(acc.as_slice()),
    })
}
