//! Inverse-dynamics control on a moving base (S §5, SPEC.md §6): commanded object acceleration
//! and null-space rates (`τ_p`), internal wrench (`τ_f`, zero for no-squeeze) and, free-flying, the
//! base acceleration → joint torques (and the base wrench), such that the plant realises them.
//!
//! The contact wrenches `f_ci = Φ_i Y + Ψ_i ε` and the tips' required accelerations
//! `a_i = L_iᵀ ẍ + [(ω × r_i) × ω; 0] − J̇_{g,i} ζ̇` come from the object kernels, as for a fixed pair;
//! the arm then has to realise `J_i q̈_i = a_i − X_i v̇_b`.
//!
//! - Cheap form ([`MovingChain::control_tick`]): per arm `q̈_i = J_i⁺(a_i − X_i v̇_b) + Z_i ξ_i`
//!   (the arm's factors), `(τ_i, w_i) = ID_i(q, q̇, q̈, base motion)` (the floating Newton–Euler
//!   kernel), `τ_i += J_iᵀ f_ci`, `f_b = R(w_body + Σ w_i) + Σ X_iᵀ f_ci`. Welded: `v̇_b = 0`;
//!   free-flying: `v̇_b` commanded, `f_b` the thrust to apply; free-floating: `f_b` is affine in
//!   `v̇_b`, `f_b(v̇_b) = f_b(0) + K v̇_b` with `K = H_bb − Σ H_bq,i J_i⁺ X_i` (M×M), so
//!   `v̇_b = −K⁻¹ f_b(0)`; the torques are affine in `v̇_b` too, `τ_i(v̇_b) = τ_i(0) + (H_bq,iᵀ −
//!   D_i J_i⁺ X_i) v̇_b` (`H_bq,i` and `D_i` from the arm's coupling kernel), so one floating pass
//!   and the coupling give both (S eq. 42–49 by elimination).
//! - Paper form ([`MovingChain::control_paper`], S eq. 24–28, 42–49, 50–60 as one system): the
//!   base rows (`v̇_b` = 0 or commanded, or free-floating the base row of S eq. 4 with
//!   `f_b = 0`), every tip's `X_i v̇_b + J_i q̈_i = a_i` and the null-space rows `W_i q̈_i = ξ_i`
//!   solved together for `ζ̈ = [v̇_b; q̈]` (dense LU of size `M + Σ N_i`), then
//!   `[f_b; τ] = H ζ̈ + c + Σ_i [X_iᵀ; J_iᵀ] f_ci`.

use super::frames::{BaseFrame, OriginInertia};
use super::matrices::{GeneralizedMatrices, MovingMatrices};
use super::state::{MovingState, MovingTickState};
use super::{BaseKind, MovingChain, MovingPair};
use crate::arm::{BaseMotion, FloatingArm};
use crate::closed_chain::arm_set::{ArmAt, ArmSet, FloatingArmSet, FloatingVisitor};
use crate::closed_chain::arm_state::ArmState;
use crate::closed_chain::bounds::all_finite;
use crate::closed_chain::flat::{Flat, sub_mut};
use crate::closed_chain::linalg::{Lu, restrict_vec};
use crate::closed_chain::object::ObjectWrenches;
use crate::closed_chain::status::{Config, Status};
use crate::closed_chain::{ClosedChain, TickState};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// What the moving-base control law outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingControl<J, const M: usize> {
    /// Joint torques, arms in pair.toml order.
    pub tau: J,
    /// The base wrench (world-aligned, about the base CM): the thrust to apply when free-flying,
    /// zero when free-floating, the weld's reaction when welded.
    pub f_b: SVector<f64, M>,
    /// The base's classical acceleration `[v̇; ω̇]` the torques give (commanded when free-flying,
    /// zero when welded).
    pub base_acc: SVector<f64, M>,
}

/// One pass of the cheap form at base acceleration `base_acc`.
struct ArmPass<'a, const M: usize, const NA: usize> {
    w: &'a ObjectWrenches<M, NA>,
    null_accel: &'a [f64],
    frame: &'a BaseFrame,
    base_acc: &'a SVector<f64, M>,
    motion: &'a BaseMotion,
    tau: &'a mut [f64],
    /// Σ w_i (base axes).
    arm_wrench: Vector6<f64>,
    /// Σ X_iᵀ f_ci (world, task).
    contact: SVector<f64, M>,
}

impl<const M: usize, const NA: usize> FloatingVisitor<M> for ArmPass<'_, M, NA> {
    #[inline(always)]
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) {
        let zero = SVector::zeros();
        let (acc, f) = (
            self.w.acc.get(at.index).unwrap_or(&zero),
            self.w.f.get(at.index).unwrap_or(&zero),
        );
        let b = acc - self.frame.transport_apply(&s.tip.p, self.base_acc);
        let xi = SVector::<f64, K>::from_fn(|i, _| {
            self.null_accel.get(at.null + i).copied().unwrap_or(0.0) - s.wdot_qd[i]
        });
        let qdd = s.task_and_null_accel(&b, &xi);
        let (id, wrench) = A::floating_inverse_dynamics_trig(
            &s.q,
            &s.trig,
            &s.qd,
            &core::array::from_fn(|i| qdd[i]),
            self.motion,
        );
        let t = s.j.transpose() * f;
        for (i, out) in sub_mut(self.tau, at.joints, N).iter_mut().enumerate() {
            *out = id[i] + t[i];
        }
        self.arm_wrench += Vector6::from(wrench);
        self.contact += self.frame.wrench_to_base(&s.tip.p, f);
    }
}

/// Free-floating: `Σ H_bq,i J_i⁺ X_i` (world, task), the arms' composite inertia, and per arm the
/// torques per unit base acceleration, `∂τ_i/∂v̇_b = H_bq,iᵀ − D_i J_i⁺ X_i` (column `c` of it in
/// `dtau[c]`): the floating inverse dynamics is affine in `(q̈_i, v̇_b)` with those coefficients
/// and `q̈_i` moves by `−J_i⁺ X_i v̇_b`, so the torques at the solved `v̇_b` need no second pass.
struct Coupling<'a, J, const M: usize> {
    frame: &'a BaseFrame,
    k: SMatrix<f64, M, M>,
    inertia: OriginInertia,
    dtau: &'a mut [J; M],
}

impl<J: Flat, const M: usize> FloatingVisitor<M> for Coupling<'_, J, M> {
    #[inline(always)]
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) {
        let cp = A::base_coupling_trig(&s.q, &s.trig);
        let r = &self.frame.rot;
        let m = &cp.momentum;
        // Column by column: one rotation pair per joint, one solve per base direction.
        let mut h_bq = SMatrix::<f64, M, N>::zeros();
        for col in 0..N {
            let p = r * Vector3::new(m[0][col], m[1][col], m[2][col]);
            let l = r * Vector3::new(m[3][col], m[4][col], m[5][col]);
            h_bq.set_column(
                col,
                &restrict_vec::<M>(&Vector6::new(p[0], p[1], p[2], l[0], l[1], l[2])),
            );
        }
        let x = self.frame.transport::<M>(&s.tip.p);
        let jx = s.solve_task_columns(&x);
        // Spelled out (fixed sizes, inlined): `K += H_bq J⁺X`, `∂τ/∂v̇_b = H_bqᵀ − D J⁺X`.
        for (col, out) in self.dtau.iter_mut().enumerate() {
            for row in 0..M {
                let mut acc = 0.0;
                for j in 0..N {
                    acc += h_bq[(row, j)] * jx[(j, col)];
                }
                self.k[(row, col)] += acc;
            }
            for (i, o) in sub_mut(out.as_flat_mut(), at.joints, N)
                .iter_mut()
                .enumerate()
            {
                let mut acc = h_bq[(col, i)];
                for (j, d) in cp.mass_matrix[i].iter().enumerate() {
                    acc -= d * jx[(j, col)];
                }
                *o = acc;
            }
        }
        self.inertia = self.inertia.add(&OriginInertia {
            m: A::MOVING_MASS,
            h: Vector3::from(cp.first_moment),
            io: Matrix3::from_fn(|i, j| cp.inertia[i][j]),
        });
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingChain<P, M, NA> {
    /// The contact wrenches and the tips' required accelerations for the commands.
    fn wrenches(
        tick: &TickState<P, M, NA>,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
    ) -> ObjectWrenches<M, NA> {
        let xdd = ClosedChain::<P, M, NA>::nu_object(tau_p);
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&tick.arms);
        P::object_wrenches(&tick.object, &xdd, tau_f.as_flat(), tips.map(|t| &t.jdqd))
    }

    /// One pass of the cheap form at base acceleration `base_acc`: `(τ, f_b)`.
    fn pass(
        ts: &MovingTickState<P, M, NA>,
        w: &ObjectWrenches<M, NA>,
        tau_p: &P::Nu,
        base_acc: &SVector<f64, M>,
    ) -> (P::Joints, SVector<f64, M>) {
        let frame = &ts.base;
        let motion = frame.motion(base_acc, &P::MODEL.gravity);
        let mut tau = P::Joints::ZERO;
        let mut pass = ArmPass {
            w,
            null_accel: tau_p.as_flat().get(M..).unwrap_or(&[]),
            frame,
            base_acc,
            motion: &motion,
            tau: tau.as_flat_mut(),
            arm_wrench: Vector6::zeros(),
            contact: SVector::zeros(),
        };
        <P::Arms as FloatingArmSet<M, NA>>::for_each_floating(&ts.tick.arms, &mut pass);
        let body = OriginInertia::from_model(&P::BASE.lumped).wrench(&motion);
        let f_b = frame.wrench_to_world::<M>(&(body + pass.arm_wrench)) + pass.contact;
        (tau, f_b)
    }

    /// The control law's cheap form on the tick's state (see the module docs): `τ_p` (object
    /// acceleration, then null-space rates), `τ_f` (`ε`), `base_acc` (the commanded base
    /// acceleration, read only when the base is free-flying).
    pub fn control_tick(
        ts: &MovingTickState<P, M, NA>,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        base_acc: &SVector<f64, M>,
    ) -> (MovingControl<P::Joints, M>, Status) {
        let w = Self::wrenches(&ts.tick, tau_p, tau_f);
        let zero = SVector::zeros();
        match ts.kind {
            BaseKind::Fixed => {
                let (tau, f_b) = Self::pass(ts, &w, tau_p, &zero);
                (
                    MovingControl {
                        tau,
                        f_b,
                        base_acc: zero,
                    },
                    Status::OK,
                )
            }
            BaseKind::FreeFlying => {
                let (tau, f_b) = Self::pass(ts, &w, tau_p, base_acc);
                (
                    MovingControl {
                        tau,
                        f_b,
                        base_acc: *base_acc,
                    },
                    Status::OK,
                )
            }
            BaseKind::FreeFloating => {
                let (tau0, f0) = Self::pass(ts, &w, tau_p, &zero);
                let mut dtau = [P::Joints::ZERO; M];
                let mut c = Coupling {
                    frame: &ts.base,
                    k: SMatrix::zeros(),
                    inertia: OriginInertia::from_model(&P::BASE.lumped),
                    dtau: &mut dtau,
                };
                <P::Arms as FloatingArmSet<M, NA>>::for_each_floating(&ts.tick.arms, &mut c);
                let k = c.inertia.rotated(&ts.base.rot).spatial::<M>() - c.k;
                let lu = Lu::new(&k);
                if !lu.ok {
                    let out = MovingControl {
                        tau: P::Joints::ZERO,
                        f_b: zero,
                        base_acc: zero,
                    };
                    return (out, Status::MODEL_SINGULAR | Status::FATAL);
                }
                let acc = lu.solve(&(-f0));
                let mut tau = tau0;
                for (col, a) in dtau.iter().zip(acc.iter()) {
                    for (t, d) in tau.as_flat_mut().iter_mut().zip(col.as_flat()) {
                        *t += d * a;
                    }
                }
                (
                    MovingControl {
                        tau,
                        f_b: zero,
                        base_acc: acc,
                    },
                    Status::OK,
                )
            }
        }
    }

    /// THE moving-base tick: [`Self::tick_state`] then [`Self::control_tick`]; torques to `tau`
    /// and the base wrench to `f_b` (the safe value of `cfg.safe_output` and zero on a fatal
    /// status). Effort limits as [`ClosedChain::tick`].
    #[allow(clippy::too_many_arguments)]
    pub fn tick(
        q: &P::Joints,
        qd: &P::Joints,
        base: &super::BaseState<M>,
        kind: BaseKind,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        base_acc: &SVector<f64, M>,
        cfg: &Config,
        tau: &mut P::Joints,
        f_b: &mut SVector<f64, M>,
    ) -> Status {
        let mut ts = MovingTickState::EMPTY;
        Self::tick_in(
            q, qd, base, kind, tau_p, tau_f, base_acc, cfg, tau, f_b, &mut ts,
        )
    }

    /// [`Self::tick`] with the tick's state in `ts`, kept by the caller from tick to tick (as
    /// [`ClosedChain::tick_in`]).
    #[allow(clippy::too_many_arguments)]
    pub fn tick_in(
        q: &P::Joints,
        qd: &P::Joints,
        base: &super::BaseState<M>,
        kind: BaseKind,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        base_acc: &SVector<f64, M>,
        cfg: &Config,
        tau: &mut P::Joints,
        f_b: &mut SVector<f64, M>,
        ts: &mut MovingTickState<P, M, NA>,
    ) -> Status {
        Self::tick_state_in(q, qd, base, kind, cfg, ts);
        let ts = &*ts;
        let mut status = ts.tick.status | ClosedChain::<P, M, NA>::command_status(tau_p, tau_f);
        if !all_finite(&[base_acc.as_slice()]) && kind == BaseKind::FreeFlying {
            status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
        *f_b = SVector::zeros();
        let mut out = None;
        let status = ClosedChain::<P, M, NA>::output(status, cfg, tau, || {
            let (c, st) = Self::control_tick(ts, tau_p, tau_f, base_acc);
            out = Some((c.f_b, st));
            if st.is_fatal() {
                P::Joints::from_fn(|_| f64::NAN)
            } else {
                c.tau
            }
        });
        match out {
            Some((fb, st)) if !status.is_fatal() => {
                if all_finite(&[fb.as_slice()]) {
                    *f_b = fb;
                    status | st
                } else {
                    ClosedChain::<P, M, NA>::write_safe(cfg, tau);
                    status | Status::NON_FINITE_OUTPUT | Status::FATAL
                }
            }
            Some((_, st)) => status | st,
            None => status,
        }
    }

    /// The control law in S's form on the full state and the generalised model (see the module
    /// docs); equal to [`Self::control_tick`] to rounding.
    pub fn control_paper(
        s: &MovingState<P, M, NA>,
        model: &P::Generalized,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        base_acc: &SVector<f64, M>,
    ) -> (MovingControl<P::Joints, M>, Status) {
        let w = Self::wrenches(&s.state.tick, tau_p, tau_f);
        model.control_resolved(s, &w, tau_p.as_flat(), base_acc)
    }
}

/// The rows of the resolved system of the paper form, per arm.
struct ResolvedRows<'a, const M: usize, const NA: usize, const NG: usize> {
    frame: &'a BaseFrame,
    w: &'a ObjectWrenches<M, NA>,
    null_accel: &'a [f64],
    sys: &'a mut SMatrix<f64, NG, NG>,
    rhs: &'a mut SVector<f64, NG>,
    /// `Σ_i [X_iᵀ; J_iᵀ] f_ci`.
    jtf: &'a mut SVector<f64, NG>,
}

impl<const M: usize, const NA: usize, const NG: usize> FloatingVisitor<M>
    for ResolvedRows<'_, M, NA, NG>
{
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) {
        let zero = SVector::zeros();
        let (acc, f) = (
            self.w.acc.get(at.index).unwrap_or(&zero),
            self.w.f.get(at.index).unwrap_or(&zero),
        );
        let x = self.frame.transport::<M>(&s.tip.p);
        let (row0, col0) = (M + M * at.index, M + at.joints);
        for r in 0..M {
            for b in 0..M {
                self.sys[(row0 + r, b)] = x[(r, b)];
            }
            for c in 0..N {
                self.sys[(row0 + r, col0 + c)] = s.j[(r, c)];
            }
            self.rhs[row0 + r] = acc[r];
        }
        let null0 = M + M * NA + at.null;
        for t in 0..K {
            for c in 0..N {
                self.sys[(null0 + t, col0 + c)] = s.w[(t, c)];
            }
            self.rhs[null0 + t] =
                self.null_accel.get(at.null + t).copied().unwrap_or(0.0) - s.wdot_qd[t];
        }
        let jt = s.j.transpose() * f;
        for c in 0..N {
            self.jtf[col0 + c] += jt[c];
        }
        let xf = x.transpose() * f;
        for b in 0..M {
            self.jtf[b] += xf[b];
        }
    }
}

impl<const NG: usize, const NRG: usize, const NE: usize> MovingMatrices<NG, NRG, NE> {
    /// The paper form's solve ([`MovingChain::control_paper`]) for the contact wrenches and tip
    /// accelerations `w`, null-space rates `tau_p[M..]` and commanded base acceleration.
    pub(crate) fn resolved<P: MovingPair<M, NA>, const M: usize, const NA: usize>(
        &self,
        s: &MovingState<P, M, NA>,
        w: &ObjectWrenches<M, NA>,
        tau_p: &[f64],
        base_acc: &SVector<f64, M>,
    ) -> ([f64; NG], SVector<f64, M>, Status) {
        let mut sys = SMatrix::<f64, NG, NG>::zeros();
        let mut rhs = SVector::<f64, NG>::zeros();
        let mut jtf = SVector::<f64, NG>::zeros();
        let mut rows = ResolvedRows {
            frame: &s.base,
            w,
            null_accel: tau_p.get(M..).unwrap_or(&[]),
            sys: &mut sys,
            rhs: &mut rhs,
            jtf: &mut jtf,
        };
        <P::Arms as FloatingArmSet<M, NA>>::for_each_floating(&s.state.tick.arms, &mut rows);
        for b in 0..M {
            match s.kind {
                BaseKind::FreeFloating => {
                    for c in 0..NG {
                        sys[(b, c)] = self.h[(b, c)];
                    }
                    rhs[b] = -self.c[b] - jtf[b];
                }
                kind => {
                    sys[(b, b)] = 1.0;
                    rhs[b] = if kind == BaseKind::FreeFlying {
                        base_acc[b]
                    } else {
                        0.0
                    };
                }
            }
        }
        let fail = Status::MODEL_SINGULAR | Status::FATAL;
        let lu = Lu::new(&sys);
        if !lu.ok {
            return ([0.0; NG], SVector::zeros(), fail);
        }
        let zdd = lu.solve(&rhs);
        let out = self.h * zdd + self.c + jtf;
        let acc = SVector::<f64, M>::from_fn(|r, _| zdd[r]);
        let status = if all_finite(&[out.as_slice()]) {
            Status::OK
        } else {
            Status::NON_FINITE_OUTPUT | Status::FATAL
        };
        (out.into(), acc, status)
    }
}
