//! The per-arm kernels of the C ABI, written once over any generated arm `A` with `N` joints
//! (`coopdyn_runtime::arm::Arm<N>`, implemented by every `coopdyn_generated::<pair>::armK::Kernels`):
//! world-frame tip pose, `J`, `J̇q̇`, the three together, `D`, `C` and inverse dynamics, exactly
//! the Rust `armK` functions. Matrices are row-major (`J`: 6 rows `[v; ω]` × N columns). The
//! kernels do not check their inputs for finiteness (non-finite inputs give non-finite outputs,
//! as in Rust); the status is `OK`, or `INVALID_ARGUMENT | FATAL` for an unusable pointer (nothing
//! written).

use crate::ffi::{boundary, load_array, store, store_array, usable};
use coopdyn_runtime::arm::Arm;
use coopdyn_runtime::closed_chain::Status;

/// Every output pointer is usable (checked before anything is computed).
#[inline(always)]
fn outputs(outs: &[*mut f64]) -> Option<()> {
    outs.iter().all(|p| usable(p.cast_const())).then_some(())
}

/// `coopdyn_<pair>_armK_tip_pose`: tip position `p` (3, m) and rotation `rot` (world ← tip, 3×3).
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn tip_pose<A: Arm<N>, const N: usize>(
    q: *const f64,
    p: *mut f64,
    rot: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        outputs(&[p, rot])?;
        let (tp, tr) = A::tip_pose(&q);
        unsafe { store_array(p, tp) };
        unsafe { store(rot.cast::<[[f64; 3]; 3]>(), tr) };
        Some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_armK_jacobian`: `J` (6×N row-major, rows `[v; ω]`, world-aligned).
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn jacobian<A: Arm<N>, const N: usize>(q: *const f64, j: *mut f64) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        outputs(&[j])?;
        unsafe { store(j.cast::<[[f64; N]; 6]>(), A::jacobian(&q)) };
        Some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_armK_jacobian_dot_qd`: `J̇ q̇` (6, classical acceleration `[a; α]` of the tip at
/// `q̈ = 0`, world frame).
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn jacobian_dot_qd<A: Arm<N>, const N: usize>(
    q: *const f64,
    qd: *const f64,
    out: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        let qd = unsafe { load_array::<N>(qd) }?;
        outputs(&[out])?;
        unsafe { store_array(out, A::jacobian_dot_qd(&q, &qd)) };
        Some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_armK_tip_kinematics`: `tip_pose`, `jacobian` and `jacobian_dot_qd` in one pass
/// (shared forward kinematics, the form the tick uses).
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn tip_kinematics<A: Arm<N>, const N: usize>(
    q: *const f64,
    qd: *const f64,
    p: *mut f64,
    rot: *mut f64,
    j: *mut f64,
    jdqd: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        let qd = unsafe { load_array::<N>(qd) }?;
        outputs(&[p, rot, j, jdqd])?;
        let k = A::tip_kinematics(&q, &qd);
        unsafe { store_array(p, k.p) };
        unsafe { store(rot.cast::<[[f64; 3]; 3]>(), k.rot) };
        unsafe { store(j.cast::<[[f64; N]; 6]>(), k.jacobian) };
        unsafe { store_array(jdqd, k.jacobian_dot_qd) };
        Some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_armK_mass_matrix`: `D(q)` (N×N row-major).
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn mass_matrix<A: Arm<N>, const N: usize>(q: *const f64, d: *mut f64) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        outputs(&[d])?;
        unsafe { store(d.cast::<[[f64; N]; N]>(), A::mass_matrix(&q)) };
        Some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_armK_bias`: `C(q, q̇)` (N): Coriolis, centrifugal and gravity torques.
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn bias<A: Arm<N>, const N: usize>(q: *const f64, qd: *const f64, c: *mut f64) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        let qd = unsafe { load_array::<N>(qd) }?;
        outputs(&[c])?;
        unsafe { store_array(c, A::bias(&q, &qd)) };
        Some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_armK_inverse_dynamics`: `τ = D q̈ + C` (N), no contact wrench.
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned doubles.
pub unsafe fn inverse_dynamics<A: Arm<N>, const N: usize>(
    q: *const f64,
    qd: *const f64,
    qdd: *const f64,
    tau: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_array::<N>(q) }?;
        let qd = unsafe { load_array::<N>(qd) }?;
        let qdd = unsafe { load_array::<N>(qdd) }?;
        outputs(&[tau])?;
        unsafe { store_array(tau, A::inverse_dynamics(&q, &qd, &qdd)) };
        Some(Status::OK)
    };
    boundary(body, || {})
}
