//! The C ABI of coopdyn: `extern "C"` functions for every fixed-base pair `coopdyn-generated` was
//! compiled with (pairs on a moving base are left out until their closed-chain tick exists) — the tracking tick, the plain tick, the object's pose and twist, the closed-chain forward
//! dynamics and each arm's world-frame kernels (tip pose, `J`, `J̇q̇`, `D`, `C`, inverse dynamics)
//! — on plain `double` arrays of fixed, documented lengths and `#[repr(C)]` structs (config,
//! reference, gains, the caller-owned tracking state), plus the status as bits and as text.
//! Built as `libcoopdyn_capi.a` for C and C++ programs; the headers (`capi/include/coopdyn.h`,
//! `coopdyn_<pair>.h`) are written by [`header`] from the same pair list.
//!
//! The logic is written once: [`pair`] (pair-level functions, generic over the runtime's
//! `Pair`) and [`arm`] (per-arm kernels, generic over `Arm<N>`) on the pointer helpers of
//! [`ffi`]. Per pair only the exported symbols are instantiated, by [`c_abi_pair`], which
//! `coopdyn_generated::for_each_pair!` calls once for every compiled-in pair (bundled or from
//! `COOPDYN_PAIR`): `coopdyn_<pair>_track_tick`, `coopdyn_<pair>_arm1_mass_matrix`, …
//!
//! No panic crosses the boundary: every body runs in [`ffi::boundary`] (written panic-free, and
//! caught if it ever did panic), a null or misaligned pointer is reported as
//! `INVALID_ARGUMENT | FATAL` and never dereferenced. The only `unsafe` is the raw-pointer copying
//! of [`ffi`] and the `extern "C"` entry points that forward their caller's contract to it.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

pub mod arm;
#[cfg(feature = "bench")]
pub mod bench;
pub mod ffi;
pub mod header;
pub mod pair;
pub mod types;

use coopdyn_runtime::closed_chain::Status;
use core::ffi::c_char;

/// What the header and the registry know of one pair's C ABI: its name (the symbol prefix
/// `coopdyn_<name>_`) and sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PairAbi {
    /// The pair's module name (pair.toml `name`).
    pub name: &'static str,
    /// Task dimension `M` (6, or 3 when planar).
    pub task_dim: usize,
    /// Joints per arm, in pair.toml order.
    pub dofs: &'static [usize],
    /// `Σ N_i`: `q`, `q̇`, `τ`, `q̈`.
    pub joints: usize,
    /// `Σ N_i − M(N − 1)`: `ν̇` (`tau_p`).
    pub nu: usize,
    /// `M(N − 1)`: `ε` (`tau_f`, `eps_desired`, `eps_measured`, the integrator).
    pub eps: usize,
    /// The generated kernels' input hash (pair.toml and URDFs), `coopdyn_<pair>_input_hash()`.
    pub input_hash: u64,
    /// The pair.toml has a `home` (`coopdyn_<pair>_home` succeeds).
    pub has_home: bool,
}

/// The exported functions of one pair (see the crate docs); invoked by
/// `coopdyn_generated::for_each_pair!` with the pair's module, sizes and arms as literals.
#[macro_export]
#[doc(hidden)]
macro_rules! c_abi_pair {
    // A pair on a moving base (pair.toml `[base]` free_floating / free_flying) gets no C ABI
    // yet: its closed-chain tick (the base's motion in the object dynamics) is not implemented,
    // and the fixed-base `ClosedChain` its `Kernels` also implement would ignore the base. Its
    // per-arm floating kernels have no C form yet either.
    (
        pair: $pair:ident,
        task_dim: $m:literal,
        arms: $na:literal,
        joints: $nj:literal,
        nu: $nu:literal,
        eps: $e:literal,
        base: moving,
        arm: [$($arm:ident $n:literal),*]
    ) => {};
    (
        pair: $pair:ident,
        task_dim: $m:literal,
        arms: $na:literal,
        joints: $nj:literal,
        nu: $nu:literal,
        eps: $e:literal,
        base: fixed,
        arm: [$($arm:ident $n:literal),*]
    ) => {
        #[doc = concat!("The C ABI of pair `", stringify!($pair), "` (`coopdyn_", stringify!($pair), "_*`).")]
        pub mod $pair {
            use $crate::types::Config;
            type P = ::coopdyn_generated::$pair::Kernels;

            /// `coopdyn_<pair>_reference`.
            pub type Reference = $crate::types::Reference<$m>;
            /// `coopdyn_<pair>_gains`.
            pub type Gains = $crate::types::Gains<$m>;
            /// `coopdyn_<pair>_tracking_state`.
            pub type TrackingState = $crate::types::TrackingState<$e>;

            /// This pair's names and sizes.
            pub const ABI: $crate::PairAbi = $crate::PairAbi {
                name: stringify!($pair),
                task_dim: $m,
                dofs: &[$($n),*],
                joints: $nj,
                nu: $nu,
                eps: $e,
                input_hash: ::coopdyn_generated::$pair::INPUT_HASH,
                has_home: ::coopdyn_generated::$pair::MODEL.home.is_some(),
            };

            // The symbols below are `coopdyn_<pair>_<function>`; `export_name` is an unsafe
            // attribute because two items exporting one name would clash at link time. Pair
            // names are unique (the generator refuses duplicates), and the arm and function
            // suffixes are distinct.

            /// `coopdyn_<pair>_input_hash`: the generated kernels' input hash.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_input_hash"))]
            pub extern "C" fn input_hash() -> u64 {
                ABI.input_hash
            }

            /// `coopdyn_<pair>_tracking_state_init` ([`pair::tracking_state_init`](crate::pair::tracking_state_init)).
            ///
            /// # Safety
            /// As the C header says: `state` is null or points to a writable tracking state.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_tracking_state_init"))]
            pub unsafe extern "C" fn tracking_state_init(state: *mut TrackingState) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::pair::tracking_state_init::<$e>(state) }
            }

            /// `coopdyn_<pair>_home` ([`pair::home`](crate::pair::home)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_home"))]
            pub unsafe extern "C" fn home(q: *mut f64) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::pair::home::<P, $m, $na>(q) }
            }

            /// `coopdyn_<pair>_track_tick` ([`pair::track_tick`](crate::pair::track_tick)).
            ///
            /// # Safety
            /// As the C header says: every pointer is null or points to its documented length.
            #[allow(clippy::too_many_arguments)]
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_track_tick"))]
            pub unsafe extern "C" fn track_tick(
                q: *const f64,
                qd: *const f64,
                reference: *const Reference,
                eps_desired: *const f64,
                eps_measured: *const f64,
                gains: *const Gains,
                dt: f64,
                tracking: *mut TrackingState,
                cfg: *const Config,
                tau: *mut f64,
            ) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe {
                    $crate::pair::track_tick::<P, $m, $na, $e>(
                        q, qd, reference, eps_desired, eps_measured, gains, dt, tracking, cfg, tau,
                    )
                }
            }

            /// `coopdyn_<pair>_tick` ([`pair::tick`](crate::pair::tick)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_tick"))]
            pub unsafe extern "C" fn tick(
                q: *const f64,
                qd: *const f64,
                tau_p: *const f64,
                tau_f: *const f64,
                cfg: *const Config,
                tau: *mut f64,
            ) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::pair::tick::<P, $m, $na>(q, qd, tau_p, tau_f, cfg, tau) }
            }

            /// `coopdyn_<pair>_object` ([`pair::object`](crate::pair::object)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_object"))]
            pub unsafe extern "C" fn object(
                q: *const f64,
                qd: *const f64,
                cfg: *const Config,
                p: *mut f64,
                rot: *mut f64,
                twist: *mut f64,
            ) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::pair::object::<P, $m, $na>(q, qd, cfg, p, rot, twist) }
            }

            /// `coopdyn_<pair>_forward_dynamics` ([`pair::forward_dynamics`](crate::pair::forward_dynamics)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_forward_dynamics"))]
            pub unsafe extern "C" fn forward_dynamics(
                q: *const f64,
                qd: *const f64,
                tau: *const f64,
                cfg: *const Config,
                qdd: *mut f64,
                eps: *mut f64,
            ) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::pair::forward_dynamics::<P, $m, $na>(q, qd, tau, cfg, qdd, eps) }
            }

            /// Timing of this pair's tick via C or Rust ([`bench`](crate::bench)).
            #[cfg(feature = "bench")]
            pub fn time_track_tick(
                states: &[::coopdyn_tools::reference::ClosedState],
                iterations: u64,
                via: $crate::bench::Via,
            ) -> Result<::std::time::Duration, String> {
                $crate::bench::time_track_tick::<P, $m, $na, $e>(track_tick, states, iterations, via)
            }

            $(
                $crate::c_abi_arm!($pair, $arm, $n);
            )*
        }
    };
}

/// The exported per-arm kernels of arm `$arm` (`$n` joints) of pair `$pair`.
#[macro_export]
#[doc(hidden)]
macro_rules! c_abi_arm {
    ($pair:ident, $arm:ident, $n:literal) => {
        #[doc = concat!("The C ABI of arm `", stringify!($arm), "` of `", stringify!($pair), "` (`coopdyn_", stringify!($pair), "_", stringify!($arm), "_*`).")]
        pub mod $arm {
            type A = ::coopdyn_generated::$pair::$arm::Kernels;

            // `export_name`: see the pair's functions; the names carry the arm's module name.

            /// `coopdyn_<pair>_<arm>_tip_pose` ([`arm::tip_pose`](crate::arm::tip_pose)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_tip_pose"))]
            pub unsafe extern "C" fn tip_pose(q: *const f64, p: *mut f64, rot: *mut f64) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::tip_pose::<A, $n>(q, p, rot) }
            }

            /// `coopdyn_<pair>_<arm>_jacobian` ([`arm::jacobian`](crate::arm::jacobian)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_jacobian"))]
            pub unsafe extern "C" fn jacobian(q: *const f64, j: *mut f64) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::jacobian::<A, $n>(q, j) }
            }

            /// `coopdyn_<pair>_<arm>_jacobian_dot_qd` ([`arm::jacobian_dot_qd`](crate::arm::jacobian_dot_qd)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_jacobian_dot_qd"))]
            pub unsafe extern "C" fn jacobian_dot_qd(q: *const f64, qd: *const f64, out: *mut f64) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::jacobian_dot_qd::<A, $n>(q, qd, out) }
            }

            /// `coopdyn_<pair>_<arm>_tip_kinematics` ([`arm::tip_kinematics`](crate::arm::tip_kinematics)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_tip_kinematics"))]
            pub unsafe extern "C" fn tip_kinematics(
                q: *const f64,
                qd: *const f64,
                p: *mut f64,
                rot: *mut f64,
                j: *mut f64,
                jdqd: *mut f64,
            ) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::tip_kinematics::<A, $n>(q, qd, p, rot, j, jdqd) }
            }

            /// `coopdyn_<pair>_<arm>_mass_matrix` ([`arm::mass_matrix`](crate::arm::mass_matrix)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_mass_matrix"))]
            pub unsafe extern "C" fn mass_matrix(q: *const f64, d: *mut f64) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::mass_matrix::<A, $n>(q, d) }
            }

            /// `coopdyn_<pair>_<arm>_bias` ([`arm::bias`](crate::arm::bias)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_bias"))]
            pub unsafe extern "C" fn bias(q: *const f64, qd: *const f64, c: *mut f64) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::bias::<A, $n>(q, qd, c) }
            }

            /// `coopdyn_<pair>_<arm>_inverse_dynamics` ([`arm::inverse_dynamics`](crate::arm::inverse_dynamics)).
            ///
            /// # Safety
            /// As the C header says.
            #[unsafe(export_name = concat!("coopdyn_", stringify!($pair), "_", stringify!($arm), "_inverse_dynamics"))]
            pub unsafe extern "C" fn inverse_dynamics(
                q: *const f64,
                qd: *const f64,
                qdd: *const f64,
                tau: *mut f64,
            ) -> u64 {
                // SAFETY: this function's contract is the generic one's, forwarded.
                unsafe { $crate::arm::inverse_dynamics::<A, $n>(q, qd, qdd, tau) }
            }
        }
    };
}

coopdyn_generated::for_each_pair!(c_abi_pair);

/// Every compiled-in pair's names and sizes, in the order coopdyn-generated lists them.
pub fn pairs() -> Vec<&'static PairAbi> {
    let mut out: Vec<&'static PairAbi> = Vec::new();
    macro_rules! push {
        // The pairs `c_abi_pair!` leaves out (a moving base) have no `ABI`.
        (pair: $pair:ident, task_dim: $m:literal, arms: $na:literal, joints: $nj:literal,
         nu: $nu:literal, eps: $e:literal, base: moving, $($rest:tt)*) => {};
        (pair: $pair:ident, $($rest:tt)*) => {
            out.push(&$pair::ABI);
        };
    }
    coopdyn_generated::for_each_pair!(push);
    out
}

/// This build's identifier (see `build.rs`), kept in the static library's data (`#[used]`) so a
/// test can tell its own build's library from the other feature sets' in cargo's `deps/`.
pub const BUILD_ID: &str = concat!("coopdyn-capi-build-id:", env!("COOPDYN_CAPI_BUILD_ID"), ";");

#[used]
static BUILD_ID_KEPT: &str = BUILD_ID;

/// `coopdyn_config_default`: the runtime's default config.
#[unsafe(no_mangle)] // Unique name, prefixed `coopdyn_` (see the pairs' functions).
pub extern "C" fn coopdyn_config_default() -> types::Config {
    types::Config::DEFAULT
}

/// `coopdyn_version`: the crate version as a NUL-terminated string (static, never freed).
#[unsafe(no_mangle)] // Unique name, prefixed `coopdyn_`.
pub extern "C" fn coopdyn_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// `coopdyn_status_string`: the status's names joined by `|` (`ok` when empty; as Rust's
/// `Display`) into `buf`, NUL-terminated and cut to `len − 1` bytes; returns the full text's
/// length (without the NUL), so a caller can size its buffer (`buf` may be null when `len` is 0).
///
/// # Safety
/// `buf` is null or points to `len` writable bytes.
#[unsafe(no_mangle)] // Unique name, prefixed `coopdyn_`.
pub unsafe extern "C" fn coopdyn_status_string(status: u64, buf: *mut c_char, len: usize) -> usize {
    use core::fmt::Write;
    /// Counts every byte, keeps the first `cap` (one is left for the NUL).
    struct Cut {
        buf: *mut c_char,
        cap: usize,
        len: usize,
    }
    impl Write for Cut {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            for &b in s.as_bytes() {
                if self.len < self.cap {
                    // SAFETY: `buf` is non-null (`cap` is 0 otherwise) and points to `cap + 1`
                    // writable bytes (the caller's contract); `len < cap` keeps this in bounds.
                    unsafe { self.buf.add(self.len).write(b as c_char) };
                }
                self.len = self.len.saturating_add(1);
            }
            Ok(())
        }
    }
    let cap = if buf.is_null() {
        0
    } else {
        len.saturating_sub(1)
    };
    let mut w = Cut { buf, cap, len: 0 };
    // Formatting a `Status` cannot panic; the catch keeps that true at the boundary regardless.
    let written = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let _ = write!(w, "{}", Status::from_bits(status));
        w.len
    }));
    if !buf.is_null() && len > 0 {
        let end = written.as_ref().map_or(0, |n| (*n).min(cap));
        // SAFETY: `buf` is non-null and points to `len` writable bytes (the caller's contract);
        // `end <= cap = len − 1`.
        unsafe { buf.add(end).write(0) };
    }
    written.unwrap_or(0)
}
