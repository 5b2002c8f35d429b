//! The closed chain on a moving base (SPEC.md §6, Swain–Morris 2003 §2, §4.2–4.3, §5): `NA` arms
//! mounted on one base body that is welded to the world, floats freely (`f_b = 0`, momentum
//! conserved) or is driven by an applied wrench `f_b` (thrusters), holding one object.
//!
//! The arms' generated kernels work in the base body frame ([`FloatingArm`]); this layer brings in
//! the base's pose and twist ([`BaseFrame`]) and couples the arms through the base:
//! - the tick's state ([`MovingTickState`], [`MovingChain::tick_state`]): every tip's world pose,
//!   world Jacobian, twist `X_i v_b + J_i q̇_i` and classical `J̇q̇` with the base's twist included,
//!   then the object's pose and twist and the closure residuals from them, as for a fixed pair;
//! - the generalised model of the base + arms tree in `ζ = [v_b; q̇]` ([`MovingMatrices`]): `H`
//!   and `c` (S eq. 4) and the closed-chain matrices of U eq. 36–47 with `J_i` replaced by the
//!   generalised Jacobian `[X_i, J_i]`, from which forward dynamics (given `τ`, and `f_b` when
//!   free-flying: `q̈`, `v̇_b`, `ε`), the reduced-order model and a U-form control law follow
//!   for every base kind ([`MovingMatrices::forward_dynamics`]);
//! - the inverse-dynamics control of S §5 ([`MovingChain::control_tick`], cheap: per-arm solves and
//!   the floating Newton–Euler kernels, one M×M solve for a free-floating base; and
//!   [`MovingChain::control_paper`], S's form: one dense system in `ζ̈` from the resolved tip
//!   accelerations, then `[f_b; τ] = H ζ̈ + c + J_gᵀ f_c`).
//!
//! The base kind is a run-time choice ([`BaseKind`]): a pair with a moving `[base]` can be run
//! with its base welded where it is (`Fixed`: `v_b = 0`, `v̇_b = 0`), floating or flying.
//!
//! Frames: world; `v_b = [v; ω]` world-aligned at the base CM (the base body frame's origin),
//! `v̇_b` the classical acceleration `[d/dt v; ω̇]`, `f_b = [f; n about the base CM]` world-aligned,
//! the base wrench applied to the base (planar pairs: `[x, y, θ_z]` entries). Everything else as
//! in [`closed_chain`](super).

mod control;
pub mod frames;
mod matrices;
mod state;
mod tracking;

pub use control::MovingControl;
pub use frames::{BaseFrame, BaseState, OriginInertia};
pub use matrices::{GeneralizedMatrices, MovingMatrices};
pub use state::{MovingState, MovingTickState};
pub use tracking::BaseCommand;

use super::arm_set::FloatingArmSet;
use super::{ClosedChain, Pair};
#[allow(unused_imports)] // doc links
use crate::arm::FloatingArm;
pub use crate::model::BaseKind;
use crate::model::BaseModel;
use core::marker::PhantomData;

/// A pair whose arms sit on a moving base (generated for pairs with a `[base]` of kind
/// `free_floating` or `free_flying`): its arms implement [`FloatingArm`], and it names the
/// sizes of its generalised model.
pub trait MovingPair<const M: usize, const NA: usize>:
    Pair<M, NA, Arms: FloatingArmSet<M, NA>>
{
    /// The base (`MODEL.base`).
    const BASE: BaseModel;
    /// The generalised model, [`MovingMatrices`]`<M + Σ N_i, NR + M, M(N − 1)>`.
    type Generalized: GeneralizedMatrices<M, NA, Eps = Self::Eps>;
}

/// The closed-chain layer of moving pair `P`; the fixed-base layer [`ClosedChain`] of the same
/// pair is reused for everything that does not involve the base.
pub struct MovingChain<P, const M: usize, const NA: usize>(PhantomData<P>);

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingChain<P, M, NA> {
    /// The (zero-sized) value.
    pub const INSTANCE: Self = MovingChain(PhantomData);
    /// `Σ N_i`.
    pub const JOINTS: usize = ClosedChain::<P, M, NA>::JOINTS;
    /// Generalised coordinates `M + Σ N_i`.
    pub const COORDS: usize = M + Self::JOINTS;

    /// Compile-time checks: the pair's base moves, the generalised sizes match.
    pub const CHECK: () = {
        let () = ClosedChain::<P, M, NA>::CHECK;
        assert!(
            P::MODEL.base.is_some(),
            "a moving pair needs PairModel::base"
        );
        assert!(
            <P::Generalized as GeneralizedMatrices<M, NA>>::COORDS == Self::COORDS,
            "Generalized must have M + Σ N_i coordinates"
        );
        assert!(
            <P::Generalized as GeneralizedMatrices<M, NA>>::NU == ClosedChain::<P, M, NA>::NU + M,
            "Generalized must have NR + M pseudovelocities"
        );
    };
}
