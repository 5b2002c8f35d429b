//! Bench support: the runtime's generic reference implementation (`coopdyn_tools::reference`,
//! nalgebra dynamic types) behind the typed [`Arm`] interface, so the same generic closed-chain
//! layer can be instantiated with reference kernels ([`RefPair`]) and timed against the generated
//! ones.

use coopdyn_runtime::arm::{Arm, TipKinematics};
use coopdyn_runtime::closed_chain::{
    ArmSet, Member, ObjectKinematics, ObjectWrenches, Pair, TipStates,
};
use coopdyn_runtime::model::{ArmModel, PairModel};
use coopdyn_tools::reference;
use nalgebra::{DMatrix, SVector};
use std::marker::PhantomData;

/// The arm of the generated kernels `A` (arm of pair `P`, task dimension `M`, `NA` arms), computed
/// by the reference implementation from `A`'s model on every call.
pub struct RefArm<P, A, const M: usize, const NA: usize>(PhantomData<(P, A)>);

fn rows<const R: usize, const C: usize>(m: &DMatrix<f64>) -> [[f64; C]; R] {
    core::array::from_fn(|r| core::array::from_fn(|c| m.get((r, c)).copied().unwrap_or(f64::NAN)))
}

fn vector<const N: usize>(v: &[f64]) -> [f64; N] {
    core::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN))
}

impl<P: Pair<M, NA>, A: Arm<N>, const M: usize, const NA: usize, const N: usize> Arm<N>
    for RefArm<P, A, M, NA>
{
    const MODEL: ArmModel = A::MODEL;

    fn tip_pose(q: &[f64; N]) -> ([f64; 3], [[f64; 3]; 3]) {
        match reference::tip_pose(&A::MODEL, q) {
            Ok((p, r)) => (
                [p[0], p[1], p[2]],
                core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)])),
            ),
            Err(_) => ([f64::NAN; 3], [[f64::NAN; 3]; 3]),
        }
    }

    fn jacobian(q: &[f64; N]) -> [[f64; N]; 6] {
        match reference::jacobian(&A::MODEL, q) {
            Ok(j) => rows(&j),
            Err(_) => [[f64::NAN; N]; 6],
        }
    }

    /// The reference has no `J̇`: central difference of `J` along `q̇` (step 1e-6; the Jacobian
    /// is smooth, so the error is ~1e-12 relative — fine for timing, not for tests).
    fn jacobian_dot(q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; 6] {
        let h = 1e-6;
        let qp: [f64; N] = core::array::from_fn(|i| q[i] + h * qd[i]);
        let qm: [f64; N] = core::array::from_fn(|i| q[i] - h * qd[i]);
        let (jp, jm) = (Self::jacobian(&qp), Self::jacobian(&qm));
        core::array::from_fn(|r| core::array::from_fn(|c| (jp[r][c] - jm[r][c]) / (2.0 * h)))
    }

    fn jacobian_dot_qd(q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
        match reference::jacobian_dot_qd(&A::MODEL, q, qd) {
            Ok(v) => vector(v.as_slice()),
            Err(_) => [f64::NAN; 6],
        }
    }

    fn mass_matrix(q: &[f64; N]) -> [[f64; N]; N] {
        match reference::crba(&A::MODEL, q) {
            Ok(d) => rows(&d),
            Err(_) => [[f64::NAN; N]; N],
        }
    }

    fn bias(q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        match reference::bias(&A::MODEL, &P::MODEL.gravity, q, qd) {
            Ok(v) => vector(v.as_slice()),
            Err(_) => [f64::NAN; N],
        }
    }

    fn inverse_dynamics(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        match reference::rnea(&A::MODEL, &P::MODEL.gravity, q, qd, qdd) {
            Ok(v) => vector(v.as_slice()),
            Err(_) => [f64::NAN; N],
        }
    }

    fn tip_kinematics(q: &[f64; N], qd: &[f64; N]) -> TipKinematics<N> {
        let (p, rot) = Self::tip_pose(q);
        TipKinematics {
            p,
            rot,
            jacobian: Self::jacobian(q),
            jacobian_dot_qd: Self::jacobian_dot_qd(q, qd),
        }
    }
}

/// The arm set of pair `P` with every arm replaced by its [`RefArm`] (same sizes).
pub trait RefArms<P, const M: usize, const NA: usize> {
    /// The tuple of reference members.
    type Out: ArmSet<M, NA>;
}

macro_rules! ref_arms {
    ($na:literal: $($a:ident $n:ident $k:ident),+) => {
        impl<P: Pair<M, $na>, const M: usize, $($a: Arm<$n>, const $n: usize, const $k: usize),+>
            RefArms<P, M, $na> for ($(Member<$a, $n, $k>,)+)
        {
            type Out = ($(Member<RefArm<P, $a, M, $na>, $n, $k>,)+);
        }
    };
}

ref_arms!(2: A1 N1 K1, A2 N2 K2);
ref_arms!(3: A1 N1 K1, A2 N2 K2, A3 N3 K3);
ref_arms!(4: A1 N1 K1, A2 N2 K2, A3 N3 K3, A4 N4 K4);
ref_arms!(5: A1 N1 K1, A2 N2 K2, A3 N3 K3, A4 N4 K4, A5 N5 K5);
ref_arms!(6: A1 N1 K1, A2 N2 K2, A3 N3 K3, A4 N4 K4, A5 N5 K5, A6 N6 K6);

/// Pair `P` with reference arms ([`RefArms`]): its model, sizes and (emitted) object kernels, so
/// the closed-chain layer on it differs from `P`'s only in the per-arm kernels.
pub struct RefPair<P, const M: usize, const NA: usize>(PhantomData<P>);

impl<P: Pair<M, NA>, const M: usize, const NA: usize> Pair<M, NA> for RefPair<P, M, NA>
where
    P::Arms: RefArms<P, M, NA>,
{
    const MODEL: PairModel = P::MODEL;
    type Arms = <P::Arms as RefArms<P, M, NA>>::Out;
    type Joints = P::Joints;
    type Nu = P::Nu;
    type Eps = P::Eps;
    type Matrices = P::Matrices;

    fn object_kinematics(tips: &TipStates<'_, M, NA>) -> ObjectKinematics<M, NA> {
        P::object_kinematics(tips)
    }

    fn object_wrenches(
        k: &ObjectKinematics<M, NA>,
        xdd: &SVector<f64, M>,
        eps: &[f64],
        jdqd: [&SVector<f64, M>; NA],
    ) -> ObjectWrenches<M, NA> {
        P::object_wrenches(k, xdd, eps, jdqd)
    }
}
