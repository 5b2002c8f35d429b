//! Bench support: the runtime's generic reference implementation (`coopdyn_tools::reference`,
//! nalgebra dynamic types) behind the typed [`Arm`] interface, so the same generic closed-chain
//! layer can be instantiated with reference kernels and timed against the generated ones.

use coopdyn_runtime::arm::{Arm, TipKinematics};
use coopdyn_runtime::closed_chain::PairConsts;
use coopdyn_runtime::model::ArmModel;
use coopdyn_tools::reference;
use nalgebra::DMatrix;
use std::marker::PhantomData;

/// Arm `I` (0 or 1) of pair `P`, computed by the reference implementation on every call.
pub struct RefArm<P, const I: usize>(PhantomData<P>);

fn arm<P: PairConsts, const I: usize>() -> &'static ArmModel {
    &P::MODEL_REF.arms[I]
}

fn rows<const R: usize, const C: usize>(m: &DMatrix<f64>) -> [[f64; C]; R] {
    core::array::from_fn(|r| core::array::from_fn(|c| m.get((r, c)).copied().unwrap_or(f64::NAN)))
}

fn vector<const N: usize>(v: &[f64]) -> [f64; N] {
    core::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN))
}

impl<P: PairConsts, const I: usize, const N: usize> Arm<N> for RefArm<P, I> {
    const MODEL: ArmModel = P::MODEL.arms[I];

    fn tip_pose(q: &[f64; N]) -> ([f64; 3], [[f64; 3]; 3]) {
        match reference::tip_pose(arm::<P, I>(), q) {
            Ok((p, r)) => (
                [p[0], p[1], p[2]],
                core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)])),
            ),
            Err(_) => ([f64::NAN; 3], [[f64::NAN; 3]; 3]),
        }
    }

    fn jacobian(q: &[f64; N]) -> [[f64; N]; 6] {
        match reference::jacobian(arm::<P, I>(), q) {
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
        match reference::jacobian_dot_qd(arm::<P, I>(), q, qd) {
            Ok(v) => vector(v.as_slice()),
            Err(_) => [f64::NAN; 6],
        }
    }

    fn mass_matrix(q: &[f64; N]) -> [[f64; N]; N] {
        match reference::crba(arm::<P, I>(), q) {
            Ok(d) => rows(&d),
            Err(_) => [[f64::NAN; N]; N],
        }
    }

    fn bias(q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        match reference::bias(arm::<P, I>(), &P::MODEL_REF.gravity, q, qd) {
            Ok(v) => vector(v.as_slice()),
            Err(_) => [f64::NAN; N],
        }
    }

    fn inverse_dynamics(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        match reference::rnea(arm::<P, I>(), &P::MODEL_REF.gravity, q, qd, qdd) {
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
