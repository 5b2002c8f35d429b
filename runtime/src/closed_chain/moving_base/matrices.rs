//! The generalised model of a moving pair in `ζ = [v_b; q̇]` (SPEC.md §6, S eq. 4): the tree's
//! `H` and `c`, and the closed-chain matrices of U eq. 36–47 with each arm's Jacobian replaced by
//! its generalised Jacobian `[X_i, J_i]` — assembled from the fixed-base layer's [`Matrices`] on the
//! placed tips (which already hold every `q̇` block) plus the base's columns:
//!
//! - `H = [[H_bb, H_bq], [H_qb, blkdiag(D_i)]]`: `H_bb` the spatial inertia of everything about the
//!   base CM (the lumped base body plus every arm's composite inertia), `H_bq` each arm's momentum
//!   columns ([`crate::arm::BaseCoupling`]), world axes;
//! - `c` = `[f_b; τ]` of the floating Newton–Euler kernels at zero classical accelerations and
//!   zero contact wrench (gravity included);
//! - `G = Φᵀ J_g = [Σ_i Φ_iᵀ X_i, G_q]`, `A = Ψᵀ J_g = [Σ_i Ψ_ikᵀ X_i, A_q]`, `D = H + GᵀΛG`,
//!   `H_m ζ̇ = GᵀΛ x`, `H_v = Gᵀ y_bias` (`x = Σ Φ_iᵀ J̇_{g,i} ζ̇ + Φ̇_iᵀ t_i`, as the fixed layer's
//!   `Ḃq̇` object rows, which already include the base's twist), `Ȧζ̇` as the fixed layer's;
//! - pseudovelocities `[ν; v_b]`: `B = [[G_b, G_q], [0, W], [I, 0]]`, whose inverse is
//!   `[Υ_g, Γ_g]` with `Γ_g = [[0, I], [Γ, −(Υ A_b + Γ_x G_b)]]`, `Υ_g = [0; Υ]` (`Γ_x` the first
//!   `M` columns of the fixed `Γ`).
//!
//! With these the fixed layer's forward dynamics, reduced-order model and control law apply as
//! they are ([`Matrices::forward_dynamics`] …). A welded base ([`BaseKind::Fixed`]) uses the same
//! matrices with the base rows decoupled ([`MovingMatrices::welded`]).

use super::control::MovingControl;
use super::frames::{BaseFrame, OriginInertia};
use super::state::MovingState;
use super::{BaseKind, MovingChain, MovingPair};
use crate::arm::{BaseMotion, FloatingArm};
use crate::closed_chain::ClosedChain;
use crate::closed_chain::arm_set::{ArmAt, ArmSet, FloatingArmSet, FloatingVisitor};
use crate::closed_chain::arm_state::ArmState;
use crate::closed_chain::bounds::all_finite;
use crate::closed_chain::flat::Flat;
use crate::closed_chain::linalg::{Lu, restrict_vec};
use crate::closed_chain::matrices::{ClosedChainMatrices, DenseView, Matrices, MatricesView};
use crate::closed_chain::object::ObjectWrenches;
use crate::closed_chain::status::Status;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// The generalised model of one state of a moving pair (`NG = M + Σ N_i` coordinates,
/// `NRG = NR + M` pseudovelocities `[ν; v_b]`, `NE = M(N − 1)` constraint rows).
#[derive(Clone, Copy, Debug)]
pub struct MovingMatrices<const NG: usize, const NRG: usize, const NE: usize> {
    /// The closed-chain matrices in `ζ = [v_b; q̇]` (see the module docs).
    pub chain: Matrices<NG, NRG, NE>,
    /// `H`: inertia of the base + arms tree (S eq. 4), world axes, base rows at the base CM.
    pub h: SMatrix<f64, NG, NG>,
    /// `c`: its bias, `[f_b; τ]` at zero classical accelerations (gravity included).
    pub c: SVector<f64, NG>,
}

/// The generalised model of a moving pair, whatever its sizes (implemented by
/// [`MovingMatrices`]).
pub trait GeneralizedMatrices<const M: usize, const NA: usize>: Copy + core::fmt::Debug {
    /// `M + Σ N_i`.
    const COORDS: usize;
    /// `NR + M`.
    const NU: usize;
    /// `[v_b; q]`-sized vectors, `[f_b; τ]`.
    type Coords: Flat;
    /// `[ν; v_b]`-sized vectors.
    type NuExt: Flat;
    /// The pair's internal-wrench vectors.
    type Eps: Flat;
    /// Assemble the model of a state.
    fn assemble<P: MovingPair<M, NA>>(s: &MovingState<P, M, NA>) -> Self;
    /// Forward dynamics for `[f_b; τ]` (`f_b` read only when `kind` is free-flying):
    /// `([v̇_b; q̈], ε, status)`.
    fn forward_dynamics(
        &self,
        kind: BaseKind,
        tau: &Self::Coords,
    ) -> (Self::Coords, Self::Eps, Status);
    /// The reduced-order model: `([ν̇; v̇_b], ε, status)`.
    fn reduced_order(&self, kind: BaseKind, tau: &Self::Coords)
    -> (Self::NuExt, Self::Eps, Status);
    /// The control law of U eq. 66–67 on the generalised model: `[f_b; τ]` that give
    /// `[ν̇; v̇_b] = tau_p` and `ε = tau_f`; the base part of `tau_p` is the commanded base
    /// acceleration when free-flying, ignored otherwise (welded: zero, and `f_b` is the weld's
    /// reaction; free-floating: `f_b = 0` decides it). Returns `([f_b; τ], [ν̇; v̇_b], status)`.
    fn control(
        &self,
        kind: BaseKind,
        tau_p: &Self::NuExt,
        tau_f: &Self::Eps,
    ) -> (Self::Coords, Self::NuExt, Status);
    /// The paper form's resolved solve ([`MovingChain::control_paper`]) for the object kernels'
    /// contact wrenches and tip accelerations `w`, null-space rates `tau_p[M..]` and the
    /// commanded base acceleration.
    fn control_resolved<P: MovingPair<M, NA>>(
        &self,
        s: &MovingState<P, M, NA>,
        w: &ObjectWrenches<M, NA>,
        tau_p: &[f64],
        base_acc: &SVector<f64, M>,
    ) -> (MovingControl<P::Joints, M>, Status);
    /// `H` and `c`.
    fn tree(&self) -> (DenseView<'_>, &[f64]);
    /// The closed-chain matrices by name.
    fn view(&self) -> MatricesView<'_>;
}

/// Per arm: `H`'s arm blocks, `c`'s joint rows, and the arm's share of `H_bb` and `c_b`.
struct Tree<'a, const NG: usize> {
    frame: &'a BaseFrame,
    motion: &'a BaseMotion,
    h: &'a mut SMatrix<f64, NG, NG>,
    c: &'a mut SVector<f64, NG>,
    /// Base axes, about the base origin.
    inertia: OriginInertia,
    base_wrench: Vector6<f64>,
}

impl<const M: usize, const NG: usize> FloatingVisitor<M> for Tree<'_, NG> {
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) {
        let o = M + at.joints;
        let coupling = A::base_coupling_trig(&s.q, &s.trig);
        let d = &coupling.mass_matrix;
        let r = &self.frame.rot;
        for col in 0..N {
            for row in 0..N {
                self.h[(o + row, o + col)] = d[row][col];
            }
            let m = &coupling.momentum;
            let p = r * Vector3::new(m[0][col], m[1][col], m[2][col]);
            let l = r * Vector3::new(m[3][col], m[4][col], m[5][col]);
            let world: SVector<f64, M> =
                restrict_vec(&Vector6::new(p[0], p[1], p[2], l[0], l[1], l[2]));
            for row in 0..M {
                self.h[(row, o + col)] = world[row];
                self.h[(o + col, row)] = world[row];
            }
        }
        self.inertia = self.inertia.add(&OriginInertia {
            m: A::MOVING_MASS,
            h: Vector3::from(coupling.first_moment),
            io: Matrix3::from_fn(|i, j| coupling.inertia[i][j]),
        });
        let (tau, w) =
            A::floating_inverse_dynamics_trig(&s.q, &s.trig, &s.qd, &[0.0; N], self.motion);
        for row in 0..N {
            self.c[o + row] = tau[row];
        }
        self.base_wrench += Vector6::from(w);
    }
}

impl<const NG: usize, const NRG: usize, const NE: usize> MovingMatrices<NG, NRG, NE> {
    /// The model with the base welded where it is: base rows and columns decoupled (`D_bb = I`,
    /// zero base entries of `c`, `H_m ζ̇`, `H_v` and of the constraint and object rows, `Γ_g`'s
    /// base columns zero on the joint rows), so that forward dynamics gives `v̇_b = 0` and the
    /// joint block is the fixed-base model of the arms mounted at the base pose.
    pub fn welded<const M: usize>(&self) -> Matrices<NG, NRG, NE> {
        let mut w = self.chain;
        let nr = NRG - M;
        for i in 0..NG {
            for b in 0..M {
                let id = if i == b { 1.0 } else { 0.0 };
                w.d[(i, b)] = id;
                w.d[(b, i)] = id;
            }
        }
        for b in 0..M {
            w.c[b] = 0.0;
            w.hm_qd[b] = 0.0;
            w.hv[b] = 0.0;
        }
        for b in 0..M {
            for r in 0..NE {
                w.a[(r, b)] = 0.0;
            }
            for r in 0..M {
                w.b[(r, b)] = 0.0;
            }
            for r in M..NG {
                w.gamma[(r, nr + b)] = 0.0;
            }
        }
        w
    }

    fn matrices_for<const M: usize>(&self, kind: BaseKind) -> Matrices<NG, NRG, NE> {
        match kind {
            BaseKind::Fixed => self.welded::<M>(),
            _ => self.chain,
        }
    }

    /// `[f_b; τ]` with `f_b` zeroed unless the base is free-flying.
    fn applied<const M: usize>(kind: BaseKind, tau: &[f64; NG]) -> SVector<f64, NG> {
        SVector::from_fn(|i, _| {
            if i < M && kind != BaseKind::FreeFlying {
                0.0
            } else {
                tau[i]
            }
        })
    }
}

impl<const M: usize, const NA: usize, const NG: usize, const NRG: usize, const NE: usize>
    GeneralizedMatrices<M, NA> for MovingMatrices<NG, NRG, NE>
{
    const COORDS: usize = NG;
    const NU: usize = NRG;
    type Coords = [f64; NG];
    type NuExt = SVector<f64, NRG>;
    type Eps = SVector<f64, NE>;

    fn assemble<P: MovingPair<M, NA>>(s: &MovingState<P, M, NA>) -> Self {
        let () = MovingChain::<P, M, NA>::CHECK;
        let st = &s.state;
        let fixed = ClosedChain::<P, M, NA>::matrices(st);
        let v = fixed.view();
        let nr = NRG - M;
        let frame = &s.base;
        let dist = &st.dist;
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&st.tick.arms);
        let x: [SMatrix<f64, M, M>; NA] = core::array::from_fn(|i| frame.transport(&tips[i].p));
        let mut g_b = SMatrix::<f64, M, M>::zeros();
        let mut a_b = SMatrix::<f64, NE, M>::zeros();
        for i in 0..NA {
            g_b += dist.phi[i].transpose() * x[i];
            for k in 1..NA {
                let blk = dist.psi[i][k].transpose() * x[i];
                for r in 0..M {
                    for c in 0..M {
                        a_b[(M * (k - 1) + r, c)] += blk[(r, c)];
                    }
                }
            }
        }

        // The tree: H and c.
        let motion = frame.motion::<M>(&SVector::zeros(), &P::MODEL.gravity);
        let mut h = SMatrix::<f64, NG, NG>::zeros();
        let mut c = SVector::<f64, NG>::zeros();
        let mut tree = Tree {
            frame,
            motion: &motion,
            h: &mut h,
            c: &mut c,
            inertia: OriginInertia::from_model(&P::BASE.lumped),
            base_wrench: Vector6::zeros(),
        };
        let body = tree.inertia;
        <P::Arms as FloatingArmSet<M, NA>>::for_each_floating(&st.tick.arms, &mut tree);
        let (all, arm_wrench) = (tree.inertia, tree.base_wrench);
        let h_bb = all.rotated(&frame.rot).spatial::<M>();
        let c_b = frame.wrench_to_world::<M>(&(body.wrench(&motion) + arm_wrench));
        for r in 0..M {
            for col in 0..M {
                h[(r, col)] = h_bb[(r, col)];
            }
            c[r] = c_b[r];
        }

        // G = Φᵀ J_g (M × NG).
        let g = SMatrix::<f64, M, NG>::from_fn(|r, col| {
            if col < M {
                g_b[(r, col)]
            } else {
                v.b.at(r, col - M)
            }
        });
        let gl = g.transpose() * st.lambda;
        let xb = SVector::<f64, M>::from_fn(|r, _| v.bdot_qd[r]);
        let mut chain = Matrices {
            a: SMatrix::from_fn(|r, col| {
                if col < M {
                    a_b[(r, col)]
                } else {
                    v.a.at(r, col - M)
                }
            }),
            b: SMatrix::from_fn(|r, col| {
                if r < M {
                    g[(r, col)]
                } else if r < nr {
                    if col < M { 0.0 } else { v.b.at(r, col - M) }
                } else if r - nr == col {
                    1.0
                } else {
                    0.0
                }
            }),
            gamma: SMatrix::zeros(),
            upsilon: SMatrix::from_fn(|r, col| if r < M { 0.0 } else { v.upsilon.at(r - M, col) }),
            d: h + gl * g,
            c,
            hm_qd: gl * xb,
            hv: g.transpose() * st.y_bias,
            adot_qd: SVector::from_fn(|r, _| v.adot_qd.get(r).copied().unwrap_or(0.0)),
            bdot_qd: SVector::from_fn(|r, _| v.bdot_qd.get(r).copied().unwrap_or(0.0)),
            nu: SVector::zeros(),
        };
        let vb = frame.twist_at::<M>(&frame.p.into());
        for r in 0..NRG {
            chain.nu[r] = if r < nr {
                v.nu.get(r).copied().unwrap_or(0.0)
            } else {
                vb[r - nr]
            };
        }
        // Γ_g = [[0, I], [Γ, −(Υ A_b + Γ_x G_b)]].
        for b in 0..M {
            chain.gamma[(b, nr + b)] = 1.0;
        }
        for r in 0..(NG - M) {
            for col in 0..nr {
                chain.gamma[(M + r, col)] = v.gamma.at(r, col);
            }
            for b in 0..M {
                let mut t = 0.0;
                for e in 0..NE {
                    t += v.upsilon.at(r, e) * a_b[(e, b)];
                }
                for k in 0..M {
                    t += v.gamma.at(r, k) * g_b[(k, b)];
                }
                chain.gamma[(M + r, nr + b)] = -t;
            }
        }
        MovingMatrices { chain, h, c }
    }

    fn forward_dynamics(
        &self,
        kind: BaseKind,
        tau: &[f64; NG],
    ) -> ([f64; NG], SVector<f64, NE>, Status) {
        let (zdd, eps, st) = self
            .matrices_for::<M>(kind)
            .forward_dynamics(&Self::applied::<M>(kind, tau));
        (zdd.into(), eps, st)
    }

    fn reduced_order(
        &self,
        kind: BaseKind,
        tau: &[f64; NG],
    ) -> (SVector<f64, NRG>, SVector<f64, NE>, Status) {
        self.matrices_for::<M>(kind)
            .reduced_order(&Self::applied::<M>(kind, tau))
    }

    fn control(
        &self,
        kind: BaseKind,
        tau_p: &SVector<f64, NRG>,
        tau_f: &SVector<f64, NE>,
    ) -> ([f64; NG], SVector<f64, NRG>, Status) {
        let nr = NRG - M;
        let mut cmd = *tau_p;
        if kind != BaseKind::FreeFlying {
            for b in 0..M {
                cmd[nr + b] = 0.0;
            }
        }
        // Welded: the free-flying law with `v̇_b = 0` (same torques; its base rows are the
        // weld's reaction).
        let m = &self.chain;
        let mut t = m.control_paper(&cmd, tau_f);
        if kind == BaseKind::FreeFloating {
            // τ_g is affine in v̇_b: τ_g(v̇_b) = τ_g(0) + D Γ_b v̇_b; f_b = 0 fixes v̇_b.
            let dg = m.d * m.gamma.fixed_columns::<M>(nr);
            let s = SMatrix::<f64, M, M>::from_fn(|r, col| dg[(r, col)]);
            let rhs = SVector::<f64, M>::from_fn(|r, _| -t[r]);
            let lu = Lu::new(&s);
            if !lu.ok {
                return (
                    [0.0; NG],
                    SVector::zeros(),
                    Status::MODEL_SINGULAR | Status::FATAL,
                );
            }
            let acc = lu.solve(&rhs);
            t += dg * acc;
            for b in 0..M {
                cmd[nr + b] = acc[b];
                t[b] = 0.0;
            }
        }
        let status = if all_finite(&[t.as_slice()]) {
            Status::OK
        } else {
            Status::NON_FINITE_OUTPUT | Status::FATAL
        };
        (t.into(), cmd, status)
    }

    fn control_resolved<P: MovingPair<M, NA>>(
        &self,
        s: &MovingState<P, M, NA>,
        w: &ObjectWrenches<M, NA>,
        tau_p: &[f64],
        base_acc: &SVector<f64, M>,
    ) -> (MovingControl<P::Joints, M>, Status) {
        let (out, acc, status) = self.resolved(s, w, tau_p, base_acc);
        let control = MovingControl {
            tau: P::Joints::from_fn(|i| out.get(M + i).copied().unwrap_or(0.0)),
            f_b: SVector::from_fn(|r, _| out[r]),
            base_acc: acc,
        };
        (control, status)
    }

    fn tree(&self) -> (DenseView<'_>, &[f64]) {
        (
            DenseView {
                rows: NG,
                cols: NG,
                data: self.h.as_slice(),
            },
            self.c.as_slice(),
        )
    }

    fn view(&self) -> MatricesView<'_> {
        <Matrices<NG, NRG, NE> as ClosedChainMatrices<M, NA>>::view(&self.chain)
    }
}
