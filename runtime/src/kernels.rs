//! Traits the generated code implements, so tools (the CLI, tests, the simulator) can serve any
//! compiled-in pair by name. The typed, fixed-size free functions of each generated `armN` module
//! are the fast path; these slice-based traits add length checks and are object safe.

use crate::model::{ArmModel, PairModel};

/// Why a slice-based call was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[must_use]
pub enum CallError {
    /// An argument slice had the wrong length.
    Length {
        argument: &'static str,
        expected: usize,
        got: usize,
    },
}

impl core::fmt::Display for CallError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CallError::Length {
                argument,
                expected,
                got,
            } => {
                write!(f, "'{argument}' has {got} entries, expected {expected}")
            }
        }
    }
}

/// Checks a slice's length and views it as a fixed-size array.
pub fn fixed<'a, const N: usize>(
    argument: &'static str,
    s: &'a [f64],
) -> Result<&'a [f64; N], CallError> {
    s.try_into().map_err(|_| CallError::Length {
        argument,
        expected: N,
        got: s.len(),
    })
}

/// Checks an output slice's length and views it as a fixed-size array.
pub fn fixed_mut<'a, const N: usize>(
    argument: &'static str,
    s: &'a mut [f64],
) -> Result<&'a mut [f64; N], CallError> {
    let got = s.len();
    s.try_into().map_err(|_| CallError::Length {
        argument,
        expected: N,
        got,
    })
}

/// Per-arm kernels (SPEC.md §1), slice-based. Matrices are row-major.
pub trait ArmKernels: Sync {
    /// The resolved chain the kernels were generated from.
    fn model(&self) -> &'static ArmModel;
    /// Number of joints `N`.
    fn dof(&self) -> usize {
        self.model().joints.len()
    }
    /// Tip position (3) and rotation (3×3, row-major into 9), world frame.
    fn tip_pose(&self, q: &[f64], p: &mut [f64], rot: &mut [f64]) -> Result<(), CallError>;
    /// `J` (6×N row-major).
    fn jacobian(&self, q: &[f64], j: &mut [f64]) -> Result<(), CallError>;
    /// `J̇ q̇` (6).
    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), CallError>;
    /// `D` (N×N row-major).
    fn mass_matrix(&self, q: &[f64], d: &mut [f64]) -> Result<(), CallError>;
    /// `C` (N): Coriolis, centrifugal and gravity.
    fn bias(&self, q: &[f64], qd: &[f64], c: &mut [f64]) -> Result<(), CallError>;
    /// `τ(q, q̇, q̈)` (N).
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), CallError>;
    /// Generator operation counts per kernel, `(kernel name, total ops)`.
    fn op_counts(&self) -> &'static [(&'static str, usize)];
}

/// One compiled-in pair.
pub trait PairKernels: Sync {
    fn model(&self) -> &'static PairModel;
    fn name(&self) -> &'static str {
        self.model().name
    }
    /// Arm `i` (0-based, pair.toml order; `None` beyond the last).
    fn arm(&self, i: usize) -> Option<&'static dyn ArmKernels>;
}
