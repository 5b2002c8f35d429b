//! The state of a moving pair at `(q, q̇)` and a base state: the fixed-base layer's tick state and
//! full state with every tip placed on the moving base (world pose, world `J`, twist
//! `X_i v_b + J_i q̇_i`, classical `J̇q̇` with the base's twist), plus the base frame.

use super::frames::{BaseFrame, BaseState};
use super::{BaseKind, MovingChain, MovingPair};
use crate::arm::TipKinematics;
use crate::closed_chain::arm_state::TipState;
use crate::closed_chain::status::{Config, Status};
use crate::closed_chain::tick::Placement;
use crate::closed_chain::{ClosedChain, State, TickState};
use nalgebra::Vector3;

/// The tick's state of a moving pair.
pub struct MovingTickState<P: MovingPair<M, NA>, const M: usize, const NA: usize> {
    /// The arms (tips in the world, on the moving base), the object, the closure, the status.
    pub tick: TickState<P, M, NA>,
    /// The base's pose and twist (zero twist when `kind` is [`BaseKind::Fixed`]).
    pub base: BaseFrame,
    /// How the base moves.
    pub kind: BaseKind,
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingTickState<P, M, NA> {
    /// A placeholder to fill with [`MovingChain::tick_state_in`].
    pub const EMPTY: Self = MovingTickState {
        tick: TickState::EMPTY,
        base: BaseFrame::IDENTITY,
        kind: BaseKind::Fixed,
    };
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> Clone for MovingTickState<P, M, NA> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> Copy for MovingTickState<P, M, NA> {}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> core::fmt::Debug
    for MovingTickState<P, M, NA>
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("MovingTickState")
            .field("tick", &self.tick)
            .field("base", &self.base)
            .field("kind", &self.kind)
            .finish()
    }
}

/// The full state of a moving pair: the fixed-base layer's [`State`] on the placed tips (its
/// distribution blocks, `Λ`, object twist are those of the moving system) and the base.
pub struct MovingState<P: MovingPair<M, NA>, const M: usize, const NA: usize> {
    /// Arms, object, distribution (tips on the moving base).
    pub state: State<P, M, NA>,
    /// The base's pose and twist.
    pub base: BaseFrame,
    /// How the base moves.
    pub kind: BaseKind,
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> Clone for MovingState<P, M, NA> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> Copy for MovingState<P, M, NA> {}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> core::fmt::Debug
    for MovingState<P, M, NA>
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("MovingState")
            .field("state", &self.state)
            .field("base", &self.base)
            .field("kind", &self.kind)
            .finish()
    }
}

/// The tick places every arm's tip on the base ([`BaseFrame::place`]) and adds the base's share of
/// the tip twist, `X_i v_b`.
impl Placement for BaseFrame {
    #[inline(always)]
    fn place<const N: usize>(&self, kin: &mut TipKinematics<N>, qd: &[f64; N]) {
        BaseFrame::place(self, kin, qd);
    }
    #[inline(always)]
    fn finish<const M: usize>(&self, tip: &mut TipState<M>) {
        tip.twist += self.twist_at::<M>(&tip.p);
    }
}

impl<P: MovingPair<M, NA>, const M: usize, const NA: usize> MovingChain<P, M, NA> {
    /// The base frame the layer computes with: `base`, its twist dropped for a welded base.
    pub fn frame(base: &BaseState<M>, kind: BaseKind) -> BaseFrame {
        let mut frame = BaseFrame::of(base);
        if kind == BaseKind::Fixed {
            frame.v = Vector3::zeros();
            frame.w = Vector3::zeros();
        }
        frame
    }

    /// The tick's state at `(q, q̇)` on a base at `base` moving as `kind` (status rules as
    /// [`ClosedChain::tick_state`]; a non-finite base state is a non-finite input). `base.rot`
    /// must be a rotation (the layer does not re-orthonormalise it).
    pub fn tick_state(
        q: &P::Joints,
        qd: &P::Joints,
        base: &BaseState<M>,
        kind: BaseKind,
        cfg: &Config,
    ) -> MovingTickState<P, M, NA> {
        let mut ts = MovingTickState::EMPTY;
        Self::tick_state_in(q, qd, base, kind, cfg, &mut ts);
        ts
    }

    /// [`Self::tick_state`] into `ts` (every field overwritten; no kilobyte-sized moves).
    #[inline(always)]
    pub fn tick_state_in(
        q: &P::Joints,
        qd: &P::Joints,
        base: &BaseState<M>,
        kind: BaseKind,
        cfg: &Config,
        ts: &mut MovingTickState<P, M, NA>,
    ) {
        let () = Self::CHECK;
        ts.base = Self::frame(base, kind);
        ts.kind = kind;
        ClosedChain::<P, M, NA>::tick_state_with(q, qd, cfg, &mut ts.tick, &ts.base);
        if !base.is_finite() {
            ts.tick.status |= Status::NON_FINITE_INPUT | Status::FATAL;
        }
    }

    /// The full state ([`ClosedChain::state`] on the placed tips).
    pub fn state(
        q: &P::Joints,
        qd: &P::Joints,
        base: &BaseState<M>,
        kind: BaseKind,
        cfg: &Config,
    ) -> MovingState<P, M, NA> {
        let ts = Self::tick_state(q, qd, base, kind, cfg);
        MovingState {
            state: ClosedChain::<P, M, NA>::state_of(ts.tick),
            base: ts.base,
            kind,
        }
    }
}
