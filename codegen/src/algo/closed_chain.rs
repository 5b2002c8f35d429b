//! The object side of the closed chain, symbolically (SPEC.md §2–3, §5, U §2–3, eq. 4–14): from
//! the N tips' poses and twists to the object pose, twist and closure residuals; from a commanded
//! object acceleration and internal wrench to each arm's task acceleration and contact wrench.
//!
//! Written densely in 6×6 blocks (`L_i = I + N(r_i)`, `N(r)` = lower-left `−S(r)`): the pair's
//! distribution kind, weights, object mass and inertia and grasp offsets are literals, so the
//! identity and zero blocks and the kind's structure fold away while the formulas are built; the
//! orthogonal kind's dense `Φ = Lᵀ(LLᵀ)⁻¹` is applied as an operator, `(LLᵀ)⁻¹` through the
//! closed form of its Schur complement (two arms: `K = (2I + ½ddᵀ)/(4 + |d|²)`, `d = r1 − r2`;
//! more: a symmetric 3×3 inverse by cofactors). Planar pairs
//! (SPEC.md §4) use the spatial formulas with the out-of-plane components zero, restricted to
//! `[v_x, v_y, ω_z]`.

use crate::model::{Distribution, Pair};
use crate::sym::{Expr, M3, V3, c, input};

type S6 = [[Expr; 6]; 6];

fn zero6() -> S6 {
    [[c(0.0); 6]; 6]
}

fn eye6() -> S6 {
    let mut m = zero6();
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = c(1.0);
    }
    m
}

/// `N(r)`: lower-left block `−S(r)`.
fn n_of(r: &V3) -> S6 {
    let mut m = zero6();
    let s = r.skew();
    for i in 0..3 {
        for j in 0..3 {
            m[3 + i][j] = -s.0[i][j];
        }
    }
    m
}

fn add(a: &S6, b: &S6) -> S6 {
    let mut m = *a;
    for i in 0..6 {
        for j in 0..6 {
            m[i][j] = a[i][j] + b[i][j];
        }
    }
    m
}

fn scale(a: &S6, s: f64) -> S6 {
    a.map(|r| r.map(|x| x * s))
}

fn tr(a: &S6) -> S6 {
    core::array::from_fn(|i| core::array::from_fn(|j| a[j][i]))
}

fn mat_vec(a: &S6, v: &[Expr; 6]) -> [Expr; 6] {
    core::array::from_fn(|i| crate::sym::ops::dot(&a[i], v))
}

fn vadd(a: &[Expr; 6], b: &[Expr; 6]) -> [Expr; 6] {
    core::array::from_fn(|i| a[i] + b[i])
}

/// `L`, `Φ`, `Ψ` blocks of `kind` at the grasp vectors `r` (SPEC.md §2 table, §5 for N > 2).
/// `Φ` is kept as blocks where they are sparse; the orthogonal kind's `Φ_i = L_iᵀ(LLᵀ)⁻¹` is dense,
/// so it is applied as an operator instead ([`Blocks::phi_times`], [`Blocks::phi_t_times`]).
/// `psi[i][k]` is the block in block row `i`, column block `k − 1` (`psi[i][0]` unused).
struct Blocks {
    r: Vec<V3>,
    l: Vec<S6>,
    /// `None` for the orthogonal kind.
    phi: Option<Vec<S6>>,
    psi: Vec<Vec<S6>>,
}

impl Blocks {
    fn new(kind: &Distribution, r: &[V3]) -> Blocks {
        let n = r.len();
        let i6 = eye6();
        let l: Vec<S6> = r.iter().map(|ri| add(&i6, &n_of(ri))).collect();
        let linv: Vec<S6> = r
            .iter()
            .map(|ri| add(&i6, &scale(&n_of(ri), -1.0)))
            .collect();
        let mut psi = vec![vec![zero6(); n]; n];
        if n == 2 && matches!(kind, Distribution::MasterSlave) {
            // Ψ1 = −L1⁻¹L2 = −(I + N(r2 − r1)), Ψ2 = I.
            psi[0][1] = scale(&add(&i6, &n_of(&(r[1] - r[0]))), -1.0);
            psi[1][1] = i6;
        } else {
            // Column block k − 1: −L_1⁻¹ in block row 1, L_k⁻¹ in block row k.
            for k in 1..n {
                psi[0][k] = scale(&linv[0], -1.0);
                psi[k][k] = linv[k];
            }
        }
        let weighted = |c: &dyn Fn(usize) -> f64| -> Option<Vec<S6>> {
            Some((0..n).map(|i| scale(&linv[i], c(i))).collect())
        };
        let phi = match kind {
            Distribution::MasterSlave => Some(
                (0..n)
                    .map(|i| if i == 0 { linv[0] } else { zero6() })
                    .collect(),
            ),
            Distribution::Weighted { c } => weighted(&|i| c.get(i).copied().unwrap_or(0.0)),
            Distribution::NoSqueeze => weighted(&|_| 1.0 / n as f64),
            Distribution::Orthogonal => None,
        };
        Blocks {
            r: r.to_vec(),
            l,
            phi,
            psi,
        }
    }

    /// `[Φ_i y]`; orthogonal: `Φ_i y = L_iᵀ (LLᵀ)⁻¹ y`, the solve done once.
    fn phi_times(&self, y: &[Expr; 6]) -> Vec<[Expr; 6]> {
        match &self.phi {
            Some(phi) => phi.iter().map(|p| mat_vec(p, y)).collect(),
            None => {
                let z = lllt_inverse_times(&self.r, y);
                self.l.iter().map(|l| mat_vec(&tr(l), &z)).collect()
            }
        }
    }

    /// `Σ_i Φ_iᵀ t_i`; orthogonal: `(LLᵀ)⁻¹ Σ_i L_i t_i`.
    fn phi_t_times(&self, t: &[[Expr; 6]]) -> [Expr; 6] {
        match &self.phi {
            Some(phi) => sum(phi.iter().zip(t).map(|(p, ti)| mat_vec(&tr(p), ti))),
            None => lllt_inverse_times(
                &self.r,
                &sum(self.l.iter().zip(t).map(|(l, ti)| mat_vec(l, ti))),
            ),
        }
    }

    /// `Σ_i Ψ_ikᵀ t_i`, constraint block `k` (`A q̇`'s rows `M(k − 1)…`).
    fn psi_t_times(&self, k: usize, t: &[[Expr; 6]]) -> [Expr; 6] {
        sum(self
            .psi
            .iter()
            .zip(t)
            .map(|(p, ti)| mat_vec(&tr(&p[k]), ti)))
    }
}

/// `Σ` of 6-vectors, added in order.
fn sum(mut terms: impl Iterator<Item = [Expr; 6]>) -> [Expr; 6] {
    let first = terms.next().unwrap_or([c(0.0); 6]);
    terms.fold(first, |acc, t| vadd(&acc, &t))
}

/// `(LLᵀ)⁻¹ u` without forming the 6×6 inverse: with `E_i = −S(r_i)`, `Ē = Σ E_i = −S(Σ r_i)`,
/// `LLᵀ = [[N I, Ēᵀ], [Ē, N I + Σ E_iE_iᵀ]]` has the Schur complement `N I + Σ S(d_i)S(d_i)ᵀ`
/// (`d_i = r_i − r̄`) with inverse `K`; with `s = K(u_n − Ē u_f / N)`,
/// `(LLᵀ)⁻¹u = [(u_f − Ēᵀ s)/N; s]`. For two arms `K = (2I + ½ddᵀ)/(4 + |d|²)`, `d = r_1 − r_2`
/// (≈ 40 operations instead of a dense 6×6 product); for more, `K` is the symmetric 3×3 inverse
/// by cofactors.
fn lllt_inverse_times(r: &[V3], u: &[Expr; 6]) -> [Expr; 6] {
    let n = r.len() as f64;
    // (Built first, as the two-arm kernels always did: the node order decides the emitted order
    // of commutative operands.)
    let d = (r.len() == 2).then(|| r[0] - r[1]);
    // Ē v = −(Σ r_i) × v, Ēᵀ v = (Σ r_i) × v.
    let total = r.iter().skip(1).fold(r[0], |s, ri| s + *ri);
    let uf = V3([u[0], u[1], u[2]]);
    let un = V3([u[3], u[4], u[5]]);
    let e_uf = total.cross(&uf);
    // w = u_n − Ē u_f / N = u_n + (Σ r_i) × u_f / N.
    let w = V3(core::array::from_fn(|i| un.0[i] + (1.0 / n) * e_uf.0[i]));
    let s = if let Some(d) = d {
        // s = K w = (2w + ½d(d·w))/(4 + |d|²), one division.
        let inv_denom = c(1.0) / (4.0 + d.dot(&d));
        let half_dw = 0.5 * d.dot(&w);
        V3(core::array::from_fn(|i| {
            (2.0 * w.0[i] + d.0[i] * half_dw) * inv_denom
        }))
    } else {
        let mean = total.scale(c(1.0 / n));
        let mut k = M3::from_f64([[n, 0.0, 0.0], [0.0, n, 0.0], [0.0, 0.0, n]]);
        for ri in r {
            let d = *ri - mean;
            let dd = d.dot(&d);
            for i in 0..3 {
                for j in 0..3 {
                    let diag = if i == j { dd } else { c(0.0) };
                    k.0[i][j] = k.0[i][j] + diag - d.0[i] * d.0[j];
                }
            }
        }
        symmetric_inverse_times(&k, &w)
    };
    let et_s = total.cross(&s);
    core::array::from_fn(|i| {
        if i < 3 {
            (1.0 / n) * (uf.0[i] - et_s.0[i])
        } else {
            s.0[i - 3]
        }
    })
}

/// `S⁻¹ w` for a symmetric 3×3 `S` by cofactors (`S⁻¹ = adj(S)/det S`), one division.
fn symmetric_inverse_times(s: &M3, w: &V3) -> V3 {
    let m = &s.0;
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[1][2];
    let c01 = m[0][2] * m[1][2] - m[0][1] * m[2][2];
    let c02 = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    let c11 = m[0][0] * m[2][2] - m[0][2] * m[0][2];
    let c12 = m[0][1] * m[0][2] - m[0][0] * m[1][2];
    let c22 = m[0][0] * m[1][1] - m[0][1] * m[0][1];
    let inv_det = c(1.0) / (m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02);
    let adj = M3([[c00, c01, c02], [c01, c11, c12], [c02, c12, c22]]);
    (adj * *w).scale(inv_det)
}

/// Task rows of the spatial coordinates: all six, or `[v_x, v_y, ω_z]`.
pub fn task_rows(pair: &Pair) -> Vec<usize> {
    if pair.planar {
        vec![0, 1, 5]
    } else {
        (0..6).collect()
    }
}

/// A task-space input vector (argument `slot`) as a spatial 6-vector (out-of-plane entries zero).
fn task_input(pair: &Pair, slot: u16) -> [Expr; 6] {
    task_block(pair, slot, 0)
}

/// The task-space block of argument `slot` from its entry `offset` on, as a spatial 6-vector.
fn task_block(pair: &Pair, slot: u16, offset: usize) -> [Expr; 6] {
    let mut v = [c(0.0); 6];
    for (k, &row) in task_rows(pair).iter().enumerate() {
        v[row] = input(slot, offset + k);
    }
    v
}

fn restrict(pair: &Pair, v: &[Expr; 6]) -> Vec<Expr> {
    task_rows(pair).iter().map(|&r| v[r]).collect()
}

fn v3_input(slot: u16) -> V3 {
    V3([input(slot, 0), input(slot, 1), input(slot, 2)])
}

fn m3_input(slot: u16) -> M3 {
    M3(core::array::from_fn(|i| {
        core::array::from_fn(|j| input(slot, 3 * i + j))
    }))
}

fn flat(m: &M3) -> Vec<Expr> {
    m.0.iter().flat_map(|r| r.iter().copied()).collect()
}

/// Grasp vector as the distribution sees it (`r_z` dropped when planar).
fn effective(pair: &Pair, r: &V3) -> V3 {
    if pair.planar {
        V3([r.0[0], r.0[1], c(0.0)])
    } else {
        *r
    }
}

/// Outputs of [`object_kinematics`], each a flat list; the constraint quantities hold arm `k`
/// (against arm 1) at index `k − 1`.
pub struct ObjectKinematics {
    pub r: Vec<Vec<Expr>>,
    pub p_o: Vec<Expr>,
    pub rot_o: Vec<Expr>,
    pub nu_obj: Vec<Expr>,
    pub a_qd: Vec<Vec<Expr>>,
    pub closure_dp: Vec<Vec<Expr>>,
    pub closure_rot: Vec<Vec<Expr>>,
}

/// Argument slots of [`object_kinematics`] for `n` arms: tip `i`'s position and rotation
/// (row-major) in slots `2i`, `2i + 1`, its task twist in slot `2n + i`.
pub fn kinematics_slots(i: usize, n: usize) -> (u16, u16, u16) {
    let s = |x: usize| u16::try_from(x).unwrap_or(u16::MAX);
    (s(2 * i), s(2 * i + 1), s(2 * n + i))
}

/// `r_i = R_i g_i`, `p_o = p_1 + r_1`, `R_o = R_1 G_1`, `ν_obj = Φᵀ[Jq̇]` (U eq. 36), velocity
/// closure `A q̇ = Ψᵀ[Jq̇]` (eq. 38) per block, and for every arm k ≥ 2 the position closure
/// `p_ok − p_o` and `vee(R_ok R_oᵀ − R_o R_okᵀ)/2` (`sin θ` times the axis). Inputs: see
/// [`kinematics_slots`].
pub fn object_kinematics(pair: &Pair) -> ObjectKinematics {
    let n = pair.arms.len();
    let tips: Vec<(V3, M3)> = (0..n)
        .map(|i| {
            let (p, rot, _) = kinematics_slots(i, n);
            (v3_input(p), m3_input(rot))
        })
        .collect();
    let g = |i: usize| {
        (
            V3::from_f64(pair.arms[i].grasp.xyz),
            M3::from_f64(pair.arms[i].grasp.rot),
        )
    };
    let r: Vec<V3> = (0..n).map(|i| tips[i].1 * g(i).0).collect();
    let p_o = tips[0].0 + r[0];
    let rot_o = tips[0].1 * g(0).1;
    let re: Vec<V3> = r.iter().map(|ri| effective(pair, ri)).collect();
    let b = Blocks::new(&pair.distribution, &re);
    let tw: Vec<[Expr; 6]> = (0..n)
        .map(|i| task_input(pair, kinematics_slots(i, n).2))
        .collect();
    let nu = b.phi_t_times(&tw);
    let vee = |m: &M3| {
        vec![
            0.5 * (m.0[2][1] - m.0[1][2]),
            0.5 * (m.0[0][2] - m.0[2][0]),
            0.5 * (m.0[1][0] - m.0[0][1]),
        ]
    };
    let others = 1..n;
    ObjectKinematics {
        r: r.iter().map(|ri| ri.0.to_vec()).collect(),
        p_o: p_o.0.to_vec(),
        rot_o: flat(&rot_o),
        nu_obj: restrict(pair, &nu),
        a_qd: others
            .clone()
            .map(|k| restrict(pair, &b.psi_t_times(k, &tw)))
            .collect(),
        closure_dp: others
            .clone()
            .map(|k| (tips[k].0 + r[k] - p_o).0.to_vec())
            .collect(),
        closure_rot: others
            .map(|k| vee(&(tips[k].1 * g(k).1 * rot_o.transpose())))
            .collect(),
    }
}

/// Outputs of [`object_wrenches`], per arm.
pub struct ObjectWrenches {
    pub acc: Vec<Vec<Expr>>,
    pub f: Vec<Vec<Expr>>,
}

/// Argument slots of [`object_wrenches`] for `n` arms: object rotation 0, `r_i` `1 + i`, object
/// twist `n + 1`, commanded object acceleration `n + 2`, internal wrench `ε` (all `M(n − 1)`
/// entries) `n + 3`, `J̇_i q̇_i` `n + 4 + i`.
pub fn wrenches_slot(what: WrenchArg, n: usize) -> u16 {
    let s = match what {
        WrenchArg::RotO => 0,
        WrenchArg::R(i) => 1 + i,
        WrenchArg::Nu => n + 1,
        WrenchArg::Xdd => n + 2,
        WrenchArg::Eps => n + 3,
        WrenchArg::Jdqd(i) => n + 4 + i,
    };
    u16::try_from(s).unwrap_or(u16::MAX)
}

/// The arguments of [`object_wrenches`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrenchArg {
    RotO,
    R(usize),
    Nu,
    Xdd,
    Eps,
    Jdqd(usize),
}

/// Outputs (SPEC.md §3, §5, inverse-dynamics form): the tip accelerations
/// `J_i q̈_i = L_iᵀẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i` and the contact wrenches
/// `f_ci = Φ_i Y + Σ_k Ψ_ik ε_k`, `Y = Λẍ + [−m g; ω × K_c ω]`, `K_c = R_o K R_oᵀ` (U eq. 4–5,
/// 14). Inputs: see [`wrenches_slot`].
pub fn object_wrenches(pair: &Pair) -> ObjectWrenches {
    let n = pair.arms.len();
    let slot = |a: WrenchArg| wrenches_slot(a, n);
    let rot_o = m3_input(slot(WrenchArg::RotO));
    let r: Vec<V3> = (0..n).map(|i| v3_input(slot(WrenchArg::R(i)))).collect();
    let nu = task_input(pair, slot(WrenchArg::Nu));
    let w = V3([nu[3], nu[4], nu[5]]);
    let xdd = task_input(pair, slot(WrenchArg::Xdd));
    let m_task = task_rows(pair).len();
    let eps: Vec<[Expr; 6]> = (0..n)
        .map(|k| task_block(pair, slot(WrenchArg::Eps), m_task * k.saturating_sub(1)))
        .collect();
    let jdqd: Vec<[Expr; 6]> = (0..n)
        .map(|i| task_input(pair, slot(WrenchArg::Jdqd(i))))
        .collect();
    let re: Vec<V3> = r.iter().map(|ri| effective(pair, ri)).collect();
    let b = Blocks::new(&pair.distribution, &re);
    let m = pair.object.mass;
    let k_c = rot_o * M3::from_f64(pair.object.inertia) * rot_o.transpose();
    let wd = V3([xdd[3], xdd[4], xdd[5]]);
    let gyro = w.cross(&(k_c * w));
    let kwd = k_c * wd;
    let g = pair.gravity;
    let mut y: [Expr; 6] = core::array::from_fn(|i| {
        if i < 3 {
            m * xdd[i] - m * g[i]
        } else {
            kwd.0[i - 3] + gyro.0[i - 3]
        }
    });
    if pair.planar {
        // Planar task space: only [f_x, f_y, n_z] of Y enter.
        for i in [2, 3, 4] {
            y[i] = c(0.0);
        }
    }
    let phi_y = b.phi_times(&y);
    let (mut acc, mut f) = (Vec::new(), Vec::new());
    for i in 0..n {
        let lt = mat_vec(&tr(&b.l[i]), &xdd);
        let cen = w.cross(&re[i]).cross(&w);
        let a: [Expr; 6] =
            core::array::from_fn(|k| lt[k] + if k < 3 { cen.0[k] } else { c(0.0) } - jdqd[i][k]);
        let internal = (1..n).map(|k| mat_vec(&b.psi[i][k], &eps[k]));
        let fi = internal.fold(phi_y[i], |acc, t| vadd(&acc, &t));
        acc.push(restrict(pair, &a));
        f.push(restrict(pair, &fi));
    }
    ObjectWrenches { acc, f }
}
