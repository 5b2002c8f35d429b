//! Issue 6 soak run on the GENERATED kernels: 10⁶ ticks of the default pair (ur5_pair) at random
//! closure-consistent states with perturbed commands, and 10⁵ at adversarial states (near
//! singularities, 10³ rad/s velocities, tiny and huge commands, NaN/∞ sprinkled in): no panic,
//! never a non-finite torque, no non-finite input without its flag, no fatal status on a valid
//! state, and zero heap allocations inside the tick loops (counting global allocator).
//!
//! Run in release: `cargo test --release --features all-pairs --test soak` (debug is ~30× slower).
//! Other compiled-in pairs get 10⁵ + 10⁴ ticks.

use coopdyn_runtime::closed_chain::{Config, SafeOutput, Status};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (per thread: the harness and the other tests running in
    /// parallel do not count against a loop).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A tiny allocation-free generator for the per-tick perturbations.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// What a loop saw; filled without allocating.
#[derive(Default, Debug)]
struct Tally {
    ticks: usize,
    fatal: usize,
    flags: [usize; 16],
    /// Violations of the invariants (the first one's index is kept).
    bad: usize,
    first_bad: Option<usize>,
}

impl Tally {
    fn record(&mut self, i: usize, st: Status, tau: &[f64], input_finite: bool) {
        self.ticks += 1;
        for (b, c) in self.flags.iter_mut().enumerate() {
            if st.bits() & (1 << b) != 0 {
                *c += 1;
            }
        }
        self.fatal += st.is_fatal() as usize;
        let ok = tau.iter().all(|x| x.is_finite())
            && (input_finite || st.contains(Status::NON_FINITE_INPUT | Status::FATAL));
        if !ok {
            self.bad += 1;
            self.first_bad.get_or_insert(i);
        }
    }
}

macro_rules! soak {
    ($feature:literal, $pair:ident, $valid:expr, $adversarial:expr) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use super::*;
            use coopdyn_generated::$pair as generated;
            use coopdyn_runtime::closed_chain::{Gains, ObjectReference, TrackingState};
            use coopdyn_tools::reference::{SampleOptions, XorShift64};
            use nalgebra::SVector;

            const N1: usize = generated::arm1::DOF;
            const N2: usize = generated::arm2::DOF;
            const N12: usize = N1 + N2;
            const M: usize = if generated::MODEL.planar { 3 } else { 6 };
            const NR: usize = N12 - M;
            type Cc = generated::ClosedChain;

            fn ring(n: usize) -> Vec<([f64; N12], [f64; N12])> {
                let mut rng = XorShift64::new(0x50A4);
                (0..n)
                    .map(|_| Cc::random_state(&mut rng, &SampleOptions::default()).unwrap())
                    .collect()
            }

            #[test]
            fn valid_states() {
                let states = ring(2000);
                let cfgs = [
                    Config::DEFAULT,
                    Config {
                        damping: 1e-3,
                        saturate_effort: true,
                        ..Config::DEFAULT
                    },
                ];
                let gains = Gains::<M> {
                    kp: SVector::repeat(100.0),
                    kd: SVector::repeat(20.0),
                    k_null: 2.0,
                    ki_eps: SVector::repeat(0.5),
                    eps_integral_limit: 5.0,
                };
                let mut ts = TrackingState::<M>::default();
                let mut rng = Lcg(7);
                let mut tally = Tally::default();
                let mut tau = [0.0; N12];
                let before = allocations();
                for i in 0..$valid {
                    let (q, qd) = &states[i % states.len()];
                    let cfg = &cfgs[(i / 7) % 2];
                    let st = if i % 2 == 0 {
                        let tp = SVector::<f64, NR>::from_fn(|_, _| 5.0 * rng.next());
                        let tf = SVector::<f64, M>::from_fn(|_, _| 20.0 * rng.next());
                        Cc::tick(q, qd, &tp, &tf, cfg, &mut tau)
                    } else {
                        let s = Cc::state(q, qd, cfg);
                        let reference = ObjectReference::<M> {
                            p: core::array::from_fn(|k| s.p_o[k] + 0.01 * rng.next()),
                            rot: core::array::from_fn(|r| {
                                core::array::from_fn(|c| s.rot_o[(r, c)])
                            }),
                            twist: SVector::from_fn(|_, _| 0.1 * rng.next()),
                            accel: SVector::from_fn(|_, _| rng.next()),
                        };
                        let eps = SVector::<f64, M>::from_fn(|_, _| 5.0 * rng.next());
                        let meas = SVector::<f64, M>::from_fn(|_, _| 5.0 * rng.next());
                        Cc::track_tick(
                            q,
                            qd,
                            &reference,
                            &eps,
                            Some(&meas),
                            &gains,
                            1e-3,
                            &mut ts,
                            cfg,
                            &mut tau,
                        )
                    };
                    tally.record(i, st, &tau, true);
                }
                let allocs = allocations() - before;
                assert_eq!(
                    allocs, 0,
                    "{allocs} heap allocations in {} ticks",
                    tally.ticks
                );
                assert_eq!(tally.bad, 0, "{tally:?}");
                assert_eq!(tally.fatal, 0, "valid states must not be fatal: {tally:?}");
                assert_eq!(tally.ticks, $valid);
            }

            /// Adversarial inputs, precomputed (allocation happens here, not in the loop).
            fn adversarial(
                states: &[([f64; N12], [f64; N12])],
            ) -> Vec<([f64; N12], [f64; N12], f64, bool)> {
                let mut rng = XorShift64::new(0xBAD);
                let mut out = Vec::new();
                for (k, (q, qd)) in states.iter().enumerate() {
                    let (mut q, mut qd) = (*q, *qd);
                    let mut command_scale = 1.0;
                    match k % 8 {
                        // Near (or at) the q = 0 singular pose of one arm.
                        0 => q[..N1]
                            .iter_mut()
                            .for_each(|x| *x = 1e-9 * rng.uniform(-1.0, 1.0)),
                        1 => q[N1..].iter_mut().for_each(|x| *x = 0.0),
                        // Huge velocities.
                        2 => qd.iter_mut().for_each(|x| *x = rng.uniform(-1e3, 1e3)),
                        3 => qd.iter_mut().for_each(|x| *x *= 1e3),
                        // Tiny and huge commands.
                        4 => command_scale = 1e-300,
                        5 => command_scale = 1e300,
                        // Random positions (chain open), far beyond the joint limits.
                        6 => q.iter_mut().for_each(|x| *x = rng.uniform(-50.0, 50.0)),
                        _ => {}
                    }
                    // NaN / ∞ sprinkled into every fourth input.
                    let poison = rng.next_u64() % 4 == 0;
                    if poison {
                        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3];
                        let j = (rng.next_u64() as usize) % N12;
                        if k % 2 == 0 { q[j] = bad } else { qd[j] = bad }
                    }
                    out.push((q, qd, command_scale, poison));
                }
                out
            }

            #[test]
            fn adversarial_states() {
                let inputs = adversarial(&ring(400));
                let cfgs = [
                    Config::DEFAULT,
                    Config {
                        damping: 1e-2,
                        closure_fatal: false,
                        ..Config::DEFAULT
                    },
                    Config {
                        saturate_effort: true,
                        safe_output: SafeOutput::HoldLast,
                        ..Config::DEFAULT
                    },
                    Config {
                        cond_threshold: 0.0,
                        closure_fatal: false,
                        damping: 1e-6,
                        saturate_effort: true,
                        ..Config::DEFAULT
                    },
                ];
                let gains = Gains::<M> {
                    kp: SVector::repeat(1e6),
                    kd: SVector::repeat(1e3),
                    k_null: 1e3,
                    ki_eps: SVector::repeat(1e3),
                    eps_integral_limit: 1e6,
                };
                let mut ts = TrackingState::<M>::default();
                let mut rng = Lcg(11);
                let mut tally = Tally::default();
                let mut tau = [0.0; N12];
                let before = allocations();
                for i in 0..$adversarial {
                    let (q, qd, scale, poison) = &inputs[i % inputs.len()];
                    let cfg = &cfgs[(i / inputs.len()) % cfgs.len()];
                    let mut tp = SVector::<f64, NR>::from_fn(|_, _| scale * rng.next());
                    let mut tf = SVector::<f64, M>::from_fn(|_, _| scale * rng.next());
                    // Poisoned commands now and then (the states' poison is in q / q̇).
                    let cmd_bad = i % 37 == 0;
                    if cmd_bad {
                        if i % 2 == 0 {
                            tp[i % M] = f64::NAN
                        } else {
                            tf[i % M] = f64::INFINITY
                        }
                    }
                    let st = if i % 3 == 0 {
                        let reference = ObjectReference::<M> {
                            p: [1e3 * rng.next(), rng.next(), rng.next()],
                            rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                            twist: tf,
                            accel: SVector::from_fn(|k, _| tp[k]),
                        };
                        let eps = SVector::<f64, M>::from_fn(|_, _| scale * rng.next());
                        Cc::track_tick(
                            q,
                            qd,
                            &reference,
                            &eps,
                            Some(&eps),
                            &gains,
                            1e-3,
                            &mut ts,
                            cfg,
                            &mut tau,
                        )
                    } else {
                        Cc::tick(q, qd, &tp, &tf, cfg, &mut tau)
                    };
                    tally.record(i, st, &tau, !(*poison || cmd_bad));
                }
                let allocs = allocations() - before;
                assert_eq!(
                    allocs, 0,
                    "{allocs} heap allocations in {} ticks",
                    tally.ticks
                );
                assert_eq!(tally.bad, 0, "{tally:?}");
                assert_eq!(tally.ticks, $adversarial);
                // The adversarial set really exercised the flags.
                for flag in [
                    Status::NON_FINITE_INPUT,
                    Status::FATAL,
                    Status::DAMPED,
                    Status::CLOSURE_POSITION,
                    Status::CLOSURE_VELOCITY,
                    Status::JOINT_LIMIT,
                    Status::EFFORT_LIMIT,
                ] {
                    let b = flag.bits().trailing_zeros() as usize;
                    assert!(tally.flags[b] > 0, "{flag} never raised: {tally:?}");
                }
                assert!(
                    tally.flags[1] + tally.flags[3] + tally.flags[2] + tally.flags[4] > 0,
                    "{tally:?}"
                );
            }
        }
    };
}

soak!("pair-ur5_pair", ur5_pair, 1_000_000, 100_000);
soak!("pair-planar_pair", planar_pair, 100_000, 10_000);
soak!("pair-dual_panda", dual_panda, 100_000, 10_000);
soak!("pair-ur5_panda", ur5_panda, 100_000, 10_000);
