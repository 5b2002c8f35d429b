//! Shared by the `sim_*` tests: the bundled pairs compiled in, as simulators and as closed-chain
//! matrix evaluators (for the bounds the tests derive).
#![allow(dead_code)]

use coopdyn_tools::sim::run::SimDyn;

/// `λ_min(ΓᵀDΓ)` of the nominal model at `q` (at rest).
pub type MinInertia = fn(&[f64]) -> f64;

macro_rules! pairs {
    ($($feature:literal => $module:ident),* $(,)?) => {
        /// Every bundled pair compiled in: its simulator and `λ_min(ΓᵀDΓ)`.
        pub fn pairs() -> Vec<(&'static dyn SimDyn, MinInertia)> {
            #[allow(unused_mut)]
            let mut v: Vec<(&'static dyn SimDyn, MinInertia)> = Vec::new();
            $(
                #[cfg(feature = $feature)]
                {
                    use coopdyn_generated::$module::ClosedChain as Cc;
                    static SIM: Cc = Cc::INSTANCE;
                    fn min_inertia(q: &[f64]) -> f64 {
                        let q = core::array::from_fn(|i| q[i]);
                        let cfg = coopdyn_runtime::closed_chain::Config::DEFAULT;
                        let s = Cc::state(&q, &[0.0; _], &cfg);
                        let m = Cc::matrices(&s);
                        let g = m.gamma.transpose() * m.d * m.gamma;
                        g.symmetric_eigenvalues().min()
                    }
                    v.push((&SIM, min_inertia));
                }
            )*
            v
        }
    };
}

pairs!(
    "pair-ur5_pair" => ur5_pair,
    "pair-planar_pair" => planar_pair,
    "pair-dual_panda" => dual_panda,
    "pair-ur5_panda" => ur5_panda,
);

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
