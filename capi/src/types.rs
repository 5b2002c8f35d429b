//! The `#[repr(C)]` structs of the C ABI and their conversions to the runtime's types. The
//! pair-independent [`Config`] is `coopdyn_config`; the structs whose array lengths depend on the
//! pair (task dimension `M`, `E = M(N − 1)` internal-wrench entries) are generic here and named
//! per pair in C (`coopdyn_<pair>_reference`, `_gains`, `_tracking_state`).

use coopdyn_runtime::closed_chain::{self as cc, Flat, SafeOutput};
use coopdyn_runtime::closed_chain::{Gains as RustGains, ObjectReference};

/// `COOPDYN_SAFE_OUTPUT_ZERO`: zero torque on a fatal status.
pub const SAFE_OUTPUT_ZERO: u8 = 0;
/// `COOPDYN_SAFE_OUTPUT_HOLD_LAST`: leave the caller's torque buffer as it was.
pub const SAFE_OUTPUT_HOLD_LAST: u8 = 1;

/// `coopdyn_config`: the runtime's [`Config`](cc::Config) field by field; the flags are bytes
/// (0 = false, anything else = true) so that no byte pattern C can write is invalid.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Pivot ratio below which an arm's Jacobian counts as ill-conditioned (default 1e-6).
    pub cond_threshold: f64,
    /// Damped-least-squares factor λ; 0 disables the fallback (default 0).
    pub damping: f64,
    /// Object CM position closure tolerance (m, default 1e-3).
    pub closure_pos_tol: f64,
    /// Object orientation closure tolerance (rad, default 1e-2).
    pub closure_rot_tol: f64,
    /// Velocity closure tolerance on `|A q̇|∞` (default 1e-2).
    pub closure_vel_tol: f64,
    /// Treat a closure violation as fatal (default 1).
    pub closure_fatal: u8,
    /// [`SAFE_OUTPUT_ZERO`] (default) or [`SAFE_OUTPUT_HOLD_LAST`]; any other value is an
    /// invalid argument.
    pub safe_output: u8,
    /// Clamp each torque to its URDF effort limit (default 0: report only).
    pub saturate_effort: u8,
}

impl Config {
    /// The runtime's defaults ([`cc::Config::DEFAULT`]).
    pub const DEFAULT: Config = Config::from_rust(&cc::Config::DEFAULT);

    /// The C form of a runtime config.
    pub const fn from_rust(c: &cc::Config) -> Config {
        Config {
            cond_threshold: c.cond_threshold,
            damping: c.damping,
            closure_pos_tol: c.closure_pos_tol,
            closure_rot_tol: c.closure_rot_tol,
            closure_vel_tol: c.closure_vel_tol,
            closure_fatal: c.closure_fatal as u8,
            safe_output: match c.safe_output {
                SafeOutput::Zero => SAFE_OUTPUT_ZERO,
                SafeOutput::HoldLast => SAFE_OUTPUT_HOLD_LAST,
            },
            saturate_effort: c.saturate_effort as u8,
        }
    }

    /// The runtime config, or `None` for an unknown `safe_output`.
    pub fn to_rust(&self) -> Option<cc::Config> {
        let safe_output = match self.safe_output {
            SAFE_OUTPUT_ZERO => SafeOutput::Zero,
            SAFE_OUTPUT_HOLD_LAST => SafeOutput::HoldLast,
            _ => return None,
        };
        Some(cc::Config {
            cond_threshold: self.cond_threshold,
            damping: self.damping,
            closure_pos_tol: self.closure_pos_tol,
            closure_rot_tol: self.closure_rot_tol,
            closure_vel_tol: self.closure_vel_tol,
            closure_fatal: self.closure_fatal != 0,
            safe_output,
            saturate_effort: self.saturate_effort != 0,
        })
    }
}

/// `coopdyn_<pair>_reference`: the runtime's [`ObjectReference`] (desired object CM position,
/// orientation world ← object row-major, twist and acceleration in task coordinates).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<const M: usize> {
    /// Desired CM position (m, world; planar pairs use x, y).
    pub p: [f64; 3],
    /// Desired orientation, world ← object, row-major.
    pub rot: [[f64; 3]; 3],
    /// Desired twist `[v; ω]` (task coordinates).
    pub twist: [f64; M],
    /// Desired acceleration (task coordinates, feed-forward).
    pub accel: [f64; M],
}

impl<const M: usize> Reference<M> {
    /// The runtime's reference.
    #[inline(always)]
    pub fn to_rust(&self) -> ObjectReference<M> {
        ObjectReference {
            p: self.p,
            rot: self.rot,
            twist: self.twist.into(),
            accel: self.accel.into(),
        }
    }

    /// The C form of a runtime reference.
    pub fn from_rust(r: &ObjectReference<M>) -> Self {
        Reference {
            p: r.p,
            rot: r.rot,
            twist: r.twist.into(),
            accel: r.accel.into(),
        }
    }
}

/// `coopdyn_<pair>_gains`: the runtime's [`Gains`](RustGains).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<const M: usize> {
    /// Pose-error gains per task axis.
    pub kp: [f64; M],
    /// Twist-error gains per task axis.
    pub kd: [f64; M],
    /// Damping of the null-space velocity.
    pub k_null: f64,
    /// Integral gains on `ε_d − ε_measured` per task axis (every block of `ε`).
    pub ki_eps: [f64; M],
    /// Anti-windup clamp of each integrator entry (infinite: no clamp).
    pub eps_integral_limit: f64,
}

impl<const M: usize> Gains<M> {
    /// The runtime's gains.
    #[inline(always)]
    pub fn to_rust(&self) -> RustGains<M> {
        RustGains {
            kp: self.kp.into(),
            kd: self.kd.into(),
            k_null: self.k_null,
            ki_eps: self.ki_eps.into(),
            eps_integral_limit: self.eps_integral_limit,
        }
    }

    /// The C form of runtime gains.
    pub fn from_rust(g: &RustGains<M>) -> Self {
        Gains {
            kp: g.kp.into(),
            kd: g.kd.into(),
            k_null: g.k_null,
            ki_eps: g.ki_eps.into(),
            eps_integral_limit: g.eps_integral_limit,
        }
    }
}

/// `coopdyn_<pair>_tracking_state`: the caller-owned integrator of the tracking tick
/// (`E = M(N − 1)` entries). All zero is the initial state.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState<const E: usize> {
    /// `∫ (ε_d − ε_measured) dt`, clamped.
    pub eps_integral: [f64; E],
}

impl<const E: usize> TrackingState<E> {
    /// The initial state (all zero).
    pub const ZERO: Self = TrackingState {
        eps_integral: [0.0; E],
    };

    /// The runtime's tracking state (`V` = the pair's `Eps`, `E` entries).
    #[inline(always)]
    pub fn to_rust<V: Flat>(&self) -> cc::TrackingState<V> {
        cc::TrackingState {
            eps_integral: V::from_fn(|i| self.eps_integral.get(i).copied().unwrap_or(0.0)),
        }
    }

    /// The C form of a runtime tracking state.
    #[inline(always)]
    pub fn from_rust<V: Flat>(t: &cc::TrackingState<V>) -> Self {
        TrackingState {
            eps_integral: core::array::from_fn(|i| t.eps_integral.at(i)),
        }
    }
}
