//! The object side of the closed chain, symbolically (SPEC.md §2–3, U §2–3, eq. 4–14): from the
//! two tips' poses and twists to the object pose, twist and closure residuals; from a commanded
//! object acceleration and internal wrench to each arm's task acceleration and contact wrench.
//!
//! Written densely in 6×6 blocks (`L_i = I + N(r_i)`, `N(r)` = lower-left `−S(r)`): the pair's
//! distribution kind, weights, object mass and inertia and grasp offsets are literals, so the
//! identity and zero blocks and the kind's structure fold away while the formulas are built; the
//! orthogonal kind's dense `Φ = Lᵀ(LLᵀ)⁻¹` is applied as an operator, `(LLᵀ)⁻¹` through the
//! closed form of its Schur complement `K = (2I + ½ddᵀ)/(4 + |d|²)`, `d = r1 − r2`. Planar pairs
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

/// `L`, `Φ`, `Ψ` blocks of `kind` at the grasp vectors `r` (SPEC.md §2 table). `Φ` is kept as
/// blocks where they are sparse; the orthogonal kind's `Φ_i = L_iᵀ(LLᵀ)⁻¹` is dense, so it is
/// applied as an operator instead ([`Blocks::phi_times`], [`Blocks::phi_t_times`]).
struct Blocks {
    r: [V3; 2],
    l: [S6; 2],
    /// `None` for the orthogonal kind.
    phi: Option<[S6; 2]>,
    psi: [S6; 2],
}

impl Blocks {
    fn new(kind: &Distribution, r: &[V3; 2]) -> Blocks {
        let i6 = eye6();
        let n = [n_of(&r[0]), n_of(&r[1])];
        let l = [add(&i6, &n[0]), add(&i6, &n[1])];
        let linv = [add(&i6, &scale(&n[0], -1.0)), add(&i6, &scale(&n[1], -1.0))];
        let weighted = |c1: f64, c2: f64| Blocks {
            r: *r,
            l,
            phi: Some([scale(&linv[0], c1), scale(&linv[1], c2)]),
            psi: [scale(&linv[0], -1.0), linv[1]],
        };
        match kind {
            Distribution::MasterSlave => Blocks {
                r: *r,
                l,
                phi: Some([linv[0], zero6()]),
                // Ψ1 = −L1⁻¹L2 = −(I + N(r2 − r1)), Ψ2 = I.
                psi: [scale(&add(&i6, &n_of(&(r[1] - r[0]))), -1.0), i6],
            },
            Distribution::Weighted { c } => weighted(c[0], c[1]),
            Distribution::NoSqueeze => weighted(0.5, 0.5),
            Distribution::Orthogonal => Blocks {
                r: *r,
                l,
                phi: None,
                psi: [scale(&linv[0], -1.0), linv[1]],
            },
        }
    }

    /// `[Φ_1 y, Φ_2 y]`; orthogonal: `Φ_i y = L_iᵀ (LLᵀ)⁻¹ y`, the solve done once.
    fn phi_times(&self, y: &[Expr; 6]) -> [[Expr; 6]; 2] {
        match &self.phi {
            Some(phi) => [mat_vec(&phi[0], y), mat_vec(&phi[1], y)],
            None => {
                let z = lllt_inverse_times(&self.r, y);
                [mat_vec(&tr(&self.l[0]), &z), mat_vec(&tr(&self.l[1]), &z)]
            }
        }
    }

    /// `Φ_1ᵀ t_1 + Φ_2ᵀ t_2`; orthogonal: `(LLᵀ)⁻¹ (L_1 t_1 + L_2 t_2)`.
    fn phi_t_times(&self, t: &[[Expr; 6]; 2]) -> [Expr; 6] {
        match &self.phi {
            Some(phi) => vadd(&mat_vec(&tr(&phi[0]), &t[0]), &mat_vec(&tr(&phi[1]), &t[1])),
            None => lllt_inverse_times(
                &self.r,
                &vadd(&mat_vec(&self.l[0], &t[0]), &mat_vec(&self.l[1], &t[1])),
            ),
        }
    }
}

/// `(LLᵀ)⁻¹ u` without forming the 6×6 inverse: `LLᵀ = [[2I, −Ē], [Ē, 2I + E_1E_1ᵀ + E_2E_2ᵀ]]`
/// (`E_i = −S(r_i)`, `Ē = E_1 + E_2 = −S(r_1 + r_2)`), whose Schur complement has the closed-form
/// inverse `K = (2I + ½ddᵀ)/(4 + |d|²)`, `d = r_1 − r_2`. With `s = K(u_n − ½Ē u_f)`:
/// `(LLᵀ)⁻¹u = [½(u_f − Ēᵀ s); s]` (≈ 40 operations instead of a dense 6×6 product).
fn lllt_inverse_times(r: &[V3; 2], u: &[Expr; 6]) -> [Expr; 6] {
    let d = r[0] - r[1];
    // Ē v = −(r_1 + r_2) × v, Ēᵀ v = (r_1 + r_2) × v.
    let sum = r[0] + r[1];
    let uf = V3([u[0], u[1], u[2]]);
    let un = V3([u[3], u[4], u[5]]);
    let e_uf = sum.cross(&uf);
    // w = u_n − ½Ē u_f = u_n + ½(r_1 + r_2) × u_f.
    let w = V3(core::array::from_fn(|i| un.0[i] + 0.5 * e_uf.0[i]));
    // s = K w = (2w + ½d(d·w))/(4 + |d|²), one division.
    let inv_denom = c(1.0) / (4.0 + d.dot(&d));
    let half_dw = 0.5 * d.dot(&w);
    let s = V3(core::array::from_fn(|i| {
        (2.0 * w.0[i] + d.0[i] * half_dw) * inv_denom
    }));
    let et_s = sum.cross(&s);
    core::array::from_fn(|i| {
        if i < 3 {
            0.5 * (uf.0[i] - et_s.0[i])
        } else {
            s.0[i - 3]
        }
    })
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
    let mut v = [c(0.0); 6];
    for (k, &row) in task_rows(pair).iter().enumerate() {
        v[row] = input(slot, k);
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

/// Outputs of [`object_kinematics`], each a flat list.
pub struct ObjectKinematics {
    pub r: [Vec<Expr>; 2],
    pub p_o: Vec<Expr>,
    pub rot_o: Vec<Expr>,
    pub nu_obj: Vec<Expr>,
    pub a_qd: Vec<Expr>,
    pub closure_dp: Vec<Expr>,
    pub closure_rot: Vec<Expr>,
}

/// Inputs: tip 1 position (slot 0) and rotation (slot 1, row-major), tip 2 (slots 2, 3), tip
/// twists in task coordinates (slots 4, 5). `r_i = R_i g_i`, `p_o = p_1 + r_1`,
/// `R_o = R_1 G_1`, `ν_obj = Φᵀ[Jq̇]` (U eq. 36), velocity closure `A q̇ = Ψᵀ[Jq̇]` (eq. 38), the
/// position closure `p_o2 − p_o` and `vee(R_o2 R_oᵀ − R_o R_o2ᵀ)/2` (`sin θ` times the axis).
pub fn object_kinematics(pair: &Pair) -> ObjectKinematics {
    let tips = [(v3_input(0), m3_input(1)), (v3_input(2), m3_input(3))];
    let g = |i: usize| {
        (
            V3::from_f64(pair.arms[i].grasp.xyz),
            M3::from_f64(pair.arms[i].grasp.rot),
        )
    };
    let r = [tips[0].1 * g(0).0, tips[1].1 * g(1).0];
    let p_o = tips[0].0 + r[0];
    let rot_o = tips[0].1 * g(0).1;
    let p_o2 = tips[1].0 + r[1];
    let rot_o2 = tips[1].1 * g(1).1;
    let re = [effective(pair, &r[0]), effective(pair, &r[1])];
    let b = Blocks::new(&pair.distribution, &re);
    let tw = [task_input(pair, 4), task_input(pair, 5)];
    let nu = b.phi_t_times(&tw);
    let aq = vadd(
        &mat_vec(&tr(&b.psi[0]), &tw[0]),
        &mat_vec(&tr(&b.psi[1]), &tw[1]),
    );
    let dr = rot_o2 * rot_o.transpose();
    let vee = |m: &M3| {
        vec![
            0.5 * (m.0[2][1] - m.0[1][2]),
            0.5 * (m.0[0][2] - m.0[2][0]),
            0.5 * (m.0[1][0] - m.0[0][1]),
        ]
    };
    ObjectKinematics {
        r: [r[0].0.to_vec(), r[1].0.to_vec()],
        p_o: p_o.0.to_vec(),
        rot_o: flat(&rot_o),
        nu_obj: restrict(pair, &nu),
        a_qd: restrict(pair, &aq),
        closure_dp: (p_o2 - p_o).0.to_vec(),
        closure_rot: vee(&dr),
    }
}

/// Outputs of [`object_wrenches`].
pub struct ObjectWrenches {
    pub acc: [Vec<Expr>; 2],
    pub f: [Vec<Expr>; 2],
}

/// Inputs: object rotation (slot 0), `r_1`, `r_2` (slots 1, 2), object twist `ν_obj` (slot 3,
/// task coordinates), commanded object acceleration `ẍ` (slot 4) and internal wrench `ε` (slot 5),
/// `J̇_i q̇_i` (slots 6, 7). Outputs (SPEC.md §3, inverse-dynamics form): the tip accelerations
/// `J_i q̈_i = L_iᵀẍ + [(ω × r_i) × ω; 0] − J̇_i q̇_i` and the contact wrenches
/// `f_ci = Φ_i Y + Ψ_i ε`, `Y = Λẍ + [−m g; ω × K_c ω]`, `K_c = R_o K R_oᵀ` (U eq. 4–5, 14).
pub fn object_wrenches(pair: &Pair) -> ObjectWrenches {
    let rot_o = m3_input(0);
    let r = [v3_input(1), v3_input(2)];
    let nu = task_input(pair, 3);
    let w = V3([nu[3], nu[4], nu[5]]);
    let xdd = task_input(pair, 4);
    let eps = task_input(pair, 5);
    let jdqd = [task_input(pair, 6), task_input(pair, 7)];
    let re = [effective(pair, &r[0]), effective(pair, &r[1])];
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
    let arm = |i: usize| {
        let lt = mat_vec(&tr(&b.l[i]), &xdd);
        let cen = w.cross(&re[i]).cross(&w);
        let acc: [Expr; 6] =
            core::array::from_fn(|k| lt[k] + if k < 3 { cen.0[k] } else { c(0.0) } - jdqd[i][k]);
        let f = vadd(&phi_y[i], &mat_vec(&b.psi[i], &eps));
        (restrict(pair, &acc), restrict(pair, &f))
    };
    let (a1, f1) = arm(0);
    let (a2, f2) = arm(1);
    ObjectWrenches {
        acc: [a1, a2],
        f: [f1, f2],
    }
}
