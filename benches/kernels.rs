//! Criterion benches: every per-arm kernel and the full tick of every compiled-in bundled pair,
//! generated code vs the runtime's generic reference implementation (nalgebra dynamic types,
//! behind the same typed `Arm` interface, see `support`).
//!
//! Inputs vary: a ring of 256 closure-consistent states (`reference::random_closed_state`) is
//! cycled through, and inputs and results pass through `black_box`. Measurement times are short
//! so the whole suite (`cargo bench --features all-pairs`) runs in a few minutes; CI runs it as a
//! smoke test (`cargo bench --features all-pairs --bench kernels -- --test`).
//!
//! Groups are `<pair>/<arm>/<kernel>` and `<pair>/<tick>`, each with `generated` and `reference`.
//! Arm 2 is benched only when its joint count differs from arm 1's.

mod support;

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::dynamic::timing::{PartScratch, TimedPart, call_tick_part};
use coopdyn_runtime::closed_chain::dynamic::{TickInputs, closed_state_ring, tick_inputs};
use coopdyn_runtime::closed_chain::{ClosedChain, PairConsts};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::marker::PhantomData;
use std::time::Duration;
use support::RefArm;

/// States in the input ring.
const RING: usize = 256;
/// Seed of the ring (the `coopdyn bench` CLI uses its own).
const SEED: u64 = 0xBE7C_4001;

/// `b.iter` over the ring, one entry per iteration.
fn cycle<S, T>(b: &mut criterion::Bencher<'_>, ring: &[S], mut f: impl FnMut(&S) -> T) {
    let mut k = 0usize;
    b.iter(|| {
        let s = &ring[k];
        k += 1;
        if k == ring.len() {
            k = 0;
        }
        f(black_box(s))
    });
}

/// One arm's kernels, generated `G` vs reference `R`, on `(q, q̇, q̈)` picked by `get`.
fn arm_benches<G: Arm<N>, R: Arm<N>, const N: usize, S>(
    c: &mut Criterion,
    prefix: &str,
    ring: &[S],
    get: impl Fn(&S) -> (&[f64; N], &[f64; N], &[f64; N]) + Copy,
) {
    macro_rules! kernel {
        ($name:literal, $with_ref:expr, |$q:ident, $qd:ident, $qdd:ident| $call:ident ($($arg:ident),*)) => {{
            let mut g = c.benchmark_group(format!("{prefix}/{}", $name));
            g.bench_function("generated", |b| {
                cycle(b, ring, |s| {
                    #[allow(unused_variables)]
                    let ($q, $qd, $qdd) = get(s);
                    G::$call($($arg),*)
                })
            });
            if $with_ref {
                g.bench_function("reference", |b| {
                    cycle(b, ring, |s| {
                        #[allow(unused_variables)]
                        let ($q, $qd, $qdd) = get(s);
                        R::$call($($arg),*)
                    })
                });
            }
            g.finish();
        }};
    }
    kernel!("tip_pose", true, |q, qd, qdd| tip_pose(q));
    kernel!("jacobian", true, |q, qd, qdd| jacobian(q));
    kernel!("jacobian_dot_qd", true, |q, qd, qdd| jacobian_dot_qd(q, qd));
    // The reference has no J̇ kernel (its stand-in is a finite difference): generated only.
    kernel!("jacobian_dot", false, |q, qd, qdd| jacobian_dot(q, qd));
    kernel!("tip_kinematics", true, |q, qd, qdd| tip_kinematics(q, qd));
    kernel!("mass_matrix", true, |q, qd, qdd| mass_matrix(q));
    kernel!("bias", true, |q, qd, qdd| bias(q, qd));
    kernel!("inverse_dynamics", true, |q, qd, qdd| inverse_dynamics(
        q, qd, qdd
    ));
}

/// The tick forms of closed chain `C` on the ring.
fn tick_benches<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    label: &str,
    form: &str,
    ring: &[TickInputs<N1, N2, N12, M, NR, K1, K2>],
) where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    let part = match form {
        "track_tick" => TimedPart::TrackTick,
        "tick" => TimedPart::Tick,
        _ => TimedPart::PaperTick,
    };
    let mut scratch = PartScratch::default();
    g.bench_function(label, |b| {
        cycle(b, ring, |s| {
            call_tick_part::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(part, s, &mut scratch)
        })
    });
}

/// Every bench of one pair; the sizes come from the pair's `ClosedChain` alias.
fn bench_pair<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
>(
    c: &mut Criterion,
    name: &str,
    _chain: PhantomData<ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>>,
) where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    let states = closed_state_ring(P::MODEL_REF, RING, SEED).expect("closure-consistent states");
    let ring =
        tick_inputs::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(&states).expect("non-fatal ticks");
    arm_benches::<A1, RefArm<P, 0>, N1, _>(c, &format!("{name}/arm1"), &ring, |s| {
        (&s.q1, &s.qd1, &s.qdd1)
    });
    if N2 != N1 {
        arm_benches::<A2, RefArm<P, 1>, N2, _>(c, &format!("{name}/arm2"), &ring, |s| {
            (&s.q2, &s.qd2, &s.qdd2)
        });
    }
    for form in ["track_tick", "tick", "paper_tick"] {
        let mut g = c.benchmark_group(format!("{name}/{form}"));
        tick_benches::<P, A1, A2, N1, N2, N12, M, NR, K1, K2>(&mut g, "generated", form, &ring);
        tick_benches::<P, RefArm<P, 0>, RefArm<P, 1>, N1, N2, N12, M, NR, K1, K2>(
            &mut g,
            "reference",
            form,
            &ring,
        );
        g.finish();
    }
}

macro_rules! pair {
    ($c:expr, $feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        bench_pair(
            $c,
            stringify!($pair),
            PhantomData::<coopdyn_generated::$pair::ClosedChain>,
        );
    };
}

fn benches(c: &mut Criterion) {
    let _ = &c;
    pair!(c, "pair-ur5_pair", ur5_pair);
    pair!(c, "pair-dual_panda", dual_panda);
    pair!(c, "pair-ur5_panda", ur5_panda);
    pair!(c, "pair-planar_pair", planar_pair);
}

criterion_group! {
    name = kernels;
    // No plots: criterion's plotters backend needs system fonts (absent on CI machines).
    config = Criterion::default()
        .without_plots()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(700))
        .sample_size(20);
    targets = benches
}
criterion_main!(kernels);
