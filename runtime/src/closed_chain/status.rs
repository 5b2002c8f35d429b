//! Status flags of the closed-chain tick and its configuration.

/// What happened during a closed-chain computation. The caller **must** look at it: on a fatal
/// status ([`Status::is_fatal`]) the torque written by the tick is the configured safe value
/// ([`SafeOutput`]), never NaN.
///
/// Flags combine (bit set); `Status::OK` is the empty set. The flags of the whole chain are
/// constants; the per-arm ones are [`Status::arm_singular`] and [`Status::arm_ill_conditioned`]
/// for arm index `i` (0-based; displayed 1-based, `arm3_singular`).
#[must_use = "the closed-chain status reports singular Jacobians, violated closure and non-finite values"]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Status(u64);

/// Bit of arm 0's `singular` flag; arm `i` uses `ARM_SINGULAR_BIT + i`.
const ARM_SINGULAR_BIT: u32 = 16;
/// Bit of arm 0's `ill_conditioned` flag.
const ARM_ILL_BIT: u32 = 40;
/// Arms with their own flags (bits 16–39 and 40–63).
pub const MAX_FLAGGED_ARMS: usize = 24;

impl Status {
    /// Nothing to report.
    pub const OK: Status = Status(0);
    /// An input (q, q̇, command, reference, gains) holds NaN or infinity.
    pub const NON_FINITE_INPUT: Status = Status(1 << 0);
    /// A damped-least-squares inverse replaced an ill-conditioned or singular Jacobian inverse
    /// (only when [`Config::damping`] > 0); the decoupling is then approximate and the null-space
    /// commands of that arm are ignored.
    pub const DAMPED: Status = Status(1 << 1);
    /// The object CM poses predicted by the arms differ by more than the tolerances.
    pub const CLOSURE_POSITION: Status = Status(1 << 2);
    /// `|A q̇|∞` exceeds [`Config::closure_vel_tol`].
    pub const CLOSURE_VELOCITY: Status = Status(1 << 3);
    /// The closed-chain inertia `D` or `A D⁻¹ Aᵀ` could not be factorised.
    pub const MODEL_SINGULAR: Status = Status(1 << 4);
    /// A computed output was not finite.
    pub const NON_FINITE_OUTPUT: Status = Status(1 << 5);
    /// The result was not usable and the output holds the safe value.
    pub const FATAL: Status = Status(1 << 6);
    /// A joint position lies outside its URDF `<limit lower upper>` (continuous joints have
    /// none). Informational: the tick still computes the torque.
    pub const JOINT_LIMIT: Status = Status(1 << 7);
    /// A commanded joint torque exceeds its URDF `<limit effort>` (absent or non-positive
    /// efforts count as unlimited). With [`Config::saturate_effort`] the torque written is clamped
    /// to `±effort`; without it the unclamped torque is written.
    pub const EFFORT_LIMIT: Status = Status(1 << 8);
    /// An argument could not be used: a null or misaligned pointer, or an out-of-range enum
    /// value, passed through the C ABI (`coopdyn-capi`; the Rust API's types rule these out).
    /// Raised together with [`Status::FATAL`]; nothing was computed.
    pub const INVALID_ARGUMENT: Status = Status(1 << 9);
    /// A panic was caught at the C ABI boundary (`coopdyn-capi`): a bug in coopdyn, never an
    /// expected outcome. Raised together with [`Status::FATAL`].
    pub const INTERNAL_ERROR: Status = Status(1 << 10);

    /// Arm `i`'s (0-based) Jacobian is singular (zero pivot / no null vector). Arms beyond
    /// [`MAX_FLAGGED_ARMS`] share the last arm's flag.
    pub const fn arm_singular(i: usize) -> Status {
        Status(1 << (ARM_SINGULAR_BIT + Self::flag_index(i)))
    }
    /// Arm `i`'s Jacobian pivot ratio is below [`Config::cond_threshold`] (also set when
    /// singular).
    pub const fn arm_ill_conditioned(i: usize) -> Status {
        Status(1 << (ARM_ILL_BIT + Self::flag_index(i)))
    }
    const fn flag_index(i: usize) -> u32 {
        if i < MAX_FLAGGED_ARMS {
            i as u32
        } else {
            MAX_FLAGGED_ARMS as u32 - 1
        }
    }
    /// Some arm's Jacobian is singular.
    pub const fn any_arm_singular(self) -> bool {
        self.0 & (0xff_ffff << ARM_SINGULAR_BIT) != 0
    }
    /// Some arm's Jacobian is ill-conditioned.
    pub const fn any_arm_ill_conditioned(self) -> bool {
        self.0 & (0xff_ffff << ARM_ILL_BIT) != 0
    }

    /// No flag set.
    pub const fn is_ok(self) -> bool {
        self.0 == 0
    }
    /// The output was replaced by the safe value.
    pub const fn is_fatal(self) -> bool {
        self.0 & Self::FATAL.0 != 0
    }
    /// All flags of `other` are set.
    pub const fn contains(self, other: Status) -> bool {
        self.0 & other.0 == other.0
    }
    /// Any flag of `other` is set.
    pub const fn intersects(self, other: Status) -> bool {
        self.0 & other.0 != 0
    }
    /// Union.
    pub const fn union(self, other: Status) -> Status {
        Status(self.0 | other.0)
    }
    /// Raw bits: the chain's flags in bits 0–10 (the constants above), arm `i`'s `singular` in bit
    /// 16 + i and `ill_conditioned` in bit 40 + i.
    pub const fn bits(self) -> u64 {
        self.0
    }
    /// The status with these raw bits (the inverse of [`Status::bits`]; bits without a flag are
    /// kept and ignored by [`Status::names`]).
    pub const fn from_bits(bits: u64) -> Status {
        Status(bits)
    }
    /// Names of the set flags, for logs: `non_finite_input`, then every arm's `armK_singular`,
    /// every arm's `armK_ill_conditioned` (K 1-based), then the other chain flags.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        const CHAIN: [(u32, &str); 10] = [
            (1, "damped"),
            (2, "closure_position"),
            (3, "closure_velocity"),
            (4, "model_singular"),
            (5, "non_finite_output"),
            (6, "fatal"),
            (7, "joint_limit"),
            (8, "effort_limit"),
            (9, "invalid_argument"),
            (10, "internal_error"),
        ];
        let first = core::iter::once((0, "non_finite_input"));
        let singular = SINGULAR_NAMES
            .iter()
            .enumerate()
            .map(|(i, n)| (ARM_SINGULAR_BIT + i as u32, *n));
        let ill = ILL_NAMES
            .iter()
            .enumerate()
            .map(|(i, n)| (ARM_ILL_BIT + i as u32, *n));
        first
            .chain(singular)
            .chain(ill)
            .chain(CHAIN)
            .filter(move |(bit, _)| self.0 & (1 << bit) != 0)
            .map(|(_, n)| n)
    }
}

macro_rules! arm_flag_names {
    ($suffix:literal: $($k:literal)+) => {
        [$(concat!("arm", $k, "_", $suffix)),+]
    };
}

const SINGULAR_NAMES: [&str; MAX_FLAGGED_ARMS] = arm_flag_names!("singular":
    1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24);
const ILL_NAMES: [&str; MAX_FLAGGED_ARMS] = arm_flag_names!("ill_conditioned":
    1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24);

impl core::ops::BitOr for Status {
    type Output = Status;
    fn bitor(self, rhs: Status) -> Status {
        self.union(rhs)
    }
}

impl core::ops::BitOrAssign for Status {
    fn bitor_assign(&mut self, rhs: Status) {
        *self = self.union(rhs);
    }
}

impl core::fmt::Display for Status {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.is_ok() {
            return f.write_str("ok");
        }
        for (i, n) in self.names().enumerate() {
            if i > 0 {
                f.write_str("|")?;
            }
            f.write_str(n)?;
        }
        Ok(())
    }
}

/// What the tick writes to the torque output on a fatal status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SafeOutput {
    /// Zero torque.
    Zero,
    /// Leave the caller's output buffer untouched (the last valid torque).
    HoldLast,
}

/// Tolerances and fallbacks of the closed-chain layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Pivot ratio `min|u_ii| / max|u_ii|` of the LU of `[J_i; Z_iᵀ]` below which arm i's
    /// Jacobian counts as ill-conditioned (default 1e-6).
    pub cond_threshold: f64,
    /// Damped-least-squares factor λ (`J⁺ ≈ Jᵀ(JJᵀ + λ²I)⁻¹`) used instead of failing when the
    /// Jacobian is ill-conditioned or singular; 0 disables the fallback (default 0).
    pub damping: f64,
    /// Object CM position closure tolerance (m, default 1e-3): every arm's prediction of the
    /// object CM against arm 1's.
    pub closure_pos_tol: f64,
    /// Object orientation closure tolerance (rad, default 1e-2).
    pub closure_rot_tol: f64,
    /// Velocity closure tolerance on `|A q̇|∞` (default 1e-2).
    pub closure_vel_tol: f64,
    /// Treat a closure violation as fatal (default true).
    pub closure_fatal: bool,
    /// Output on a fatal status (default zero torque).
    pub safe_output: SafeOutput,
    /// Clamp each commanded torque to its URDF effort limit `±effort` (the status still
    /// reports [`Status::EFFORT_LIMIT`]; default false: report only).
    pub saturate_effort: bool,
}

impl Config {
    /// The defaults listed on the fields.
    pub const DEFAULT: Config = Config {
        cond_threshold: 1e-6,
        damping: 0.0,
        closure_pos_tol: 1e-3,
        closure_rot_tol: 1e-2,
        closure_vel_tol: 1e-2,
        closure_fatal: true,
        safe_output: SafeOutput::Zero,
        saturate_effort: false,
    };
}

impl Default for Config {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::ToString;
    use std::vec::Vec;

    fn names(s: Status) -> Vec<&'static str> {
        s.names().collect()
    }

    #[test]
    fn two_arm_names_keep_their_order() {
        let all = Status::NON_FINITE_INPUT
            | Status::arm_singular(0)
            | Status::arm_singular(1)
            | Status::arm_ill_conditioned(0)
            | Status::arm_ill_conditioned(1)
            | Status::DAMPED
            | Status::CLOSURE_POSITION
            | Status::CLOSURE_VELOCITY
            | Status::MODEL_SINGULAR
            | Status::NON_FINITE_OUTPUT
            | Status::FATAL
            | Status::JOINT_LIMIT
            | Status::EFFORT_LIMIT
            | Status::INVALID_ARGUMENT
            | Status::INTERNAL_ERROR;
        assert_eq!(
            names(all),
            [
                "non_finite_input",
                "arm1_singular",
                "arm2_singular",
                "arm1_ill_conditioned",
                "arm2_ill_conditioned",
                "damped",
                "closure_position",
                "closure_velocity",
                "model_singular",
                "non_finite_output",
                "fatal",
                "joint_limit",
                "effort_limit",
                "invalid_argument",
                "internal_error",
            ]
        );
        assert_eq!(Status::OK.to_string(), "ok");
        assert_eq!(
            (Status::arm_ill_conditioned(0) | Status::FATAL).to_string(),
            "arm1_ill_conditioned|fatal"
        );
    }

    #[test]
    fn every_arm_has_its_own_flags() {
        let mut seen = Status::OK;
        for i in 0..MAX_FLAGGED_ARMS {
            let (s, ill) = (Status::arm_singular(i), Status::arm_ill_conditioned(i));
            assert!(
                !seen.intersects(s) && !seen.intersects(ill),
                "arm {i} shares a bit"
            );
            assert_eq!(names(s), [SINGULAR_NAMES[i]]);
            assert_eq!(names(ill), [ILL_NAMES[i]]);
            assert!(s.any_arm_singular() && !s.any_arm_ill_conditioned());
            assert!(ill.any_arm_ill_conditioned() && !ill.any_arm_singular());
            seen |= s | ill;
        }
        assert_eq!(Status::arm_singular(2).to_string(), "arm3_singular");
        assert_eq!(
            Status::arm_ill_conditioned(23).to_string(),
            "arm24_ill_conditioned"
        );
        // Arms beyond the flagged ones share the last flag instead of overflowing the shift.
        assert_eq!(Status::arm_singular(100), Status::arm_singular(23));
        // No arm flag overlaps a chain flag.
        let chain = Status::NON_FINITE_INPUT
            | Status::DAMPED
            | Status::CLOSURE_POSITION
            | Status::CLOSURE_VELOCITY
            | Status::MODEL_SINGULAR
            | Status::NON_FINITE_OUTPUT
            | Status::FATAL
            | Status::JOINT_LIMIT
            | Status::EFFORT_LIMIT
            | Status::INVALID_ARGUMENT
            | Status::INTERNAL_ERROR;
        assert!(!seen.intersects(chain));
        assert!(!chain.any_arm_singular() && !chain.any_arm_ill_conditioned());
    }
}
