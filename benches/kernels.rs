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
//! An arm is benched only when its joint count differs from every earlier arm's (arm 2 of a
//! two-arm pair only when it differs from arm 1's).

mod support;

use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::{ArmAt, ArmSet, KernelVisitor, Pair};
use coopdyn_tools::registry::timing::{PartScratch, arm_inputs, call_tick_part};
use coopdyn_tools::registry::{TickInputs, TimedPart, closed_state_ring, tick_inputs};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use support::{RefArm, RefArms, RefPair};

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

/// The tick forms of pair `P` on the ring.
fn tick_benches<P: Pair<M, NA>, const M: usize, const NA: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    label: &str,
    form: &str,
    ring: &[TickInputs<P, M, NA>],
) {
    let part = match form {
        "track_tick" => TimedPart::TrackTick,
        "tick" => TimedPart::Tick,
        _ => TimedPart::PaperTick,
    };
    let mut scratch = PartScratch::default();
    g.bench_function(label, |b| {
        cycle(b, ring, |s| {
            call_tick_part::<P, M, NA>(part, s, &mut scratch)
        })
    });
}

/// [`arm_benches`] for every arm of pair `P` whose joint count no earlier arm has, generated vs
/// its [`RefArm`], on the arm's joints of the ring.
struct ArmBenches<'a, 'c, P: Pair<M, NA>, const M: usize, const NA: usize> {
    c: &'c mut Criterion,
    name: &'a str,
    ring: &'a [TickInputs<P, M, NA>],
    seen: Vec<usize>,
}

impl<P: Pair<M, NA>, const M: usize, const NA: usize> KernelVisitor<M>
    for ArmBenches<'_, '_, P, M, NA>
{
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt) {
        if self.seen.contains(&N) {
            return;
        }
        self.seen.push(N);
        let ring = arm_inputs::<P, M, NA, N>(self.ring, at);
        arm_benches::<A, RefArm<P, A, M, NA>, N, _>(
            self.c,
            &format!("{}/arm{}", self.name, at.index + 1),
            &ring,
            |(q, qd, qdd)| (q, qd, qdd),
        );
    }
}

/// Every bench of pair `P`: its arms' kernels and its tick forms, generated and on the reference
/// arms ([`RefPair`]).
fn bench_pair<P: Pair<M, NA>, const M: usize, const NA: usize>(c: &mut Criterion, name: &str)
where
    P::Arms: RefArms<P, M, NA>,
{
    let states = closed_state_ring(P::MODEL_REF, RING, SEED).expect("closure-consistent states");
    let ring = tick_inputs::<P, M, NA>(&states).expect("non-fatal ticks");
    // The same inputs (up to the rounding of the reference kernels in the derived fields).
    let ref_ring = tick_inputs::<RefPair<P, M, NA>, M, NA>(&states).expect("non-fatal ticks");
    <P::Arms as ArmSet<M, NA>>::for_each_kernel(&mut ArmBenches {
        c,
        name,
        ring: &ring,
        seen: Vec::new(),
    });
    for form in ["track_tick", "tick", "paper_tick"] {
        let mut g = c.benchmark_group(format!("{name}/{form}"));
        tick_benches::<P, M, NA>(&mut g, "generated", form, &ring);
        tick_benches::<RefPair<P, M, NA>, M, NA>(&mut g, "reference", form, &ref_ring);
        g.finish();
    }
}

/// The bench of every bundled pair compiled in (a newly bundled pair: one line).
macro_rules! pair {
    ($c:expr, $feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        {
            use coopdyn_generated::$pair as g;
            bench_pair::<g::Kernels, { if g::MODEL.planar { 3 } else { 6 } }, { g::DOFS.len() }>(
                $c,
                stringify!($pair),
            );
        }
    };
}

fn benches(c: &mut Criterion) {
    let _ = &c;
    pair!(c, "pair-ur5_pair", ur5_pair);
    pair!(c, "pair-dual_panda", dual_panda);
    pair!(c, "pair-ur5_panda", ur5_panda);
    pair!(c, "pair-planar_pair", planar_pair);
    pair!(c, "pair-tri_ur5", tri_ur5);
    pair!(c, "pair-quad_mixed", quad_mixed);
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
