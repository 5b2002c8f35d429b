//! The end effectors as a rigid formation (De Pascali et al. 2019, "P"; SPEC.md §5): grasp
//! matrix, the formation constraint `Ā`, `b̄`, the internal (formation-maintaining) wrenches of
//! P eq. 23a, the static allocator of eq. 30, the interaction dynamics of eq. 6–12 and the
//! impedance law of eq. 27. Everything for `NA` end effectors in task coordinates (`M` = 6, or
//! the planar `[x, y, θ_z]`), fixed-size, allocation-free, `no_std`.
//!
//! **P's conventions, kept apart from U's** (the closed-chain layer's): P's grasp vector points
//! from the object CM to the tip, `r^P_i = p_i − p_o` (U's `r_i` is the opposite), and P's wrench
//! `h_i` is the one the object exerts on end effector `i` ([`EeWrenches`]), so `h = −f_c` and
//! `h_o = −G h` (P eq. 1); numerically `G(r^P) = L(r)`. Wrenches are `[f; n]`, world-aligned, at
//! the tip origin; twists `[v; ω]` likewise.
//!
//! The constraint systems are never formed densely: with `M = blkdiag(M_i)`,
//! `Ā M⁻¹ Āᵀ = blkdiag(M_2⁻¹ … M_N⁻¹) + U M_1⁻¹ Uᵀ` (`U`'s block `k` is `X_kᵀ`), so by the Woodbury
//! identity `(Ā M⁻¹ Āᵀ)⁻¹ w` is one symmetric `M×M` solve with
//! `S = M_1 + Σ_k X_k M_k X_kᵀ` plus per-arm products: the 6(N−1) system of eq. 23a and 30 solved
//! exactly in O(N).

// Index loops are bounded by the const sizes.
#![allow(clippy::needless_range_loop, clippy::manual_memcpy)]

use crate::closed_chain::linalg::{skew, task_index};
use nalgebra::{Cholesky, Matrix3, SMatrix, SVector, Vector3};

/// Wrenches on the end effectors in P's convention: `h_i`, exerted by the object (or whatever the
/// name says: commanded, non-interaction, internal) on end effector `i`, `[f; n]` at its tip
/// origin, world-aligned, task coordinates. `h = −f_c` for U's contact wrenches `f_c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EeWrenches<const M: usize, const NA: usize>(pub [SVector<f64, M>; NA]);

impl<const M: usize, const NA: usize> EeWrenches<M, NA> {
    /// All zero.
    pub const ZERO: Self = EeWrenches([crate::closed_chain::linalg::zeros(); NA]);

    /// From a flat list (`M` entries per end effector, in arm order; 0 beyond its end).
    pub fn from_flat(v: &[f64]) -> Self {
        EeWrenches(core::array::from_fn(|i| {
            crate::closed_chain::flat::task_vec::<M>(v, M * i)
        }))
    }

    /// The flat list (`M` entries per end effector).
    pub fn flat(&self, out: &mut [f64]) {
        for (i, h) in self.0.iter().enumerate() {
            for (o, x) in crate::closed_chain::flat::sub_mut(out, M * i, M)
                .iter_mut()
                .zip(h.iter())
            {
                *o = *x;
            }
        }
    }

    /// `self + other`.
    pub fn plus(&self, other: &Self) -> Self {
        EeWrenches(core::array::from_fn(|i| self.0[i] + other.0[i]))
    }

    /// `|self|∞`.
    pub fn amax(&self) -> f64 {
        self.0.iter().map(|h| h.amax()).fold(0.0, f64::max)
    }
}

/// The end effectors' inertias `M_i` (SPD, `M×M`) and their inverses: P's `M = blkdiag(M_i)`
/// (the impedance's apparent masses, or on URDF arms `Λ_i = (J_i D_i⁻¹ J_iᵀ)⁻¹`).
#[derive(Clone, Copy, Debug)]
pub struct EeInertias<const M: usize, const NA: usize> {
    /// `M_i`.
    pub m: [SMatrix<f64, M, M>; NA],
    /// `M_i⁻¹`.
    pub m_inv: [SMatrix<f64, M, M>; NA],
}

impl<const M: usize, const NA: usize> EeInertias<M, NA> {
    /// From the `M_i`; `None` when one is not positive definite.
    pub fn new(m: [SMatrix<f64, M, M>; NA]) -> Option<Self> {
        let mut m_inv = [SMatrix::zeros(); NA];
        for (inv, mi) in m_inv.iter_mut().zip(&m) {
            *inv = Cholesky::new(*mi)?.inverse();
        }
        Some(EeInertias { m, m_inv })
    }

    /// From `M_i` and `M_i⁻¹` computed elsewhere (e.g. `Λ_i⁻¹ = J_i D_i⁻¹ J_iᵀ` first).
    pub fn from_parts(m: [SMatrix<f64, M, M>; NA], m_inv: [SMatrix<f64, M, M>; NA]) -> Self {
        EeInertias { m, m_inv }
    }

    /// `M⁻¹ h`, arm by arm.
    pub fn solve_all(&self, h: &EeWrenches<M, NA>) -> [SVector<f64, M>; NA] {
        core::array::from_fn(|i| self.m_inv[i] * h.0[i])
    }
}

/// The rigid-formation geometry of one state (P eq. 1–5, 23): tip positions, object CM and
/// angular velocity.
#[derive(Clone, Copy, Debug)]
pub struct Formation<const M: usize, const NA: usize> {
    /// `r^P_i = p_i − p_o` (object CM → tip, world; z dropped when planar).
    pub r: [Vector3<f64>; NA],
    /// `p_k − p_1` (index 0 zero).
    pub d: [Vector3<f64>; NA],
    /// Object angular velocity `ω_o` (planar: `(0, 0, ω_z)`).
    pub omega: Vector3<f64>,
}

/// The task restriction of the spatial `[[I, 0], [S(a), I]]` (P's `G_i` with `a = r^P_i`, `X_k`
/// with `a = p_k − p_1`).
fn shift<const M: usize>(a: &Vector3<f64>) -> SMatrix<f64, M, M> {
    let s = skew(a);
    SMatrix::from_fn(|i, j| {
        let (r, c) = (task_index::<M>(i), task_index::<M>(j));
        match (r < 3, c < 3) {
            (true, true) | (false, false) => f64::from(u8::from(r == c)),
            (false, true) => s[(r - 3, c)],
            (true, false) => 0.0,
        }
    })
}

/// The task restriction of `[S(ω)² a; 0]` (the centripetal acceleration of a point at `a`).
fn centripetal<const M: usize>(omega: &Vector3<f64>, a: &Vector3<f64>) -> SVector<f64, M> {
    let c = omega.cross(&omega.cross(a));
    SVector::from_fn(|i, _| {
        let t = task_index::<M>(i);
        if t < 3 { c[t] } else { 0.0 }
    })
}

impl<const M: usize, const NA: usize> Formation<M, NA> {
    /// From the tip positions `p` (world), the object CM `p_o` and angular velocity `omega`.
    pub fn new(p: &[[f64; 3]; NA], p_o: &[f64; 3], omega: &Vector3<f64>, planar: bool) -> Self {
        let flat = |v: Vector3<f64>| {
            if planar {
                Vector3::new(v[0], v[1], 0.0)
            } else {
                v
            }
        };
        let po = Vector3::from(*p_o);
        let p1 = Vector3::from(p[0]);
        Formation {
            r: core::array::from_fn(|i| flat(Vector3::from(p[i]) - po)),
            d: core::array::from_fn(|k| flat(Vector3::from(p[k]) - p1)),
            omega: if planar {
                Vector3::new(0.0, 0.0, omega[2])
            } else {
                *omega
            },
        }
    }

    /// `G_i` (P eq. 1): `h_o = −Σ G_i h_i`.
    pub fn grasp_block(&self, i: usize) -> SMatrix<f64, M, M> {
        self.r.get(i).map_or_else(SMatrix::zeros, shift::<M>)
    }

    /// `G h = Σ G_i h_i`.
    pub fn grasp_times(&self, h: &EeWrenches<M, NA>) -> SVector<f64, M> {
        (0..NA).fold(SVector::zeros(), |s, i| s + self.grasp_block(i) * h.0[i])
    }

    /// `Gᵀ(GGᵀ)⁻¹ h_o`: the minimum-norm end-effector wrenches with `G h = h_o` (a load
    /// distribution of an object wrench; U's orthogonal `Φ`). `None` if `GGᵀ` is singular.
    pub fn min_norm_split(&self, h_o: &SVector<f64, M>) -> Option<EeWrenches<M, NA>> {
        let ggt = (0..NA).fold(SMatrix::<f64, M, M>::zeros(), |s, i| {
            let g = self.grasp_block(i);
            s + g * g.transpose()
        });
        let z = Cholesky::new(ggt)?.solve(h_o);
        Some(EeWrenches(core::array::from_fn(|i| {
            self.grasp_block(i).transpose() * z
        })))
    }

    /// The part of `h` in `Ker G` (the Euclidean projection `h − Gᵀ(GGᵀ)⁻¹G h`): a valid internal
    /// wrench reference (P Proposition 1) from any desired pattern.
    pub fn kernel_part(&self, h: &EeWrenches<M, NA>) -> Option<EeWrenches<M, NA>> {
        let away = self.min_norm_split(&self.grasp_times(h))?;
        Some(EeWrenches(core::array::from_fn(|i| h.0[i] - away.0[i])))
    }

    /// `b_i = [S(ω_o)² r^P_i; 0]` (P eq. 3b, 5): the tips' centripetal accelerations.
    pub fn b(&self) -> [SVector<f64, M>; NA] {
        core::array::from_fn(|i| centripetal::<M>(&self.omega, &self.r[i]))
    }

    /// `X_k`, `k ≥ 1` (0-based; P eq. 23b with the sign of SPEC.md §5: `p_k − p_1`).
    fn x(&self, k: usize) -> SMatrix<f64, M, M> {
        self.d.get(k).map_or_else(SMatrix::zeros, shift::<M>)
    }

    /// `(Ā x)_k = x_k − X_kᵀ x_1` for `k ≥ 1` (index 0 zero): the formation's constraint rows.
    pub fn a_bar_times(&self, x: &[SVector<f64, M>; NA]) -> [SVector<f64, M>; NA] {
        core::array::from_fn(|k| {
            if k == 0 {
                SVector::zeros()
            } else {
                x[k] - self.x(k).transpose() * x[0]
            }
        })
    }

    /// `Āᵀ y` (`y`'s index 0 unused): block 1 `−Σ_k X_k y_k`, block `k` `y_k`.
    pub fn a_bar_t_times(&self, y: &[SVector<f64, M>; NA]) -> EeWrenches<M, NA> {
        let mut out = [SVector::zeros(); NA];
        for k in 1..NA {
            out[0] -= self.x(k) * y[k];
            out[k] = y[k];
        }
        EeWrenches(out)
    }

    /// `b̄_k = [S(ω_o)²(p_k − p_1); 0]` (P eq. 23c with SPEC.md §5's sign), index 0 zero.
    pub fn b_bar(&self) -> [SVector<f64, M>; NA] {
        core::array::from_fn(|k| {
            if k == 0 {
                SVector::zeros()
            } else {
                centripetal::<M>(&self.omega, &self.d[k])
            }
        })
    }

    /// `(Ā M⁻¹ Āᵀ)⁻¹ w` by the Woodbury identity (module docs): `t_k = M_k w_k`,
    /// `s = S⁻¹ Σ_k X_k t_k`, `y_k = t_k − M_k X_kᵀ s`; `None` when `S` is not positive definite.
    fn constraint_solve(
        &self,
        inertia: &EeInertias<M, NA>,
        w: &[SVector<f64, M>; NA],
    ) -> Option<[SVector<f64, M>; NA]> {
        let mut s_mat = inertia.m[0];
        let mut rhs = SVector::<f64, M>::zeros();
        let t: [SVector<f64, M>; NA] = core::array::from_fn(|k| inertia.m[k] * w[k]);
        for k in 1..NA {
            let xk = self.x(k);
            s_mat += xk * inertia.m[k] * xk.transpose();
            rhs += xk * t[k];
        }
        let s = Cholesky::new(s_mat)?.solve(&rhs);
        Some(core::array::from_fn(|k| {
            if k == 0 {
                SVector::zeros()
            } else {
                t[k] - inertia.m[k] * (self.x(k).transpose() * s)
            }
        }))
    }

    /// `Āᵀ(ĀM⁻¹Āᵀ)⁻¹(b̄ − ĀM⁻¹h^Σ)`: the internal (formation-maintaining) wrenches that the
    /// non-interaction wrenches `h_sigma` give rise to (P eq. 23a). `None` when a solve fails.
    pub fn internal_wrenches(
        &self,
        inertia: &EeInertias<M, NA>,
        h_sigma: &EeWrenches<M, NA>,
    ) -> Option<EeWrenches<M, NA>> {
        let bbar = self.b_bar();
        let am = self.a_bar_times(&inertia.solve_all(h_sigma));
        let w = core::array::from_fn(|k| bbar[k] - am[k]);
        Some(self.a_bar_t_times(&self.constraint_solve(inertia, &w)?))
    }

    /// The static allocator of P eq. 30: `h_w = Āᵀ(ĀM⁻¹Āᵀ)⁻¹(−ĀM⁻¹h^{int,d} + v)`,
    /// `v = b̄ − ĀM⁻¹hˣ` — the wrench to add to the other commanded wrenches `h_x` so that the
    /// internal wrenches become `h_int_d` (which must lie in `Ker G`), without changing the
    /// object's motion (`G h_w = 0`). Equal to `internal_wrenches(h_x + h_int_d)`.
    pub fn allocate(
        &self,
        inertia: &EeInertias<M, NA>,
        h_x: &EeWrenches<M, NA>,
        h_int_d: &EeWrenches<M, NA>,
    ) -> Option<EeWrenches<M, NA>> {
        self.internal_wrenches(inertia, &h_x.plus(h_int_d))
    }

    /// The internal part `Āᵀ(ĀM⁻¹Āᵀ)⁻¹ĀM⁻¹ h` of interaction wrenches `h` (the `M⁻¹`-oblique
    /// projection onto `Ker G = Im Āᵀ`): on rigidly constrained motion, `M ẍ = h^Σ + h` with
    /// `Āẍ = b̄` gives exactly eq. 23a's `h^int(h^Σ)`, so this is the internal wrench measured on
    /// the plant's actual interaction wrenches.
    pub fn internal_part(
        &self,
        inertia: &EeInertias<M, NA>,
        h: &EeWrenches<M, NA>,
    ) -> Option<EeWrenches<M, NA>> {
        let w = self.a_bar_times(&inertia.solve_all(h));
        Some(self.a_bar_t_times(&self.constraint_solve(inertia, &w)?))
    }

    /// The object's acceleration under non-interaction wrenches (P eq. 12):
    /// `ẍ_o = 𝓜⁻¹(h_o^Σ + G h^Σ − G M b)`, `𝓜 = M_o + G M Gᵀ` (`m_o` = the object's `M×M` inertia
    /// `M_o`, `h_o_sigma` the object's own non-interaction wrench: disturbance − gyroscopic −
    /// gravity terms). Returns `(ẍ_o, h)`: the object acceleration and the interaction wrenches
    /// `h_i = M_i(G_iᵀ ẍ_o + b_i) − h^Σ_i` (P eq. 6 on the constrained motion, eq. 3b).
    pub fn interaction(
        &self,
        inertia: &EeInertias<M, NA>,
        m_o: &SMatrix<f64, M, M>,
        h_o_sigma: &SVector<f64, M>,
        h_sigma: &EeWrenches<M, NA>,
    ) -> Option<(SVector<f64, M>, EeWrenches<M, NA>)> {
        let b = self.b();
        let mut big_m = *m_o;
        let mut rhs = *h_o_sigma;
        for i in 0..NA {
            let g = self.grasp_block(i);
            big_m += g * inertia.m[i] * g.transpose();
            rhs += g * (h_sigma.0[i] - inertia.m[i] * b[i]);
        }
        let xdd_o = Cholesky::new(big_m)?.solve(&rhs);
        let h = EeWrenches(core::array::from_fn(|i| {
            inertia.m[i] * (self.grasp_block(i).transpose() * xdd_o + b[i]) - h_sigma.0[i]
        }));
        Some((xdd_o, h))
    }
}

/// Impedance parameters of one end effector (P eq. 27): damping `d` (translational) and `delta`
/// (rotational), stiffness `k` (translational, N/m) and `kappa` (rotational, N·m/rad). The
/// apparent mass is the end effector's inertia ([`EeInertias`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impedance {
    pub d: f64,
    pub delta: f64,
    pub k: f64,
    pub kappa: f64,
}

/// A pose, twist and acceleration of one end effector (world; rotation row-major).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EeMotion<const M: usize> {
    pub p: [f64; 3],
    pub rot: [[f64; 3]; 3],
    pub twist: SVector<f64, M>,
    pub accel: SVector<f64, M>,
}

/// The geometrically consistent stiffness wrench `h^K = [k Δp; 2Δη κ Δε]` (P eq. 27, unit
/// quaternions, no Euler angles): `Δp = p − p_d`, `Δq = (Δη, Δε)` the unit quaternion of the
/// relative rotation `R R_dᵀ` (world frame) with `Δη ≥ 0`.
pub fn stiffness_wrench<const M: usize>(
    imp: &Impedance,
    p: &[f64; 3],
    rot: &[[f64; 3]; 3],
    p_d: &[f64; 3],
    rot_d: &[[f64; 3]; 3],
) -> SVector<f64, M> {
    let r = Matrix3::from_fn(|i, j| rot[i][j]);
    let rd = Matrix3::from_fn(|i, j| rot_d[i][j]);
    let (eta, eps) = quaternion(&(r * rd.transpose()));
    let dp = Vector3::from(*p) - Vector3::from(*p_d);
    let n = eps * (2.0 * eta * imp.kappa);
    SVector::from_fn(|i, _| {
        let t = task_index::<M>(i);
        if t < 3 { imp.k * dp[t] } else { n[t - 3] }
    })
}

/// `(η, ε)` of the unit quaternion of rotation `r`, `η ≥ 0` (Shepperd's method: the largest of
/// the four squared components is taken first, so no cancellation).
pub fn quaternion(r: &Matrix3<f64>) -> (f64, Vector3<f64>) {
    let t = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let (w, x, y, z) = if t > r[(0, 0)].max(r[(1, 1)]).max(r[(2, 2)]) {
        let s = 2.0 * libm::sqrt((1.0 + t).max(0.0));
        (
            0.25 * s,
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        )
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = 2.0 * libm::sqrt((1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).max(0.0));
        (
            (r[(2, 1)] - r[(1, 2)]) / s,
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
        )
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = 2.0 * libm::sqrt((1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)]).max(0.0));
        (
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
        )
    } else {
        let s = 2.0 * libm::sqrt((1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)]).max(0.0));
        (
            (r[(1, 0)] - r[(0, 1)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
        )
    };
    let sign = if w < 0.0 { -1.0 } else { 1.0 };
    (w * sign, Vector3::new(x, y, z) * sign)
}

/// The impedance's commanded wrench `hˣ_i = M_i ẍ_i^d − D_i(ẋ_i − ẋ_i^d) − h_i^K` (P eq. 28), for
/// the end effector's inertia `m_i` (`M_i`), its actual `(p, R, ẋ)` and desired motion.
pub fn impedance_wrench<const M: usize>(
    imp: &Impedance,
    m_i: &SMatrix<f64, M, M>,
    p: &[f64; 3],
    rot: &[[f64; 3]; 3],
    twist: &SVector<f64, M>,
    desired: &EeMotion<M>,
) -> SVector<f64, M> {
    let damping = SVector::<f64, M>::from_fn(|i, _| {
        let gain = if task_index::<M>(i) < 3 {
            imp.d
        } else {
            imp.delta
        };
        gain * (twist[i] - desired.twist[i])
    });
    m_i * desired.accel - damping - stiffness_wrench::<M>(imp, p, rot, &desired.p, &desired.rot)
}
