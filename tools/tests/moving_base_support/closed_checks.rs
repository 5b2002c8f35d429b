//! Checks of the closed chain on a moving base: momentum and energy balance along the forward
//! dynamics, the acceleration-level closure, the welded base against the fixed-base KKT
//! reference, a very heavy free-floating base against the welded one, control → forward dynamics
//! round trips, the welded control against SPEC.md §3's inverse-dynamics form, and the no-squeeze
//! split of S eq. 23.

use super::*;
use coopdyn_runtime::model::Distribution;
use coopdyn_tools::reference::moving_base::{
    ControlCommand, MovingControl, MovingSolution, moving_control, moving_forward_dynamics,
    tip_on_base, total_momentum, tree_mass_matrix,
};
use coopdyn_tools::reference::util::pinv;
use coopdyn_tools::reference::{
    grasp_vectors, jacobian, jacobian_dot_qd, kkt_forward_dynamics, object_inertia_world,
    pair_distribution, rnea,
};
use nalgebra::DMatrix;

/// `kind`'s states: the base at rest for `Fixed`, moving otherwise.
fn kind_states(pair: &PairModel, kind: BaseKind, seed: u64, n: usize) -> Vec<MovingState> {
    states(pair, seed, n, kind != BaseKind::Fixed)
}

/// Forward dynamics with random `τ` (and `f_b` for `FreeFlying`).
fn random_fd(
    pair: &PairModel,
    kind: BaseKind,
    s: &MovingState,
    rng: &mut XorShift64,
) -> (DVector<f64>, DVector<f64>, MovingSolution) {
    let tau = rand_vec(rng, s.q.len(), 20.0);
    let fb = if kind == BaseKind::FreeFlying {
        rand_vec(rng, k_of(pair), 50.0)
    } else {
        DVector::zeros(0)
    };
    let sol = moving_forward_dynamics(
        pair,
        kind,
        &s.base,
        s.q.as_slice(),
        s.qd.as_slice(),
        tau.as_slice(),
        fb.as_slice(),
    )
    .unwrap_or_else(|e| panic!("{}: {e}", pair.name));
    (tau, fb, sol)
}

fn solution_motion(pair: &PairModel, s: &MovingState, sol: &MovingSolution) -> Motion {
    Motion {
        base: s.base,
        acc: spatial6(pair, sol.base_acc.as_slice()),
        q: s.q.clone(),
        qd: s.qd.clone(),
        qdd: sol.qdd.clone(),
    }
}

/// The selection of in-plane rows of `[P; L]` (all six for spatial pairs).
fn momentum_rows(pair: &PairModel) -> &'static [usize] {
    if pair.planar {
        &[0, 1, 5]
    } else {
        &[0, 1, 2, 3, 4, 5]
    }
}

/// Total mass and first moment `Σ m c` of base, links and object.
fn mass_moment(pair: &PairModel, base: &BaseState, q: &[f64]) -> (f64, Vector3<f64>) {
    let (mut m, mut mc) = (0.0, Vector3::zeros());
    for b in bodies(pair, base, q) {
        m += b.m;
        mc += b.c * b.m;
    }
    let (pc, _) = object_pose_from(pair, 0, base, q);
    (m + pair.object.mass, mc + pc * pair.object.mass)
}

/// Along the forward dynamics (random `τ`, and `f_b` free-flying), the total momentum of base,
/// arms and object changes by the external wrenches only: `Ṗ = f_b + M g`,
/// `L̇_O = n_b + p_b × f_b + (Σ m c) × g` (finite differences of [`total_momentum`]); with
/// `f_b = 0` and zero gravity it is conserved. `Fixed`: `f_b` is the weld's reaction.
pub fn momentum_balance(pair: &PairModel, kind: BaseKind, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x1234);
    let g = Vector3::from(pair.gravity);
    for s in kind_states(pair, kind, seed, n) {
        let (tau, _, sol) = random_fd(pair, kind, &s, &mut rng);
        let mo = solution_motion(pair, &s, &sol);
        let h = |t: f64| {
            let (b, q, qd) = mo.at(t);
            total_momentum(pair, &b, q.as_slice(), qd.as_slice())
                .unwrap()
                .to_vector()
        };
        let (rate, _) = derivatives(&h, 1e-3);
        let fb = spatial6(pair, sol.f_b.as_slice());
        let f = Vector3::new(fb[0], fb[1], fb[2]);
        let nb = Vector3::new(fb[3], fb[4], fb[5]);
        let (m, mc) = mass_moment(pair, &s.base, s.q.as_slice());
        let lin = f + g * m;
        let ang = nb + s.base.position().cross(&f) + mc.cross(&g);
        let expect = DVector::from_column_slice(&[lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]]);
        let rows = momentum_rows(pair);
        let sel = |v: &DVector<f64>| DVector::from_fn(rows.len(), |i, _| v[rows[i]]);
        let scale = tau.amax().max(sol.f_c.amax()).max(sol.f_b.amax()).max(1.0);
        let e = (sel(&rate) - sel(&expect)).amax() / scale;
        assert!(
            e < 1e-9,
            "{} {kind:?}: momentum rate {} vs {} ({e:e})",
            pair.name,
            sel(&rate),
            sel(&expect)
        );
        worst = worst.max(e);
    }
    worst
}

/// Kinetic energy of the object, its CM velocity from arm 1's tip twist and grasp.
fn object_energy(pair: &PairModel, base: &BaseState, q: &[f64], qd: &[f64]) -> f64 {
    let n1 = pair.arms[0].dof();
    let tip = tip_on_base(pair, 0, base, &q[..n1], &qd[..n1]).unwrap();
    let r1 = tip.rot * pose_xyz(&pair.arms[0].grasp);
    let v = Vector3::new(tip.twist[0], tip.twist[1], tip.twist[2]);
    let w = Vector3::new(tip.twist[3], tip.twist[4], tip.twist[5]);
    let (_, ro) = object_pose_from(pair, 0, base, q);
    let i = &pair.object.inertia;
    let kb = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    let kc = ro * kb * ro.transpose();
    let vc = v + w.cross(&r1);
    0.5 * pair.object.mass * vc.norm_squared() + 0.5 * w.dot(&(kc * w))
}

/// Total energy `½ ζᵀ H ζ + T_object + V` (V of base, links and object).
fn total_energy(pair: &PairModel, base: &BaseState, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
    let h = tree_mass_matrix(pair, base, q.as_slice()).unwrap();
    let z = zeta(pair, base, qd);
    let g = Vector3::from(pair.gravity);
    let (pc, _) = object_pose_from(pair, 0, base, q.as_slice());
    0.5 * z.dot(&(&h * &z))
        + object_energy(pair, base, q.as_slice(), qd.as_slice())
        + tree_checks::tree_potential(pair, base, q.as_slice())
        - pair.object.mass * g.dot(&pc)
}

/// Along the forward dynamics the energy changes by the power of the actuators only (the grasp
/// does no work): `Ė = τᵀ q̇ + f_bᵀ v_b`.
pub fn energy_balance(pair: &PairModel, kind: BaseKind, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x4321);
    for s in kind_states(pair, kind, seed, n) {
        let (tau, _, sol) = random_fd(pair, kind, &s, &mut rng);
        let mo = solution_motion(pair, &s, &sol);
        let e = |t: f64| {
            let (b, q, qd) = mo.at(t);
            DVector::from_element(1, total_energy(pair, &b, &q, &qd))
        };
        let (rate, _) = derivatives(&e, 1e-3);
        let vb = task_of(pair, &s.base.twist);
        let power = tau.dot(&s.qd) + sol.f_b.dot(&vb);
        let scale = tau.abs().dot(&s.qd.abs()) + sol.f_b.abs().dot(&vb.abs()) + 1.0;
        let err = (rate[0] - power).abs() / scale;
        assert!(
            err < 1e-9,
            "{} {kind:?}: Ė {} vs {power} ({err:e})",
            pair.name,
            rate[0]
        );
        worst = worst.max(err);
    }
    worst
}

/// The object as every arm holds it, followed along the forward dynamics: each arm's object
/// twist (finite differences of the object pose it holds) is `ν`, and the rate of the object
/// twist it predicts from its tip twist (`v_c = v_tip + ω × r_i`, the tip twist from
/// [`tip_on_base`], itself checked against the poses) is the solved `ẍ_c`: the grasp holds at
/// acceleration level.
pub fn closure(pair: &PairModel, kind: BaseKind, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x5678);
    let rows = task_rows(pair);
    let offs = arm_offsets(pair).unwrap();
    for s in kind_states(pair, kind, seed, n) {
        let (_, _, sol) = random_fd(pair, kind, &s, &mut rng);
        let mo = solution_motion(pair, &s, &sol);
        let poses = |t: f64| {
            let (b, q, _) = mo.at(t);
            (0..pair.arms.len())
                .map(|i| object_pose_from(pair, i, &b, q.as_slice()))
                .collect()
        };
        let (d1, _) = derivatives(&pose_series(&poses), 1e-3);
        let twists = |t: f64| {
            let (b, q, qd) = mo.at(t);
            let mut out = Vec::new();
            for (i, arm) in pair.arms.iter().enumerate() {
                let rg = offs[i]..offs[i + 1];
                let tip = tip_on_base(pair, i, &b, &q.as_slice()[rg.clone()], &qd.as_slice()[rg])
                    .unwrap();
                let ri = tip.rot * pose_xyz(&arm.grasp);
                let w = Vector3::new(tip.twist[3], tip.twist[4], tip.twist[5]);
                let vc = Vector3::new(tip.twist[0], tip.twist[1], tip.twist[2]) + w.cross(&ri);
                out.extend_from_slice(&[vc[0], vc[1], vc[2], w[0], w[1], w[2]]);
            }
            DVector::from_vec(out)
        };
        let (acc, _) = derivatives(&twists, 1e-3);
        for i in 0..pair.arms.len() {
            let v = DVector::from_fn(rows.len(), |t, _| d1[6 * i + rows[t]]);
            let a = DVector::from_fn(rows.len(), |t, _| acc[6 * i + rows[t]]);
            let ev = rel(&v, &s.nu, 1.0);
            let ea = rel(&a, &sol.xdd_c, 1.0);
            assert!(
                ev < 1e-9,
                "{} {kind:?}: arm {i} object twist ({ev:e})",
                pair.name
            );
            assert!(
                ea < 1e-9,
                "{} {kind:?}: arm {i} object acceleration ({ea:e})",
                pair.name
            );
            worst = worst.max(ev).max(ea);
        }
    }
    worst
}

/// A welded base: [`moving_forward_dynamics`] equals the fixed-base KKT reference
/// ([`kkt_forward_dynamics`]) of the arms mounted at the base pose.
pub fn fixed_equals_kkt(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x9abc);
    for s in kind_states(pair, BaseKind::Fixed, seed, n) {
        let (tau, _, sol) = random_fd(pair, BaseKind::Fixed, &s, &mut rng);
        let fixed = mounted_pair(pair, &s.base);
        let kkt =
            kkt_forward_dynamics(fixed, s.q.as_slice(), s.qd.as_slice(), tau.as_slice()).unwrap();
        let e = rel(&sol.qdd, &kkt.qdd, 1.0)
            .max(rel(&sol.xdd_c, &kkt.xdd_c, 1.0))
            .max(rel(&sol.f_c, &kkt.f_c, 1.0));
        assert!(
            e < 1e-9,
            "{}: welded base vs fixed-base KKT ({e:e})",
            pair.name
        );
        assert!(sol.base_acc.iter().all(|x| *x == 0.0));
        worst = worst.max(e);
    }
    worst
}

/// Null-space rows for redundant arms: `W_i = N_iᵀ` (orthonormal basis of null(J_i)) with random
/// right-hand sides (`zero`: zero ones), or empty when every arm has `N_i = k`.
fn null_rows(
    pair: &PairModel,
    s: &MovingState,
    rng: &mut XorShift64,
    zero: bool,
) -> (Vec<DMatrix<f64>>, Vec<DVector<f64>>) {
    let k = k_of(pair);
    if pair.arms.iter().all(|a| a.dof() == k) {
        return (Vec::new(), Vec::new());
    }
    let offs = arm_offsets(pair).unwrap();
    let (mut w, mut r) = (Vec::new(), Vec::new());
    for (i, arm) in pair.arms.iter().enumerate() {
        let ni = arm.dof();
        let rg = offs[i]..offs[i + 1];
        let tip = tip_on_base(
            pair,
            i,
            &s.base,
            &s.q.as_slice()[rg.clone()],
            &s.qd.as_slice()[rg],
        )
        .unwrap();
        let (j, _, _) = tip.task(pair.planar);
        let p = DMatrix::identity(ni, ni) - pinv(&j).unwrap() * &j;
        // Orthonormal basis of null(J): the eigenvectors of the projector with eigenvalue 1.
        let eig = p.symmetric_eigen();
        let cols: Vec<usize> = (0..ni).filter(|&c| eig.eigenvalues[c] > 0.5).collect();
        assert_eq!(cols.len(), ni - k, "{}: null(J_{i}) dimension", pair.name);
        let basis = DMatrix::from_fn(ni, ni - k, |rr, c| eig.eigenvectors[(rr, cols[c])]);
        w.push(basis.transpose());
        r.push(if zero {
            DVector::zeros(ni - k)
        } else {
            rand_vec(rng, ni - k, 1.0)
        });
    }
    (w, r)
}

fn control(
    pair: &PairModel,
    kind: BaseKind,
    s: &MovingState,
    xdd: &DVector<f64>,
    eps: &DVector<f64>,
    ab: &DVector<f64>,
    null: &(Vec<DMatrix<f64>>, Vec<DVector<f64>>),
) -> MovingControl {
    let cmd = ControlCommand {
        object_acc: xdd.as_slice(),
        eps: eps.as_slice(),
        base_acc: ab.as_slice(),
        null_rows: &null.0,
        null_rhs: &null.1,
    };
    moving_control(pair, kind, &s.base, s.q.as_slice(), s.qd.as_slice(), &cmd)
        .unwrap_or_else(|e| panic!("{} {kind:?}: {e}", pair.name))
}

/// Control then forward dynamics: the control's `τ` (and free-flying `f_b`) fed to
/// [`moving_forward_dynamics`] give the commanded object acceleration, `ε`, base acceleration
/// (free-flying; free-floating: the one control predicts), null-space rows, and the same `q̈`,
/// `f_c`.
pub fn round_trip(pair: &PairModel, kind: BaseKind, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0xdef0);
    let k = k_of(pair);
    let na = pair.arms.len();
    let offs = arm_offsets(pair).unwrap();
    for s in kind_states(pair, kind, seed, n) {
        let xdd = rand_vec(&mut rng, k, 2.0);
        let eps = rand_vec(&mut rng, k * (na - 1), 5.0);
        let ab = if kind == BaseKind::FreeFlying {
            rand_vec(&mut rng, k, 1.0)
        } else {
            DVector::zeros(0)
        };
        let null = null_rows(pair, &s, &mut rng, false);
        let c = control(pair, kind, &s, &xdd, &eps, &ab, &null);
        let fb_in = if kind == BaseKind::FreeFlying {
            c.f_b.clone()
        } else {
            DVector::zeros(0)
        };
        let sol = moving_forward_dynamics(
            pair,
            kind,
            &s.base,
            s.q.as_slice(),
            s.qd.as_slice(),
            c.tau.as_slice(),
            fb_in.as_slice(),
        )
        .unwrap();
        let mut e = rel(&sol.xdd_c, &xdd, 1.0)
            .max(rel(&sol.eps, &eps, 1.0))
            .max(rel(&sol.qdd, &c.qdd, 1.0))
            .max(rel(&sol.f_c, &c.f_c, 1.0))
            .max(rel(&sol.base_acc, &c.base_acc, 1.0))
            .max(rel(&sol.f_b, &c.f_b, 1.0));
        if kind == BaseKind::FreeFlying {
            e = e.max(rel(&c.base_acc, &ab, 1.0));
        } else {
            assert!(c.f_b.iter().all(|x| *x == 0.0) || kind == BaseKind::Fixed);
        }
        for (i, (w, r)) in null.0.iter().zip(&null.1).enumerate() {
            let qi = sol.qdd.rows(offs[i], offs[i + 1] - offs[i]).into_owned();
            e = e.max(rel(&(w * qi), r, 1.0));
        }
        assert!(
            e < 1e-9,
            "{} {kind:?}: control → forward dynamics ({e:e})",
            pair.name
        );
        worst = worst.max(e);
    }
    worst
}

/// The welded base's control equals SPEC.md §3's inverse-dynamics form on the mounted pair
/// (fixed-base RNEA, Jacobians, `J̇q̇` and distribution): `q̈_i = J_i⁺(L_iᵀ ẍ + [(ω × r_i) × ω; 0]
/// − J̇_i q̇_i)`, `f_c = Φ Y + Ψ ε`, `τ_i = RNEA_i + J_iᵀ f_ci`; and a free-flying base at rest
/// commanded `v̇_b = 0` needs the same torques, its thrust being the weld's reaction.
pub fn fixed_control(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x2468);
    let k = k_of(pair);
    let na = pair.arms.len();
    let offs = arm_offsets(pair).unwrap();
    let rows = task_rows(pair);
    let g = Vector3::from(pair.gravity);
    for s in kind_states(pair, BaseKind::Fixed, seed, n) {
        let xdd = rand_vec(&mut rng, k, 2.0);
        let eps = rand_vec(&mut rng, k * (na - 1), 5.0);
        let null = null_rows(pair, &s, &mut rng, true);
        let c = control(
            pair,
            BaseKind::Fixed,
            &s,
            &xdd,
            &eps,
            &DVector::zeros(0),
            &null,
        );
        let ff = control(
            pair,
            BaseKind::FreeFlying,
            &s,
            &xdd,
            &eps,
            &DVector::zeros(k),
            &null,
        );
        let fixed = mounted_pair(pair, &s.base);
        let q = s.q.as_slice();
        let qd = s.qd.as_slice();
        let r = grasp_vectors(fixed, q).unwrap();
        let dist = pair_distribution(fixed, q).unwrap();
        let j1 = jacobian(&fixed.arms[0], &q[..offs[1]]).unwrap();
        let tw1 = j1 * DVector::from_column_slice(&qd[..offs[1]]);
        let w = Vector3::new(tw1[3], tw1[4], tw1[5]);
        let kc = object_inertia_world(fixed, q).unwrap();
        let x6 = spatial6(pair, xdd.as_slice());
        let (a, wd) = (
            Vector3::new(x6[0], x6[1], x6[2]),
            Vector3::new(x6[3], x6[4], x6[5]),
        );
        let yf = (a - g) * pair.object.mass;
        let yn = kc * wd + w.cross(&(kc * w));
        let y = task_of(pair, &[yf[0], yf[1], yf[2], yn[0], yn[1], yn[2]]);
        let f_c = &dist.phi * &y + &dist.psi * &eps;
        let mut tau = DVector::zeros(q.len());
        for (i, arm) in fixed.arms.iter().enumerate() {
            let rg = offs[i]..offs[i + 1];
            let (qi, qdi) = (&q[rg.clone()], &qd[rg.clone()]);
            let jf = jacobian(arm, qi).unwrap();
            let jd = jacobian_dot_qd(arm, qi, qdi).unwrap();
            let j = DMatrix::from_fn(k, qi.len(), |a, b| jf[(rows[a], b)]);
            let extra = w.cross(&r[i]).cross(&w);
            // L_iᵀ ẍ + [(ω × r_i) × ω; 0]: the tip (at −r_i from the CM) of the rigid object.
            let lt = {
                let ri = r[i];
                let v = a + ri.cross(&wd) + extra;
                task_of(pair, &[v[0], v[1], v[2], wd[0], wd[1], wd[2]])
            };
            let target = lt - task_of(pair, jd.as_slice());
            let qdd = pinv(&j).unwrap() * &target;
            let mut t = rnea(arm, &pair.gravity, qi, qdi, qdd.as_slice()).unwrap();
            t += j.transpose() * f_c.rows(k * i, k);
            tau.rows_mut(rg.start, rg.len()).copy_from(&t);
        }
        let e = rel(&c.tau, &tau, 1.0);
        let e_ff = rel(&ff.tau, &c.tau, 1.0).max(rel(&ff.f_b, &c.f_b, 1.0));
        assert!(
            e < 1e-9,
            "{}: welded control vs SPEC §3 form ({e:e})",
            pair.name
        );
        assert!(
            e_ff < 1e-9,
            "{}: free-flying at rest vs welded ({e_ff:e})",
            pair.name
        );
        worst = worst.max(e).max(e_ff);
    }
    worst
}

/// The no-squeeze split (S eq. 23) with `ε = 0`: every arm carries `1/N` of the object's
/// required wrench `Y = [m (a − g); K ω̇ + ω × K ω]` — `f_i = Y_f / N` and its moment about the
/// CM, `n_i − r_i × f_i`, is `Y_n / N` — for every base kind.
pub fn no_squeeze(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let mut p = *pair;
    p.distribution = Distribution::NoSqueeze;
    let pair = &p;
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x1357);
    let k = k_of(pair);
    let na = pair.arms.len();
    let offs = arm_offsets(pair).unwrap();
    let g = Vector3::from(pair.gravity);
    for kind in [
        BaseKind::Fixed,
        BaseKind::FreeFloating,
        BaseKind::FreeFlying,
    ] {
        for s in kind_states(pair, kind, seed, n) {
            let xdd = rand_vec(&mut rng, k, 2.0);
            let ab = if kind == BaseKind::FreeFlying {
                rand_vec(&mut rng, k, 1.0)
            } else {
                DVector::zeros(0)
            };
            let null = null_rows(pair, &s, &mut rng, false);
            let eps = DVector::zeros(k * (na - 1));
            let c = control(pair, kind, &s, &xdd, &eps, &ab, &null);
            let (q, qd) = (s.q.as_slice(), s.qd.as_slice());
            let base = if kind == BaseKind::Fixed {
                s.base.at_rest_here()
            } else {
                s.base
            };
            let t1 = tip_on_base(pair, 0, &base, &q[..offs[1]], &qd[..offs[1]]).unwrap();
            let w = Vector3::new(t1.twist[3], t1.twist[4], t1.twist[5]);
            let (_, ro) = object_pose_from(pair, 0, &base, q);
            let i = &pair.object.inertia;
            let kb = Matrix3::new(
                i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
            );
            let kc = ro * kb * ro.transpose();
            let x6 = spatial6(pair, xdd.as_slice());
            let (a, wd) = (
                Vector3::new(x6[0], x6[1], x6[2]),
                Vector3::new(x6[3], x6[4], x6[5]),
            );
            let yf = (a - g) * pair.object.mass;
            let yn = kc * wd + w.cross(&(kc * w));
            let share = task_of(pair, &[yf[0], yf[1], yf[2], yn[0], yn[1], yn[2]]) / na as f64;
            for (ai, arm) in pair.arms.iter().enumerate() {
                let rg = offs[ai]..offs[ai + 1];
                let tip = tip_on_base(pair, ai, &base, &q[rg.clone()], &qd[rg]).unwrap();
                let ri = tip.rot * pose_xyz(&arm.grasp);
                let f6 = spatial6(pair, &c.f_c.as_slice()[k * ai..k * (ai + 1)]);
                let f = Vector3::new(f6[0], f6[1], f6[2]);
                let nc = Vector3::new(f6[3], f6[4], f6[5]) - ri.cross(&f);
                let got = task_of(pair, &[f[0], f[1], f[2], nc[0], nc[1], nc[2]]);
                let e = rel(&got, &share, 1.0);
                assert!(
                    e < 1e-9,
                    "{} {kind:?}: arm {ai} no-squeeze share ({e:e})",
                    pair.name
                );
                worst = worst.max(e);
            }
        }
    }
    worst
}

/// A base a trillion times heavier than the arms (mass and inertia 1e12), free-floating, at
/// rest, zero gravity (in gravity the whole system falls freely, the welded one does not):
/// forward dynamics and control ≈ the welded base (differences O(1e-12)).
pub fn heavy_base(pair: &PairModel, seed: u64, n: usize) -> f64 {
    let heavy = with_base(
        with_gravity(pair, [0.0; 3]),
        BaseKind::FreeFloating,
        1e12,
        [1e12; 3],
    );
    let mut worst = 0.0f64;
    let mut rng = XorShift64::new(seed ^ 0x8642);
    let k = k_of(pair);
    let na = pair.arms.len();
    for s in states(heavy, seed, n, false) {
        let (tau, _, free) = random_fd(heavy, BaseKind::FreeFloating, &s, &mut rng);
        let welded = moving_forward_dynamics(
            heavy,
            BaseKind::Fixed,
            &s.base,
            s.q.as_slice(),
            s.qd.as_slice(),
            tau.as_slice(),
            &[],
        )
        .unwrap();
        let e_fd = rel(&free.qdd, &welded.qdd, 1.0)
            .max(rel(&free.xdd_c, &welded.xdd_c, 1.0))
            .max(rel(&free.f_c, &welded.f_c, 1.0));
        assert!(
            free.base_acc.amax() < 1e-9,
            "{}: heavy base moved {}",
            pair.name,
            free.base_acc
        );
        let xdd = rand_vec(&mut rng, k, 2.0);
        let eps = rand_vec(&mut rng, k * (na - 1), 5.0);
        let null = null_rows(heavy, &s, &mut rng, false);
        let cf = control(
            heavy,
            BaseKind::FreeFloating,
            &s,
            &xdd,
            &eps,
            &DVector::zeros(0),
            &null,
        );
        let cw = control(
            heavy,
            BaseKind::Fixed,
            &s,
            &xdd,
            &eps,
            &DVector::zeros(0),
            &null,
        );
        let e_c = rel(&cf.tau, &cw.tau, 1.0).max(rel(&cf.f_c, &cw.f_c, 1.0));
        let e = e_fd.max(e_c);
        assert!(
            e < 1e-9,
            "{}: heavy free-floating vs welded ({e_fd:e}, {e_c:e})",
            pair.name
        );
        worst = worst.max(e);
    }
    worst
}
