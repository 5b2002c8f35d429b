//! Helpers and physics checks of the moving-base reference (`coopdyn_tools::reference::
//! moving_base`), shared by `reference_moving_base_*.rs` and (through `#[path]`) by the codegen
//! test that runs them on the bundled pairs. Self-contained: only the tools crate, the runtime
//! model and nalgebra.
//!
//! Everything the checks compare against is computed here from first principles — poses from the
//! fixed-base reference's forward kinematics (the arms mounted at the current base pose),
//! velocities and accelerations by finite differences of those poses along a motion, momentum,
//! energy and Lagrange's equations — not from the spatial algebra under test.
#![allow(dead_code)]

pub mod closed_checks;
pub mod tree_checks;

use coopdyn_runtime::model::{ArmModel, BaseKind, BaseModel, Inertia, PairModel};
use coopdyn_tools::reference::forward_kinematics;
use coopdyn_tools::reference::moving_base::{
    BaseState, MovingSampleOptions, MovingState, random_moving_state, world_arm,
};
use coopdyn_tools::reference::util::{PLANAR_ROWS, axis_angle, log_so3, pose_rot, pose_xyz};
use coopdyn_tools::reference::{XorShift64, arm_offsets};
use nalgebra::{DVector, Matrix3, Vector3};

/// The pair with a base of kind `kind`: the `[base]` body `mass`, inertia `diag(d)` about its CM,
/// and a lumped body (base + the arms' base links, as the frontend builds it) of `1.1 mass` with
/// its CM off the base frame origin and a full inertia (diagonal for planar pairs).
pub fn with_base(pair: &PairModel, kind: BaseKind, mass: f64, d: [f64; 3]) -> &'static PairModel {
    let body = Inertia {
        mass,
        com: [0.0; 3],
        inertia: [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]],
    };
    let (com, off) = if pair.planar {
        ([0.04, -0.03, 0.0], 0.0)
    } else {
        ([0.04, -0.03, 0.05], 0.02)
    };
    let o = off * d[0];
    let lumped = Inertia {
        mass: 1.1 * mass,
        com,
        inertia: [
            [1.1 * d[0], o, -o],
            [o, 1.1 * d[1], 0.5 * o],
            [-o, 0.5 * o, 1.1 * d[2]],
        ],
    };
    let mut p = *pair;
    p.base = Some(BaseModel {
        kind,
        body,
        lumped,
        pose: coopdyn_runtime::model::Pose::IDENTITY,
    });
    Box::leak(Box::new(p))
}

/// The same pair with another gravity.
pub fn with_gravity(pair: &PairModel, g: [f64; 3]) -> &'static PairModel {
    let mut p = *pair;
    p.gravity = g;
    Box::leak(Box::new(p))
}

/// The fixed pair (no `[base]`) whose arms are mounted where the base at `base` carries them.
pub fn mounted_pair(pair: &PairModel, base: &BaseState) -> &'static PairModel {
    let arms: Vec<ArmModel> = pair.arms.iter().map(|a| world_arm(a, base)).collect();
    let mut p = *pair;
    p.arms = Box::leak(arms.into_boxed_slice());
    p.base = None;
    Box::leak(Box::new(p))
}

/// `n` closure-consistent states on a moving base (`twist = false`: the base at rest), the
/// velocities (joint rates, base twist, object twist, scaled together so the closure still holds)
/// capped at 3 (rad/s, m/s): near-singular arms otherwise give joint rates of 20 rad/s and more,
/// where finite differences lose their accuracy.
pub fn states(pair: &PairModel, seed: u64, n: usize, twist: bool) -> Vec<MovingState> {
    let mut xs = XorShift64::new(seed);
    let mut rng = || xs.next_f64();
    let opts = MovingSampleOptions {
        base_twist_scale: if twist { 0.5 } else { 0.0 },
        ..MovingSampleOptions::default()
    };
    (0..n)
        .map(|_| {
            let mut s = random_moving_state(pair, &mut rng, &opts)
                .unwrap_or_else(|e| panic!("{}: {e}", pair.name));
            let speed =
                s.qd.amax()
                    .max(s.base.twist.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            if speed > 3.0 {
                let f = 3.0 / speed;
                s.qd *= f;
                s.nu *= f;
                for x in s.base.twist.iter_mut() {
                    *x *= f;
                }
            }
            s
        })
        .collect()
}

/// Task dimension k.
pub fn k_of(pair: &PairModel) -> usize {
    if pair.planar { 3 } else { 6 }
}

/// The task entries of a spatial 6-vector.
pub fn task_rows(pair: &PairModel) -> &'static [usize] {
    if pair.planar {
        &PLANAR_ROWS
    } else {
        &[0, 1, 2, 3, 4, 5]
    }
}

/// A task-space base vector (k) as the spatial 6.
pub fn spatial6(pair: &PairModel, x: &[f64]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (t, &r) in task_rows(pair).iter().enumerate() {
        out[r] = x[t];
    }
    out
}

/// The task entries of a spatial 6-vector.
pub fn task_of(pair: &PairModel, v: &[f64]) -> DVector<f64> {
    let rows = task_rows(pair);
    DVector::from_fn(rows.len(), |i, _| v[rows[i]])
}

/// Random vector in `[−s, s]ⁿ`.
pub fn rand_vec(rng: &mut XorShift64, n: usize, s: f64) -> DVector<f64> {
    DVector::from_fn(n, |_, _| rng.uniform(-s, s))
}

/// Max-abs error of `a` against `b` relative to `max(|b|∞, floor)`.
pub fn rel(a: &DVector<f64>, b: &DVector<f64>, floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    (a - b).amax() / b.amax().max(floor)
}

/// A motion through a state: the base moving with twist `[v; ω]` and classical acceleration
/// `acc` (spatial 6), the joints with `q̇`, `q̈`. At time `t`: `p = p_0 + t v + ½t² v̇`,
/// `R = exp(S(t ω + ½t² ω̇)) R_0`, twist `+ t acc`, `q = q_0 + t q̇ + ½t² q̈`, `q̇ + t q̈` — exact
/// to second order in the positions and first order in the velocities, which is all the first
/// and second derivatives at `t = 0` see.
#[derive(Clone, Debug)]
pub struct Motion {
    pub base: BaseState,
    pub acc: [f64; 6],
    pub q: DVector<f64>,
    pub qd: DVector<f64>,
    pub qdd: DVector<f64>,
}

impl Motion {
    /// Step for second differences along the motion (the states of [`states`] have rates of at
    /// most 3 rad/s: truncation O(1e-12), rounding O(1e-10) relative).
    pub fn step2(&self) -> f64 {
        1e-2
    }

    pub fn at(&self, t: f64) -> (BaseState, DVector<f64>, DVector<f64>) {
        let b = &self.base;
        let tw = &b.twist;
        let a = &self.acc;
        let mut out = *b;
        for i in 0..3 {
            out.p[i] = b.p[i] + t * tw[i] + 0.5 * t * t * a[i];
        }
        let phi = Vector3::new(
            t * tw[3] + 0.5 * t * t * a[3],
            t * tw[4] + 0.5 * t * t * a[4],
            t * tw[5] + 0.5 * t * t * a[5],
        );
        let angle = phi.norm();
        let r = if angle > 0.0 {
            axis_angle(&(phi / angle), angle) * b.rot_matrix()
        } else {
            b.rot_matrix()
        };
        for i in 0..3 {
            for j in 0..3 {
                out.rot[i][j] = r[(i, j)];
            }
        }
        for i in 0..6 {
            out.twist[i] = tw[i] + t * a[i];
        }
        let q = &self.q + &self.qd * t + &self.qdd * (0.5 * t * t);
        let qd = &self.qd + &self.qdd * t;
        (out, q, qd)
    }
}

/// Central differences at `t = 0` with steps h, h/2, h/4, twice Richardson-extrapolated:
/// `(f', f'')`, both O(h⁶).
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
    let extrapolate = |d: &[DVector<f64>]| {
        let r1 = (&d[1] * 4.0 - &d[0]) / 3.0;
        let r2 = (&d[2] * 4.0 - &d[1]) / 3.0;
        (r2 * 16.0 - r1) / 15.0
    };
    (extrapolate(&d1), extrapolate(&d2))
}

/// One rigid body of the tree in the world: mass, CM, inertia about the CM, orientation.
#[derive(Clone, Debug)]
pub struct Body {
    pub m: f64,
    pub c: Vector3<f64>,
    pub ic: Matrix3<f64>,
    pub rot: Matrix3<f64>,
}

fn body(inertia: &Inertia, rot: &Matrix3<f64>, pos: &Vector3<f64>) -> Body {
    let i = &inertia.inertia;
    let ib = Matrix3::new(
        i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2],
    );
    Body {
        m: inertia.mass,
        c: pos + rot * Vector3::from(inertia.com),
        ic: rot * ib * rot.transpose(),
        rot: *rot,
    }
}

/// Every body of the base + arms tree at `base`, `q`: the lumped base body, then each arm's links
/// (fixed-base forward kinematics of the arms mounted at the base pose).
pub fn bodies(pair: &PairModel, base: &BaseState, q: &[f64]) -> Vec<Body> {
    let bm = pair.base.as_ref().expect("a pair with a base");
    let mut out = vec![body(&bm.lumped, &base.rot_matrix(), &base.position())];
    let offs = arm_offsets(pair).unwrap();
    for (i, arm) in pair.arms.iter().enumerate() {
        let f = forward_kinematics(&world_arm(arm, base), &q[offs[i]..offs[i + 1]]).unwrap();
        for (k, j) in arm.joints.iter().enumerate() {
            out.push(body(&j.body, &f.rot[k], &f.pos[k]));
        }
    }
    out
}

/// The object pose `(p_c, R_o)` as arm `i` holds it at `base`, `q`.
pub fn object_pose_from(
    pair: &PairModel,
    i: usize,
    base: &BaseState,
    q: &[f64],
) -> (Vector3<f64>, Matrix3<f64>) {
    let offs = arm_offsets(pair).unwrap();
    let arm = &pair.arms[i];
    let f = forward_kinematics(&world_arm(arm, base), &q[offs[i]..offs[i + 1]]).unwrap();
    (
        f.tip_pos + f.tip_rot * pose_xyz(&arm.grasp),
        f.tip_rot * pose_rot(&arm.grasp),
    )
}

/// Poses along a motion as `[p_1; θ_1; p_2; θ_2; …]`, `θ_j = log(R_j(t) R_j(0)ᵀ)`: the first
/// derivative at 0 is `[v_j; ω_j]`, the second the classical `[a_j; ω̇_j]`.
pub fn pose_series(
    poses: &dyn Fn(f64) -> Vec<(Vector3<f64>, Matrix3<f64>)>,
) -> impl Fn(f64) -> DVector<f64> + '_ {
    let r0: Vec<Matrix3<f64>> = poses(0.0).into_iter().map(|(_, r)| r).collect();
    move |t| {
        let ps = poses(t);
        let mut out = Vec::with_capacity(6 * ps.len());
        for ((p, r), r0) in ps.iter().zip(&r0) {
            let th = log_so3(&(r * r0.transpose()));
            out.extend_from_slice(&[p[0], p[1], p[2], th[0], th[1], th[2]]);
        }
        DVector::from_vec(out)
    }
}

/// Velocities `(v_c, ω)` of every body of [`bodies`] along `motion` at t = 0 (finite differences
/// of the poses).
pub fn body_velocities(
    pair: &PairModel,
    motion: &Motion,
) -> Vec<(Body, Vector3<f64>, Vector3<f64>)> {
    let poses = |t: f64| {
        let (b, q, _) = motion.at(t);
        bodies(pair, &b, q.as_slice())
            .into_iter()
            .map(|x| (x.c, x.rot))
            .collect()
    };
    let (d1, _) = derivatives(&pose_series(&poses), 1e-3);
    let (b, q, _) = motion.at(0.0);
    bodies(pair, &b, q.as_slice())
        .into_iter()
        .enumerate()
        .map(|(j, x)| {
            let o = 6 * j;
            let v = Vector3::new(d1[o], d1[o + 1], d1[o + 2]);
            let w = Vector3::new(d1[o + 3], d1[o + 4], d1[o + 5]);
            (x, v, w)
        })
        .collect()
}

/// `ζ = [v_b (task entries); q̇]`.
pub fn zeta(pair: &PairModel, base: &BaseState, qd: &DVector<f64>) -> DVector<f64> {
    let mut z: Vec<f64> = task_of(pair, &base.twist).iter().copied().collect();
    z.extend(qd.iter());
    DVector::from_vec(z)
}
