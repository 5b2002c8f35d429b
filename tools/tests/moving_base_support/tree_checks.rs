//! Checks of the base + arms tree: mass matrix, kinetic energy, momentum, inverse dynamics (base
//! rows against the momentum rate, joint rows against Lagrange's equations and, on a base at
//! rest, against the fixed-base RNEA), tip kinematics.

use super::*;
use coopdyn_tools::reference::moving_base::{
    tip_on_base, tree_bias, tree_inverse_dynamics, tree_mass_matrix, tree_momentum,
};
use coopdyn_tools::reference::{jacobian, rnea};
use nalgebra::DMatrix;

/// A motion with random accelerations through state `s`.
fn random_motion(pair: &PairModel, s: &MovingState, rng: &mut XorShift64, acc: bool) -> Motion {
    let k = k_of(pair);
    let n = s.q.len();
    let (ab, qdd) = if acc {
        (rand_vec(rng, k, 1.0), rand_vec(rng, n, 2.0))
    } else {
        (DVector::zeros(k), DVector::zeros(n))
    };
    Motion {
        base: s.base,
        acc: spatial6(pair, ab.as_slice()),
        q: s.q.clone(),
        qd: s.qd.clone(),
        qdd,
    }
}

/// `H` symmetric, positive definite (Cholesky), and equal to the columns of the inverse dynamics
/// (`ID(e_j) − c`: the composite-rigid-body algorithm against Newton–Euler). Returns the worst
/// relative error.
pub fn mass_matrix(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    for s in states(pair, seed, n, true) {
        let (q, qd) = (s.q.as_slice(), s.qd.as_slice());
        let h = tree_mass_matrix(pair, &s.base, q).unwrap();
        let dim = h.nrows();
        assert_eq!(dim, k_of(pair) + q.len());
        let sym = (&h - h.transpose()).amax() / h.amax();
        assert!(sym < 1e-14, "{}: H asymmetric {sym:e}", pair.name);
        let eig = h.clone().symmetric_eigenvalues();
        let (lo, hi) = (eig.min(), eig.max());
        assert!(
            lo > 1e-9 * hi,
            "{}: H not positive definite ({lo:e}, {hi:e})",
            pair.name
        );
        assert!(h.clone().cholesky().is_some(), "{}: Cholesky", pair.name);
        let c = tree_bias(pair, &s.base, q, qd).unwrap();
        let k = k_of(pair);
        let mut cols = DMatrix::zeros(dim, dim);
        for j in 0..dim {
            let mut e = DVector::zeros(dim);
            e[j] = 1.0;
            let id =
                tree_inverse_dynamics(pair, &s.base, q, qd, &e.as_slice()[..k], &e.as_slice()[k..])
                    .unwrap();
            cols.set_column(j, &(id - &c));
        }
        let e = (&cols - &h).amax() / h.amax();
        assert!(e < 1e-12, "{}: CRBA vs RNEA columns {e:e}", pair.name);
        worst = worst.max(e).max(sym);
    }
    worst
}

/// `½ ζᵀ H ζ` = `Σ ½ m |v_c|² + ½ ωᵀ I_c ω` over the base and every link, the velocities by
/// finite differences of the poses.
pub fn kinetic_energy(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x55);
    for s in states(pair, seed, n, true) {
        let mo = random_motion(pair, &s, &mut rng, false);
        let h = tree_mass_matrix(pair, &s.base, s.q.as_slice()).unwrap();
        let z = zeta(pair, &s.base, &s.qd);
        let t_h = 0.5 * z.dot(&(&h * &z));
        let t_b: f64 = body_velocities(pair, &mo)
            .iter()
            .map(|(b, v, w)| 0.5 * b.m * v.norm_squared() + 0.5 * w.dot(&(b.ic * w)))
            .sum();
        let e = (t_h - t_b).abs() / t_b.max(1e-3);
        assert!(
            e < 1e-9,
            "{}: kinetic energy {t_h} vs {t_b} ({e:e})",
            pair.name
        );
        worst = worst.max(e);
    }
    worst
}

/// [`tree_momentum`] = `Σ m v_c`, `Σ c × m v_c + I_c ω` (velocities by finite differences).
pub fn momentum(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x66);
    for s in states(pair, seed, n, true) {
        let mo = random_motion(pair, &s, &mut rng, false);
        let m = tree_momentum(pair, &s.base, s.q.as_slice(), s.qd.as_slice()).unwrap();
        let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
        for (b, v, w) in body_velocities(pair, &mo) {
            p += v * b.m;
            l += b.c.cross(&(v * b.m)) + b.ic * w;
        }
        let scale = p.amax().max(l.amax()).max(1.0);
        let e = (m.linear - p).amax().max((m.angular - l).amax()) / scale;
        assert!(e < 1e-9, "{}: momentum ({e:e})", pair.name);
        worst = worst.max(e);
    }
    worst
}

/// Base rows of [`tree_inverse_dynamics`]: the wrench on the base is the rate of the tree's
/// momentum minus its weight, `Ṗ = f + M g`, `L̇_O = n + p_b × f + Σ c_j × m_j g` (finite
/// differences of [`tree_momentum`] along a motion with random accelerations, gravity on).
pub fn base_rows(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x77);
    let g = Vector3::from(pair.gravity);
    for s in states(pair, seed, n, true) {
        let mo = random_motion(pair, &s, &mut rng, true);
        let k = k_of(pair);
        let ab: Vec<f64> = task_rows(pair).iter().map(|&r| mo.acc[r]).collect();
        let id = tree_inverse_dynamics(
            pair,
            &s.base,
            s.q.as_slice(),
            s.qd.as_slice(),
            &ab,
            mo.qdd.as_slice(),
        )
        .unwrap();
        let fb6 = spatial6(pair, &id.as_slice()[..k]);
        let f = Vector3::new(fb6[0], fb6[1], fb6[2]);
        let nb = Vector3::new(fb6[3], fb6[4], fb6[5]);
        let hm = |t: f64| {
            let (b, q, qd) = mo.at(t);
            tree_momentum(pair, &b, q.as_slice(), qd.as_slice())
                .unwrap()
                .to_vector()
        };
        let (rate, _) = derivatives(&hm, 1e-3);
        let (mut mg, mut cmg) = (Vector3::zeros(), Vector3::zeros());
        for b in bodies(pair, &s.base, s.q.as_slice()) {
            mg += g * b.m;
            cmg += b.c.cross(&(g * b.m));
        }
        let lin = f + mg;
        let ang = nb + s.base.position().cross(&f) + cmg;
        let expect = DVector::from_column_slice(&[lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]]);
        // Planar pairs: only the in-plane components are the base's generalised forces.
        let rows: &[usize] = if pair.planar {
            &[0, 1, 5]
        } else {
            &[0, 1, 2, 3, 4, 5]
        };
        let sel = |v: &DVector<f64>| DVector::from_fn(rows.len(), |i, _| v[rows[i]]);
        let e = rel(&sel(&rate), &sel(&expect), 1.0);
        assert!(
            e < 1e-9,
            "{}: base rows vs momentum rate ({e:e})",
            pair.name
        );
        worst = worst.max(e);
    }
    worst
}

/// Potential energy `−Σ m g · c` of the tree's bodies.
pub fn tree_potential(pair: &PairModel, base: &BaseState, q: &[f64]) -> f64 {
    let g = Vector3::from(pair.gravity);
    bodies(pair, base, q)
        .iter()
        .map(|b| -b.m * g.dot(&b.c))
        .sum()
}

/// Joint rows of [`tree_inverse_dynamics`] against Lagrange's equations for the (true)
/// coordinates `q_k`: `τ_k = d/dt (H ζ)_k − ∂T/∂q_k + ∂V/∂q_k`, `T = ½ ζᵀ H ζ` (checked by
/// [`kinetic_energy`]), the derivatives by finite differences, base moving and accelerating.
pub fn joint_rows(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x88);
    let k = k_of(pair);
    for s in states(pair, seed, n, true) {
        let mo = random_motion(pair, &s, &mut rng, true);
        let ab: Vec<f64> = task_rows(pair).iter().map(|&r| mo.acc[r]).collect();
        let id = tree_inverse_dynamics(
            pair,
            &s.base,
            s.q.as_slice(),
            s.qd.as_slice(),
            &ab,
            mo.qdd.as_slice(),
        )
        .unwrap();
        let p = |t: f64| {
            let (b, q, qd) = mo.at(t);
            let h = tree_mass_matrix(pair, &b, q.as_slice()).unwrap();
            &h * zeta(pair, &b, &qd)
        };
        let (pdot, _) = derivatives(&p, 1e-3);
        let z = zeta(pair, &s.base, &s.qd);
        let nq = s.q.len();
        let mut tau = DVector::zeros(nq);
        for j in 0..nq {
            let tv = |e: f64| {
                let mut q = s.q.clone();
                q[j] += e;
                let h = tree_mass_matrix(pair, &s.base, q.as_slice()).unwrap();
                DVector::from_column_slice(&[
                    0.5 * z.dot(&(&h * &z)),
                    tree_potential(pair, &s.base, q.as_slice()),
                ])
            };
            let (d, _) = derivatives(&tv, 1e-3);
            tau[j] = pdot[k + j] - d[0] + d[1];
        }
        let got = id.rows(k, nq).into_owned();
        let e = rel(&got, &tau, 1.0);
        assert!(e < 1e-8, "{}: joint rows vs Lagrange ({e:e})", pair.name);
        worst = worst.max(e);
    }
    worst
}

/// Base at rest, `v̇_b = 0`: the joint rows are the fixed-base RNEA of each arm mounted at the
/// base pose; with the base translating at constant velocity (no rotation) too (Galilean
/// invariance).
pub fn fixed_base_rnea(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x99);
    let k = k_of(pair);
    let offs = arm_offsets(pair).unwrap();
    for (t, s) in states(pair, seed, n, false).into_iter().enumerate() {
        let mut base = s.base;
        if t % 2 == 1 {
            let v = rand_vec(&mut rng, 2, 1.0);
            base.twist = [v[0], v[1], 0.0, 0.0, 0.0, 0.0];
            if !pair.planar {
                base.twist[2] = rng.uniform(-1.0, 1.0);
            }
        }
        let qdd = rand_vec(&mut rng, s.q.len(), 2.0);
        let qd = rand_vec(&mut rng, s.q.len(), 1.0);
        let id = tree_inverse_dynamics(
            pair,
            &base,
            s.q.as_slice(),
            qd.as_slice(),
            &vec![0.0; k],
            qdd.as_slice(),
        )
        .unwrap();
        for (i, arm) in pair.arms.iter().enumerate() {
            let r = offs[i]..offs[i + 1];
            let tau = rnea(
                &world_arm(arm, &base),
                &pair.gravity,
                &s.q.as_slice()[r.clone()],
                &qd.as_slice()[r.clone()],
                &qdd.as_slice()[r.clone()],
            )
            .unwrap();
            let got = id.rows(k + r.start, r.len()).into_owned();
            let e = rel(&got, &tau, 1.0);
            assert!(
                e < 1e-12,
                "{}: arm {i} vs fixed-base RNEA ({e:e})",
                pair.name
            );
            worst = worst.max(e);
        }
    }
    worst
}

/// [`tip_on_base`]: `J_i` equals the fixed-base Jacobian of the arm mounted at the base pose;
/// `X_i v_b + J_i q̇_i` and the reported twist equal the finite-difference tip twist; `b_i` the
/// finite-difference tip acceleration along the motion with `q̈ = 0` and `v̇_b = 0`.
pub fn tip_kinematics(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0xaa);
    let offs = arm_offsets(pair).unwrap();
    for s in states(pair, seed, n, true) {
        let mo = random_motion(pair, &s, &mut rng, false);
        let poses = |t: f64| {
            let (b, q, _) = mo.at(t);
            pair.arms
                .iter()
                .enumerate()
                .map(|(i, arm)| {
                    let r = offs[i]..offs[i + 1];
                    let f = forward_kinematics(&world_arm(arm, &b), &q.as_slice()[r]).unwrap();
                    (f.tip_pos, f.tip_rot)
                })
                .collect()
        };
        let series = pose_series(&poses);
        let (d1, _) = derivatives(&series, 1e-3);
        // Second differences lose more to rounding: a larger step (truncation is O(h⁶)).
        let (_, d2) = derivatives(&series, mo.step2());
        let vb = DVector::from_column_slice(&s.base.twist);
        for (i, arm) in pair.arms.iter().enumerate() {
            let r = offs[i]..offs[i + 1];
            let (qi, qdi) = (&s.q.as_slice()[r.clone()], &s.qd.as_slice()[r.clone()]);
            let tip = tip_on_base(pair, i, &s.base, qi, qdi).unwrap();
            let j = jacobian(&world_arm(arm, &s.base), qi).unwrap();
            let ej = (&tip.jac - &j).amax() / j.amax().max(1.0);
            assert!(ej < 1e-13, "{}: arm {i} J ({ej:e})", pair.name);
            let tw = d1.rows(6 * i, 6).into_owned();
            let acc = d2.rows(6 * i, 6).into_owned();
            let via_x = &tip.x * &vb + &tip.jac * DVector::from_column_slice(qdi);
            let e1 = rel(&tip.twist, &tw, 1.0).max(rel(&via_x, &tw, 1.0));
            assert!(e1 < 1e-9, "{}: arm {i} tip twist ({e1:e})", pair.name);
            let e2 = rel(&tip.jdqd, &acc, 1.0);
            assert!(e2 < 1e-8, "{}: arm {i} b_i ({e2:e})", pair.name);
            worst = worst.max(ej).max(e1).max(e2);
        }
    }
    worst
}
