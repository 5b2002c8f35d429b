//! The moving-base layer against the independent reference (`coopdyn_tools::reference::
//! moving_base`: Featherstone's floating-root RNEA/CRBA of the base + arms tree, the object's
//! Newton–Euler and the rigid grasps at acceleration level, each problem one dense square system,
//! nothing of the runtime's matrices) on random closure-consistent states with the base at a
//! random pose and twist, for every base kind, on the bundled moving pairs: `swain_morris`
//! (planar, N = 2), `planar_tri_base` (planar, N = 3, orthogonal), `space_ur5` (spatial, N = 2,
//! no-squeeze), `space_tri` (spatial, N = 3, orthogonal distribution), `space_ur5_panda` (spatial,
//! a UR5 and a redundant Panda, master-slave):
//! - the tips on the moving base (world pose, twist `X_i v_b + J_i q̇_i`, `J̇q̇` with the base's
//!   twist);
//! - forward dynamics (`q̈`, `v̇_b`, `ε` from `τ` and, free-flying, `f_b`);
//! - the control law's cheap (tick) form: `τ`, `f_b` (thrust / zero / the weld's reaction) and
//!   `v̇_b` for commanded object acceleration, `ε` and (free-flying) base acceleration;
//! - the simulator's total momentum.
//!
//! Run with `cargo test --release --features all-pairs --test moving_base_reference`.

#![cfg(all(
    feature = "pair-swain_morris",
    feature = "pair-planar_tri_base",
    feature = "pair-space_ur5",
    feature = "pair-space_tri",
    feature = "pair-space_ur5_panda"
))]

mod support;

use coopdyn_runtime::arm::FloatingArm;
use coopdyn_runtime::closed_chain::arm_set::{ArmAt, FloatingArmSet, FloatingVisitor};
use coopdyn_runtime::closed_chain::moving_base::{
    BaseKind, BaseState, GeneralizedMatrices, MovingChain, MovingPair,
};
use coopdyn_runtime::closed_chain::{ArmSet, ArmState, Config, Flat, Status};
use coopdyn_tools::reference::XorShift64;
use coopdyn_tools::reference::moving_base::{
    self as reference, ControlCommand, MovingSampleOptions,
};
use coopdyn_tools::sim::moving::MovingSimulator;
use nalgebra::{DMatrix, DVector, SVector};
use support::rel_err;

/// Every arm's null-space rows `W_i` and `Ẇ_i q̇_i` from the layer's tick state: they define what
/// the command's null-space rates mean (`W_i q̈_i = ξ_i − Ẇ_i q̇_i`, the layer's convention), which
/// the reference then imposes in its own system.
#[derive(Default)]
struct NullRows {
    rows: Vec<DMatrix<f64>>,
    wdot_qd: Vec<(usize, DVector<f64>)>,
}

impl<const M: usize> FloatingVisitor<M> for NullRows {
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        s: &ArmState<N, M, K>,
    ) {
        self.rows.push(DMatrix::from_fn(K, N, |r, c| s.w[(r, c)]));
        self.wdot_qd
            .push((at.null, DVector::from_fn(K, |r, _| s.wdot_qd[r])));
    }
}

const KINDS: [BaseKind; 3] = [
    BaseKind::Fixed,
    BaseKind::FreeFloating,
    BaseKind::FreeFlying,
];

/// The task entries of a spatial 6-vector.
fn task<const M: usize>(v: &[f64]) -> SVector<f64, M> {
    let rows: &[usize] = if M == 3 {
        &[0, 1, 5]
    } else {
        &[0, 1, 2, 3, 4, 5]
    };
    SVector::from_fn(|i, _| v[rows[i]])
}

#[derive(Default)]
struct Worst {
    tips: f64,
    fd: f64,
    control: f64,
    momentum: f64,
}

fn cross_check<P: MovingPair<M, NA>, const M: usize, const NA: usize>(
    states: usize,
    seed: u64,
) -> Worst {
    type Mc<P, const M: usize, const NA: usize> = MovingChain<P, M, NA>;
    let model = P::MODEL_REF;
    let mut rng = XorShift64::new(seed);
    let cfg = Config {
        closure_fatal: false,
        ..Config::DEFAULT
    };
    let mut w = Worst::default();
    for n in 0..states {
        let kind = KINDS[n % 3];
        // A welded base is at rest (the reference ignores its twist; q̇ must match that).
        let opts = MovingSampleOptions {
            base_twist_scale: if kind == BaseKind::Fixed { 0.0 } else { 0.5 },
            ..MovingSampleOptions::default()
        };
        let st = reference::random_moving_state(model, &mut || rng.next_f64(), &opts)
            .expect("closure-consistent moving state");
        let q = P::Joints::from_fn(|i| st.q[i]);
        let qd = P::Joints::from_fn(|i| st.qd[i]);
        let base = BaseState::<M> {
            p: st.base.p,
            rot: st.base.rot,
            twist: task::<M>(&st.base.twist),
        };

        // Tips.
        let ts = Mc::<P, M, NA>::tick_state(&q, &qd, &base, kind, &cfg);
        assert!(!ts.tick.status.is_fatal(), "{}", ts.tick.status);
        let tips = <P::Arms as ArmSet<M, NA>>::tips(&ts.tick.arms);
        let mut at = 0;
        for (i, tip) in tips.iter().enumerate() {
            let ni = model.arms[i].joints.len();
            let r = reference::tip_on_base(
                model,
                i,
                &st.base,
                &st.q.as_slice()[at..at + ni],
                &st.qd.as_slice()[at..at + ni],
            )
            .expect("reference tip");
            at += ni;
            let rot: Vec<f64> = (0..9).map(|k| r.rot[(k / 3, k % 3)]).collect();
            let e = rel_err(&tip.p, r.pos.as_slice())
                .max(rel_err(tip.rot.as_flattened(), &rot))
                .max(rel_err(
                    tip.twist.as_slice(),
                    task::<M>(r.twist.as_slice()).as_slice(),
                ))
                .max(rel_err(
                    tip.jdqd.as_slice(),
                    task::<M>(r.jdqd.as_slice()).as_slice(),
                ));
            w.tips = w.tips.max(e);
        }

        // Forward dynamics.
        let tau = P::Joints::from_fn(|_| rng.uniform(-20.0, 20.0));
        let f_b = SVector::<f64, M>::from_fn(|_, _| {
            if kind == BaseKind::FreeFlying {
                rng.uniform(-50.0, 50.0)
            } else {
                0.0
            }
        });
        let s = Mc::<P, M, NA>::state(&q, &qd, &base, kind, &cfg);
        let mm = <P::Generalized as GeneralizedMatrices<M, NA>>::assemble(&s);
        let applied = <P::Generalized as GeneralizedMatrices<M, NA>>::Coords::from_fn(|i| {
            if i < M { f_b[i] } else { tau.at(i - M) }
        });
        let (zdd, eps, status) = mm.forward_dynamics(kind, &applied);
        assert!(!status.is_fatal(), "{status}");
        let fb_in: Vec<f64> = if kind == BaseKind::FreeFlying {
            f_b.as_slice().to_vec()
        } else {
            vec![]
        };
        let r = reference::moving_forward_dynamics(
            model,
            kind,
            &st.base,
            st.q.as_slice(),
            st.qd.as_slice(),
            tau.as_flat(),
            &fb_in,
        )
        .expect("reference forward dynamics");
        let zdd = zdd.as_flat();
        w.fd =
            w.fd.max(rel_err(&zdd[M..], r.qdd.as_slice()))
                .max(rel_err(&zdd[..M], r.base_acc.as_slice()))
                .max(rel_err(eps.as_flat(), r.eps.as_slice()));

        // Control (cheap form).
        let tau_p = P::Nu::from_fn(|_| rng.uniform(-2.0, 2.0));
        let tau_f = P::Eps::from_fn(|_| rng.uniform(-5.0, 5.0));
        let base_acc = SVector::<f64, M>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let (c, status) = Mc::<P, M, NA>::control_tick(&ts, &tau_p, &tau_f, &base_acc);
        assert!(!status.is_fatal(), "{status}");
        let acc_in: Vec<f64> = if kind == BaseKind::FreeFlying {
            base_acc.as_slice().to_vec()
        } else {
            vec![]
        };
        // Redundant arms: the commanded null-space rates as rows of the reference's system.
        let mut null = NullRows::default();
        <P::Arms as FloatingArmSet<M, NA>>::for_each_floating(&ts.tick.arms, &mut null);
        let redundant = null.rows.iter().any(|w| w.nrows() > 0);
        let null_rhs: Vec<DVector<f64>> = null
            .wdot_qd
            .iter()
            .map(|(at, wq)| DVector::from_fn(wq.len(), |t, _| tau_p.as_flat()[M + at + t] - wq[t]))
            .collect();
        let (null_rows, null_rhs) = if redundant {
            (null.rows.as_slice(), null_rhs.as_slice())
        } else {
            (&[][..], &[][..])
        };
        let r = reference::moving_control(
            model,
            kind,
            &st.base,
            st.q.as_slice(),
            st.qd.as_slice(),
            &ControlCommand {
                object_acc: &tau_p.as_flat()[..M],
                eps: tau_f.as_flat(),
                base_acc: &acc_in,
                null_rows,
                null_rhs,
            },
        )
        .expect("reference control");
        let f_scale = r.tau.amax().max(1.0);
        let e = rel_err(c.tau.as_flat(), r.tau.as_slice())
            .max((c.f_b - SVector::<f64, M>::from_fn(|i, _| r.f_b[i])).amax() / f_scale)
            .max((c.base_acc - SVector::<f64, M>::from_fn(|i, _| r.base_acc[i])).amax());
        w.control = w.control.max(e);

        // Momentum, as the simulator reports it at its sample.
        if kind != BaseKind::Fixed {
            let mut sim = MovingSimulator::<P, M, NA>::new(q, qd, base, kind, 1e-3);
            sim.projection = None;
            let rep = sim.step(&mut |_, _, _, _, _, _| Status::OK);
            let m = reference::total_momentum(model, &st.base, st.q.as_slice(), st.qd.as_slice())
                .expect("reference momentum");
            let want: Vec<f64> = m.linear.iter().chain(m.angular.iter()).copied().collect();
            w.momentum = w.momentum.max(rel_err(&rep.momentum, &want));
        }
    }
    w
}

fn report(name: &str, w: &Worst) {
    println!(
        "{name}: tips {:.1e}, forward dynamics {:.1e}, control {:.1e}, momentum {:.1e}",
        w.tips, w.fd, w.control, w.momentum
    );
    assert!(w.tips < 1e-9, "{name}: tips {:.3e}", w.tips);
    assert!(w.fd < 1e-9, "{name}: forward dynamics {:.3e}", w.fd);
    assert!(w.control < 1e-9, "{name}: control {:.3e}", w.control);
    assert!(w.momentum < 1e-9, "{name}: momentum {:.3e}", w.momentum);
}

#[test]
fn swain_morris_agrees_with_the_reference() {
    let w = cross_check::<coopdyn_generated::swain_morris::Kernels, 3, 2>(900, 0x5A_11_0F);
    report("swain_morris", &w);
}

#[test]
fn planar_tri_base_agrees_with_the_reference() {
    let w = cross_check::<coopdyn_generated::planar_tri_base::Kernels, 3, 3>(900, 0x5A_3A_0F);
    report("planar_tri_base", &w);
}

#[test]
fn space_ur5_agrees_with_the_reference() {
    let w = cross_check::<coopdyn_generated::space_ur5::Kernels, 6, 2>(600, 0x5A_CE_05);
    report("space_ur5", &w);
}

#[test]
fn space_tri_agrees_with_the_reference() {
    let w = cross_check::<coopdyn_generated::space_tri::Kernels, 6, 3>(300, 0x5A_CE_03);
    report("space_tri", &w);
}

#[test]
fn space_ur5_panda_agrees_with_the_reference() {
    let w = cross_check::<coopdyn_generated::space_ur5_panda::Kernels, 6, 2>(300, 0x5A_7D_02);
    report("space_ur5_panda", &w);
}
