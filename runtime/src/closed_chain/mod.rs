//! The closed-chain layer (SPEC.md §2–§4, Unseren 1997 §2–§7): load distribution, constraint and
//! pseudovelocity matrices, the closed-chain joint-space model, forward dynamics, the decoupled
//! control law (paper form and the cheap inverse-dynamics form used by the tick) and an
//! object-trajectory tracking wrapper.
//!
//! Written once, generically: every pair instantiates [`ClosedChain`] with its kernels and sizes,
//! e.g. `ClosedChain<Kernels, arm1::Kernels, arm2::Kernels, 6, 6, 12, 6, 6>`. All storage is
//! fixed-size (nalgebra `SMatrix`/`SVector` on the stack), nothing allocates, nothing panics.
//!
//! Frames and conventions (SPEC.md §1): world frame; twists `[v; ω]` at the tip origins; `f_ci` =
//! wrench `[f; n]` by arm i on the object about tip i's origin; `r_i` = tip i → object CM;
//! `J_i` = task rows of the world-aligned tip Jacobian (all 6, or `[v_x, v_y, ω_z]` = 0, 1, 5 for
//! planar pairs, `M = 3`). Pseudovelocities `ν = B q̇ = [ẋ_c; W_1 q̇_1; W_2 q̇_2]`: the object CM
//! twist followed by the null-space coordinates of the redundant arms (see [`arm_state`]).

// `!(a <= b)` is deliberate (NaN counts as a violation); index loops are bounded by the const sizes.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod arm_state;
pub mod bounds;
#[cfg(feature = "std")]
pub mod checks;
mod control;
pub mod distribution;
#[cfg(feature = "std")]
pub mod dynamic;
pub mod linalg;
mod model;
pub mod object;
mod state;
pub mod status;
pub mod tick;
pub mod tracking;

pub use arm_state::ArmState;
pub use distribution::DistributionBlocks;
pub use model::Matrices;
pub use object::{ObjectKinematics, ObjectWrenches, TipStates};
pub use state::{ClosureErrors, State};
pub use status::{Config, SafeOutput, Status};
pub use tick::TickState;
pub use tracking::{Gains, ObjectReference, TrackingState};

use crate::arm::Arm;
use crate::model::{Distribution, PairModel};
use core::marker::PhantomData;
use nalgebra::SVector;

/// The pair's constants; generated code implements it for its pair type.
pub trait PairConsts {
    /// The resolved pair (arms, object, gravity, distribution).
    const MODEL: PairModel;
    /// The same, as a `'static` reference (generic code cannot promote `&P::MODEL`).
    const MODEL_REF: &'static PairModel = &Self::MODEL;

    /// Object pose, twist and closure residuals from both tips ([`object`]); generated pairs
    /// emit this as a straight-line kernel, the default is the generic numeric version.
    fn object_kinematics<const M: usize>(
        tips: &object::TipStates<'_, M>,
    ) -> object::ObjectKinematics<M> {
        object::generic_object_kinematics::<Self, M>(tips)
    }

    /// Per-arm task accelerations and contact wrenches for a commanded object acceleration `xdd`
    /// and internal wrench `eps` ([`object`]); generated pairs emit this as a kernel.
    fn object_wrenches<const M: usize>(
        k: &object::ObjectKinematics<M>,
        xdd: &nalgebra::SVector<f64, M>,
        eps: &nalgebra::SVector<f64, M>,
        jdqd: [&nalgebra::SVector<f64, M>; 2],
    ) -> object::ObjectWrenches<M> {
        object::generic_object_wrenches::<Self, M>(k, xdd, eps, jdqd)
    }
}

/// The closed-chain layer of one pair: `P` the pair constants, `A1`/`A2` the arms' kernels,
/// `N1`, `N2` their joint counts, `N12 = N1 + N2`, `M` the task dimension (6, or 3 when
/// `P::MODEL.planar`), `NR = N12 − M` the number of pseudovelocities. The relations are checked
/// at compile time. All functionality is in associated functions.
pub struct ClosedChain<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
>(PhantomData<(P, A1, A2)>);

impl<
    P,
    A1,
    A2,
    const N1: usize,
    const N2: usize,
    const N12: usize,
    const M: usize,
    const NR: usize,
    const K1: usize,
    const K2: usize,
> ClosedChain<P, A1, A2, N1, N2, N12, M, NR, K1, K2>
where
    P: PairConsts,
    A1: Arm<N1>,
    A2: Arm<N2>,
{
    /// Compile-time checks of the const relations (evaluated when the type is used).
    pub const CHECK: () = {
        assert!(N1 + N2 == N12, "N12 must equal N1 + N2");
        assert!(
            M == if P::MODEL.planar { 3 } else { 6 },
            "M must be 6 (3 for planar pairs)"
        );
        assert!(NR + M == N12, "NR must equal N12 - M");
        assert!(N1 >= M && N2 >= M, "each arm needs at least M joints");
        assert!(
            K1 + M == N1 && K2 + M == N2,
            "K1, K2 must equal N1 - M, N2 - M"
        );
        assert!(
            A1::MODEL.joints.len() == N1,
            "arm 1 model has a different joint count"
        );
        assert!(
            A2::MODEL.joints.len() == N2,
            "arm 2 model has a different joint count"
        );
        assert!(
            P::MODEL.arms[0].joints.len() == N1,
            "pair arm 1 has a different joint count"
        );
        assert!(
            P::MODEL.arms[1].joints.len() == N2,
            "pair arm 2 has a different joint count"
        );
        if let Distribution::Weighted { c } = P::MODEL.distribution {
            let s = c[0] + c[1] - 1.0;
            assert!(
                s < 1e-9 && s > -1e-9,
                "weighted distribution needs c1 + c2 = 1"
            );
        }
    };

    /// Joint and effort limits of both arms, as flat arrays (built at compile time).
    pub const BOUNDS: bounds::JointBounds<N12> =
        bounds::JointBounds::new(A1::MODEL.joints, A2::MODEL.joints);

    /// A pseudovelocity-sized vector (`ν`, `ν̇`, `τ_p`, ...) from its object part and the two
    /// arms' null-space parts, in that order.
    pub fn stack_nu(
        object: &SVector<f64, M>,
        null1: &SVector<f64, K1>,
        null2: &SVector<f64, K2>,
    ) -> SVector<f64, NR> {
        SVector::from_fn(|r, _| {
            if r < M {
                object[r]
            } else if r < M + K1 {
                null1[r - M]
            } else {
                null2[r - M - K1]
            }
        })
    }

    /// The (zero-sized) value, for `&'static dyn` registries.
    pub const INSTANCE: Self = ClosedChain(PhantomData);
}
