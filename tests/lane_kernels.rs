//! The two-lane kernels the tick runs for arms that share a chain (`Arm::tip_kinematics_x2`,
//! `Arm::inverse_dynamics_x2` on the chain's generated `_x2` kernels) against the scalar kernels
//! of each arm, bit for bit on the same sines and cosines, on 1000 random states of every pair of
//! arms the generated pair groups (finite, large and non-finite joint values among them); for arms
//! of different chains that share their dynamics from the first joint on (`Arm::DYNAMICS`, the
//! generated `dynamicsK` kernel), the lanes' inverse dynamics against each arm's scalar kernel to
//! rounding (the same torques in a different order of operations); the lanes' sines and cosines
//! against the scalar `Arm::trig` (libm) to one ulp of 1, the same non-finite values where those
//! are; and the grouped visit
//! (`Pair::for_each_arm`, `for_each_arm_mut`) reaches every arm exactly once, at its place, with
//! the expected arms paired.
//!
//! Run with `cargo test --release --features all-pairs --test lane_kernels`.

#[macro_use]
mod support;

use coopdyn_runtime::arm::{Arm, TipKinematics, Trig};
use coopdyn_runtime::closed_chain::{
    ArmAt, ArmSet, ArmState, ArmVisitor, ArmVisitorMut, KernelVisitor, Pair, TickState,
};
use coopdyn_runtime::lanes;
use coopdyn_tools::reference::closure::XorShift64;
use support::{random_q, random_vec, task_dim};

const STATES: usize = 1000;

/// Every entry's bits (so `-0.0 ≠ 0.0`), every NaN as one: the compiler may swap the operands of
/// a commutative operation, which changes which NaN an operation on two NaNs returns.
fn bits(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

fn tip_bits<const N: usize>(t: &Trig<N>, k: &TipKinematics<N>) -> Vec<u64> {
    let mut v: Vec<f64> = t.sin.iter().chain(&t.cos).copied().collect();
    v.extend(k.p);
    v.extend(k.rot.iter().flatten());
    v.extend(k.jacobian.iter().flatten());
    v.extend(k.jacobian_dot_qd);
    v.iter().map(|&x| bits(x)).collect()
}

/// Random inputs of arm `A`: mostly inside its limits, every 50th state far outside them, every
/// 97th with a NaN or infinite joint.
fn inputs<A: Arm<N>, const N: usize>(rng: &mut XorShift64, i: usize) -> [[f64; N]; 3] {
    let mut q: [f64; N] = random_q(&A::MODEL, rng).try_into().unwrap();
    let qd: [f64; N] = random_vec(N, 2.0, rng).try_into().unwrap();
    let qdd: [f64; N] = random_vec(N, 5.0, rng).try_into().unwrap();
    if i % 50 == 7 {
        q = q.map(|x| x * 1e4);
    }
    if i % 97 == 11 {
        q[i % N] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][i % 3];
    }
    [q, qd, qdd]
}

/// `|x − y|` against the scale of `y` (NaN where exactly one is NaN).
fn relative(x: f64, y: f64, scale: f64) -> f64 {
    if x.is_nan() && y.is_nan() || x == y {
        0.0
    } else {
        (x - y).abs() / scale
    }
}

/// The lanes of arms `A` and `B` against their scalar kernels; panics on the first difference
/// (beyond rounding for shared root dynamics). Returns the largest relative difference of the
/// root dynamics' torques (0 for arms of one chain).
fn check_lanes<A: Arm<N>, B: Arm<N>, const N: usize>(label: &str, seed: u64) -> f64 {
    let chain = lanes::same_chain::<A, B, N>();
    assert!(
        chain || lanes::same_dynamics::<A, B, N>(),
        "{label}: the pair groups two arms that share neither chain nor dynamics"
    );
    let mut rng = XorShift64::new(seed);
    let mut worst = 0.0f64;
    for i in 0..STATES {
        let [qa, qda, qdda] = inputs::<A, N>(&mut rng, i);
        let [qb, qdb, qddb] = inputs::<B, N>(&mut rng, i + 1);
        let lane = A::tip_kinematics_x2::<B>([&qa, &qb], [&qda, &qdb]);
        let libm = [A::trig(&qa), B::trig(&qb)];
        // The scalar kernels on the lanes' trigonometry.
        let scalar_kin = [
            A::tip_kinematics_trig(&qa, &lane[0].0, &qda),
            B::tip_kinematics_trig(&qb, &lane[1].0, &qdb),
        ];
        for l in 0..2 {
            assert_eq!(
                tip_bits(&lane[l].0, &lane[l].1),
                tip_bits(&lane[l].0, &scalar_kin[l]),
                "{label}: tip_kinematics_x2 lane {l} differs at state {i}"
            );
            let (t, r) = (&lane[l].0, &libm[l]);
            for (x, y) in t.sin.iter().chain(&t.cos).zip(r.sin.iter().chain(&r.cos)) {
                let close = (x - y).abs() <= f64::EPSILON || (x.is_nan() && y.is_nan());
                assert!(
                    close,
                    "{label}: lane {l} trigonometry {x} vs libm {y} at state {i}"
                );
            }
        }
        let (ta, tb) = (&lane[0].0, &lane[1].0);
        let tau = A::inverse_dynamics_x2::<B>([&qa, &qb], [ta, tb], [&qda, &qdb], [&qdda, &qddb]);
        let scalar = [
            A::inverse_dynamics_trig(&qa, ta, &qda, &qdda),
            B::inverse_dynamics_trig(&qb, tb, &qdb, &qddb),
        ];
        for l in 0..2 {
            if chain {
                let (x, y): (Vec<u64>, Vec<u64>) = (
                    tau[l].iter().map(|&v| bits(v)).collect(),
                    scalar[l].iter().map(|&v| bits(v)).collect(),
                );
                assert_eq!(
                    x, y,
                    "{label}: inverse_dynamics_x2 lane {l} differs at state {i}"
                );
                continue;
            }
            // The same torques to rounding: relative to the largest torque of the arm (≥ 1 N·m).
            let scale = scalar[l].iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for (x, y) in tau[l].iter().zip(&scalar[l]) {
                let e = relative(*x, *y, scale);
                assert!(
                    e <= 1e-14,
                    "{label}: inverse_dynamics_x2 lane {l}: {x} vs {y} at state {i}"
                );
                worst = worst.max(e);
            }
        }
    }
    worst
}

/// Records the grouped visit and checks every pair it makes.
struct Visits {
    pair: &'static str,
    seen: Vec<ArmAt>,
    pairs: Vec<[usize; 2]>,
}

impl Visits {
    fn pair_of<A: Arm<N>, B: Arm<N>, const N: usize>(&mut self, at: [ArmAt; 2]) {
        self.seen.extend(at);
        self.pairs.push(at.map(|a| a.index));
        let label = format!(
            "{} arms {} and {}",
            self.pair,
            at[0].index + 1,
            at[1].index + 1
        );
        let worst = check_lanes::<A, B, N>(&label, 0x1a9e_0000 + at[0].index as u64);
        if worst > 0.0 {
            println!("{label}: shared root dynamics within {worst:.1e} of the scalar torques");
        }
    }
}

impl<const M: usize> ArmVisitor<M> for Visits {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt, _: &ArmState<N, M, K>) {
        self.seen.push(at);
    }
    fn arm_pair<A: Arm<N>, B: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: [ArmAt; 2],
        _: &ArmState<N, M, K>,
        _: &ArmState<N, M, K>,
    ) {
        self.pair_of::<A, B, N>(at);
    }
}

impl<const M: usize> ArmVisitorMut<M> for Visits {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        _: &mut ArmState<N, M, K>,
    ) {
        self.seen.push(at);
    }
    fn arm_pair<A: Arm<N>, B: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: [ArmAt; 2],
        _: &mut ArmState<N, M, K>,
        _: &mut ArmState<N, M, K>,
    ) {
        self.pair_of::<A, B, N>(at);
    }
}

/// Every arm's place, from the one-at-a-time visit of the arm set.
struct Places(Vec<ArmAt>);

impl<const M: usize> KernelVisitor<M> for Places {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt) {
        self.0.push(at);
    }
}

fn check_pair<P: Pair<M, NA>, const M: usize, const NA: usize>(expected: &[[usize; 2]]) {
    let mut places = Places(Vec::new());
    <P::Arms as ArmSet<M, NA>>::for_each_kernel(&mut places);
    let mut ts = TickState::<P, M, NA>::EMPTY;
    let mut shared = Visits {
        pair: P::MODEL.name,
        seen: Vec::new(),
        pairs: Vec::new(),
    };
    P::for_each_arm(&ts.arms, &mut shared);
    let mut unique = Visits {
        pair: P::MODEL.name,
        seen: Vec::new(),
        pairs: Vec::new(),
    };
    P::for_each_arm_mut(&mut ts.arms, &mut unique);
    for v in [&mut shared, &mut unique] {
        v.seen.sort_by_key(|a| a.index);
        assert_eq!(v.seen, places.0, "{}: the grouped visit's arms", v.pair);
        assert_eq!(v.pairs, expected, "{}: the arms run in lanes", v.pair);
    }
}

macro_rules! pair {
    ($feature:literal, $pair:ident, $expected:expr) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            check_pair::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>(&$expected);
        }
    };
}

// The arms that share a chain module ("used by" in each pair's chain doc), or (dual_panda) the
// dynamics of a `dynamicsK` module: each arm with the next one of its group not yet paired.
pair!("pair-ur5_pair", ur5_pair, [[0, 1]]);
pair!("pair-planar_pair", planar_pair, [[0, 1]]);
pair!("pair-dual_panda", dual_panda, [[0, 1]]);
pair!("pair-ur5_panda", ur5_panda, []);
pair!("pair-tri_ur5", tri_ur5, [[0, 1]]);
pair!("pair-quad_mixed", quad_mixed, [[0, 2], [1, 3]]);
pair!("pair-swain_morris", swain_morris, [[0, 1]]);
pair!("pair-space_ur5", space_ur5, [[0, 1]]);
pair!("pair-space_tri", space_tri, [[0, 1]]);
pair!("pair-planar_tri_base", planar_tri_base, [[0, 1]]);
pair!("pair-space_ur5_panda", space_ur5_panda, []);
