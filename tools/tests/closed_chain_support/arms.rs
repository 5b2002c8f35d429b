//! Test arms: the numeric reference implementation behind the fixed-size `Arm<N>` trait.
//! `jacobian_dot` (not in the reference) is a Richardson-extrapolated central difference of the
//! reference Jacobian along `q̇`.

use coopdyn_runtime::arm::TipKinematics;
use coopdyn_runtime::model::ArmModel;
use coopdyn_tools::reference;
use nalgebra::DMatrix;

fn nan3() -> ([f64; 3], [[f64; 3]; 3]) {
    ([f64::NAN; 3], [[f64::NAN; 3]; 3])
}

pub fn tip_pose<const N: usize>(arm: &ArmModel, q: &[f64; N]) -> ([f64; 3], [[f64; 3]; 3]) {
    match reference::tip_pose(arm, q) {
        Ok((p, r)) => (
            [p[0], p[1], p[2]],
            core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)])),
        ),
        Err(_) => nan3(),
    }
}

fn to6<const N: usize>(m: &DMatrix<f64>) -> [[f64; N]; 6] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

pub fn jacobian<const N: usize>(arm: &ArmModel, q: &[f64; N]) -> [[f64; N]; 6] {
    match reference::jacobian(arm, q) {
        Ok(j) => to6(&j),
        Err(_) => [[f64::NAN; N]; 6],
    }
}

pub fn jacobian_dot<const N: usize>(arm: &ArmModel, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; 6] {
    let central = |h: f64| -> Option<DMatrix<f64>> {
        let qp: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - h * b).collect();
        let jp = reference::jacobian(arm, &qp).ok()?;
        let jm = reference::jacobian(arm, &qm).ok()?;
        Some((jp - jm) / (2.0 * h))
    };
    let h = 2e-3;
    match (central(h), central(h / 2.0), central(h / 4.0)) {
        (Some(d1), Some(d2), Some(d4)) => {
            // Two Richardson steps: O(h^6).
            let r1 = (&d2 * 4.0 - &d1) / 3.0;
            let r2 = (&d4 * 4.0 - &d2) / 3.0;
            to6(&((r2 * 16.0 - r1) / 15.0))
        }
        _ => [[f64::NAN; N]; 6],
    }
}

pub fn jacobian_dot_qd<const N: usize>(arm: &ArmModel, q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
    match reference::jacobian_dot_qd(arm, q, qd) {
        Ok(v) => core::array::from_fn(|i| v[i]),
        Err(_) => [f64::NAN; 6],
    }
}

pub fn mass_matrix<const N: usize>(arm: &ArmModel, q: &[f64; N]) -> [[f64; N]; N] {
    match reference::crba(arm, q) {
        Ok(d) => core::array::from_fn(|i| core::array::from_fn(|j| d[(i, j)])),
        Err(_) => [[f64::NAN; N]; N],
    }
}

pub fn inverse_dynamics<const N: usize>(
    arm: &ArmModel,
    g: &[f64; 3],
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
) -> [f64; N] {
    match reference::rnea(arm, g, q, qd, qdd) {
        Ok(t) => core::array::from_fn(|i| t[i]),
        Err(_) => [f64::NAN; N],
    }
}

pub fn tip_kinematics<const N: usize>(
    arm: &ArmModel,
    q: &[f64; N],
    qd: &[f64; N],
) -> TipKinematics<N> {
    let (p, rot) = tip_pose(arm, q);
    TipKinematics {
        p,
        rot,
        jacobian: jacobian(arm, q),
        jacobian_dot_qd: jacobian_dot_qd(arm, q, qd),
    }
}

/// Implement `Arm<$n>` for a new unit type `$name` with model `$model` and gravity `$g`.
#[macro_export]
macro_rules! reference_arm {
    ($name:ident, $n:literal, $model:expr, $g:expr) => {
        pub struct $name;
        impl coopdyn_runtime::arm::Arm<$n> for $name {
            const MODEL: coopdyn_runtime::model::ArmModel = $model;
            fn tip_pose(q: &[f64; $n]) -> ([f64; 3], [[f64; 3]; 3]) {
                $crate::closed_chain_support::arms::tip_pose(&Self::MODEL, q)
            }
            fn jacobian(q: &[f64; $n]) -> [[f64; $n]; 6] {
                $crate::closed_chain_support::arms::jacobian(&Self::MODEL, q)
            }
            fn jacobian_dot(q: &[f64; $n], qd: &[f64; $n]) -> [[f64; $n]; 6] {
                $crate::closed_chain_support::arms::jacobian_dot(&Self::MODEL, q, qd)
            }
            fn jacobian_dot_qd(q: &[f64; $n], qd: &[f64; $n]) -> [f64; 6] {
                $crate::closed_chain_support::arms::jacobian_dot_qd(&Self::MODEL, q, qd)
            }
            fn mass_matrix(q: &[f64; $n]) -> [[f64; $n]; $n] {
                $crate::closed_chain_support::arms::mass_matrix(&Self::MODEL, q)
            }
            fn bias(q: &[f64; $n], qd: &[f64; $n]) -> [f64; $n] {
                $crate::closed_chain_support::arms::inverse_dynamics(
                    &Self::MODEL,
                    &$g,
                    q,
                    qd,
                    &[0.0; $n],
                )
            }
            fn inverse_dynamics(q: &[f64; $n], qd: &[f64; $n], qdd: &[f64; $n]) -> [f64; $n] {
                $crate::closed_chain_support::arms::inverse_dynamics(&Self::MODEL, &$g, q, qd, qdd)
            }
            fn tip_kinematics(
                q: &[f64; $n],
                qd: &[f64; $n],
            ) -> coopdyn_runtime::arm::TipKinematics<$n> {
                $crate::closed_chain_support::arms::tip_kinematics(&Self::MODEL, q, qd)
            }
        }
    };
}
