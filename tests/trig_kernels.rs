//! The kernels the tick calls (`Arm<N>`'s `_trig` variants, which take the joints' sines and
//! cosines from one `joint_trig`) against the plain kernels that `arm_kernels.rs` checks against
//! the reference implementation, on 1000 random states of every arm of every compiled-in pair
//! (also the tip pose of `tip_kinematics_trig` and `joint_trig` against `sin`/`cos`); the
//! generated full `J̇` against central differences of `J` along `q̇` and against `J̇ q̇`; and the
//! runtime's `J̇` from `J`'s columns (`arm::jacobian_rate`, what the tick of a redundant arm uses
//! for the null-space rate) against the generated `J̇`, as a matrix and times a random vector.
//!
//! Run with `cargo test --release --features all-pairs --test trig_kernels`.

#[macro_use]
mod support;

use coopdyn_runtime::arm::{Arm, jacobian_rate};
use coopdyn_runtime::closed_chain::{ArmAt, ArmSet, KernelVisitor, Pair};
use coopdyn_runtime::model::JointKind;
use coopdyn_tools::reference::closure::XorShift64;
use support::{random_q, random_vec, rel_err, task_dim};

const STATES: usize = 1000;
/// The `_trig` kernels run the same expressions as the plain ones (only the sines and cosines
/// come from outside), so they agree to rounding.
const SAME: f64 = 1e-13;
/// `J̇` from the Lie brackets of `J`'s columns is a different computation from the generated
/// symbolic derivative; both are exact, so they differ by rounding only (observed ≲ 1e-15).
const BRACKET: f64 = 1e-12;

fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn check_arm<A: Arm<N>, const N: usize>(label: &str, seed: u64) {
    let mut rng = XorShift64::new(seed);
    let (mut worst_same, mut worst_fd, mut worst_jdqd) = (0.0f64, 0.0f64, 0.0f64);
    let mut worst_bracket = 0.0f64;
    for _ in 0..STATES {
        let q: [f64; N] = random_q(&A::MODEL, &mut rng).try_into().unwrap();
        let qd: [f64; N] = random_vec(N, 2.0, &mut rng).try_into().unwrap();
        let qdd: [f64; N] = random_vec(N, 5.0, &mut rng).try_into().unwrap();
        let t = A::trig(&q);
        let tk = A::tip_kinematics(&q, &qd);
        let jdot = A::jacobian_dot(&q, &qd);
        let tkt = A::tip_kinematics_trig(&q, &t, &qd);
        // The joints' trigonometry itself (prismatic entries are unused by the kernels).
        let revolute = |i: &usize| A::MODEL.joints[*i].kind == JointKind::Revolute;
        let trig_of: Vec<f64> = (0..N)
            .filter(revolute)
            .flat_map(|i| [q[i].sin(), q[i].cos()])
            .collect();
        let trig_kernel: Vec<f64> = (0..N)
            .filter(revolute)
            .flat_map(|i| [t.sin[i], t.cos[i]])
            .collect();
        let pairs: [(Vec<f64>, Vec<f64>); 8] = [
            (trig_kernel, trig_of),
            (tkt.p.to_vec(), tk.p.to_vec()),
            (flat(&tkt.rot), flat(&tk.rot)),
            (flat(&tkt.jacobian), flat(&tk.jacobian)),
            (tkt.jacobian_dot_qd.to_vec(), tk.jacobian_dot_qd.to_vec()),
            (
                flat(&A::mass_matrix_trig(&q, &t)),
                flat(&A::mass_matrix(&q)),
            ),
            (
                A::bias_trig(&q, &t, &qd).to_vec(),
                A::bias(&q, &qd).to_vec(),
            ),
            (
                A::inverse_dynamics_trig(&q, &t, &qd, &qdd).to_vec(),
                A::inverse_dynamics(&q, &qd, &qdd).to_vec(),
            ),
        ];
        for (a, b) in &pairs {
            worst_same = worst_same.max(rel_err(a, b));
        }
        // The runtime's J̇ from the columns of J (the tick's J̇ n for the null-space rate).
        let x: [f64; N] = random_vec(N, 1.0, &mut rng).try_into().unwrap();
        let bracket = jacobian_rate::jacobian_dot(&tk.jacobian, &qd);
        worst_bracket = worst_bracket.max(rel_err(&flat(&bracket), &flat(&jdot)));
        let jdot_x: Vec<f64> = jdot
            .iter()
            .map(|row| row.iter().zip(&x).map(|(a, b)| a * b).sum())
            .collect();
        let bracket_x = jacobian_rate::jacobian_dot_times(&tk.jacobian, &qd, &x);
        worst_bracket = worst_bracket.max(rel_err(&bracket_x, &jdot_x));
        // J̇ = dJ/dt along q̇ (central differences), and J̇ q̇ is the classical bias acceleration.
        let h = 1e-5;
        let shifted = |s: f64| -> [f64; N] { core::array::from_fn(|i| q[i] + s * h * qd[i]) };
        let (jp, jm) = (A::jacobian(&shifted(1.0)), A::jacobian(&shifted(-1.0)));
        let fd: Vec<f64> = flat(&jp)
            .iter()
            .zip(flat(&jm))
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect();
        worst_fd = worst_fd.max(rel_err(&flat(&jdot), &fd));
        let jdot_qd: Vec<f64> = jdot
            .iter()
            .map(|row| row.iter().zip(&qd).map(|(a, b)| a * b).sum())
            .collect();
        worst_jdqd = worst_jdqd.max(rel_err(&jdot_qd, &tk.jacobian_dot_qd));
    }
    assert!(worst_same <= SAME, "{label}: _trig vs plain {worst_same:e}");
    assert!(
        worst_bracket <= BRACKET,
        "{label}: J̇ from J's columns vs jacobian_dot {worst_bracket:e}"
    );
    assert!(
        worst_fd <= 1e-8,
        "{label}: J̇ vs central differences {worst_fd:e}"
    );
    assert!(
        worst_jdqd <= 1e-13,
        "{label}: J̇ q̇ vs jacobian_dot_qd {worst_jdqd:e}"
    );
}

/// [`check_arm`] on every arm of the pair, arm `i` (0-based) with seed `0x7216_0001 + i`.
struct CheckArms {
    pair: &'static str,
}

impl<const M: usize> KernelVisitor<M> for CheckArms {
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt) {
        check_arm::<A, N>(
            &format!("{} arm {}", self.pair, at.index + 1),
            0x7216_0001 + at.index as u64,
        );
    }
}

fn check_pair<P: Pair<M, NA>, const M: usize, const NA: usize>() {
    <P::Arms as ArmSet<M, NA>>::for_each_kernel(&mut CheckArms {
        pair: P::MODEL.name,
    });
}

macro_rules! pair {
    ($feature:literal, $pair:ident) => {
        #[cfg(feature = $feature)]
        #[test]
        fn $pair() {
            use coopdyn_generated::$pair as g;
            check_pair::<g::Kernels, { task_dim(&g::MODEL) }, { g::DOFS.len() }>();
        }
    };
}

bundled_pairs!(pair);
