//! The emitted object kernels (`Pair::object_kinematics`, `object_wrenches`) of every
//! compiled-in pair against the runtime's dense generic formulas, on 2000 *arbitrary* tip states
//! each (random tip rotations, positions and twists of every arm, not closure-consistent): on
//! consistent states with the bundled symmetric grasps `r_1 + r_2 = 0`, which would hide errors in
//! the orthogonal kind's `(LLᵀ)⁻¹` off that line. Plus two identities that need neither
//! implementation: the contact wrenches balance the object, `Σ L_i f_ci = Y = Λẍ + [−m g; ω × K_c ω]`
//! for any internal wrench `ε` (`LΦ = I`, `LΨ = 0`), and twists transported from one object twist,
//! `t_i = L_iᵀ ẋ`, give `ν_obj = ẋ` and `A q̇ = 0` (every block) for any grasp vectors.
//!
//! Run with `cargo test --release --features all-pairs --test object_kernels`.

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::linalg::task_index;
use coopdyn_runtime::closed_chain::object::{generic_object_kinematics, generic_object_wrenches};
use coopdyn_runtime::closed_chain::{ObjectKinematics, ObjectWrenches, Pair, TipState, TipStates};
use coopdyn_tools::reference::closure::XorShift64;
use coopdyn_tools::reference::util::axis_angle;
use nalgebra::{Matrix3, SVector, Vector3};
use support::{rel_err, task_dim};

const STATES: usize = 2000;
/// Emitted (simplified, reassociated) and generic (dense nalgebra) forms of the same formulas.
const TOL: f64 = 1e-12;

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

fn random_rotation(rng: &mut XorShift64) -> Matrix3<f64> {
    let axis = Vector3::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    );
    let axis = if axis.norm() > 1e-3 {
        axis.normalize()
    } else {
        Vector3::z()
    };
    axis_angle(&axis, rng.uniform(-3.1, 3.1))
}

fn random_task<const M: usize>(rng: &mut XorShift64, s: f64) -> SVector<f64, M> {
    SVector::from_fn(|_, _| rng.uniform(-s, s))
}

/// `L_i w` (wrench about the tip → the same wrench about the CM, `r` from tip to CM):
/// `[f; n − r × f]`, from task coordinates to spatial ones.
fn l_times<const M: usize>(r: &[f64; 3], w: &SVector<f64, M>) -> [f64; 6] {
    let mut s = [0.0; 6];
    for i in 0..M {
        s[task_index::<M>(i)] = w[i];
    }
    let f = Vector3::new(s[0], s[1], s[2]);
    let rf = Vector3::new(r[0], r[1], r[2]).cross(&f);
    [s[0], s[1], s[2], s[3] - rf[0], s[4] - rf[1], s[5] - rf[2]]
}

/// `L_iᵀ ẋ` (object twist → tip twist): `[v − ω × r; ω]` (SPEC.md §3, `v_tip = v_c − ω × r_i`),
/// in task coordinates.
fn lt_times<const M: usize>(r: &[f64; 3], x: &SVector<f64, M>) -> SVector<f64, M> {
    let mut s = [0.0; 6];
    for i in 0..M {
        s[task_index::<M>(i)] = x[i];
    }
    let w = Vector3::new(s[3], s[4], s[5]);
    let wr = w.cross(&Vector3::new(r[0], r[1], r[2]));
    let full = [s[0] - wr[0], s[1] - wr[1], s[2] - wr[2], s[3], s[4], s[5]];
    SVector::from_fn(|i, _| full[task_index::<M>(i)])
}

/// Tip states of every arm (no `J̇ q̇`: the object kinematics do not read it).
fn tip_states<const M: usize, const NA: usize>(
    p: &[[f64; 3]; NA],
    rot: &[[[f64; 3]; 3]; NA],
    twist: &[SVector<f64, M>; NA],
) -> [TipState<M>; NA] {
    core::array::from_fn(|i| TipState {
        p: p[i],
        rot: rot[i],
        twist: twist[i],
        jdqd: SVector::zeros(),
    })
}

fn check<P: Pair<M, NA>, const M: usize, const NA: usize>(label: &str, seed: u64) {
    let model = &P::MODEL;
    let mut rng = XorShift64::new(seed);
    let (mut worst_kin, mut worst_wr, mut worst_balance, mut worst_transport) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..STATES {
        let mut rot: [Matrix3<f64>; NA] = core::array::from_fn(|_| random_rotation(&mut rng));
        if model.planar {
            // Planar tips turn about z only.
            let a: [f64; NA] = core::array::from_fn(|_| rng.uniform(-3.1, 3.1));
            rot = a.map(|a| axis_angle(&Vector3::z(), a));
        }
        let rot_rows = rot.map(|r| rows(&r));
        let p: [[f64; 3]; NA] = core::array::from_fn(|_| {
            core::array::from_fn(|k| {
                if model.planar && k == 2 {
                    0.0
                } else {
                    rng.uniform(-1.0, 1.0)
                }
            })
        });
        let twist: [SVector<f64, M>; NA] = core::array::from_fn(|_| random_task(&mut rng, 1.0));
        let tip = tip_states(&p, &rot_rows, &twist);
        let tips: TipStates<'_, M, NA> = core::array::from_fn(|i| &tip[i]);
        let k = P::object_kinematics(&tips);
        let kg = generic_object_kinematics::<P, M, NA>(&tips);
        let flat_k = |o: &ObjectKinematics<M, NA>| -> Vec<f64> {
            let mut v: Vec<f64> = o.r.iter().flatten().copied().collect();
            v.extend(o.p_o);
            v.extend(o.rot_o.iter().flatten());
            v.extend(o.nu_obj.iter());
            v.extend(o.a_qd.iter().flatten());
            v.extend(o.closure_dp.iter().flatten());
            v.extend(o.closure_rot.iter().flatten());
            v
        };
        worst_kin = worst_kin.max(rel_err(&flat_k(&k), &flat_k(&kg)));

        let xdd: SVector<f64, M> = random_task(&mut rng, 3.0);
        let eps: Vec<f64> = (0..M * (NA - 1)).map(|_| rng.uniform(-5.0, 5.0)).collect();
        let jdqd: [SVector<f64, M>; NA] = core::array::from_fn(|_| random_task(&mut rng, 2.0));
        let jdqd_refs: [&SVector<f64, M>; NA] = core::array::from_fn(|i| &jdqd[i]);
        let w = P::object_wrenches(&k, &xdd, &eps, jdqd_refs);
        let wg = generic_object_wrenches::<P, M, NA>(&k, &xdd, &eps, jdqd_refs);
        let flat_w = |o: &ObjectWrenches<M, NA>| -> Vec<f64> {
            o.acc
                .iter()
                .chain(o.f.iter())
                .flat_map(|v| v.iter().copied())
                .collect()
        };
        worst_wr = worst_wr.max(rel_err(&flat_w(&w), &flat_w(&wg)));

        // Σ L_i f_ci = Y, with Y from the object's Newton–Euler equations.
        let l: [[f64; 6]; NA] = core::array::from_fn(|i| l_times::<M>(&k.r[i], &w.f[i]));
        let mut x6 = [0.0; 6];
        let mut nu6 = [0.0; 6];
        for i in 0..M {
            x6[task_index::<M>(i)] = xdd[i];
            nu6[task_index::<M>(i)] = k.nu_obj[i];
        }
        let rot_o = Matrix3::from_fn(|i, j| k.rot_o[i][j]);
        let k_c = rot_o * Matrix3::from_fn(|i, j| model.object.inertia[i][j]) * rot_o.transpose();
        let om = Vector3::new(nu6[3], nu6[4], nu6[5]);
        let ang = k_c * Vector3::new(x6[3], x6[4], x6[5]) + om.cross(&(k_c * om));
        let m = model.object.mass;
        let g = model.gravity;
        let y = [
            m * (x6[0] - g[0]),
            m * (x6[1] - g[1]),
            m * (x6[2] - g[2]),
            ang[0],
            ang[1],
            ang[2],
        ];
        let sum: Vec<f64> = (0..M)
            .map(|i| l.iter().map(|li| li[task_index::<M>(i)]).sum())
            .collect();
        let y_task: Vec<f64> = (0..M).map(|i| y[task_index::<M>(i)]).collect();
        worst_balance = worst_balance.max(rel_err(&sum, &y_task));

        // Twists transported from one object twist: ν_obj recovers it, the closure rate is zero.
        let xd: SVector<f64, M> = random_task(&mut rng, 1.0);
        let moved: [SVector<f64, M>; NA] = core::array::from_fn(|i| lt_times::<M>(&k.r[i], &xd));
        let tip = tip_states(&p, &rot_rows, &moved);
        let tips: TipStates<'_, M, NA> = core::array::from_fn(|i| &tip[i]);
        let kt = P::object_kinematics(&tips);
        worst_transport = worst_transport.max(rel_err(kt.nu_obj.as_slice(), xd.as_slice()));
        for a in &kt.a_qd {
            worst_transport = worst_transport.max(a.amax() / xd.amax());
        }
    }
    assert!(
        worst_kin <= TOL,
        "{label}: object_kinematics vs generic {worst_kin:e}"
    );
    assert!(
        worst_wr <= TOL,
        "{label}: object_wrenches vs generic {worst_wr:e}"
    );
    assert!(
        worst_balance <= TOL,
        "{label}: Σ L_i f_ci vs Y {worst_balance:e}"
    );
    assert!(
        worst_transport <= TOL,
        "{label}: ν_obj / A q̇ of transported twists {worst_transport:e}"
    );
}

macro_rules! pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            check::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>(
                stringify!($pair),
                0x0b1e_c700,
            );
        }
    };
}

bundled_pairs!(pair);
