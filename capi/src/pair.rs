//! The pair-level functions of the C ABI, written once over any pair `P` (task dimension `M`,
//! `NA` arms, `E = M(N − 1)` internal-wrench entries): the tracking tick, the plain tick, the
//! object's pose and twist, the closed-chain forward dynamics, the home configuration and the
//! tracking state's initialiser. [`crate::c_abi_pair`] gives each an `extern "C"` symbol per pair.
//!
//! Every function copies its inputs, runs the Rust function of
//! `coopdyn_runtime::closed_chain::ClosedChain` on them and copies the results out, in
//! [`boundary`]: a null or misaligned pointer is `INVALID_ARGUMENT | FATAL` (nothing computed; the
//! ticks then still write the safe torque when `tau` is usable), a panic would be
//! `INTERNAL_ERROR | FATAL`.

use crate::ffi::{boundary, load, load_flat, store, store_array, store_flat};
use crate::types::{Config, Gains, Reference, TrackingState};
use coopdyn_runtime::closed_chain::{self as cc, ClosedChain, Flat, Pair, Status};

/// The runtime config at `cfg` (`None`: unusable pointer or unknown `safe_output`).
///
/// # Safety
/// As [`load`].
#[inline(always)]
unsafe fn config(cfg: *const Config) -> Option<cc::Config> {
    // SAFETY: forwarded to the caller.
    unsafe { load(cfg) }?.to_rust()
}

/// The safe torque into `tau` after a failed call: the configured safe value (zero, or `tau` as
/// it is for `HOLD_LAST`), with the default config when `cfg` is unusable; nothing when `tau`
/// itself is unusable.
///
/// # Safety
/// As [`load`] and [`store`] for `cfg` and `tau`.
unsafe fn write_safe<P: Pair<M, NA>, const M: usize, const NA: usize>(
    tau: *mut f64,
    cfg: *const Config,
) {
    // SAFETY: forwarded to the caller.
    let cfg = unsafe { config(cfg) }.unwrap_or(cc::Config::DEFAULT);
    // SAFETY: forwarded to the caller.
    if let Some(mut t) = unsafe { load_flat::<P::Joints>(tau) } {
        ClosedChain::<P, M, NA>::write_safe(&cfg, &mut t);
        // SAFETY: forwarded to the caller.
        unsafe { store_flat(tau, &t) };
    }
}

/// `coopdyn_<pair>_track_tick`: [`ClosedChain::track_tick`]. `eps_measured` may be null (no
/// integral action, the integrator is not advanced); `tau` is read (`HOLD_LAST`) and written.
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned values (the header):
/// `q`, `qd`, `tau` Σ N_i doubles, `eps_desired`, `eps_measured` `E`, `reference`, `gains`,
/// `tracking`, `cfg` one struct each.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub unsafe fn track_tick<P: Pair<M, NA>, const M: usize, const NA: usize, const E: usize>(
    q: *const f64,
    qd: *const f64,
    reference: *const Reference<M>,
    eps_desired: *const f64,
    eps_measured: *const f64,
    gains: *const Gains<M>,
    dt: f64,
    tracking: *mut TrackingState<E>,
    cfg: *const Config,
    tau: *mut f64,
) -> u64 {
    const { assert!(E == <P::Eps as Flat>::LEN, "E must be the pair's M(N − 1)") };
    let body = || {
        // SAFETY (every block of this body): the pointers are the caller's, with the contract of
        // this function's `# Safety` section, which is what `load*` and `store*` require.
        let q = unsafe { load_flat::<P::Joints>(q) }?;
        let qd = unsafe { load_flat::<P::Joints>(qd) }?;
        let reference = unsafe { load(reference) }?.to_rust();
        let eps_desired = unsafe { load_flat::<P::Eps>(eps_desired) }?;
        let eps_measured = if eps_measured.is_null() {
            None
        } else {
            Some(unsafe { load_flat::<P::Eps>(eps_measured) }?)
        };
        let gains = unsafe { load(gains) }?.to_rust();
        let mut state = unsafe { load(tracking.cast_const()) }?.to_rust::<P::Eps>();
        let cfg = unsafe { config(cfg) }?;
        let mut t = unsafe { load_flat::<P::Joints>(tau) }?;
        let status = ClosedChain::<P, M, NA>::track_tick(
            &q,
            &qd,
            &reference,
            &eps_desired,
            eps_measured.as_ref(),
            &gains,
            dt,
            &mut state,
            &cfg,
            &mut t,
        );
        // Both were read above, so both are usable.
        unsafe { store(tracking, TrackingState::from_rust(&state)) };
        unsafe { store_flat(tau, &t) };
        Some(status)
    };
    // SAFETY: `tau` and `cfg` as above.
    boundary(body, || unsafe { write_safe::<P, M, NA>(tau, cfg) })
}

/// `coopdyn_<pair>_tick`: [`ClosedChain::tick`] with the commands given (`tau_p`: `ν̇`, Σ N_i −
/// M(N − 1) entries; `tau_f`: `ε`, M(N − 1)); `tau` is read (`HOLD_LAST`) and written.
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned values.
#[inline(always)]
pub unsafe fn tick<P: Pair<M, NA>, const M: usize, const NA: usize>(
    q: *const f64,
    qd: *const f64,
    tau_p: *const f64,
    tau_f: *const f64,
    cfg: *const Config,
    tau: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_flat::<P::Joints>(q) }?;
        let qd = unsafe { load_flat::<P::Joints>(qd) }?;
        let tau_p = unsafe { load_flat::<P::Nu>(tau_p) }?;
        let tau_f = unsafe { load_flat::<P::Eps>(tau_f) }?;
        let cfg = unsafe { config(cfg) }?;
        let mut t = unsafe { load_flat::<P::Joints>(tau) }?;
        let status = ClosedChain::<P, M, NA>::tick(&q, &qd, &tau_p, &tau_f, &cfg, &mut t);
        unsafe { store_flat(tau, &t) };
        Some(status)
    };
    // SAFETY: `tau` and `cfg` as above.
    boundary(body, || unsafe { write_safe::<P, M, NA>(tau, cfg) })
}

/// `coopdyn_<pair>_object`: the object CM position `p` (3), orientation `rot` (world ← object,
/// 3×3 row-major) and twist (`M`, task coordinates) at `(q, q̇)`, from arm 1 (as the tick
/// computes them, [`ClosedChain::tick_state`]); the status of that state (closure, conditioning,
/// non-finite input).
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned values.
pub unsafe fn object<P: Pair<M, NA>, const M: usize, const NA: usize>(
    q: *const f64,
    qd: *const f64,
    cfg: *const Config,
    p: *mut f64,
    rot: *mut f64,
    twist: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_flat::<P::Joints>(q) }?;
        let qd = unsafe { load_flat::<P::Joints>(qd) }?;
        let cfg = unsafe { config(cfg) }?;
        outputs_usable(&[p, rot, twist])?;
        let ts = ClosedChain::<P, M, NA>::tick_state(&q, &qd, &cfg);
        let o = &ts.object;
        unsafe { store_array(p, o.p_o) };
        unsafe { store(rot.cast::<[[f64; 3]; 3]>(), o.rot_o) };
        unsafe { store_flat(twist, &o.nu_obj) };
        Some(ts.status)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_forward_dynamics`: the closed-chain forward dynamics at `(q, q̇)` under the
/// torque `tau` (U eq. 48–50): `qdd` (Σ N_i) and the internal wrench `eps` (M(N − 1)), as
/// `ClosedChain::state`, `matrices` and `forward_dynamics` compute them. The status is the
/// forward dynamics' (`MODEL_SINGULAR`, `NON_FINITE_INPUT` for `tau`, `NON_FINITE_OUTPUT`, with
/// `FATAL` and zero outputs), plus `NON_FINITE_INPUT | FATAL` for a non-finite `q` or `q̇`.
///
/// # Safety
/// Every pointer is null or points to its documented length of aligned values.
pub unsafe fn forward_dynamics<P: Pair<M, NA>, const M: usize, const NA: usize>(
    q: *const f64,
    qd: *const f64,
    tau: *const f64,
    cfg: *const Config,
    qdd: *mut f64,
    eps: *mut f64,
) -> u64 {
    let body = || {
        // SAFETY (every block): the caller's pointers, with this function's contract.
        let q = unsafe { load_flat::<P::Joints>(q) }?;
        let qd = unsafe { load_flat::<P::Joints>(qd) }?;
        let tau = unsafe { load_flat::<P::Joints>(tau) }?;
        let cfg = unsafe { config(cfg) }?;
        outputs_usable(&[qdd, eps])?;
        let s = ClosedChain::<P, M, NA>::state(&q, &qd, &cfg);
        let (mut a, mut e, mut status) = if s.status().contains(Status::NON_FINITE_INPUT) {
            (P::Joints::ZERO, P::Eps::ZERO, Status::NON_FINITE_INPUT)
        } else {
            ClosedChain::<P, M, NA>::forward_dynamics(&ClosedChain::<P, M, NA>::matrices(&s), &tau)
        };
        if status.contains(Status::NON_FINITE_INPUT) {
            (a, e, status) = (P::Joints::ZERO, P::Eps::ZERO, status | Status::FATAL);
        }
        unsafe { store_flat(qdd, &a) };
        unsafe { store_flat(eps, &e) };
        Some(status)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_home`: the pair.toml `home` joint positions (Σ N_i) into `q`;
/// `INVALID_ARGUMENT | FATAL` when the pair has none (or `q` is unusable).
///
/// # Safety
/// `q` is null or points to Σ N_i aligned, writable doubles.
pub unsafe fn home<P: Pair<M, NA>, const M: usize, const NA: usize>(q: *mut f64) -> u64 {
    let body = || {
        let home = P::MODEL.home?;
        let v = P::Joints::from_fn(|i| home.get(i).copied().unwrap_or(f64::NAN));
        if home.len() != <P::Joints as Flat>::LEN {
            return None;
        }
        // SAFETY: the caller's pointer, with this function's contract.
        unsafe { store_flat(q, &v) }.then_some(Status::OK)
    };
    boundary(body, || {})
}

/// `coopdyn_<pair>_tracking_state_init`: the initial (all-zero) tracking state into `state`.
///
/// # Safety
/// `state` is null or points to one aligned, writable tracking state.
pub unsafe fn tracking_state_init<const E: usize>(state: *mut TrackingState<E>) -> u64 {
    // SAFETY: the caller's pointer, with this function's contract.
    boundary(
        || unsafe { store(state, TrackingState::ZERO) }.then_some(Status::OK),
        || {},
    )
}

/// `Some(())` when every output pointer is usable (checked before anything is computed).
#[inline(always)]
fn outputs_usable(outs: &[*mut f64]) -> Option<()> {
    outs.iter()
        .all(|p| crate::ffi::usable(p.cast_const()))
        .then_some(())
}
