//! The registry entry of a pair on a moving base ([`MovingEntry`]): `eval` with the base's state
//! (SPEC.md §6, issue 13's interface), the moving-base simulator, and everything else as the
//! fixed-base [`Entry`] of the same pair (with the base at its identity pose, at rest).

use super::{ClosedChainEval, Entry, FormationEval, PairEntry, TimedPart, finite, flat};
use crate::reference::ClosedState;
use crate::sim::de_pascali::{DpRecord, DpScenario};
use crate::sim::moving_run::MovingRecord;
use crate::sim::run::{Record, Scenario, SimDyn};
use coopdyn_runtime::arm::FloatingArm;
use coopdyn_runtime::closed_chain::arm_set::{ArmAt, FloatingArmSet, FloatingVisitor};
use coopdyn_runtime::closed_chain::moving_base::{
    BaseFrame, BaseKind, BaseState, GeneralizedMatrices, MovingChain, MovingPair,
};
use coopdyn_runtime::closed_chain::{ArmState, Config, Flat, ImpedanceGains, Status};
use coopdyn_runtime::kernels::PairKernels;
use coopdyn_runtime::model::PairModel;
use nalgebra::SVector;
use std::time::Duration;

/// The base's state and commands of one `eval` state (world; see SPEC.md §6).
#[derive(Clone, Debug, Default)]
pub struct BaseInputs {
    /// `base_p` (3).
    pub p: Vec<f64>,
    /// `base_R` (9, row-major).
    pub rot: Vec<f64>,
    /// `base_v` (M): `[v; ω]` world-aligned at the base CM.
    pub v: Vec<f64>,
    /// `f_b` (M, free-flying, with `tau`).
    pub f_b: Option<Vec<f64>>,
    /// `base_acc_d` (M, free-flying, with `nu_dot` and `eps`).
    pub acc_d: Option<Vec<f64>>,
}

/// One arm's world quantities at the given base state.
#[derive(Clone, Debug, Default)]
pub struct ArmWorld {
    pub tip_p: Vec<f64>,
    /// Row-major 3×3.
    pub tip_r: Vec<f64>,
    /// 6 × N rows, world-aligned.
    pub j: Vec<Vec<f64>>,
    /// The tip's classical acceleration at `q̈ = 0`, `v̇_b = 0` (base twist included), 6.
    pub jdot_qd: Vec<f64>,
    /// The arm's rows of the tree's bias `c` (joint torques at zero accelerations, base motion
    /// and gravity included).
    pub c: Vec<f64>,
}

/// What `eval` gives for a pair on a moving base.
#[derive(Clone, Debug, Default)]
pub struct MovingEval {
    /// The closed-chain keys (the arms at the base pose; `nu` the object twist first).
    pub chain: ClosedChainEval,
    /// `fd_base_acc` (M) with `tau`.
    pub fd_base_acc: Option<Vec<f64>>,
    /// `control_f_b` (M), free-flying, with `nu_dot` and `eps`.
    pub control_f_b: Option<Vec<f64>>,
    /// Per arm.
    pub arms: Vec<ArmWorld>,
}

/// The registry entry of moving pair `P`.
pub struct MovingEntry<P, const M: usize, const NA: usize> {
    fixed: Entry<P, M, NA>,
}

impl<P, const M: usize, const NA: usize> MovingEntry<P, M, NA> {
    /// The entry of `P`, whose per-arm kernels are `kernels`.
    pub const fn new(kernels: &'static dyn PairKernels) -> Self {
        MovingEntry {
            fixed: Entry::new(kernels),
        }
    }
}

/// Per arm: world `J` (6 rows), `J̇q̇` with the base's twist, and `c`'s rows.
struct WorldArms<'a> {
    frame: &'a BaseFrame,
    c: &'a [f64],
    out: Vec<ArmWorld>,
}

impl<const M: usize> FloatingVisitor<M> for WorldArms<'_> {
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) {
        let mut kin = A::tip_kinematics_trig(&s.q, &s.trig, &s.qd);
        self.frame.place(&mut kin, &s.qd);
        self.out.push(ArmWorld {
            tip_p: kin.p.to_vec(),
            tip_r: kin.rot.iter().flatten().copied().collect(),
            j: kin.jacobian.iter().map(|r| r.to_vec()).collect(),
            jdot_qd: kin.jacobian_dot_qd.to_vec(),
            c: (0..N)
                .map(|i| self.c.get(M + at.joints + i).copied().unwrap_or(0.0))
                .collect(),
        });
    }
}

fn base_state<const M: usize>(b: &BaseInputs) -> Result<BaseState<M>, String> {
    let p: [f64; 3] = flat("base_p", &b.p)?;
    let r: [f64; 9] = flat("base_R", &b.rot)?;
    let v: SVector<f64, M> = flat("base_v", &b.v)?;
    finite("base_p", &p)?;
    finite("base_R", &r)?;
    finite("base_v", v.as_slice())?;
    let rot = nalgebra::Matrix3::from_row_slice(&r);
    let orth = (rot.transpose() * rot - nalgebra::Matrix3::identity()).amax();
    if orth > 1e-9 || (rot.determinant() - 1.0).abs() > 1e-9 {
        return Err(format!(
            "\"base_R\" is not a rotation matrix (|RᵀR − I| = {orth:.1e}, det = {:.6}); give its rows",
            rot.determinant()
        ));
    }
    Ok(BaseState {
        p,
        rot: core::array::from_fn(|i| core::array::from_fn(|j| r[3 * i + j])),
        twist: v,
    })
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingEntry<P, M, NA> {
    /// `eval` of one state on the moving base.
    pub fn evaluate_on_base(
        &self,
        q: &[f64],
        qd: &[f64],
        base: &BaseInputs,
        nu_dot: Option<&[f64]>,
        eps: Option<&[f64]>,
        tau: Option<&[f64]>,
    ) -> Result<MovingEval, String> {
        type Mc<P, const M: usize, const NA: usize> = MovingChain<P, M, NA>;
        let kind = P::BASE.kind;
        let flying = kind == BaseKind::FreeFlying;
        let name = P::MODEL.name;
        if !flying && (base.f_b.is_some() || base.acc_d.is_some()) {
            return Err(format!(
                "\"f_b\" and \"base_acc_d\" are for a free-flying base; pair {name}'s base is {}",
                kind.name()
            ));
        }
        let q: P::Joints = flat("q", q)?;
        let qd: P::Joints = flat("qd", qd)?;
        finite("q", q.as_flat())?;
        finite("qd", qd.as_flat())?;
        let b = base_state::<M>(base)?;
        let cfg = Config {
            closure_fatal: false,
            ..Config::DEFAULT
        };
        let s = Mc::<P, M, NA>::state(&q, &qd, &b, kind, &cfg);
        let st = &s.state;
        let fixed = coopdyn_runtime::closed_chain::ClosedChain::<P, M, NA>::matrices(st);
        let view = coopdyn_runtime::closed_chain::ClosedChainMatrices::view(&fixed);
        let model = <P::Generalized as GeneralizedMatrices<M, NA>>::assemble(&s);
        let mut status: Status = st.status();
        let mut chain = ClosedChainEval::of::<P, M, NA>(st, &view);
        let mut out = MovingEval::default();
        match (nu_dot, eps) {
            (Some(nd), Some(e)) => {
                let nd: P::Nu = flat("nu_dot", nd)?;
                let e: P::Eps = flat("eps", e)?;
                finite("nu_dot", nd.as_flat())?;
                finite("eps", e.as_flat())?;
                let acc: SVector<f64, M> = match (&base.acc_d, flying) {
                    (Some(a), true) => {
                        finite("base_acc_d", a)?;
                        flat("base_acc_d", a)?
                    }
                    (None, true) => {
                        return Err(String::from(
                            "a free-flying base needs \"base_acc_d\" with \"nu_dot\" and \"eps\"",
                        ));
                    }
                    _ => SVector::zeros(),
                };
                let (mut t, mut f_b) = (P::Joints::ZERO, SVector::zeros());
                status |=
                    Mc::<P, M, NA>::tick(&q, &qd, &b, kind, &nd, &e, &acc, &cfg, &mut t, &mut f_b);
                chain.control_tau = Some(t.as_flat().to_vec());
                if flying {
                    out.control_f_b = Some(f_b.as_slice().to_vec());
                }
            }
            (None, None) if base.acc_d.is_some() => {
                return Err(String::from(
                    "\"base_acc_d\" goes with \"nu_dot\" and \"eps\" (the control law)",
                ));
            }
            (None, None) => {}
            _ => {
                return Err(String::from(
                    "\"nu_dot\" and \"eps\" go together (the control law needs both)",
                ));
            }
        }
        match (tau, &base.f_b) {
            (Some(t), f_b) => {
                let t: P::Joints = flat("tau", t)?;
                finite("tau", t.as_flat())?;
                let f_b: SVector<f64, M> = match (f_b, flying) {
                    (Some(f), _) => {
                        finite("f_b", f)?;
                        flat("f_b", f)?
                    }
                    (None, true) => {
                        return Err(String::from(
                            "a free-flying base needs \"f_b\" (the applied base wrench) with \"tau\"",
                        ));
                    }
                    (None, false) => SVector::zeros(),
                };
                let applied =
                    <P::Generalized as GeneralizedMatrices<M, NA>>::Coords::from_fn(|i| {
                        if i < M { f_b[i] } else { t.at(i - M) }
                    });
                let (zdd, e, st) = model.forward_dynamics(kind, &applied);
                status |= st;
                let zdd = zdd.as_flat();
                out.fd_base_acc = Some(zdd[..M].to_vec());
                chain.fd_qdd = Some(zdd[M..].to_vec());
                chain.fd_eps = Some(e.as_flat().to_vec());
            }
            (None, Some(_)) => {
                return Err(String::from(
                    "\"f_b\" goes with \"tau\" (the forward dynamics)",
                ));
            }
            (None, None) => {}
        }
        let (_, c) = model.tree();
        let mut arms = WorldArms {
            frame: &s.base,
            c,
            out: Vec::new(),
        };
        <P::Arms as FloatingArmSet<M, NA>>::for_each_floating(&st.tick.arms, &mut arms);
        out.arms = arms.out;
        chain.status = status.names().collect();
        out.chain = chain;
        Ok(out)
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> SimDyn for MovingEntry<P, M, NA> {
    fn model(&self) -> &'static PairModel {
        P::MODEL_REF
    }
    fn run(&self, sc: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Record, String> {
        self.run_moving(sc, None, progress).map(|r| r.record)
    }
    fn run_de_pascali(&self, sc: &DpScenario, gains: &ImpedanceGains) -> Result<DpRecord, String> {
        self.fixed.run_de_pascali(sc, gains)
    }
    fn run_de_pascali_decoupled(&self, sc: &DpScenario) -> Result<(f64, DpRecord), String> {
        self.fixed.run_de_pascali_decoupled(sc)
    }
    fn run_moving(
        &self,
        sc: &Scenario,
        kind: Option<BaseKind>,
        progress: &mut dyn FnMut(f64),
    ) -> Result<MovingRecord, String> {
        crate::sim::moving_run::run_moving_scenario::<P, M, NA>(
            sc,
            kind.unwrap_or(P::BASE.kind),
            progress,
        )
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> PairEntry for MovingEntry<P, M, NA> {
    fn kernels(&self) -> &'static dyn PairKernels {
        self.fixed.kernels()
    }
    fn dofs(&self) -> Vec<usize> {
        self.fixed.dofs()
    }
    fn task_dim(&self) -> usize {
        M
    }
    fn base_kind(&self) -> Option<BaseKind> {
        Some(P::BASE.kind)
    }
    fn evaluate(
        &self,
        _q: &[f64],
        _qd: &[f64],
        _nu_dot: Option<&[f64]>,
        _eps: Option<&[f64]>,
        _tau: Option<&[f64]>,
    ) -> Result<ClosedChainEval, String> {
        Err(format!(
            "pair {} has a moving base ({}): each state needs \"base_p\", \"base_R\" and \"base_v\"",
            P::MODEL.name,
            P::BASE.kind.name()
        ))
    }
    fn evaluate_moving(
        &self,
        q: &[f64],
        qd: &[f64],
        base: &BaseInputs,
        nu_dot: Option<&[f64]>,
        eps: Option<&[f64]>,
        tau: Option<&[f64]>,
    ) -> Result<MovingEval, String> {
        self.evaluate_on_base(q, qd, base, nu_dot, eps, tau)
    }
    fn evaluate_formation(
        &self,
        q: &[f64],
        qd: &[f64],
        h_sigma: Option<&[f64]>,
        h_x_and_int_d: Option<(&[f64], &[f64])>,
    ) -> Result<FormationEval, String> {
        self.fixed.evaluate_formation(q, qd, h_sigma, h_x_and_int_d)
    }
    /// The moving-base firmware tick ([`MovingChain::track_tick`]) with the pair's base kind, on
    /// the set-up of [`timing::moving`](super::timing::moving) (the base at its `[base] pose`
    /// with a small twist).
    fn bench_tick(&self, states: &[ClosedState], iterations: usize) -> Result<Vec<f64>, String> {
        use super::timing::moving::{MovingBench, MovingScratch, moving_track_tick};
        use std::hint::black_box;
        use std::time::Instant;
        let ring = super::tick_inputs::<P, M, NA>(states)?;
        let kind = P::BASE.kind;
        let b = MovingBench::<M>::of::<P, NA>();
        let mut scratch = MovingScratch::<P, M, NA>::default();
        for s in ring.iter() {
            let st = moving_track_tick(&b, kind, s, &mut scratch);
            if st.is_fatal() {
                return Err(format!("a benchmark state takes the fatal path: {st}"));
            }
        }
        for s in ring.iter().cycle().take(ring.len().max(1000)) {
            let _ = black_box(moving_track_tick(&b, kind, s, &mut scratch));
        }
        let mut out = Vec::with_capacity(iterations);
        for s in ring.iter().cycle().take(iterations) {
            let t0 = Instant::now();
            let st = moving_track_tick(&b, kind, s, &mut scratch);
            let _ = black_box((st, &scratch.tau, &scratch.f_b));
            out.push(t0.elapsed().as_nanos() as f64);
        }
        Ok(out)
    }
    fn time_part(
        &self,
        part: TimedPart,
        states: &[ClosedState],
        iterations: u64,
    ) -> Result<Duration, String> {
        match part {
            TimedPart::Moving { kind, part } => {
                let ring = super::tick_inputs::<P, M, NA>(states)?;
                super::timing::moving::time_moving_part::<P, M, NA>(part, kind, &ring, iterations)
            }
            part => self.fixed.time_part(part, states, iterations),
        }
    }
}
