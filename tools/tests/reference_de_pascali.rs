//! De Pascali et al. 2019 (P) in its own conventions, for N = 2, 3, 4 end effectors: `G = L`
//! (with `r^P = −r`), `G Āᵀ = 0` (eq. 24, with SPEC.md's sign; P's printed sign fails), the rigid
//! grasp `Ā ẋ = 0`, `Ā ẍ = b̄`, `ẍ = Gᵀẍ_o + b` on solved motions, `h^int ∈ Ker(G)` (eq. 25),
//! Lemma 2, and the N-arm KKT against P's Gauss-principle interaction wrenches (eq. 10) on the
//! real arms (end-effector inertias `Λ_i`).

#![allow(clippy::needless_range_loop)]
mod reference_fixtures;
use coopdyn_runtime::model::PairModel;
use coopdyn_tools::reference::util::skew;
use coopdyn_tools::reference::{
    DePascaliGeometry, ReferenceError, XorShift64, bias, distribution_matrices,
    end_effector_inertia, grasp_vectors, interaction_wrenches, internal_wrenches,
    kkt_forward_dynamics, object_inertia_matrix, task_jacobian, task_jacobian_dot_qd,
};
use nalgebra::{DMatrix, DVector, Vector3};
use reference_fixtures::chain::*;
use reference_fixtures::n_arms::*;
use reference_fixtures::*;

fn rand3(rng: &mut XorShift64, s: f64) -> Vector3<f64> {
    Vector3::new(rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s))
}

/// Random geometry of `n` end effectors (planar: in the x-y plane, ω along z).
fn random_geometry(rng: &mut XorShift64, n: usize, planar: bool) -> DePascaliGeometry {
    let flat = |v: Vector3<f64>| {
        if planar {
            Vector3::new(v[0], v[1], 0.0)
        } else {
            v
        }
    };
    let p_o = flat(rand3(rng, 1.0));
    let p = (0..n).map(|_| flat(rand3(rng, 1.0))).collect();
    let w = rand3(rng, 2.0);
    let w = if planar {
        Vector3::new(0.0, 0.0, w[2])
    } else {
        w
    };
    DePascaliGeometry::new(p_o, p, w, planar).unwrap()
}

/// A random symmetric positive-definite k×k inertia.
fn random_spd(rng: &mut XorShift64, k: usize) -> DMatrix<f64> {
    let a = DMatrix::from_fn(k, k, |_, _| rng.uniform(-1.0, 1.0));
    &a * a.transpose() + DMatrix::identity(k, k) * 0.5
}

/// Random geometries for N = 2, 3, 4, spatial and planar, and the geometries of every fixture
/// pair on closure-consistent states.
fn geometries() -> Vec<DePascaliGeometry> {
    let mut rng = XorShift64::new(41);
    let mut out = Vec::new();
    for n in 2..=4 {
        for planar in [false, true] {
            out.extend((0..100).map(|_| random_geometry(&mut rng, n, planar)));
        }
    }
    for pair in every_pair() {
        for s in states(pair, 42, 25) {
            out.push(DePascaliGeometry::of_pair(pair, s.q.as_slice(), s.qd.as_slice()).unwrap());
        }
    }
    out
}

#[test]
fn grasp_matrix_is_unserens_l_with_r_p_the_other_way() {
    for pair in every_pair() {
        for s in states(pair, 43, 50) {
            let geo = DePascaliGeometry::of_pair(pair, s.q.as_slice(), s.qd.as_slice()).unwrap();
            let r = grasp_vectors(pair, s.q.as_slice()).unwrap();
            for (rp, ru) in geo.r_p().iter().zip(&r) {
                assert!((rp + ru).amax() < 1e-14, "{}: r^P = −r", pair.name);
            }
            let l = distribution_matrices(&pair.distribution, &r, pair.planar)
                .unwrap()
                .l;
            assert!(
                (geo.grasp_matrix() - l).amax() < 1e-14,
                "{}: G = L",
                pair.name
            );
            // ω_o is the object twist's angular part.
            let w = geo.omega_o;
            let nu_w = if pair.planar { s.nu[2] } else { s.nu[5] };
            assert!((w[2] - nu_w).abs() < 1e-12, "{}", pair.name);
        }
    }
}

#[test]
fn a_bar_spans_ker_g_with_the_spec_sign_and_not_with_the_printed_one() {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(44);
    for geo in geometries() {
        let (n, k) = (geo.arms(), geo.dim());
        let (g, a, b, bb) = (geo.grasp_matrix(), geo.a_bar(), geo.b(), geo.b_bar());
        assert_eq!(a.shape(), (k * (n - 1), k * n));
        assert_eq!(bb.len(), k * (n - 1));
        let scale = 1.0 + g.amax() * a.amax();
        let e = [
            (&g * a.transpose()).amax() / scale,        // eq. 24
            (&a * g.transpose()).amax() / scale,        // Ā Gᵀ = 0
            (&a * &b - &bb).amax() / (1.0 + bb.amax()), // Ā b = b̄ (Lemma 2's proof)
        ];
        assert!(
            e.iter().all(|x| *x < 1e-14),
            "N = {n} planar {}: {e:?}",
            geo.planar
        );
        worst = e.iter().fold(worst, |m, x| m.max(*x));
        // Ker(G) = Im(Āᵀ): rank Ā = k(N − 1) = kN − rank G.
        let sa = a.transpose().singular_values();
        assert!(sa.min() > 1e-3 * sa.max(), "rank Ā");
        assert_eq!(g.rank(1e-10), k);
        // Every Āᵀ z is internal: G Āᵀ z = 0.
        let z = DVector::from_fn(k * (n - 1), |_, _| rng.uniform(-5.0, 5.0));
        assert!((&g * (a.transpose() * z)).amax() < 1e-13);
        // P's printed offsets r_1i = p_1 − p_i (X_k with S(p_1 − p_k)) break eq. 24.
        if !geo.planar {
            let mut wrong = DMatrix::<f64>::zeros(6 * (n - 1), 6 * n);
            for kk in 1..n {
                let mut x = DMatrix::<f64>::identity(6, 6);
                x.view_mut((3, 0), (3, 3))
                    .copy_from(&skew(&(geo.p[0] - geo.p[kk])));
                wrong
                    .view_mut((6 * (kk - 1), 0), (6, 6))
                    .copy_from(&(-x.transpose()));
                wrong
                    .view_mut((6 * (kk - 1), 6 * kk), (6, 6))
                    .fill_with_identity();
            }
            let d = geo.p[1] - geo.p[0];
            if d.norm() > 0.1 {
                assert!(
                    (&g * wrong.transpose()).amax() > 0.1,
                    "the printed sign fails eq. 24"
                );
            }
        }
    }
    println!("G Āᵀ = 0, Ā Gᵀ = 0, Ā b = b̄ within {worst:e}");
}

#[test]
fn solved_motions_satisfy_the_rigid_grasp_constraints() {
    // ẋ = Gᵀẋ_o, Ā ẋ = 0 (eq. 3a), and ẍ = Gᵀẍ_o + b, Ā ẍ = b̄ (eq. 3b, 23) with the tip
    // accelerations J_i q̈_i + J̇_i q̇_i of the KKT solution.
    let mut worst = 0.0f64;
    for pair in every_pair() {
        let k = k_of(pair);
        let mut rng = XorShift64::new(45);
        for s in states(pair, 46, 50) {
            let tau = rand_vec(&mut rng, s.q.len(), 20.0);
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), tau.as_slice())
                .unwrap();
            let geo = DePascaliGeometry::of_pair(pair, s.q.as_slice(), s.qd.as_slice()).unwrap();
            let (g, a) = (geo.grasp_matrix(), geo.a_bar());
            let n = pair.arms.len();
            let (mut xd, mut xdd) = (DVector::zeros(k * n), DVector::zeros(k * n));
            let (q, qd, qdd) = (split(pair, &s.q), split(pair, &s.qd), split(pair, &sol.qdd));
            for (i, arm) in pair.arms.iter().enumerate() {
                let j = task_jacobian(arm, q[i], pair.planar).unwrap();
                let jd = task_jacobian_dot_qd(arm, q[i], qd[i], pair.planar).unwrap();
                xd.rows_mut(k * i, k)
                    .copy_from(&(&j * DVector::from_column_slice(qd[i])));
                let acc = &j * DVector::from_column_slice(qdd[i]) + jd;
                xdd.rows_mut(k * i, k).copy_from(&acc);
            }
            let (sv, sa) = (1.0 + xd.amax(), 1.0 + xdd.amax());
            let e = [
                (&xd - g.transpose() * &s.nu).amax() / sv,
                (&a * &xd).amax() / sv,
                (&xdd - g.transpose() * &sol.xdd_c - geo.b()).amax() / sa,
                (&a * &xdd - geo.b_bar()).amax() / sa,
            ];
            assert!(e.iter().all(|x| *x < 1e-12), "{}: {e:?}", pair.name);
            worst = e.iter().fold(worst, |m, x| m.max(*x));
        }
    }
    println!("rigid-grasp constraints on solved motions within {worst:e}");
}

#[test]
fn internal_wrenches_are_internal_and_lemma_2() {
    let mut rng = XorShift64::new(47);
    let (mut worst_ker, mut worst_form, mut worst_l2) = (0.0f64, 0.0f64, 0.0f64);
    for geo in geometries() {
        let (n, k) = (geo.arms(), geo.dim());
        let m: Vec<DMatrix<f64>> = (0..n).map(|_| random_spd(&mut rng, k)).collect();
        let (g, a, bb) = (geo.grasp_matrix(), geo.a_bar(), geo.b_bar());
        let h_sigma = DVector::from_fn(k * n, |_, _| rng.uniform(-20.0, 20.0));
        let h_int = internal_wrenches(&a, &bb, &m, &h_sigma).unwrap();
        // eq. 25: G h^int = 0 (relative to the size of G's terms).
        let e = (&g * &h_int).amax() / (1.0 + g.amax() * h_int.amax());
        assert!(e < 1e-14, "N = {n}: G h^int = {e:e}");
        worst_ker = worst_ker.max(e);
        // h^int maintains the formation: ẍ = M⁻¹(h^Σ + h^int) satisfies Ā ẍ = b̄.
        let mut xdd = DVector::zeros(k * n);
        for i in 0..n {
            let rhs = h_sigma.rows(k * i, k) + h_int.rows(k * i, k);
            xdd.rows_mut(k * i, k)
                .copy_from(&m[i].clone().lu().solve(&rhs).unwrap());
        }
        let e = (&a * &xdd - &bb).amax() / (1.0 + xdd.amax() * a.amax());
        assert!(e < 1e-13, "N = {n}: Ā ẍ − b̄ = {e:e}");
        worst_form = worst_form.max(e);
        // Lemma 2: h^Σ = M (Gᵀ ẍ_o + b) (constraint-compatible) gives h^int = 0.
        let xdd_o = DVector::from_fn(k, |_, _| rng.uniform(-3.0, 3.0));
        let acc = g.transpose() * xdd_o + geo.b();
        let mut hs = DVector::zeros(k * n);
        for i in 0..n {
            hs.rows_mut(k * i, k)
                .copy_from(&(&m[i] * acc.rows(k * i, k)));
        }
        let h0 = internal_wrenches(&a, &bb, &m, &hs).unwrap();
        let e = h0.amax() / (1.0 + hs.amax());
        assert!(e < 1e-13, "N = {n}: Lemma 2, h^int = {e:e}");
        worst_l2 = worst_l2.max(e);
    }
    println!(
        "G h^int within {worst_ker:e}; Ā M⁻¹(h^Σ + h^int) = b̄ within {worst_form:e}; Lemma 2 within {worst_l2:e}"
    );
}

/// Object inertia `M_o` and non-interaction wrench `h_o^Σ = [m g; −ω × K_c ω]` in task rows.
fn object_terms(pair: &PairModel, q1: &[f64], w: &Vector3<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let kc = object_inertia_world(pair, q1);
    let m = pair.object.mass;
    let g = Vector3::from(pair.gravity);
    let gyro = w.cross(&(kc * w));
    let h6 =
        DVector::from_column_slice(&[m * g[0], m * g[1], m * g[2], -gyro[0], -gyro[1], -gyro[2]]);
    let rows = task_rows(pair);
    let h = DVector::from_fn(rows.len(), |t, _| h6[rows[t]]);
    (object_inertia_matrix(m, &kc, pair.planar), h)
}

#[test]
fn kkt_agrees_with_gauss_principle_on_the_real_arms() {
    // τ_i = C_i + J_iᵀ(h_i^Σ − Λ_i J̇_i q̇_i) makes tip i the body of P's eq. 6 with M_i = Λ_i;
    // then the KKT's wrenches are P's eq. 10 (h = −f_c, h_o = L f_c) and its object
    // acceleration follows M_o ẍ_o = h_o^Σ + h_o (eq. 8).
    let (mut worst_h, mut worst_x) = (0.0f64, 0.0f64);
    for pair in every_pair() {
        let k = k_of(pair);
        let n = pair.arms.len();
        let mut rng = XorShift64::new(48);
        for s in states(pair, 49, 50) {
            let (q, qd) = (split(pair, &s.q), split(pair, &s.qd));
            let h_sigma = DVector::from_fn(k * n, |_, _| rng.uniform(-20.0, 20.0));
            let mut lambdas = Vec::new();
            let mut tau = Vec::new();
            for (i, arm) in pair.arms.iter().enumerate() {
                let lam = end_effector_inertia(arm, q[i], pair.planar).unwrap();
                let j = task_jacobian(arm, q[i], pair.planar).unwrap();
                let jd = task_jacobian_dot_qd(arm, q[i], qd[i], pair.planar).unwrap();
                let c = bias(arm, &pair.gravity, q[i], qd[i]).unwrap();
                let wrench = h_sigma.rows(k * i, k) - &lam * jd;
                tau.extend((c + j.transpose() * wrench).iter());
                lambdas.push(lam);
            }
            let sol = kkt_forward_dynamics(pair, s.q.as_slice(), s.qd.as_slice(), &tau).unwrap();
            let geo = DePascaliGeometry::of_pair(pair, s.q.as_slice(), s.qd.as_slice()).unwrap();
            let (m_o, h_o_sigma) = object_terms(pair, q[0], &geo.omega_o);
            let g = geo.grasp_matrix();
            let (h_o, h) =
                interaction_wrenches(&g, &geo.b(), &m_o, &lambdas, &h_o_sigma, &h_sigma).unwrap();
            let e_h = rel_err_v(&h, &(-&sol.f_c)).max(rel_err_v(&h_o, &(&g * &sol.f_c)));
            let xdd_o = m_o.clone().lu().solve(&(&h_o_sigma + &h_o)).unwrap();
            let e_x = rel_err_v(&xdd_o, &sol.xdd_c);
            assert!(
                e_h < 1e-10 && e_x < 1e-10,
                "{}: h {e_h:e}, ẍ_o {e_x:e}",
                pair.name
            );
            worst_h = worst_h.max(e_h);
            worst_x = worst_x.max(e_x);
        }
    }
    println!(
        "KKT vs P eq. 10: wrenches within {worst_h:e}, object acceleration within {worst_x:e}"
    );
}

#[test]
fn bad_inputs_are_errors() {
    let z = Vector3::zeros();
    let bad_model = |r: Result<DePascaliGeometry, ReferenceError>| {
        matches!(r, Err(ReferenceError::BadModel { .. }))
    };
    assert!(bad_model(DePascaliGeometry::new(z, vec![z], z, false)));
    assert!(matches!(
        DePascaliGeometry::new(z, vec![z, Vector3::new(f64::NAN, 0.0, 0.0)], z, false),
        Err(ReferenceError::NonFinite { what: "p" })
    ));
    let geo = DePascaliGeometry::new(z, vec![Vector3::x(), -Vector3::x(), Vector3::y()], z, false)
        .unwrap();
    let (a, bb) = (geo.a_bar(), geo.b_bar());
    let m = vec![DMatrix::identity(6, 6); 3];
    let h = DVector::zeros(18);
    assert!(internal_wrenches(&a, &bb, &m, &h).is_ok());
    assert!(matches!(
        internal_wrenches(&a, &bb, &m[..2], &h),
        Err(ReferenceError::Dimension { .. })
    ));
    assert!(matches!(
        internal_wrenches(&a, &bb, &m, &DVector::zeros(17)),
        Err(ReferenceError::Dimension {
            what: "h_sigma",
            ..
        })
    ));
    let mut singular = m.clone();
    singular[1] = DMatrix::zeros(6, 6);
    assert!(matches!(
        internal_wrenches(&a, &bb, &singular, &h),
        Err(ReferenceError::Singular { what: "M_i" })
    ));
    assert!(matches!(
        internal_wrenches(&a, &bb, &m[..1], &h),
        Err(ReferenceError::BadModel { .. })
    ));
}
