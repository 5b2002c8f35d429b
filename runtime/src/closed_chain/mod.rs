//! The closed-chain layer (SPEC.md §2–§5, Unseren 1997 §2–§7) for N ≥ 2 arms holding one object:
//! load distribution, constraint and pseudovelocity matrices, the closed-chain joint-space model,
//! forward dynamics, the decoupled control law (paper form and the cheap inverse-dynamics form used
//! by the tick) and an object-trajectory tracking wrapper.
//!
//! Written once, generically: a pair is a type implementing [`Pair`] (generated code does it),
//! whose [`Pair::Arms`] is a tuple of [`Member`]s — the number of arms is that tuple's length, and
//! each arm brings its own kernels and sizes. [`ClosedChain<P, M, NA>`] (task dimension `M`, `NA`
//! arms) holds every function of the layer. All storage is fixed-size (nalgebra `SMatrix` /
//! `SVector` on the stack), nothing allocates, nothing panics.
//!
//! Frames and conventions (SPEC.md §1): world frame; twists `[v; ω]` at the tip origins; `f_ci` =
//! wrench `[f; n]` by arm i on the object about tip i's origin; `r_i` = tip i → object CM;
//! `J_i` = task rows of the world-aligned tip Jacobian (all 6, or `[v_x, v_y, ω_z]` = 0, 1, 5 for
//! planar pairs, `M = 3`). Stacked vectors hold the arms in pair.toml order: `q = [q_1; …; q_N]`;
//! pseudovelocities `ν = B q̇ = [ẋ_c; W_1 q̇_1; …; W_N q̇_N]` (the object CM twist followed by the
//! null-space coordinates of the redundant arms, see [`arm_state`]); `ε` (M(N − 1) entries) has
//! block `k − 1` for the internal wrench between arm 1 and arm `k` ([`distribution`]).

// `!(a <= b)` is deliberate (NaN counts as a violation); index loops are bounded by the const sizes.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod arm_set;
pub mod arm_state;
pub mod bounds;
mod control;
pub mod distribution;
mod dynamics;
pub mod flat;
pub mod impedance;
pub mod linalg;
pub mod matrices;
pub mod moving_base;
pub mod object;
mod state;
pub mod status;
pub mod tick;
pub mod tracking;

pub use arm_set::{
    ArmAt, ArmSet, ArmVisitor, ArmVisitorMut, KernelVisitor, MAX_ARMS, Member, SetArm,
};
pub use arm_state::{ArmState, TipState};
pub use distribution::DistributionBlocks;
pub use flat::Flat;
pub use impedance::{ImpedanceCommand, ImpedanceGains};
pub use matrices::{ClosedChainMatrices, Matrices};
pub use object::{ObjectKinematics, ObjectWrenches, TipStates};
pub use state::{ClosureErrors, State};
pub use status::{Config, SafeOutput, Status};
pub use tick::TickState;
pub use tracking::{Gains, ObjectReference, TrackingState};

use crate::model::{Distribution, PairModel};
use core::marker::PhantomData;
use nalgebra::SVector;

/// One set of `NA` arms holding one object, task dimension `M` (6, or 3 for planar pairs): the
/// constants, the arm set and the sizes of the stacked vectors. Generated code implements it for
/// each pair; the layer is [`ClosedChain<Self, M, NA>`].
pub trait Pair<const M: usize, const NA: usize>: 'static {
    /// The resolved pair (arms, object, gravity, distribution).
    const MODEL: PairModel;
    /// The same, as a `'static` reference (generic code cannot promote `&P::MODEL`).
    const MODEL_REF: &'static PairModel = &Self::MODEL;
    /// The arms, a tuple of [`Member`]s in pair.toml order.
    type Arms: ArmSet<M, NA>;
    /// Joint positions, velocities, torques: `[f64; Σ N_i]`.
    type Joints: Flat;
    /// Pseudovelocities `ν` and their commanded rates `τ_p`: `SVector<f64, Σ N_i − M(N − 1)>`.
    type Nu: Flat;
    /// Internal-wrench parameters `ε` and their commands `τ_f`: `SVector<f64, M(N − 1)>`.
    type Eps: Flat;
    /// The dense closed-chain matrices of the paper form, [`Matrices`] of the pair's sizes.
    type Matrices: ClosedChainMatrices<M, NA, Joints = Self::Joints, Nu = Self::Nu, Eps = Self::Eps>;

    /// Object pose, twist and closure residuals from the tips ([`object`]); generated pairs emit
    /// this as a straight-line kernel, the default is the generic numeric version.
    fn object_kinematics(tips: &TipStates<'_, M, NA>) -> ObjectKinematics<M, NA> {
        object::generic_object_kinematics::<Self, M, NA>(tips)
    }

    /// Calls `v` with every arm (pair.toml order), arms that share their chain's kernels two at a
    /// time ([`ArmVisitor::arm_pair`]) so that the tick's per-arm steps run them in lanes
    /// ([`crate::lanes`]). Generated pairs group their arms so; the default visits them one at a
    /// time ([`ArmSet::for_each`]).
    #[inline(always)]
    fn for_each_arm<V: ArmVisitor<M>>(states: &<Self::Arms as ArmSet<M, NA>>::States, v: &mut V) {
        <Self::Arms as ArmSet<M, NA>>::for_each(states, v)
    }

    /// [`Pair::for_each_arm`], updating the states.
    #[inline(always)]
    fn for_each_arm_mut<V: ArmVisitorMut<M>>(
        states: &mut <Self::Arms as ArmSet<M, NA>>::States,
        v: &mut V,
    ) {
        <Self::Arms as ArmSet<M, NA>>::for_each_mut(states, v)
    }

    /// Per-arm task accelerations and contact wrenches for a commanded object acceleration `xdd`
    /// and internal wrench `eps` (the `M(N − 1)` entries of `ε`) ([`object`]); generated pairs
    /// emit this as a kernel.
    fn object_wrenches(
        k: &ObjectKinematics<M, NA>,
        xdd: &SVector<f64, M>,
        eps: &[f64],
        jdqd: [&SVector<f64, M>; NA],
    ) -> ObjectWrenches<M, NA> {
        object::generic_object_wrenches::<Self, M, NA>(k, xdd, eps, jdqd)
    }
}

/// The closed-chain layer of pair `P` (task dimension `M`, `NA` arms). Every function is an
/// associated function; the value is zero-sized ([`ClosedChain::INSTANCE`], for registries).
pub struct ClosedChain<P, const M: usize, const NA: usize>(PhantomData<P>);

impl<P: Pair<M, NA>, const M: usize, const NA: usize> ClosedChain<P, M, NA> {
    /// The (zero-sized) value.
    pub const INSTANCE: Self = ClosedChain(PhantomData);

    /// `Σ N_i`.
    pub const JOINTS: usize = <P::Arms as ArmSet<M, NA>>::JOINTS;
    /// `M(N − 1)`: entries of `ε`.
    pub const EPS: usize = M * (NA - 1);
    /// `Σ N_i − M(N − 1)`: entries of `ν`.
    pub const NU: usize = Self::JOINTS - Self::EPS;

    /// Compile-time checks of the pair's sizes against its arms and model (evaluated wherever
    /// the layer is used: a pair whose sizes do not match does not build).
    pub const CHECK: () = {
        assert!(NA >= 2, "a closed chain needs at least two arms");
        assert!(
            M == if P::MODEL.planar { 3 } else { 6 },
            "M must be 6 (3 for planar pairs)"
        );
        assert!(
            P::MODEL.arms.len() == NA,
            "the model has a different arm count"
        );
        let dofs = <P::Arms as ArmSet<M, NA>>::DOFS;
        let mut i = 0;
        while i < NA {
            assert!(
                P::MODEL.arms[i].joints.len() == dofs[i],
                "an arm of the model has a different joint count than its kernels"
            );
            assert!(dofs[i] >= M, "each arm needs at least M joints");
            i += 1;
        }
        assert!(
            <P::Joints as Flat>::LEN == Self::JOINTS,
            "Joints must have Σ N_i entries"
        );
        assert!(
            <P::Eps as Flat>::LEN == Self::EPS,
            "Eps must have M(N − 1) entries"
        );
        assert!(
            <P::Nu as Flat>::LEN == Self::NU,
            "Nu must have Σ N_i − M(N − 1) entries"
        );
        assert!(
            Self::NU == M + <P::Arms as ArmSet<M, NA>>::REDUNDANT,
            "Nu must hold the object twist and the null-space coordinates"
        );
        if let Distribution::Weighted { c } = P::MODEL.distribution {
            assert!(c.len() == NA, "weighted distribution needs one c per arm");
            let mut s = -1.0;
            let mut i = 0;
            while i < c.len() {
                s += c[i];
                i += 1;
            }
            assert!(s < 1e-9 && s > -1e-9, "weighted distribution needs Σ c = 1");
        }
    };

    /// A pseudovelocity-sized vector (`ν`, `ν̇`, `τ_p`, ...) from its object part and the arms'
    /// null-space parts (`null` holds them stacked, arm by arm).
    pub fn stack_nu(object: &SVector<f64, M>, null: &[f64]) -> P::Nu {
        P::Nu::from_fn(|r| {
            if r < M {
                object[r]
            } else {
                null.get(r - M).copied().unwrap_or(0.0)
            }
        })
    }

    /// The object part (first `M` entries) of a pseudovelocity-sized vector.
    pub fn nu_object(nu: &P::Nu) -> SVector<f64, M> {
        flat::task_vec::<M>(nu.as_flat(), 0)
    }
}
