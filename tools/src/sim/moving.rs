//! The closed-loop simulator of a pair on a moving base (SPEC.md §6): the generalised forward
//! dynamics ([`GeneralizedMatrices::forward_dynamics`]: `q̈`, `v̇_b`, `ε` from `τ` and, free-flying,
//! `f_b`) integrated with RK4 at a fixed step, the base pose on SE(3): its position with the
//! stages' velocities, its rotation by the exponential map (`R ← exp(h S(ω̄)) R`, `ω̄` the RK4
//! combination of the stages' angular velocities; each stage at `exp(c h S(ω)) R_0`), so `R_b`
//! stays a rotation to rounding however long the run; the closure restored by projection after
//! every step (the arms' relative configuration: the closure does not depend on the base's pose
//! or twist). Every step reports the total linear and angular momentum of base, arms and object
//! about the world origin.

use super::StepReport;
use super::projection::{ProjectionOptions, ProjectionReport, project_closure};
use super::trajectory::axis_angle;
use coopdyn_runtime::closed_chain::flat::task_vec;
use coopdyn_runtime::closed_chain::linalg::expand_vec;
use coopdyn_runtime::closed_chain::moving_base::{
    BaseKind, BaseState, GeneralizedMatrices, MovingChain, MovingPair, OriginInertia,
};
use coopdyn_runtime::closed_chain::{ClosureErrors, Config, Flat, Status};
use nalgebra::{Matrix3, SVector, Vector3};

/// What one step of the moving-base plant gives at its sample (start of the step): what the
/// fixed-base plant reports ([`StepReport`]: time, statuses, torques, `ε`, object acceleration,
/// the contact wrenches' split, closure, projection) and the base's share.
#[derive(Clone, Copy, Debug)]
pub struct MovingStepReport<P: MovingPair<M, NA>, const M: usize, const NA: usize> {
    /// The closed chain's part, as for a fixed base.
    pub chain: StepReport<P, M, NA>,
    /// Applied base wrench (world, at the base CM; zero unless free-flying).
    pub f_b: SVector<f64, M>,
    /// Base acceleration `[v̇; ω̇]` (world).
    pub base_acc: SVector<f64, M>,
    /// The wrench the arms exert on the base body (world, about the base CM).
    pub base_interaction: SVector<f64, M>,
    /// Total momentum of base, arms and object about the world origin: `[p; L]` (spatial).
    pub momentum: [f64; 6],
}

/// The moving-base plant at one state.
struct Eval<P: MovingPair<M, NA>, const M: usize, const NA: usize> {
    qdd: P::Joints,
    base_acc: SVector<f64, M>,
    eps: P::Eps,
    xdd: SVector<f64, M>,
    motion: [SVector<f64, M>; NA],
    internal: [SVector<f64, M>; NA],
    interaction: SVector<f64, M>,
    momentum: [f64; 6],
    closure: ClosureErrors,
    status: Status,
}

/// The simulator of moving pair `P`.
pub struct MovingSimulator<P: MovingPair<M, NA>, const M: usize, const NA: usize> {
    pub q: P::Joints,
    pub qd: P::Joints,
    /// The base's pose and twist.
    pub base: BaseState<M>,
    /// How the base moves.
    pub kind: BaseKind,
    pub t: f64,
    pub steps: u64,
    /// Step (s).
    pub dt: f64,
    /// Closure projection after every step.
    pub projection: Option<ProjectionOptions>,
    /// The plant's state evaluation settings (no conditioning limits, closure not fatal).
    pub plant_cfg: Config,
}

fn rot_of(b: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| b[i][j])
}

fn rows_of(r: &Matrix3<f64>) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)]))
}

/// `exp(S(w h))` (a rotation to rounding).
fn exp_so3(w: &Vector3<f64>, h: f64) -> Matrix3<f64> {
    let v = w * h;
    let n = v.norm();
    if n > 0.0 {
        axis_angle(&(v / n), n)
    } else {
        Matrix3::identity()
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingSimulator<P, M, NA> {
    /// A simulator at `(q, q̇)` on a base at `base`.
    pub fn new(q: P::Joints, qd: P::Joints, base: BaseState<M>, kind: BaseKind, dt: f64) -> Self {
        MovingSimulator {
            q,
            qd,
            base,
            kind,
            t: 0.0,
            steps: 0,
            dt,
            projection: Some(ProjectionOptions::default()),
            plant_cfg: Config {
                cond_threshold: 0.0,
                closure_fatal: false,
                ..Config::DEFAULT
            },
        }
    }

    fn eval(
        &self,
        q: &P::Joints,
        qd: &P::Joints,
        base: &BaseState<M>,
        tau: &P::Joints,
        f_b: &SVector<f64, M>,
    ) -> Eval<P, M, NA> {
        let s = MovingChain::<P, M, NA>::state(q, qd, base, self.kind, &self.plant_cfg);
        let model = <P::Generalized as GeneralizedMatrices<M, NA>>::assemble(&s);
        let applied = <P::Generalized as GeneralizedMatrices<M, NA>>::Coords::from_fn(|i| {
            if i < M { f_b[i] } else { tau.at(i - M) }
        });
        let (zdd, eps, mut status) = model.forward_dynamics(self.kind, &applied);
        if s.state.status().contains(Status::NON_FINITE_INPUT) {
            status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
        let v = model.view();
        let zdd = zdd.as_flat();
        // ẍ_c: the object rows of [ν̇; v̇_b] = B ζ̈ + Ḃ ζ̇.
        let xdd = SVector::<f64, M>::from_fn(|r, _| {
            (0..v.b.cols).map(|c| v.b.at(r, c) * zdd[c]).sum::<f64>()
                + v.bdot_qd.get(r).copied().unwrap_or(0.0)
        });
        let st = &s.state;
        let y = st.lambda * xdd + st.y_bias;
        let e: [SVector<f64, M>; NA] =
            core::array::from_fn(|k| task_vec::<M>(eps.as_flat(), M * k.saturating_sub(1)));
        let base_acc = SVector::<f64, M>::from_fn(|r, _| zdd[r]);
        // The base body's Newton–Euler: its net non-gravitational wrench is f_b plus what the
        // arms exert on it.
        let motion = s.base.motion(&base_acc, &P::MODEL.gravity);
        let body = OriginInertia::from_model(&P::BASE.lumped).wrench(&motion);
        // Welded: the weld applies the base rows of the generalised model at ζ̈ = [0; q̈].
        let applied_b = if self.kind == BaseKind::Fixed {
            SVector::<f64, M>::from_fn(|r, _| {
                (0..v.d.cols).map(|c| v.d.at(r, c) * zdd[c]).sum::<f64>()
                    + v.c[r]
                    + v.hm_qd[r]
                    + v.hv[r]
                    + (0..v.a.rows).map(|e| v.a.at(e, r) * eps.at(e)).sum::<f64>()
            })
        } else {
            *f_b
        };
        let interaction = s.base.wrench_to_world::<M>(&body) - applied_b;
        // Momentum: the tree's about the base CM (H's base rows times ζ), moved to the world
        // origin, plus the object's.
        let (h, _) = model.tree();
        let vb = &v.nu[v.nu.len() - M..];
        let zeta = |c: usize| if c < M { vb[c] } else { qd.at(c - M) };
        let tree = SVector::<f64, M>::from_fn(|r, _| {
            (0..h.cols).map(|c| h.at(r, c) * zeta(c)).sum::<f64>()
        });
        let tree6 = expand_vec(&tree);
        let (p_tree, l_tree) = (
            Vector3::new(tree6[0], tree6[1], tree6[2]),
            Vector3::new(tree6[3], tree6[4], tree6[5]),
        );
        let nu6 = expand_vec(&st.nu_obj);
        let m_o = P::MODEL.object.mass;
        let v_o = Vector3::new(nu6[0], nu6[1], nu6[2]);
        let p_obj = v_o * m_o;
        let l_obj = st.k_c * st.omega + st.p_o.cross(&p_obj);
        let p_b = s.base.p;
        let lin = p_tree + p_obj;
        let ang = l_tree + p_b.cross(&p_tree) + l_obj;
        Eval {
            qdd: P::Joints::from_fn(|i| zdd.get(M + i).copied().unwrap_or(0.0)),
            base_acc,
            eps,
            xdd,
            motion: core::array::from_fn(|i| st.dist.phi[i] * y),
            internal: core::array::from_fn(|i| {
                (1..NA).fold(SVector::zeros(), |acc, k| acc + st.dist.psi[i][k] * e[k])
            }),
            interaction,
            momentum: [lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]],
            closure: st.tick.closure,
            status,
        }
    }

    /// The state `h` along the stage derivatives from the step's start.
    fn stage_state(
        base0: &BaseState<M>,
        h: f64,
        v: &SVector<f64, M>,
        a: &SVector<f64, M>,
    ) -> BaseState<M> {
        let v6 = expand_vec(v);
        let p = Vector3::from(base0.p) + Vector3::new(v6[0], v6[1], v6[2]) * h;
        let rot = exp_so3(&Vector3::new(v6[3], v6[4], v6[5]), h) * rot_of(&base0.rot);
        BaseState {
            p: [p[0], p[1], p[2]],
            rot: rows_of(&rot),
            twist: base0.twist + a * h,
        }
    }

    /// Advance one step: the controller at the sample (`controller(t, q, q̇, base, τ, f_b)`), its
    /// output held over the step, RK4 on `(q, q̇, p_b, v_b)` with `R_b` on SO(3), projection.
    pub fn step<C>(&mut self, controller: &mut C) -> MovingStepReport<P, M, NA>
    where
        C: FnMut(
            f64,
            &P::Joints,
            &P::Joints,
            &BaseState<M>,
            &mut P::Joints,
            &mut SVector<f64, M>,
        ) -> Status,
    {
        let h = self.dt;
        let (q0, qd0, b0) = (self.q, self.qd, self.base);
        let mut tau = P::Joints::ZERO;
        let mut f_b = SVector::<f64, M>::zeros();
        let control_status = controller(self.t, &q0, &qd0, &b0, &mut tau, &mut f_b);
        if self.kind != BaseKind::FreeFlying {
            f_b = SVector::zeros();
        }
        let e1 = self.eval(&q0, &qd0, &b0, &tau, &f_b);
        let mut report = MovingStepReport {
            chain: StepReport {
                t: self.t,
                control_status,
                plant_status: e1.status,
                tau,
                eps: e1.eps,
                xdd: e1.xdd,
                wrench_motion: e1.motion,
                wrench_internal: e1.internal,
                closure: e1.closure,
                projection: ProjectionReport::default(),
            },
            f_b,
            base_acc: e1.base_acc,
            base_interaction: e1.interaction,
            momentum: e1.momentum,
        };
        // A welded base does not move.
        let welded = self.kind == BaseKind::Fixed;
        let bv = |b: &BaseState<M>| if welded { SVector::zeros() } else { b.twist };
        let ba = |a: &SVector<f64, M>| if welded { SVector::zeros() } else { *a };
        let stage = |this: &Self,
                     c: f64,
                     kq: &P::Joints,
                     kv: &P::Joints,
                     kb: &SVector<f64, M>,
                     ka: &SVector<f64, M>| {
            let q = P::Joints::from_fn(|i| q0.at(i) + c * h * kq.at(i));
            let qd = P::Joints::from_fn(|i| qd0.at(i) + c * h * kv.at(i));
            let b = Self::stage_state(&b0, c * h, kb, ka);
            let e = this.eval(&q, &qd, &b, &tau, &f_b);
            (qd, e.qdd, bv(&b), ba(&e.base_acc), e.status)
        };
        let (v1, a1) = (bv(&b0), ba(&e1.base_acc));
        let (k2q, k2v, v2, a2, s2) = stage(self, 0.5, &qd0, &e1.qdd, &v1, &a1);
        let (k3q, k3v, v3, a3, s3) = stage(self, 0.5, &k2q, &k2v, &v2, &a2);
        let (k4q, k4v, v4, a4, s4) = stage(self, 1.0, &k3q, &k3v, &v3, &a3);
        report.chain.plant_status |= s2 | s3 | s4;
        if report.chain.plant_status.is_fatal() {
            return report;
        }
        let comb = |a: f64, b: f64, c: f64, d: f64| (a + 2.0 * b + 2.0 * c + d) / 6.0;
        self.q =
            P::Joints::from_fn(|i| q0.at(i) + h * comb(qd0.at(i), k2q.at(i), k3q.at(i), k4q.at(i)));
        self.qd = P::Joints::from_fn(|i| {
            qd0.at(i) + h * comb(e1.qdd.at(i), k2v.at(i), k3v.at(i), k4v.at(i))
        });
        let vbar = (v1 + v2 * 2.0 + v3 * 2.0 + v4) / 6.0;
        let abar = (a1 + a2 * 2.0 + a3 * 2.0 + a4) / 6.0;
        let mut b = Self::stage_state(&b0, h, &vbar, &abar);
        if welded {
            b.twist = SVector::zeros();
        }
        self.base = b;
        if let Some(opts) = &self.projection {
            report.chain.projection = project_closure::<P, M, NA>(&mut self.q, &mut self.qd, opts);
        }
        self.t += h;
        self.steps += 1;
        report
    }

    /// `|R_bᵀ R_b − I|∞` now.
    pub fn rotation_drift(&self) -> f64 {
        let r = rot_of(&self.base.rot);
        (r.transpose() * r - Matrix3::identity()).amax()
    }
}
