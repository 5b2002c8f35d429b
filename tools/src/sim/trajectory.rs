//! Smooth reference trajectories for the object and the internal wrench: minimum-jerk (quintic)
//! moves composed into an object path, the Swain–Morris circle (SPEC.md §4), and a load cycle of
//! the internal-wrench parameter `ε`. Everything is a closed-form function of time (no state, no
//! allocation), so the same reference can be sampled at every RK4 stage.

// `!(d > 0.0)` is deliberate: a NaN duration is a step.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use coopdyn_runtime::closed_chain::linalg::{restrict_vec, skew};
use coopdyn_runtime::closed_chain::{Flat, MAX_ARMS, ObjectReference};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Minimum-jerk blend `s(t)` from 0 to 1 over `[t0, t0 + duration]` with its first two time
/// derivatives: `s = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = (t − t0)/duration` clamped to `[0, 1]` (so the
/// velocity and acceleration are zero at both ends). A non-positive duration is a step.
pub fn min_jerk(t: f64, t0: f64, duration: f64) -> [f64; 3] {
    if !(duration > 0.0) {
        return [if t >= t0 { 1.0 } else { 0.0 }, 0.0, 0.0];
    }
    let tau = (t - t0) / duration;
    if tau <= 0.0 {
        return [0.0; 3];
    }
    if tau >= 1.0 {
        return [1.0, 0.0, 0.0];
    }
    let (t2, t3) = (tau * tau, tau * tau * tau);
    [
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * tau + t2) / duration,
        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (duration * duration),
    ]
}

/// `exp(S(a) φ)` for a unit axis `a` (Rodrigues).
pub fn axis_angle(a: &Vector3<f64>, phi: f64) -> Matrix3<f64> {
    let k = skew(a);
    Matrix3::identity() + k * libm::sin(phi) + k * k * (1.0 - libm::cos(phi))
}

/// One minimum-jerk move of the object: translate by `dp` and rotate by `angle` about the fixed
/// world axis `axis` (normalised when used), over `[t0, t0 + duration]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move {
    /// Start time (s).
    pub t0: f64,
    /// Duration (s).
    pub duration: f64,
    /// Translation of the CM (m, world).
    pub dp: [f64; 3],
    /// Rotation axis (world).
    pub axis: [f64; 3],
    /// Rotation angle (rad).
    pub angle: f64,
}

impl Move {
    /// A move that does nothing.
    pub const NONE: Move = Move {
        t0: 0.0,
        duration: 0.0,
        dp: [0.0; 3],
        axis: [0.0, 0.0, 1.0],
        angle: 0.0,
    };
}

/// Maximum number of moves of a [`Path::Moves`].
pub const MAX_MOVES: usize = 6;

/// A desired object CM trajectory (fixed-size on purpose: no heap in `no_std`, so the moves are
/// stored inline and the variants differ in size).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Path {
    /// Start pose `(p0, R0)` followed by up to [`MAX_MOVES`] moves (the first `count`):
    /// `p = p0 + Σ dp_k s_k(t)`, `R = E_K ⋯ E_1 R0` with `E_k = exp(S(a_k) θ_k s_k(t))`.
    Moves {
        /// Start position (m).
        p0: [f64; 3],
        /// Start orientation (world ← object, row-major).
        r0: [[f64; 3]; 3],
        /// The moves.
        moves: [Move; MAX_MOVES],
        /// How many of `moves` are used.
        count: usize,
    },
    /// Swain–Morris circle (SPEC.md §4), planar: `p = (c_x + r cos ξt, c_y + r sin ξt)`,
    /// orientation about z `γ = r1 sin ξt` (relative to `r0`).
    Circle {
        /// Centre (m).
        centre: [f64; 2],
        /// Radius `r` (m).
        radius: f64,
        /// Angular rate `ξ` (rad/s).
        xi: f64,
        /// Orientation amplitude `r1` (rad).
        r1: f64,
        /// Orientation at `γ = 0`.
        r0: [[f64; 3]; 3],
        /// Height of the plane (z, m).
        z: f64,
    },
    /// Swain–Morris's augmented Egeland–Sagli trajectory (SPEC.md §4), planar: arm 1's tip at
    /// `(x0 + 0.1 t, h + a sin ξt)` with its last link at `γ = −π − r sin ξt`, `h = h1` up to
    /// `t_switch` and `h2` after (a step); the object's CM is `l_e` along the last link beyond
    /// the tip, `p = tip + l_e (cos γ, sin γ)`, its orientation `γ + π` (relative to `r0`).
    EgelandSagli {
        /// Tip x at t = 0 (m).
        x0: f64,
        /// Tip x rate (m/s).
        vx: f64,
        /// Tip y amplitude `a` (m).
        a: f64,
        /// Orientation amplitude `r` (rad).
        r: f64,
        /// `ξ` (rad/s).
        xi: f64,
        /// `h` before and after the step (m).
        h: [f64; 2],
        /// Time of the step (s).
        t_switch: f64,
        /// Tip → object CM along the last link (m).
        l_e: f64,
        /// Orientation at `γ = −π`.
        r0: [[f64; 3]; 3],
        /// Height of the plane (z, m).
        z: f64,
    },
}

/// Position, orientation, twist `[v; ω]` and acceleration `[a; α]` (spatial, world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample {
    /// CM position (m).
    pub p: Vector3<f64>,
    /// Orientation (world ← object).
    pub rot: Matrix3<f64>,
    /// Twist `[v; ω]`.
    pub twist: Vector6<f64>,
    /// Acceleration `[v̇; ω̇]`.
    pub accel: Vector6<f64>,
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn unit(a: &[f64; 3]) -> Vector3<f64> {
    let v = v3(a);
    let n = libm::sqrt(v.dot(&v));
    if n > 0.0 { v / n } else { Vector3::z() }
}

impl Path {
    /// Sample the path at time `t`.
    pub fn sample(&self, t: f64) -> PathSample {
        match self {
            Path::Moves {
                p0,
                r0,
                moves,
                count,
            } => {
                let moves = &moves[..(*count).min(MAX_MOVES)];
                let mut p = v3(p0);
                let (mut v, mut a) = (Vector3::zeros(), Vector3::zeros());
                for m in moves {
                    let [s, sd, sdd] = min_jerk(t, m.t0, m.duration);
                    let d = v3(&m.dp);
                    p += d * s;
                    v += d * sd;
                    a += d * sdd;
                }
                // Rotations, last move outermost: P = E_K ⋯ E_{k+1}, W = angular velocity of P.
                let mut pm = Matrix3::identity();
                let (mut w, mut alpha) = (Vector3::zeros(), Vector3::zeros());
                for m in moves.iter().rev() {
                    let [s, sd, sdd] = min_jerk(t, m.t0, m.duration);
                    let ax = unit(&m.axis);
                    let wk = pm * ax * (m.angle * sd);
                    alpha += pm * ax * (m.angle * sdd) + w.cross(&wk);
                    w += wk;
                    pm *= axis_angle(&ax, m.angle * s);
                }
                let rot = pm * coopdyn_runtime::closed_chain::linalg::mat3(r0);
                PathSample {
                    p,
                    rot,
                    twist: Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2]),
                    accel: Vector6::new(a[0], a[1], a[2], alpha[0], alpha[1], alpha[2]),
                }
            }
            Path::Circle {
                centre,
                radius,
                xi,
                r1,
                r0,
                z,
            } => {
                let (s, c) = (libm::sin(xi * t), libm::cos(xi * t));
                let (r, x2) = (*radius, xi * xi);
                let gamma = r1 * s;
                let rot = axis_angle(&Vector3::z(), gamma)
                    * coopdyn_runtime::closed_chain::linalg::mat3(r0);
                PathSample {
                    p: Vector3::new(centre[0] + r * c, centre[1] + r * s, *z),
                    rot,
                    twist: Vector6::new(-r * xi * s, r * xi * c, 0.0, 0.0, 0.0, r1 * xi * c),
                    accel: Vector6::new(-r * x2 * c, -r * x2 * s, 0.0, 0.0, 0.0, -r1 * x2 * s),
                }
            }
            Path::EgelandSagli {
                x0,
                vx,
                a,
                r,
                xi,
                h,
                t_switch,
                l_e,
                r0,
                z,
            } => {
                let (s, c) = (libm::sin(xi * t), libm::cos(xi * t));
                let x2 = xi * xi;
                let hy = if t <= *t_switch { h[0] } else { h[1] };
                let theta = -r * s;
                let (th_d, th_dd) = (-r * xi * c, r * x2 * s);
                // γ = θ − π: cos γ = −cos θ, sin γ = −sin θ.
                let (cg, sg) = (-libm::cos(theta), -libm::sin(theta));
                let p = Vector3::new(x0 + vx * t + l_e * cg, hy + a * s + l_e * sg, *z);
                let v = Vector3::new(vx - l_e * sg * th_d, a * xi * c + l_e * cg * th_d, 0.0);
                let acc = Vector3::new(
                    -l_e * (cg * th_d * th_d + sg * th_dd),
                    -a * x2 * s + l_e * (-sg * th_d * th_d + cg * th_dd),
                    0.0,
                );
                let rot = axis_angle(&Vector3::z(), theta)
                    * coopdyn_runtime::closed_chain::linalg::mat3(r0);
                PathSample {
                    p,
                    rot,
                    twist: Vector6::new(v[0], v[1], 0.0, 0.0, 0.0, th_d),
                    accel: Vector6::new(acc[0], acc[1], 0.0, 0.0, 0.0, th_dd),
                }
            }
        }
    }

    /// The sample as the tracking wrapper's [`ObjectReference`] (task coordinates).
    pub fn reference<const M: usize>(&self, t: f64) -> ObjectReference<M> {
        let s = self.sample(t);
        ObjectReference {
            p: [s.p[0], s.p[1], s.p[2]],
            rot: core::array::from_fn(|i| core::array::from_fn(|j| s.rot[(i, j)])),
            twist: restrict_vec::<M>(&s.twist),
            accel: restrict_vec::<M>(&s.accel),
        }
    }
}

/// Load cycle of the internal wrench: block `k` of `ε_d(t)` (arm `k + 1` against arm 1) is
/// `[R_d(t) u_k · f(t); 0]`, a force of signed magnitude `f(t)` along the object-fixed unit
/// direction `u_k` (for the squeeze direction take `u_k` from tip 1 to tip `k + 1`: with every
/// distribution kind the force part of `ε_k` is arm `k + 1`'s internal force, so `f > 0` pulls the
/// object apart and `f < 0` squeezes it). `f(t) = Σ_j Δ_j s_j(t)` with minimum-jerk steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadCycle {
    /// Directions `u_k` in the object frame (normalised when used), one per block of `ε`.
    pub dirs_body: [[f64; 3]; MAX_ARMS - 1],
    /// Blocks of `ε` (arms − 1) the cycle fills.
    pub blocks: usize,
    /// Steps `(t0, duration, Δ)` of the force level (N); the first `count` are used.
    pub steps: [(f64, f64, f64); MAX_MOVES],
    /// How many of `steps` are used.
    pub count: usize,
}

impl LoadCycle {
    /// No internal wrench.
    pub const ZERO: LoadCycle = LoadCycle {
        dirs_body: [[1.0, 0.0, 0.0]; MAX_ARMS - 1],
        blocks: 0,
        steps: [(0.0, 0.0, 0.0); MAX_MOVES],
        count: 0,
    };

    /// The force level `f(t)` (N).
    pub fn level(&self, t: f64) -> f64 {
        self.steps[..self.count.min(MAX_MOVES)]
            .iter()
            .map(|&(t0, d, delta)| delta * min_jerk(t, t0, d)[0])
            .sum()
    }

    /// `ε_d(t)` (every block, task coordinates), with the object orientation `rot` (world ←
    /// object).
    pub fn eps<E: Flat, const M: usize>(&self, t: f64, rot: &Matrix3<f64>) -> E {
        let level = self.level(t);
        let mut out = E::ZERO;
        for (block, dir) in out
            .as_flat_mut()
            .chunks_mut(M)
            .zip(self.dirs_body.iter().take(self.blocks))
        {
            let f = rot * unit(dir) * level;
            let e = restrict_vec::<M>(&Vector6::new(f[0], f[1], f[2], 0.0, 0.0, 0.0));
            for (o, x) in block.iter_mut().zip(e.iter()) {
                *o = *x;
            }
        }
        out
    }
}
