//! Reusable numerical checks of any pair's closed-chain layer against the identities of SPEC.md
//! §2–3, §5 and the independent reference implementation, as an extension trait of
//! [`ClosedChain`] ([`ChainChecks`]). The tests of this crate run them on hand-written fixtures;
//! the generated pairs are checked with the same code.
//!
//! Relative errors are `|a − b|∞ / max(1, |b|∞)`.

use crate::dense;
use crate::reference::{self, ReferenceError, SampleOptions};
use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::{
    ArmAt, ArmSet, ArmState, ArmVisitor, ClosedChain, ClosedChainMatrices, Config, Flat, Pair,
    State,
};
use coopdyn_runtime::model::JointKind;
use nalgebra::{DMatrix, DVector, SMatrix};

/// `|a − b|∞ / max(1, |b|∞)`.
pub fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// Max-abs residuals of the identities (all should be at rounding level).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IdentityResiduals {
    /// `LΦ − I`.
    pub l_phi: f64,
    /// `LΨ`.
    pub l_psi: f64,
    /// `MΦ`.
    pub m_phi: f64,
    /// `MΨ − I`.
    pub m_psi: f64,
    /// `ΦL + ΨM − I` (blockwise).
    pub phi_l_psi_m: f64,
    /// `AΓ`.
    pub a_gamma: f64,
    /// `BΓ − I`.
    pub b_gamma: f64,
    /// `BΥ`.
    pub b_upsilon: f64,
    /// `AΥ − I`.
    pub a_upsilon: f64,
    /// `ΥA + ΓB − I`.
    pub u_complete: f64,
    /// `Γν − q̇` (closure-consistent states only).
    pub gamma_nu: f64,
}

impl IdentityResiduals {
    /// Largest residual.
    pub fn max(&self) -> f64 {
        [
            self.l_phi,
            self.l_psi,
            self.m_phi,
            self.m_psi,
            self.phi_l_psi_m,
            self.a_gamma,
            self.b_gamma,
            self.b_upsilon,
            self.a_upsilon,
            self.u_complete,
            self.gamma_nu,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

/// Result of [`ClosedChain::check_closed_loop`] (relative errors).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosedLoopReport {
    /// Inverse-dynamics form vs paper form of the control law.
    pub forms: f64,
    /// KKT `ν̇` (object acceleration from the KKT system, null-space part `W q̈ + Ẇ q̇`) vs `τ_p`.
    pub nu_dot: f64,
    /// KKT `ε = M f_c` (reference `M`) vs `τ_f`.
    pub eps: f64,
    /// Closed-chain forward dynamics `q̈` vs KKT.
    pub fd_qdd: f64,
    /// Closed-chain forward dynamics `ε` vs KKT.
    pub fd_eps: f64,
    /// Reduced-order model (`ν̇`, `ε`) vs `(τ_p, τ_f)`.
    pub reduced: f64,
    /// `L`, `Ψ`, `M`, `Φ` vs the reference distribution matrices.
    pub distribution: f64,
}

impl ClosedLoopReport {
    /// Largest error.
    pub fn max(&self) -> f64 {
        [
            self.forms,
            self.nu_dot,
            self.eps,
            self.fd_qdd,
            self.fd_eps,
            self.reduced,
            self.distribution,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

fn dvec(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

fn rel_d(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// `ν̇`'s null-space entries `W_i q̈_i + Ẇ_i q̇_i` of every redundant arm, for joint accelerations
/// `qdd` (all arms stacked).
struct NullRates<'a> {
    qdd: &'a [f64],
    out: Vec<f64>,
}

impl<const M: usize> ArmVisitor<M> for NullRates<'_> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let qdd = nalgebra::SVector::<f64, N>::from_fn(|i, _| {
            self.qdd.get(at.joints + i).copied().unwrap_or(f64::NAN)
        });
        let n = s.w * qdd + s.wdot_qd;
        self.out.extend(n.iter());
    }
}

/// The checks, for every [`ClosedChain`].
pub trait ChainChecks {
    /// The pair's joint vectors.
    type Joints;
    /// Its pseudovelocity vectors.
    type Nu;
    /// Its internal-wrench vectors.
    type Eps;
    /// Its full state.
    type State;

    /// A closure-consistent random state of the pair from the reference generator, inside the
    /// URDF joint limits: revolute joints outside them are shifted by ±2π when that brings them
    /// inside (the same pose), other draws are rejected (up to 64 draws).
    fn random_state(
        rng: &mut reference::XorShift64,
        opts: &SampleOptions,
    ) -> Result<(Self::Joints, Self::Joints), ReferenceError>;
    /// Residuals of U eq. 12 and eq. 55 at a state.
    fn check_identities(s: &Self::State) -> IdentityResiduals;
    /// Compare the distribution blocks with the reference's dense matrices.
    fn check_distribution(s: &Self::State) -> Result<f64, ReferenceError>;
    /// The closed-loop check: apply the tick's control torque (inverse-dynamics form) for
    /// commands `(tau_p, tau_f)` to the reference KKT forward dynamics (no `Ψ/Φ/Γ` inside) and
    /// compare `ν̇` with `τ_p` and `ε` with `τ_f`; also compare the two control-law forms, this
    /// layer's forward dynamics and reduced-order model with the KKT solution, and the
    /// distribution blocks with the reference. `(q, qd)` must be closure-consistent.
    fn check_closed_loop(
        q: &Self::Joints,
        qd: &Self::Joints,
        tau_p: &Self::Nu,
        tau_f: &Self::Eps,
        cfg: &Config,
    ) -> Result<ClosedLoopReport, ReferenceError>;
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ChainChecks for ClosedChain<P, M, NA> {
    type Joints = P::Joints;
    type Nu = P::Nu;
    type Eps = P::Eps;
    type State = State<P, M, NA>;

    fn random_state(
        rng: &mut reference::XorShift64,
        opts: &SampleOptions,
    ) -> Result<(P::Joints, P::Joints), ReferenceError> {
        let model = P::MODEL;
        let joints = || model.arms.iter().flat_map(|a| a.joints.iter());
        let mut last = None;
        for _ in 0..64 {
            let st = reference::random_closed_state(&model, &mut || rng.next_f64(), opts)?;
            let mut q = P::Joints::from_fn(|i| st.q[i]);
            let mut inside = true;
            for (x, j) in q.as_flat_mut().iter_mut().zip(joints()) {
                let Some((lo, hi)) = j.limits else { continue };
                if j.kind == JointKind::Revolute {
                    let tau = 2.0 * core::f64::consts::PI;
                    if *x < lo && *x + tau <= hi {
                        *x += tau;
                    } else if *x > hi && *x - tau >= lo {
                        *x -= tau;
                    }
                }
                inside &= lo <= *x && *x <= hi;
            }
            let qd = P::Joints::from_fn(|i| st.qd[i]);
            if inside {
                return Ok((q, qd));
            }
            last = Some((q, qd));
        }
        // Every draw left the limits: return the last one (the tick flags JOINT_LIMIT).
        last.ok_or(ReferenceError::ClosureFailed { residual: f64::NAN })
    }

    fn check_identities(s: &State<P, M, NA>) -> IdentityResiduals {
        let mats = Self::matrices(s);
        let v = mats.view();
        let dd = dense::distribution(&s.dist);
        let (a, b, gamma, upsilon) = (
            dense::matrix(&v.a),
            dense::matrix(&v.b),
            dense::matrix(&v.gamma),
            dense::matrix(&v.upsilon),
        );
        let eye = |n: usize| DMatrix::<f64>::identity(n, n);
        let (n, e, nt) = (M * NA, M * (NA - 1), v.d.rows);
        let mut stack = StackQd(Vec::with_capacity(nt));
        <P::Arms as ArmSet<M, NA>>::for_each(&s.tick.arms, &mut stack);
        let qd = DVector::from_vec(stack.0);
        let nu = dvec(v.nu);
        IdentityResiduals {
            l_phi: (&dd.l * &dd.phi - eye(M)).amax(),
            l_psi: (&dd.l * &dd.psi).amax(),
            m_phi: (&dd.m * &dd.phi).amax(),
            m_psi: (&dd.m * &dd.psi - eye(e)).amax(),
            phi_l_psi_m: (&dd.phi * &dd.l + &dd.psi * &dd.m - eye(n)).amax(),
            a_gamma: (&a * &gamma).amax(),
            b_gamma: (&b * &gamma - eye(b.nrows())).amax(),
            b_upsilon: (&b * &upsilon).amax(),
            a_upsilon: (&a * &upsilon - eye(e)).amax(),
            u_complete: (&upsilon * &a + &gamma * &b - eye(nt)).amax(),
            gamma_nu: (&gamma * nu - &qd).amax() / qd.amax().max(1.0),
        }
    }

    fn check_distribution(s: &State<P, M, NA>) -> Result<f64, ReferenceError> {
        let model = P::MODEL;
        let rd = reference::distribution_matrices(&model.distribution, &s.r, model.planar)?;
        let dd = dense::distribution(&s.dist);
        let e = |a: &DMatrix<f64>, b: &DMatrix<f64>| (a - b).amax() / b.amax().max(1.0);
        Ok([
            e(&dd.l, &rd.l),
            e(&dd.psi, &rd.psi),
            e(&dd.m, &rd.m),
            e(&dd.phi, &rd.phi),
        ]
        .into_iter()
        .fold(0.0, f64::max))
    }

    fn check_closed_loop(
        q: &P::Joints,
        qd: &P::Joints,
        tau_p: &P::Nu,
        tau_f: &P::Eps,
        cfg: &Config,
    ) -> Result<ClosedLoopReport, ReferenceError> {
        let model = P::MODEL;
        let s = Self::state(q, qd, cfg);
        let mats = Self::matrices(&s);
        let tau_id = Self::control_id(&s, tau_p, tau_f);
        let tau_paper = Self::control_paper(&mats, tau_p, tau_f);
        let kkt =
            reference::kkt_forward_dynamics(&model, q.as_flat(), qd.as_flat(), tau_id.as_flat())?;
        let rd = reference::distribution_matrices(&model.distribution, &s.r, model.planar)?;
        let eps_kkt = kkt.eps(&rd);
        // ν̇: object part from the KKT unknowns, null-space part W q̈ + Ẇ q̇.
        let mut null = NullRates {
            qdd: kkt.qdd.as_slice(),
            out: Vec::new(),
        };
        <P::Arms as ArmSet<M, NA>>::for_each(&s.tick.arms, &mut null);
        let nu_dot: Vec<f64> = kkt.xdd_c.iter().copied().chain(null.out).collect();
        let (fd_qdd, fd_eps, _) = Self::forward_dynamics(&mats, &tau_id);
        let (ro_nu, ro_eps, _) = Self::reduced_order(&mats, &tau_id);
        let r = |a: &[f64], b: &[f64]| rel_d(&dvec(a), &dvec(b));
        Ok(ClosedLoopReport {
            forms: r(tau_id.as_flat(), tau_paper.as_flat()),
            nu_dot: rel_d(&DVector::from_vec(nu_dot), &dvec(tau_p.as_flat())),
            eps: rel_d(&eps_kkt, &dvec(tau_f.as_flat())),
            fd_qdd: rel_d(&dvec(fd_qdd.as_flat()), &kkt.qdd),
            fd_eps: rel_d(&dvec(fd_eps.as_flat()), &eps_kkt),
            reduced: r(ro_nu.as_flat(), tau_p.as_flat()).max(r(ro_eps.as_flat(), tau_f.as_flat())),
            distribution: Self::check_distribution(&s)?,
        })
    }
}

/// Every arm's `q̇`, stacked.
struct StackQd(Vec<f64>);

impl<const M: usize> ArmVisitor<M> for StackQd {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, _: ArmAt, s: &ArmState<N, M, K>) {
        self.0.extend_from_slice(&s.qd);
    }
}
