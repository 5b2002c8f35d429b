//! The moving-base layer (`runtime::closed_chain::moving_base`, SPEC.md §6) on the bundled pairs
//! with a moving base (`swain_morris` and `planar_tri_base`, planar, N = 2 and 3; `space_ur5`,
//! spatial; `space_ur5_panda`, spatial with a redundant 7-joint arm), on random closure-consistent
//! states with the base at a random pose and twist, for every base kind:
//! - the three forms of the control law agree: the cheap tick form (per-arm solves, floating
//!   Newton–Euler kernels), S's form (one dense system in `ζ̈`, then `H ζ̈ + c + J_gᵀ f`) and U's
//!   law on the generalised model;
//! - the plant realises what the controller commands: the generalised forward dynamics and the
//!   reduced-order model, fed the controller's `[f_b; τ]`, give back the commanded object
//!   acceleration, null-space rates, internal wrench and base acceleration (free-floating: `f_b = 0`
//!   and the base acceleration the controller predicted);
//! - `H` is symmetric positive definite.
//!
//! The independent check (a tree Newton–Euler with the object as a constraint, not built from these
//! matrices) is `moving_base_reference.rs`.
//!
//! Run with `cargo test --release --features all-pairs --test moving_base`.

#![cfg(all(
    feature = "pair-swain_morris",
    feature = "pair-planar_tri_base",
    feature = "pair-space_ur5",
    feature = "pair-space_ur5_panda"
))]

mod support;

use coopdyn_runtime::closed_chain::moving_base::{
    BaseKind, GeneralizedMatrices, MovingChain, MovingPair,
};
use coopdyn_runtime::closed_chain::{ClosedChain, Config, Flat};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::SVector;
use support::{random_base, rel_err};

const KINDS: [BaseKind; 3] = [
    BaseKind::Fixed,
    BaseKind::FreeFloating,
    BaseKind::FreeFlying,
];

struct Worst {
    paper: f64,
    u_form: f64,
    fd: f64,
    reduced: f64,
}

fn check<P: MovingPair<M, NA>, const M: usize, const NA: usize>(states: usize, seed: u64) -> Worst {
    type Mc<P, const M: usize, const NA: usize> = MovingChain<P, M, NA>;
    let planar = P::MODEL.planar;
    let mut rng = XorShift64::new(seed);
    let opts = SampleOptions::default();
    let cfg = Config::DEFAULT;
    let mut w = Worst {
        paper: 0.0,
        u_form: 0.0,
        fd: 0.0,
        reduced: 0.0,
    };
    let nr = ClosedChain::<P, M, NA>::NU;
    for n in 0..states {
        let (q, qd) = ClosedChain::<P, M, NA>::random_state(&mut rng, &opts).expect("closed state");
        let base = random_base::<M>(&mut rng, planar);
        let kind = KINDS[n % 3];
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let base_acc = SVector::<f64, M>::from_fn(|_, _| rng.uniform(-1.0, 1.0));

        let ts = Mc::<P, M, NA>::tick_state(&q, &qd, &base, kind, &cfg);
        assert!(!ts.tick.status.is_fatal(), "{:?}", ts.tick.status);
        let (cheap, st) = Mc::<P, M, NA>::control_tick(&ts, &tau_p, &tau_f, &base_acc);
        assert!(!st.is_fatal());
        let s = Mc::<P, M, NA>::state(&q, &qd, &base, kind, &cfg);
        let model = <P::Generalized as GeneralizedMatrices<M, NA>>::assemble(&s);
        let (paper, st) = Mc::<P, M, NA>::control_paper(&s, &model, &tau_p, &tau_f, &base_acc);
        assert!(!st.is_fatal());
        let stack = |tau: &P::Joints, f_b: &SVector<f64, M>| -> Vec<f64> {
            f_b.iter()
                .copied()
                .chain(tau.as_flat().iter().copied())
                .collect()
        };
        let c_out = stack(&cheap.tau, &cheap.f_b);
        let p_out = stack(&paper.tau, &paper.f_b);
        // Free-floating: the paper form's base rows are the residual of f_b = 0 (rounding).
        let e = rel_err(&p_out[M..], &c_out[M..]).max(rel_err(
            paper.base_acc.as_slice(),
            cheap.base_acc.as_slice(),
        ));
        let e = if kind == BaseKind::FreeFloating {
            e.max(paper.f_b.amax() / c_out.iter().fold(1.0f64, |a, x| a.max(x.abs())))
        } else {
            e.max(rel_err(&p_out[..M], &c_out[..M]))
        };
        w.paper = w.paper.max(e);

        // U's law on the generalised model.
        let cmd = <P::Generalized as GeneralizedMatrices<M, NA>>::NuExt::from_fn(|i| {
            if i < nr {
                tau_p.at(i)
            } else {
                base_acc[i - nr]
            }
        });
        let (u_out, u_acc, st) = model.control(kind, &cmd, &tau_f);
        assert!(!st.is_fatal());
        let u_out = u_out.as_flat();
        let e = rel_err(&u_out[M..], &c_out[M..]);
        let e = if kind == BaseKind::FreeFloating {
            e.max(rel_err(&u_acc.as_flat()[nr..], cheap.base_acc.as_slice()))
        } else {
            e.max(rel_err(&u_out[..M], &c_out[..M]))
        };
        w.u_form = w.u_form.max(e);

        // The plant: forward dynamics and the reduced model on the controller's output.
        let applied = <P::Generalized as GeneralizedMatrices<M, NA>>::Coords::from_fn(|i| c_out[i]);
        let (zdd, eps, st) = model.forward_dynamics(kind, &applied);
        assert!(!st.is_fatal());
        let (nu_dot, eps_r, st) = model.reduced_order(kind, &applied);
        assert!(!st.is_fatal());
        let want: Vec<f64> = (0..nr)
            .map(|i| tau_p.at(i))
            .chain(cheap.base_acc.iter().copied())
            .collect();
        w.reduced = w
            .reduced
            .max(rel_err(nu_dot.as_flat(), &want))
            .max(rel_err(eps_r.as_flat(), tau_f.as_flat()));
        // ν̇ from ζ̈: B ζ̈ + Ḃ ζ̇.
        let v = model.view();
        let zdd = zdd.as_flat();
        let nu_dot_fd: Vec<f64> = (0..v.b.rows)
            .map(|r| (0..v.b.cols).map(|c| v.b.at(r, c) * zdd[c]).sum::<f64>() + v.bdot_qd[r])
            .collect();
        w.fd =
            w.fd.max(rel_err(&nu_dot_fd, &want))
                .max(rel_err(eps.as_flat(), tau_f.as_flat()));

        // H: symmetric, positive definite.
        let (h, _) = model.tree();
        let ng = h.rows;
        let hm = nalgebra::DMatrix::from_fn(ng, ng, |r, c| h.at(r, c));
        assert!(
            (&hm - hm.transpose()).amax() <= 1e-12 * hm.amax(),
            "H symmetric"
        );
        assert!(hm.clone().cholesky().is_some(), "H positive definite");
    }
    w
}

fn report(name: &str, w: &Worst) {
    println!(
        "{name}: paper {:.1e}, U form {:.1e}, forward dynamics {:.1e}, reduced {:.1e}",
        w.paper, w.u_form, w.fd, w.reduced
    );
    assert!(
        w.paper < 1e-9,
        "{name}: paper form vs cheap form {:.3e}",
        w.paper
    );
    assert!(
        w.u_form < 1e-9,
        "{name}: U form vs cheap form {:.3e}",
        w.u_form
    );
    assert!(
        w.fd < 1e-8,
        "{name}: forward dynamics round trip {:.3e}",
        w.fd
    );
    assert!(
        w.reduced < 1e-8,
        "{name}: reduced model round trip {:.3e}",
        w.reduced
    );
}

#[test]
fn swain_morris_control_forms_agree_and_the_plant_realises_them() {
    let w = check::<coopdyn_generated::swain_morris::Kernels, 3, 2>(600, 0x5A11);
    report("swain_morris", &w);
}

#[test]
fn space_ur5_control_forms_agree_and_the_plant_realises_them() {
    let w = check::<coopdyn_generated::space_ur5::Kernels, 6, 2>(600, 0x5ACE);
    report("space_ur5", &w);
}

#[test]
fn planar_tri_base_control_forms_agree_and_the_plant_realises_them() {
    let w = check::<coopdyn_generated::planar_tri_base::Kernels, 3, 3>(600, 0x3A5E);
    report("planar_tri_base", &w);
}

#[test]
fn space_ur5_panda_control_forms_agree_and_the_plant_realises_them() {
    let w = check::<coopdyn_generated::space_ur5_panda::Kernels, 6, 2>(600, 0x5A7D);
    report("space_ur5_panda", &w);
}
