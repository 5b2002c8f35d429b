//! De Pascali et al.'s controller on the pair's URDF arms (SPEC.md §5, P eq. 27–30): each arm is
//! made the end-effector body of P eq. 6 by `τ_i = C_i + J_iᵀ(h_i^Σ − Λ_i J̇_i q̇_i)` with
//! `Λ_i = (J_i D_i⁻¹ J_iᵀ)⁻¹` (so `Λ_i ẍ_i = h_i^Σ + h_i`, `M_i = Λ_i(q_i)`); the non-interaction
//! wrench is `h^Σ = hˣ + h^d + h_w`: the impedance law of eq. 27 towards the tip motion the
//! desired object motion imposes through the rigid grasp, the pair's load distribution of the
//! desired object wrench (`h^d_i = Φ_i h_o^d`, the object kernel with `ε = 0`), and the static
//! allocator of eq. 30 that makes the internal wrenches `h^{int,d}`. Redundant arms add the
//! dynamically consistent null-space damping `(I − J_iᵀ Λ_i J_i D_i⁻¹)(−k_null D_i q̇_i)`, which does
//! not accelerate the tip.
//!
//! Wrenches here are P's ([`EeWrenches`]: by the object on the end effector, `h = −f_c`).

use super::arm_set::{ArmAt, ArmSet, ArmVisitor};
use super::arm_state::ArmState;
use super::bounds::all_finite;
use super::flat::{Flat, sub_mut};
use super::linalg::{mat_from, mat3, restrict_vec};
use super::status::{Config, Status};
use super::tick::TickState;
use super::tracking::{ObjectReference, reference_finite};
use super::{ClosedChain, Pair};
use crate::arm::Arm;
use crate::formation::{EeInertias, EeMotion, EeWrenches, Formation, Impedance, impedance_wrench};
use nalgebra::{Cholesky, Matrix3, SMatrix, SVector, Vector3, Vector6};

/// Gains of the controller: the impedance of every end effector and the null-space damping of
/// redundant arms (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceGains {
    pub impedance: Impedance,
    pub k_null: f64,
}

/// What the controller computed at one state (P's conventions).
#[derive(Clone, Copy, Debug)]
pub struct ImpedanceCommand<const M: usize, const NA: usize> {
    /// The formation geometry (tips, object CM, `ω_o`).
    pub formation: Formation<M, NA>,
    /// `M_i = Λ_i(q_i)`.
    pub inertia: EeInertias<M, NA>,
    /// The impedance's wrenches `hˣ` (eq. 28).
    pub h_x: EeWrenches<M, NA>,
    /// The distributed desired object wrench `h^d`.
    pub h_d: EeWrenches<M, NA>,
    /// The allocator's wrenches `h_w` (eq. 30).
    pub h_w: EeWrenches<M, NA>,
    /// `h^Σ = hˣ + h^d + h_w`.
    pub h_sigma: EeWrenches<M, NA>,
}

/// Per arm: `Λ_i`, `Λ_i⁻¹ = J_i D_i⁻¹ J_iᵀ`; `false` in `ok` when `D_i` or `Λ_i⁻¹` is not positive
/// definite.
struct Inertias<const M: usize, const NA: usize> {
    m: [SMatrix<f64, M, M>; NA],
    m_inv: [SMatrix<f64, M, M>; NA],
    ok: bool,
}

impl<const M: usize, const NA: usize> ArmVisitor<M> for Inertias<M, NA> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let d: SMatrix<f64, N, N> = mat_from(&A::mass_matrix_trig(&s.q, &s.trig));
        let Some(dch) = Cholesky::new(d) else {
            self.ok = false;
            return;
        };
        let lam_inv = s.j * dch.solve(&s.j.transpose());
        let Some(lch) = Cholesky::new(lam_inv) else {
            self.ok = false;
            return;
        };
        if let (Some(m), Some(m_inv)) = (self.m.get_mut(at.index), self.m_inv.get_mut(at.index)) {
            *m = lch.inverse();
            *m_inv = lam_inv;
        }
    }
}

/// Per arm: `τ_i = C_i + J_iᵀ(h_i^Σ − Λ_i J̇_i q̇_i)` (+ null-space damping).
struct Torques<'a, const M: usize, const NA: usize> {
    h_sigma: &'a EeWrenches<M, NA>,
    inertia: &'a EeInertias<M, NA>,
    k_null: f64,
    out: &'a mut [f64],
}

impl<const M: usize, const NA: usize> ArmVisitor<M> for Torques<'_, M, NA> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let i = at.index;
        let (Some(h), Some(lam)) = (self.h_sigma.0.get(i), self.inertia.m.get(i)) else {
            return;
        };
        let c = A::bias_trig(&s.q, &s.trig, &s.qd);
        let mut tau = SVector::<f64, N>::from(c) + s.j.transpose() * (h - lam * s.tip.jdqd);
        if K > 0 {
            let d: SMatrix<f64, N, N> = mat_from(&A::mass_matrix_trig(&s.q, &s.trig));
            if let Some(dch) = Cholesky::new(d) {
                let tau0 = d * s.qd_vec() * -self.k_null;
                tau += tau0 - s.j.transpose() * (lam * (s.j * dch.solve(&tau0)));
            }
        }
        for (o, t) in sub_mut(self.out, at.joints, N).iter_mut().zip(tau.iter()) {
            *o = *t;
        }
    }
}

/// The tip motion that the object's motion `(p_o, R_o, twist, accel)` imposes through the rigid
/// grasp `grasp` (tip frame ← object CM frame), P eq. 2.
pub fn tip_motion_of<const M: usize>(
    reference: &ObjectReference<M>,
    grasp: &crate::model::Pose,
) -> EeMotion<M> {
    let ro = mat3(&reference.rot);
    let rt = ro * mat3(&grasp.rot).transpose();
    let p = Vector3::from(reference.p) - rt * Vector3::from(grasp.xyz);
    let r = p - Vector3::from(reference.p);
    let spatial = |v: &SVector<f64, M>| super::linalg::expand_vec(v);
    let (tw, ac) = (spatial(&reference.twist), spatial(&reference.accel));
    let (v, w) = (
        Vector3::new(tw[0], tw[1], tw[2]),
        Vector3::new(tw[3], tw[4], tw[5]),
    );
    let (a, al) = (
        Vector3::new(ac[0], ac[1], ac[2]),
        Vector3::new(ac[3], ac[4], ac[5]),
    );
    let vt = v + w.cross(&r);
    let at = a + al.cross(&r) + w.cross(&w.cross(&r));
    let rows = |m: &Matrix3<f64>| core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]));
    EeMotion {
        p: [p[0], p[1], p[2]],
        rot: rows(&rt),
        twist: restrict_vec::<M>(&Vector6::new(vt[0], vt[1], vt[2], w[0], w[1], w[2])),
        accel: restrict_vec::<M>(&Vector6::new(at[0], at[1], at[2], al[0], al[1], al[2])),
    }
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// The end effectors' inertias `M_i = Λ_i(q_i) = (J_i D_i⁻¹ J_iᵀ)⁻¹` at the tick state `ts`;
    /// `None` when some `D_i` or `J_i D_i⁻¹ J_iᵀ` is not positive definite (a singular arm).
    pub fn ee_inertias(ts: &TickState<P, M, NA>) -> Option<EeInertias<M, NA>> {
        let mut lam = Inertias {
            m: [SMatrix::zeros(); NA],
            m_inv: [SMatrix::zeros(); NA],
            ok: true,
        };
        <P::Arms as ArmSet<M, NA>>::for_each(&ts.arms, &mut lam);
        lam.ok.then(|| EeInertias::from_parts(lam.m, lam.m_inv))
    }

    /// The formation of the tick state `ts` (P's geometry: tips, object CM, `ω_o`).
    pub fn formation(ts: &TickState<P, M, NA>) -> Formation<M, NA> {
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&ts.arms);
        let nu = super::linalg::expand_vec(&ts.object.nu_obj);
        Formation::<M, NA>::new(
            &tips.map(|t| t.p),
            &ts.object.p_o,
            &Vector3::new(nu[3], nu[4], nu[5]),
            P::MODEL.planar,
        )
    }

    /// The controller's wrenches at the tick state `ts` for the desired object motion `reference`
    /// and internal wrenches `h_int_d` (must lie in `Ker G`); `None` when an inertia or the
    /// allocator's solve is not positive definite.
    pub fn impedance_command(
        ts: &TickState<P, M, NA>,
        reference: &ObjectReference<M>,
        h_int_d: &EeWrenches<M, NA>,
        gains: &ImpedanceGains,
    ) -> Option<ImpedanceCommand<M, NA>> {
        let inertia = Self::ee_inertias(ts)?;
        let formation = Self::formation(ts);
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&ts.arms);
        let grasp = |i: usize| {
            P::MODEL
                .arms
                .get(i)
                .map_or(crate::model::Pose::IDENTITY, |a| a.grasp)
        };
        let h_x = EeWrenches(core::array::from_fn(|i| {
            let desired = tip_motion_of::<M>(reference, &grasp(i));
            impedance_wrench::<M>(
                &gains.impedance,
                &inertia.m[i],
                &tips[i].p,
                &tips[i].rot,
                &tips[i].twist,
                &desired,
            )
        }));
        // h^d = Φ h_o^d: the object kernel's contact wrenches with ε = 0 (U's f_c = P's h^d).
        let eps = P::Eps::ZERO;
        let w = P::object_wrenches(
            &ts.object,
            &reference.accel,
            eps.as_flat(),
            tips.map(|t| &t.jdqd),
        );
        let h_d = EeWrenches(w.f);
        let h_w = formation.allocate(&inertia, &h_x.plus(&h_d), h_int_d)?;
        let h_sigma = h_x.plus(&h_d).plus(&h_w);
        Some(ImpedanceCommand {
            formation,
            inertia,
            h_x,
            h_d,
            h_w,
            h_sigma,
        })
    }

    /// The joint torques that realise non-interaction wrenches `h_sigma` on the arms:
    /// `τ_i = C_i + J_iᵀ(h_i^Σ − Λ_i J̇_i q̇_i)` (+ the null-space damping of redundant arms).
    pub fn impedance_torques(
        ts: &TickState<P, M, NA>,
        cmd: &ImpedanceCommand<M, NA>,
        k_null: f64,
    ) -> P::Joints {
        let mut tau = P::Joints::ZERO;
        <P::Arms as ArmSet<M, NA>>::for_each(
            &ts.arms,
            &mut Torques {
                h_sigma: &cmd.h_sigma,
                inertia: &cmd.inertia,
                k_null,
                out: tau.as_flat_mut(),
            },
        );
        tau
    }

    /// The impedance + allocator tick (P eq. 27–30 on the URDF arms): the tick state, the
    /// controller's wrenches ([`Self::impedance_command`]), the torques
    /// ([`Self::impedance_torques`]) into `tau`. Status and safe output as [`Self::tick`];
    /// `MODEL_SINGULAR | FATAL` when an arm's inertia or the allocator's system is not positive
    /// definite.
    pub fn impedance_tick(
        q: &P::Joints,
        qd: &P::Joints,
        reference: &ObjectReference<M>,
        h_int_d: &EeWrenches<M, NA>,
        gains: &ImpedanceGains,
        cfg: &Config,
        tau: &mut P::Joints,
    ) -> Status {
        let mut ts = TickState::EMPTY;
        Self::tick_state_in(q, qd, cfg, &mut ts);
        let imp = &gains.impedance;
        let finite = reference_finite(reference)
            && all_finite(&[&[imp.d, imp.delta, imp.k, imp.kappa, gains.k_null]])
            && h_int_d.0.iter().all(|h| all_finite(&[h.as_slice()]));
        let mut status = ts.status;
        if !finite {
            status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
        if status.is_fatal() {
            Self::write_safe(cfg, tau);
            return status;
        }
        let Some(cmd) = Self::impedance_command(&ts, reference, h_int_d, gains) else {
            Self::write_safe(cfg, tau);
            return status | Status::MODEL_SINGULAR | Status::FATAL;
        };
        let t = Self::impedance_torques(&ts, &cmd, gains.k_null);
        Self::finish(status, &t, cfg, tau)
    }
}
