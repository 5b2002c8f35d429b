//! Closed chains of three and four arms, every distribution kind, on closure-consistent random
//! states:
//! - the identities of U eq. 12 / eq. 55 (`L Ψ = 0`, `M Φ = 0`, `M Ψ = I`, `L Φ = I`,
//!   `Φ L + Ψ M = I`, `A Γ = 0`, `B Γ = I`, `B Υ = 0`, `A Υ = I`, `Υ A + Γ B = I`, `Γ ν = q̇`;
//!   `check_identities`) and the distribution blocks against the reference
//!   (`check_distribution`), with the two-arm tests' tolerances (1e-11 absolute, 1e-13 relative);
//! - De Pascali's `G`, `Ā`, `b̄` as `coopdyn eval` outputs them (the registry entry's `evaluate`,
//!   i.e. `coopdyn_tools::dense::de_pascali`): `G Āᵀ = 0`, `Ā` of full rank, `G = L`, equal to the
//!   reference's `DePascaliGeometry` matrices, and `Ā ẍ = b̄` on the tip accelerations of the
//!   reference KKT solution (the rigid formation);
//! - `evaluate`'s control torque and forward dynamics are the layer's.
mod closed_chain_support;

use closed_chain_support::n_arm_checks::{n_states, rel};
use closed_chain_support::n_arms::*;
use coopdyn_runtime::closed_chain::{ArmSet, ClosedChain, Config, Flat, Pair};
use coopdyn_runtime::kernels::{ArmKernels, PairKernels};
use coopdyn_runtime::model::PairModel;
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::dense;
use coopdyn_tools::reference::{self, DePascaliGeometry, SampleOptions, XorShift64};
use coopdyn_tools::registry::{Entry, PairEntry};
use nalgebra::{DMatrix, DVector};

/// The slice-based kernels a registry entry carries (used by the timing harness and the CLI's
/// listings, not by `evaluate`, which runs the fixed-size layer): the model only.
struct Kernels(&'static PairModel);
impl PairKernels for Kernels {
    fn model(&self) -> &'static PairModel {
        self.0
    }
    fn arm(&self, _i: usize) -> Option<&'static dyn ArmKernels> {
        None
    }
}

fn dm(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c])
}

/// Worst `[identities, distribution]` over random states.
fn identities<P: Pair<M, NA>, const M: usize, const NA: usize>(seed: u64) -> [f64; 2] {
    let model = P::MODEL;
    let cfg = Config::DEFAULT;
    let mut rng = XorShift64::new(seed);
    let mut worst = [0.0f64; 2];
    for _ in 0..n_states(200) {
        let (q, qd) = ClosedChain::<P, M, NA>::random_state(&mut rng, &SampleOptions::default())
            .expect("closed state");
        let s = ClosedChain::<P, M, NA>::state(&q, &qd, &cfg);
        assert!(s.status().is_ok(), "{}: status {}", model.name, s.status());
        let c = s.tick.closure;
        assert!(c.position < 1e-11 && c.rotation < 1e-11, "{c:?}");
        assert!(c.velocity < 1e-10, "{c:?}");
        let r = ClosedChain::<P, M, NA>::check_identities(&s);
        assert!(
            r.max() < 1e-11,
            "{} {:?}: identities {r:?}",
            model.name,
            model.distribution
        );
        let d = ClosedChain::<P, M, NA>::check_distribution(&s).expect("reference distribution");
        assert!(
            d < 1e-13,
            "{} {:?}: distribution vs reference {d:e}",
            model.name,
            model.distribution
        );
        worst = [worst[0].max(r.max()), worst[1].max(d)];
    }
    worst
}

/// Worst `[G Āᵀ, G − L, G vs reference, Ā vs reference, b̄ vs reference, Ā ẍ − b̄]`.
fn de_pascali<P: Pair<M, NA>, const M: usize, const NA: usize>(seed: u64) -> [f64; 6] {
    let model = P::MODEL;
    let planar = model.planar;
    let cfg = Config::DEFAULT;
    let entry = Entry::<P, M, NA>::new(Box::leak(Box::new(Kernels(P::MODEL_REF))));
    let mut rng = XorShift64::new(seed);
    let mut worst = [0.0f64; 6];
    for _ in 0..n_states(200) {
        let (q, qd) = ClosedChain::<P, M, NA>::random_state(&mut rng, &SampleOptions::default())
            .expect("closed state");
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let tau = P::Joints::from_fn(|_| rng.uniform(-20.0, 20.0));
        let ev = entry
            .evaluate(
                q.as_flat(),
                qd.as_flat(),
                Some(tau_p.as_flat()),
                Some(tau_f.as_flat()),
                Some(tau.as_flat()),
            )
            .expect("evaluate");
        assert!(ev.status.is_empty(), "{}: {:?}", model.name, ev.status);
        let (g, a_bar) = (dm(&ev.g), dm(&ev.a_bar));
        let b_bar = DVector::from_column_slice(&ev.b_bar);
        assert_eq!(g.shape(), (M, M * NA));
        assert_eq!(a_bar.shape(), (M * (NA - 1), M * NA));
        assert_eq!(b_bar.len(), M * (NA - 1));

        // What eval prints is the dense module's De Pascali and the layer's torque and dynamics.
        let s = ClosedChain::<P, M, NA>::state(&q, &qd, &cfg);
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&s.tick.arms);
        let dp = dense::de_pascali(&tips, &s.r, &s.omega, planar);
        assert!(dp.g == g && dp.a_bar == a_bar && dp.b_bar == b_bar);
        let mut t = P::Joints::ZERO;
        let _ = ClosedChain::<P, M, NA>::tick_with_state(&s, &tau_p, &tau_f, &cfg, &mut t);
        assert_eq!(ev.control_tau.as_deref(), Some(t.as_flat()));
        let mats = ClosedChain::<P, M, NA>::matrices(&s);
        let (qdd, eps, _) = ClosedChain::<P, M, NA>::forward_dynamics(&mats, &tau);
        assert_eq!(ev.fd_qdd.as_deref(), Some(qdd.as_flat()));
        assert_eq!(ev.fd_eps.as_deref(), Some(eps.as_flat()));

        // G Āᵀ = 0 (P eq. 24), relative to the size of the products' terms, and Ā of full rank.
        let scale = g.amax() * a_bar.amax();
        let e_ker = (&g * a_bar.transpose()).amax() / scale;
        let sv = a_bar.clone().singular_values();
        assert!(sv.min() > 1e-3 * sv.max(), "{}: rank Ā {sv:?}", model.name);
        // G(r^P) = L with r^P = −r.
        let l = dense::distribution(&s.dist).l;
        let e_gl = (&g - &l).amax();
        // The reference (tip positions, arm 1's object CM and angular velocity).
        let geo = DePascaliGeometry::of_pair(&model, q.as_flat(), qd.as_flat()).expect("geometry");
        let e_g = rel(g.as_slice(), geo.grasp_matrix().as_slice());
        let e_a = rel(a_bar.as_slice(), geo.a_bar().as_slice());
        let e_b = rel(b_bar.as_slice(), geo.b_bar().as_slice());
        // The rigid formation: Ā ẍ = b̄ for the tip accelerations of the reference KKT.
        let sol = reference::kkt_forward_dynamics(&model, q.as_flat(), qd.as_flat(), tau.as_flat())
            .expect("reference KKT");
        let offs = reference::arm_offsets(&model).unwrap();
        let mut xdd = DVector::zeros(M * NA);
        for (i, arm) in model.arms.iter().enumerate() {
            let (o, n) = (offs[i], offs[i + 1] - offs[i]);
            let j = reference::task_jacobian(arm, &q.as_flat()[o..o + n], planar).unwrap();
            let jd = reference::task_jacobian_dot_qd(
                arm,
                &q.as_flat()[o..o + n],
                &qd.as_flat()[o..o + n],
                planar,
            )
            .unwrap();
            xdd.rows_mut(M * i, M)
                .copy_from(&(j * sol.qdd.rows(o, n) + jd));
        }
        let e_formation = (&a_bar * &xdd - &b_bar).amax() / (1.0 + xdd.amax());
        let e = [e_ker, e_gl, e_g, e_a, e_b, e_formation];
        // G Āᵀ, G − L, Ā: a few products of O(1) entries (rounding); G, b̄ vs the reference: the
        // reference builds r^P from arm 1's object CM and ω from arm 1's tip, the layer from each
        // arm's grasp and the distributed object twist, equal to the closure (< 1e-11) of the
        // states; Ā ẍ = b̄: the KKT's accuracy (as `reference_de_pascali`).
        let tol = [1e-13, 1e-15, 1e-11, 1e-13, 1e-11, 1e-12];
        assert!(
            e.iter().zip(&tol).all(|(x, t)| x < t),
            "{} {:?}: [G Āᵀ, G − L, G, Ā, b̄, Ā ẍ − b̄] {e:?}\nq = {q:?}\nqd = {qd:?}",
            model.name,
            model.distribution
        );
        for (w, x) in worst.iter_mut().zip(e) {
            *w = w.max(x);
        }
    }
    worst
}

macro_rules! group_tests {
    ($g:ident, $m:literal, $na:literal, $seed:literal, $id:ident, $dp:ident) => {
        #[test]
        fn $id() {
            let w = every_kind!(identities, $g, $m, $na, $seed);
            eprintln!(
                "{}: worst [identities, distribution] per kind {w:?}",
                stringify!($g)
            );
        }
        #[test]
        fn $dp() {
            let w = every_kind!(de_pascali, $g, $m, $na, $seed + 1);
            eprintln!(
                "{}: De Pascali, worst [G Āᵀ, G − L, G, Ā, b̄, Ā ẍ − b̄] per kind {w:?}",
                stringify!($g)
            );
        }
    };
}

group_tests!(G3r, 6, 3, 2100, identities_3_arms_6r, de_pascali_3_arms_6r);
group_tests!(
    G3s,
    6,
    3,
    2200,
    identities_3_arms_spatial,
    de_pascali_3_arms_spatial
);
group_tests!(
    G4s,
    6,
    4,
    2300,
    identities_4_arms_spatial,
    de_pascali_4_arms_spatial
);
group_tests!(
    G3p,
    3,
    3,
    2400,
    identities_3_arms_planar,
    de_pascali_3_arms_planar
);
group_tests!(
    G4p,
    3,
    4,
    2500,
    identities_4_arms_planar,
    de_pascali_4_arms_planar
);
