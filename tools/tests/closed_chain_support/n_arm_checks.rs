//! Helpers of the N-arm tests: state counts, relative errors, `ν̇` from joint accelerations, the
//! reference `ε`, and a macro running a generic check for every distribution kind of a group.

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::{ArmAt, ArmSet, ArmState, ArmVisitor, Pair, State};
use coopdyn_runtime::model::PairModel;
use coopdyn_tools::reference::{self, KktSolution};
use nalgebra::DVector;

/// States per check: `COOPDYN_CC_STATES`, else `release` in release builds and a fifth of it in
/// debug builds.
pub fn n_states(release: usize) -> usize {
    std::env::var("COOPDYN_CC_STATES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if cfg!(debug_assertions) {
            (release / 5).max(1)
        } else {
            release
        })
}

/// `|a − b|∞ / max(1, |b|∞)`.
pub fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths");
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let diff = a.iter().zip(b).fold(0.0f64, |m, (x, y)| {
        if (x - y).is_nan() {
            f64::NAN
        } else {
            m.max((x - y).abs())
        }
    });
    diff / scale
}

/// `ν̇`'s null-space entries `W_i q̈_i + Ẇ_i q̇_i` of every redundant arm (the layer's `W_i`: the
/// null-space coordinates are the layer's choice), for joint accelerations `qdd`.
struct NullRates<'a> {
    qdd: &'a [f64],
    out: Vec<f64>,
}

impl<const M: usize> ArmVisitor<M> for NullRates<'_> {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, s: &ArmState<N, M, K>) {
        let qdd = nalgebra::SVector::<f64, N>::from_fn(|i, _| self.qdd[at.joints + i]);
        self.out.extend((s.w * qdd + s.wdot_qd).iter());
    }
}

/// `ν̇ = [ẍ_c; W_i q̈_i + Ẇ_i q̇_i …]` for an object acceleration and joint accelerations.
pub fn nu_dot<P: Pair<M, NA>, const M: usize, const NA: usize>(
    s: &State<P, M, NA>,
    xdd_c: &[f64],
    qdd: &[f64],
) -> Vec<f64> {
    let mut v = NullRates {
        qdd,
        out: xdd_c.to_vec(),
    };
    <P::Arms as ArmSet<M, NA>>::for_each(&s.tick.arms, &mut v);
    v.out
}

/// `ε = M f_c` of a KKT solution with the reference `M` at the reference grasp vectors (nothing
/// of the layer).
pub fn reference_eps(model: &PairModel, q: &[f64], sol: &KktSolution) -> DVector<f64> {
    let r = reference::grasp_vectors(model, q).expect("grasp vectors");
    let d = reference::distribution_matrices(&model.distribution, &r, model.planar)
        .expect("reference distribution");
    sol.eps(&d)
}

/// `[$f::<$g<0>, $m, $na>($args), …, $f::<$g<5>, …>($args)]`: a generic check for every kind of
/// `n_arms::kind_n`.
#[macro_export]
macro_rules! every_kind {
    ($f:ident, $g:ident, $m:literal, $na:literal $(, $arg:expr)* $(,)?) => {
        [
            $f::<$g<0>, $m, $na>($($arg),*),
            $f::<$g<1>, $m, $na>($($arg),*),
            $f::<$g<2>, $m, $na>($($arg),*),
            $f::<$g<3>, $m, $na>($($arg),*),
            $f::<$g<4>, $m, $na>($($arg),*),
            $f::<$g<5>, $m, $na>($($arg),*),
        ]
    };
}
