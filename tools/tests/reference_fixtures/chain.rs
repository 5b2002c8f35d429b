//! Helpers of the N-arm closed-chain tests, written from first principles (forward kinematics,
//! cross products), not from the matrices under test.

use coopdyn_runtime::model::PairModel;
use coopdyn_tools::reference::util::{PLANAR_ROWS, log_so3, pose_xyz};
use coopdyn_tools::reference::{
    ClosedState, SampleOptions, XorShift64, arm_offsets, jacobian, object_pose,
    random_closed_state, tip_pose,
};
use nalgebra::{DVector, Matrix3, Vector3};

/// `n` closure-consistent states of `pair` (default options) from `XorShift64::new(seed)`.
pub fn states(pair: &PairModel, seed: u64, n: usize) -> Vec<ClosedState> {
    let mut xs = XorShift64::new(seed);
    let mut rng = || xs.next_f64();
    (0..n)
        .map(|_| {
            random_closed_state(pair, &mut rng, &SampleOptions::default())
                .unwrap_or_else(|e| panic!("{}: {e}", pair.name))
        })
        .collect()
}

/// A stacked vector's per-arm slices.
pub fn split<'a>(pair: &PairModel, v: &'a DVector<f64>) -> Vec<&'a [f64]> {
    let offs = arm_offsets(pair).unwrap();
    let s = v.as_slice();
    offs.windows(2).map(|w| &s[w[0]..w[1]]).collect()
}

pub fn v3(v: &DVector<f64>, o: usize) -> Vector3<f64> {
    Vector3::new(v[o], v[o + 1], v[o + 2])
}

/// Object twist `(v_c, ω)` predicted by arm `i` from its tip twist: `v_c = v_tip + ω × r_i`.
pub fn object_twist(
    pair: &PairModel,
    i: usize,
    q: &[f64],
    qd: &[f64],
) -> (Vector3<f64>, Vector3<f64>) {
    let arm = &pair.arms[i];
    let tw = jacobian(arm, q).unwrap() * DVector::from_column_slice(qd);
    let (_, r) = tip_pose(arm, q).unwrap();
    let ri = r * pose_xyz(&arm.grasp);
    let w = v3(&tw, 3);
    (v3(&tw, 0) + w.cross(&ri), w)
}

/// `K_c = R_o K_body R_oᵀ`, `R_o` as arm 1 holds the object.
pub fn object_inertia_world(pair: &PairModel, q1: &[f64]) -> Matrix3<f64> {
    let (_, ro) = object_pose(&pair.arms[0], q1).unwrap();
    let i = pair.object.inertia;
    let kb = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    ro * kb * ro.transpose()
}

/// Expand a task-space vector (k = 3 planar / 6) to the spatial 6.
pub fn spatial(pair: &PairModel, x: &[f64]) -> DVector<f64> {
    if pair.planar {
        let mut out = DVector::zeros(6);
        for (t, &row) in PLANAR_ROWS.iter().enumerate() {
            out[row] = x[t];
        }
        out
    } else {
        DVector::from_column_slice(x)
    }
}

/// Task dimension k.
pub fn k_of(pair: &PairModel) -> usize {
    if pair.planar { 3 } else { 6 }
}

/// The task rows of a spatial 6-vector.
pub fn task_rows(pair: &PairModel) -> &'static [usize] {
    if pair.planar {
        &PLANAR_ROWS
    } else {
        &[0, 1, 2, 3, 4, 5]
    }
}

/// Central differences of a vector function of time at t = 0 with steps h, h/2, h/4, twice
/// Richardson-extrapolated: `(f', f'')`, both O(h⁶).
pub fn derivatives(f: &dyn Fn(f64) -> DVector<f64>, h: f64) -> (DVector<f64>, DVector<f64>) {
    let f0 = f(0.0);
    let steps = [h, h / 2.0, h / 4.0];
    let vals: Vec<(DVector<f64>, DVector<f64>)> = steps.iter().map(|&s| (f(s), f(-s))).collect();
    let d1: Vec<DVector<f64>> = vals
        .iter()
        .zip(steps)
        .map(|((p, m), s)| (p - m) / (2.0 * s))
        .collect();
    let d2: Vec<DVector<f64>> = vals
        .iter()
        .zip(steps)
        .map(|((p, m), s)| (p - &f0 * 2.0 + m) / (s * s))
        .collect();
    // Error series in h², h⁴: (4 D(h/2) − D(h)) / 3, then (16 R(h/2) − R(h)) / 15.
    let extrapolate = |d: &[DVector<f64>]| {
        let r1 = (&d[1] * 4.0 - &d[0]) / 3.0;
        let r2 = (&d[2] * 4.0 - &d[1]) / 3.0;
        (r2 * 16.0 - r1) / 15.0
    };
    (extrapolate(&d1), extrapolate(&d2))
}

/// A pose along a motion as `[p; θ]` with `θ = log(R(t) R(0)ᵀ)`: its first and second time
/// derivatives at t = 0 are `[ṗ; ω]` and `[p̈; ω̇]` (ω world-frame; `θ̈(0) = ω̇(0)` because
/// `ω = θ̇ + ½ θ × θ̇ + O(θ²)`).
pub fn pose_curve(
    pose: &dyn Fn(f64) -> (Vector3<f64>, Matrix3<f64>),
) -> impl Fn(f64) -> DVector<f64> + '_ {
    let r0 = pose(0.0).1;
    move |t| {
        let (p, r) = pose(t);
        let th = log_so3(&(r * r0.transpose()));
        DVector::from_column_slice(&[p[0], p[1], p[2], th[0], th[1], th[2]])
    }
}
