//! Issue 6 soak run on the GENERATED kernels: 10⁶ ticks of the default pair (ur5_pair) at random
//! closure-consistent states with perturbed commands, and 10⁵ at adversarial states (near
//! singularities, 10³ rad/s velocities, tiny and huge commands, NaN/∞ sprinkled in): no panic,
//! never a non-finite torque, no non-finite input without its flag, no fatal status on a valid
//! state, and zero heap allocations inside the tick loops (counting global allocator).
//!
//! Run in release: `cargo test --release --features all-pairs --test soak` (debug is ~30× slower).
//! Other compiled-in pairs get 10⁵ + 10⁴ ticks. The loops are generic over the pair (any number of
//! arms); the near-singular adversarial states visit every arm in turn.

#[macro_use]
mod support;

use coopdyn_runtime::closed_chain::{
    ClosedChain, Config, Flat, Gains, ObjectReference, Pair, SafeOutput, Status, TrackingState,
};
use coopdyn_tools::checks::ChainChecks;
use coopdyn_tools::reference::{SampleOptions, XorShift64};
use nalgebra::SVector;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use support::{arm_ranges, task_dim};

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
#[derive(Debug)]
struct Tally {
    ticks: usize,
    fatal: usize,
    /// Ticks with each status bit set (`Status::bits`: chain flags, then the per-arm ones).
    flags: [usize; 64],
    /// Ticks with some arm's Jacobian flagged singular or ill-conditioned.
    arm_flags: usize,
    /// Violations of the invariants (the first one's index is kept).
    bad: usize,
    first_bad: Option<usize>,
}

impl Default for Tally {
    fn default() -> Self {
        Tally {
            ticks: 0,
            fatal: 0,
            flags: [0; 64],
            arm_flags: 0,
            bad: 0,
            first_bad: None,
        }
    }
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
        self.arm_flags += (st.any_arm_singular() || st.any_arm_ill_conditioned()) as usize;
        let ok = tau.iter().all(|x| x.is_finite())
            && (input_finite || st.contains(Status::NON_FINITE_INPUT | Status::FATAL));
        if !ok {
            self.bad += 1;
            self.first_bad.get_or_insert(i);
        }
    }
}

type Cc<P, const M: usize, const NA: usize> = ClosedChain<P, M, NA>;

/// Ticks of the two loops: the default pair (ur5_pair) gets 10⁶ + 10⁵, the others 10⁵ + 10⁴.
fn ticks(name: &str) -> (usize, usize) {
    if name == "ur5_pair" {
        (1_000_000, 100_000)
    } else {
        (100_000, 10_000)
    }
}

fn ring<P: Pair<M, NA>, const M: usize, const NA: usize>(n: usize) -> Vec<(P::Joints, P::Joints)> {
    let mut rng = XorShift64::new(0x50A4);
    (0..n)
        .map(|_| Cc::<P, M, NA>::random_state(&mut rng, &SampleOptions::default()).unwrap())
        .collect()
}

fn valid_states<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let (valid, _) = ticks(P::MODEL.name);
    let states = ring::<P, M, NA>(2000);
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
    let mut ts = TrackingState::<P::Eps>::default();
    let mut rng = Lcg(7);
    let mut tally = Tally::default();
    let mut tau = P::Joints::ZERO;
    let before = allocations();
    for i in 0..valid {
        let (q, qd) = &states[i % states.len()];
        let cfg = &cfgs[(i / 7) % 2];
        let st = if i % 2 == 0 {
            let tp = P::Nu::from_fn(|_| 5.0 * rng.next());
            let tf = P::Eps::from_fn(|_| 20.0 * rng.next());
            Cc::<P, M, NA>::tick(q, qd, &tp, &tf, cfg, &mut tau)
        } else {
            let s = Cc::<P, M, NA>::state(q, qd, cfg);
            let reference = ObjectReference::<M> {
                p: core::array::from_fn(|k| s.p_o[k] + 0.01 * rng.next()),
                rot: core::array::from_fn(|r| core::array::from_fn(|c| s.rot_o[(r, c)])),
                twist: SVector::from_fn(|_, _| 0.1 * rng.next()),
                accel: SVector::from_fn(|_, _| rng.next()),
            };
            let eps = P::Eps::from_fn(|_| 5.0 * rng.next());
            let meas = P::Eps::from_fn(|_| 5.0 * rng.next());
            Cc::<P, M, NA>::track_tick(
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
        tally.record(i, st, tau.as_flat(), true);
    }
    let allocs = allocations() - before;
    assert_eq!(
        allocs, 0,
        "{allocs} heap allocations in {} ticks",
        tally.ticks
    );
    assert_eq!(tally.bad, 0, "{tally:?}");
    assert_eq!(tally.fatal, 0, "valid states must not be fatal: {tally:?}");
    assert_eq!(tally.ticks, valid);
}

/// Adversarial inputs, precomputed (allocation happens here, not in the loop).
fn adversarial<P: Pair<M, NA>, const M: usize, const NA: usize>(
    states: &[(P::Joints, P::Joints)],
) -> Vec<(P::Joints, P::Joints, f64, bool)> {
    let mut rng = XorShift64::new(0xBAD);
    let arms = arm_ranges(&P::MODEL);
    let n = <P::Joints as Flat>::LEN;
    let mut out = Vec::new();
    for (k, (q, qd)) in states.iter().enumerate() {
        let (mut q, mut qd) = (*q, *qd);
        let (qm, qdm) = (q.as_flat_mut(), qd.as_flat_mut());
        let mut command_scale = 1.0;
        // The arm made (nearly) singular: arms 1 and 2 of a two-arm pair, every arm in turn
        // beyond.
        let arm = |j: usize| arms[(2 * (k / 8) + j) % NA].clone();
        match k % 8 {
            // Near (or at) the q = 0 singular pose of one arm.
            0 => qm[arm(0)]
                .iter_mut()
                .for_each(|x| *x = 1e-9 * rng.uniform(-1.0, 1.0)),
            1 => qm[arm(1)].iter_mut().for_each(|x| *x = 0.0),
            // Huge velocities.
            2 => qdm.iter_mut().for_each(|x| *x = rng.uniform(-1e3, 1e3)),
            3 => qdm.iter_mut().for_each(|x| *x *= 1e3),
            // Tiny and huge commands.
            4 => command_scale = 1e-300,
            5 => command_scale = 1e300,
            // Random positions (chain open), far beyond the joint limits.
            6 => qm.iter_mut().for_each(|x| *x = rng.uniform(-50.0, 50.0)),
            _ => {}
        }
        // NaN / ∞ sprinkled into every fourth input.
        let poison = rng.next_u64().is_multiple_of(4);
        if poison {
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3];
            let j = (rng.next_u64() as usize) % n;
            if k % 2 == 0 {
                qm[j] = bad
            } else {
                qdm[j] = bad
            }
        }
        out.push((q, qd, command_scale, poison));
    }
    out
}

fn adversarial_states<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    let (_, adversarial_ticks) = ticks(P::MODEL.name);
    let inputs = adversarial::<P, M, NA>(&ring::<P, M, NA>(400));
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
    let mut ts = TrackingState::<P::Eps>::default();
    let mut rng = Lcg(11);
    let mut tally = Tally::default();
    let mut tau = P::Joints::ZERO;
    let before = allocations();
    for i in 0..adversarial_ticks {
        let (q, qd, scale, poison) = &inputs[i % inputs.len()];
        let cfg = &cfgs[(i / inputs.len()) % cfgs.len()];
        let mut tp = P::Nu::from_fn(|_| scale * rng.next());
        let mut tf = P::Eps::from_fn(|_| scale * rng.next());
        // Poisoned commands now and then (the states' poison is in q / q̇).
        let cmd_bad = i % 37 == 0;
        if cmd_bad {
            if i % 2 == 0 {
                tp.as_flat_mut()[i % M] = f64::NAN
            } else {
                tf.as_flat_mut()[i % M] = f64::INFINITY
            }
        }
        let st = if i % 3 == 0 {
            let reference = ObjectReference::<M> {
                p: [1e3 * rng.next(), rng.next(), rng.next()],
                rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                twist: SVector::from_fn(|k, _| tf.at(k)),
                accel: SVector::from_fn(|k, _| tp.at(k)),
            };
            let eps = P::Eps::from_fn(|_| scale * rng.next());
            Cc::<P, M, NA>::track_tick(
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
            Cc::<P, M, NA>::tick(q, qd, &tp, &tf, cfg, &mut tau)
        };
        tally.record(i, st, tau.as_flat(), !(*poison || cmd_bad));
    }
    let allocs = allocations() - before;
    assert_eq!(
        allocs, 0,
        "{allocs} heap allocations in {} ticks",
        tally.ticks
    );
    assert_eq!(tally.bad, 0, "{tally:?}");
    assert_eq!(tally.ticks, adversarial_ticks);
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
    assert!(tally.arm_flags > 0, "{tally:?}");
    // Every arm's conditioning flags were raised (each is made singular in turn).
    for arm in 0..NA {
        let flags = Status::arm_singular(arm) | Status::arm_ill_conditioned(arm);
        let raised = (0..64)
            .filter(|&b| flags.bits() & (1 << b) != 0)
            .map(|b| tally.flags[b])
            .sum::<usize>();
        assert!(raised > 0, "arm {} never flagged: {tally:?}", arm + 1);
    }
}

macro_rules! soak {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        mod $pair {
            use coopdyn_generated::$pair as g;
            type P = g::Kernels;
            const M: usize = super::task_dim(&g::MODEL);
            const NA: usize = g::DOFS.len();

            #[test]
            fn valid_states() {
                super::valid_states::<P, M, NA>();
            }

            #[test]
            fn adversarial_states() {
                super::adversarial_states::<P, M, NA>();
            }
        }
    };
}

bundled_pairs!(soak);
