//! The arms of a closed chain as one set: a tuple of [`Member`]s, one per `[[arm]]` of pair.toml in
//! order, so the number of arms is the tuple's length and every arm keeps its own fixed sizes
//! (`N` joints, `K = N − M` redundant degrees).
//!
//! The layer reaches the arms through [`ArmSet`]: their states as one value (a tuple of
//! [`ArmState`]s, filled in place), their tip states side by side ([`ArmSet::tips`], what the
//! object kernels read), their joint and effort limits, and a visitor ([`ArmVisitor`],
//! [`ArmVisitorMut`]) called with each arm's kernels, sizes, state and place in the stacked vectors
//! ([`ArmAt`]). Every per-arm step of the layer (factorisation, torques, matrix blocks, the
//! tracking law's null-space damping) is one visitor, written once, generic over the arm.
//! Everything is monomorphised: the loop over the arms is unrolled at compile time.

use super::arm_state::{ArmState, TipState};
use super::bounds::JointBounds;
use crate::arm::{Arm, FloatingArm};
use crate::model::ArmModel;
use core::marker::PhantomData;

/// Arm `A` (kernels implementing [`Arm<N>`]) with `N` joints and `K = N − M` redundant degrees, as a
/// member of an arm set.
pub struct Member<A, const N: usize, const K: usize>(PhantomData<A>);

/// Where an arm sits among the set's stacked vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArmAt {
    /// 0-based arm index (pair.toml order).
    pub index: usize,
    /// Offset of the arm's joints in `q`, `q̇`, `τ` (the joint counts of the arms before it).
    pub joints: usize,
    /// Offset of the arm's null-space coordinates among the null-space entries of `ν` (which
    /// follow the `M` object entries): the redundant degrees of the arms before it.
    pub null: usize,
}

impl ArmAt {
    /// The first arm.
    pub const FIRST: ArmAt = ArmAt {
        index: 0,
        joints: 0,
        null: 0,
    };

    /// The next arm's place, after an arm with `n` joints and `k` redundant degrees.
    #[inline(always)]
    pub const fn next(self, n: usize, k: usize) -> ArmAt {
        ArmAt {
            index: self.index + 1,
            joints: self.joints + n,
            null: self.null + k,
        }
    }
}

/// A per-arm step that reads the arm's state.
pub trait ArmVisitor<const M: usize> {
    /// Called once per arm, in order.
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        state: &ArmState<N, M, K>,
    );
    /// Called for two arms of the same size at once ([`Pair::for_each_arm`](super::Pair::for_each_arm)
    /// groups arms that share their chain's kernels), for steps that run them in lanes; by
    /// default [`ArmVisitor::arm`] on each.
    #[inline(always)]
    fn arm_pair<A: Arm<N>, B: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: [ArmAt; 2],
        a: &ArmState<N, M, K>,
        b: &ArmState<N, M, K>,
    ) {
        self.arm::<A, N, K>(at[0], a);
        self.arm::<B, N, K>(at[1], b);
    }
}

/// A per-arm step that updates the arm's state.
pub trait ArmVisitorMut<const M: usize> {
    /// Called once per arm, in order.
    fn arm<A: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        state: &mut ArmState<N, M, K>,
    );
    /// [`ArmVisitor::arm_pair`], updating the states.
    #[inline(always)]
    fn arm_pair<A: Arm<N>, B: Arm<N>, const N: usize, const K: usize>(
        &mut self,
        at: [ArmAt; 2],
        a: &mut ArmState<N, M, K>,
        b: &mut ArmState<N, M, K>,
    ) {
        self.arm::<A, N, K>(at[0], a);
        self.arm::<B, N, K>(at[1], b);
    }
}

/// A per-arm step that needs only the arm's kernels and sizes (no state): tools that call the
/// kernels themselves (projection onto the closure, timing).
pub trait KernelVisitor<const M: usize> {
    /// Called once per arm, in order.
    fn arm<A: Arm<N>, const N: usize, const K: usize>(&mut self, at: ArmAt);
}

/// One member of an arm set (implemented by [`Member`]).
pub trait SetArm<const M: usize> {
    /// Joints `N`.
    const JOINTS: usize;
    /// Redundant degrees `K = N − M`.
    const REDUNDANT: usize;
    /// The arm's resolved chain.
    const MODEL: ArmModel;
    /// The arm's state, `ArmState<N, M, K>`.
    type State: Copy + core::fmt::Debug;
    /// Nothing computed yet.
    const EMPTY: Self::State;
    /// The tip's pose, twist and `J̇ q̇` in `state`.
    fn tip(state: &Self::State) -> &TipState<M>;
    /// Call `v` with this arm.
    fn visit<V: ArmVisitor<M>>(at: ArmAt, state: &Self::State, v: &mut V);
    /// Call `v` with this arm, mutably.
    fn visit_mut<V: ArmVisitorMut<M>>(at: ArmAt, state: &mut Self::State, v: &mut V);
    /// Call `v` with this arm's kernels.
    fn visit_kernels<V: KernelVisitor<M>>(at: ArmAt, v: &mut V);
    /// Some position of `q` (this arm's joints) lies outside its URDF limits.
    fn beyond_limits(q: &[f64]) -> bool;
    /// Copy `t` (this arm's torques) to `out`, clamping to the effort limits with `saturate`;
    /// `true` when some entry exceeds its limit.
    fn apply_effort(t: &[f64], saturate: bool, out: &mut [f64]) -> bool;
}

impl<A: Arm<N>, const N: usize, const K: usize> Member<A, N, K> {
    /// The arm's joint and effort limits as constant arrays.
    const BOUNDS: JointBounds<N> = JointBounds::new(A::MODEL.joints);
}

impl<A: Arm<N>, const N: usize, const K: usize, const M: usize> SetArm<M> for Member<A, N, K> {
    const JOINTS: usize = N;
    const REDUNDANT: usize = K;
    const MODEL: ArmModel = A::MODEL;
    type State = ArmState<N, M, K>;
    const EMPTY: Self::State = ArmState::EMPTY;

    #[inline(always)]
    fn tip(state: &Self::State) -> &TipState<M> {
        &state.tip
    }
    #[inline(always)]
    fn visit<V: ArmVisitor<M>>(at: ArmAt, state: &Self::State, v: &mut V) {
        v.arm::<A, N, K>(at, state);
    }
    #[inline(always)]
    fn visit_mut<V: ArmVisitorMut<M>>(at: ArmAt, state: &mut Self::State, v: &mut V) {
        v.arm::<A, N, K>(at, state);
    }
    #[inline(always)]
    fn visit_kernels<V: KernelVisitor<M>>(at: ArmAt, v: &mut V) {
        v.arm::<A, N, K>(at);
    }
    #[inline(always)]
    fn beyond_limits(q: &[f64]) -> bool {
        Self::BOUNDS.beyond_limits(q)
    }
    #[inline(always)]
    fn apply_effort(t: &[f64], saturate: bool, out: &mut [f64]) -> bool {
        Self::BOUNDS.apply_effort(t, saturate, out)
    }
}

/// A per-arm step of the moving-base layer, which calls the arm's [`FloatingArm`] kernels.
pub trait FloatingVisitor<const M: usize> {
    /// Called once per arm, in order.
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        state: &ArmState<N, M, K>,
    );
}

/// [`FloatingVisitor`], updating the arm's state.
pub trait FloatingVisitorMut<const M: usize> {
    /// Called once per arm, in order.
    fn arm<A: FloatingArm<N>, const N: usize, const K: usize>(
        &mut self,
        at: ArmAt,
        state: &mut ArmState<N, M, K>,
    );
}

/// A member of an arm set on a moving base (its kernels implement [`FloatingArm`]).
pub trait FloatingSetArm<const M: usize>: SetArm<M> {
    /// Call `v` with this arm.
    fn visit_floating<V: FloatingVisitor<M>>(at: ArmAt, state: &Self::State, v: &mut V);
    /// Call `v` with this arm, mutably.
    fn visit_floating_mut<V: FloatingVisitorMut<M>>(at: ArmAt, state: &mut Self::State, v: &mut V);
}

impl<A: FloatingArm<N>, const N: usize, const K: usize, const M: usize> FloatingSetArm<M>
    for Member<A, N, K>
{
    #[inline(always)]
    fn visit_floating<V: FloatingVisitor<M>>(at: ArmAt, state: &Self::State, v: &mut V) {
        v.arm::<A, N, K>(at, state);
    }
    #[inline(always)]
    fn visit_floating_mut<V: FloatingVisitorMut<M>>(at: ArmAt, state: &mut Self::State, v: &mut V) {
        v.arm::<A, N, K>(at, state);
    }
}

/// The arms of a pair on a moving base: every member is a [`FloatingSetArm`].
pub trait FloatingArmSet<const M: usize, const NA: usize>: ArmSet<M, NA> {
    /// Call `v` with every arm, in order.
    fn for_each_floating<V: FloatingVisitor<M>>(states: &Self::States, v: &mut V);
    /// Call `v` with every arm, in order, mutably.
    fn for_each_floating_mut<V: FloatingVisitorMut<M>>(states: &mut Self::States, v: &mut V);
}

/// `NA` arms with task dimension `M`: a tuple of [`SetArm`]s (2 to 12 of them).
pub trait ArmSet<const M: usize, const NA: usize> {
    /// `Σ N_i`.
    const JOINTS: usize;
    /// `Σ K_i`: the null-space entries of `ν`.
    const REDUNDANT: usize;
    /// Every arm's joint count.
    const DOFS: [usize; NA];
    /// Every arm's resolved chain.
    const MODELS: [ArmModel; NA];
    /// The arms' states (a tuple of `ArmState`s).
    type States: Copy + core::fmt::Debug;
    /// Nothing computed yet.
    const EMPTY: Self::States;
    /// The tips' poses, twists and `J̇ q̇`, arm by arm.
    fn tips(states: &Self::States) -> [&TipState<M>; NA];
    /// Call `v` with every arm, in order.
    fn for_each<V: ArmVisitor<M>>(states: &Self::States, v: &mut V);
    /// Call `v` with every arm, in order, mutably.
    fn for_each_mut<V: ArmVisitorMut<M>>(states: &mut Self::States, v: &mut V);
    /// Call `v` with every arm's kernels, in order.
    fn for_each_kernel<V: KernelVisitor<M>>(v: &mut V);
    /// Some position of `q` (all arms' joints, stacked) lies outside its URDF limits (NaN
    /// compares false: it is reported as non-finite input instead).
    fn beyond_limits(q: &[f64]) -> bool;
    /// Copy `t` to `out` arm by arm through [`SetArm::apply_effort`].
    fn apply_effort(t: &[f64], saturate: bool, out: &mut [f64]) -> bool;
}

macro_rules! arm_set {
    ($na:literal: $($arm:ident $i:tt),+) => {
        impl<const M: usize, $($arm: SetArm<M>),+> ArmSet<M, $na> for ($($arm,)+) {
            const JOINTS: usize = 0 $(+ $arm::JOINTS)+;
            const REDUNDANT: usize = 0 $(+ $arm::REDUNDANT)+;
            const DOFS: [usize; $na] = [$($arm::JOINTS),+];
            const MODELS: [ArmModel; $na] = [$($arm::MODEL),+];
            type States = ($($arm::State,)+);
            const EMPTY: Self::States = ($($arm::EMPTY,)+);

            #[inline(always)]
            fn tips(states: &Self::States) -> [&TipState<M>; $na] {
                [$($arm::tip(&states.$i)),+]
            }
            #[inline(always)]
            #[allow(unused_assignments)]
            fn for_each<V: ArmVisitor<M>>(states: &Self::States, v: &mut V) {
                let mut at = ArmAt::FIRST;
                $(
                    $arm::visit(at, &states.$i, v);
                    at = at.next($arm::JOINTS, $arm::REDUNDANT);
                )+
            }
            #[inline(always)]
            #[allow(unused_assignments)]
            fn for_each_mut<V: ArmVisitorMut<M>>(states: &mut Self::States, v: &mut V) {
                let mut at = ArmAt::FIRST;
                $(
                    $arm::visit_mut(at, &mut states.$i, v);
                    at = at.next($arm::JOINTS, $arm::REDUNDANT);
                )+
            }
            #[inline(always)]
            #[allow(unused_assignments)]
            fn for_each_kernel<V: KernelVisitor<M>>(v: &mut V) {
                let mut at = ArmAt::FIRST;
                $(
                    $arm::visit_kernels(at, v);
                    at = at.next($arm::JOINTS, $arm::REDUNDANT);
                )+
            }
            #[inline(always)]
            #[allow(unused_assignments)]
            fn beyond_limits(q: &[f64]) -> bool {
                let (mut out, mut at) = (false, 0);
                $(
                    out |= $arm::beyond_limits(super::flat::sub(q, at, $arm::JOINTS));
                    at += $arm::JOINTS;
                )+
                out
            }
            #[inline(always)]
            #[allow(unused_assignments)]
            fn apply_effort(t: &[f64], saturate: bool, out: &mut [f64]) -> bool {
                let (mut over, mut at) = (false, 0);
                $(
                    over |= $arm::apply_effort(
                        super::flat::sub(t, at, $arm::JOINTS),
                        saturate,
                        super::flat::sub_mut(out, at, $arm::JOINTS),
                    );
                    at += $arm::JOINTS;
                )+
                over
            }
        }

        impl<const M: usize, $($arm: FloatingSetArm<M>),+> FloatingArmSet<M, $na> for ($($arm,)+) {
            #[inline(always)]
            #[allow(unused_assignments)]
            fn for_each_floating<V: FloatingVisitor<M>>(states: &Self::States, v: &mut V) {
                let mut at = ArmAt::FIRST;
                $(
                    $arm::visit_floating(at, &states.$i, v);
                    at = at.next($arm::JOINTS, $arm::REDUNDANT);
                )+
            }
            #[inline(always)]
            #[allow(unused_assignments)]
            fn for_each_floating_mut<V: FloatingVisitorMut<M>>(states: &mut Self::States, v: &mut V) {
                let mut at = ArmAt::FIRST;
                $(
                    $arm::visit_floating_mut(at, &mut states.$i, v);
                    at = at.next($arm::JOINTS, $arm::REDUNDANT);
                )+
            }
        }
    };
}

arm_set!(2: A1 0, A2 1);
arm_set!(3: A1 0, A2 1, A3 2);
arm_set!(4: A1 0, A2 1, A3 2, A4 3);
arm_set!(5: A1 0, A2 1, A3 2, A4 3, A5 4);
arm_set!(6: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5);
arm_set!(7: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5, A7 6);
arm_set!(8: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5, A7 6, A8 7);
arm_set!(9: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5, A7 6, A8 7, A9 8);
arm_set!(10: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5, A7 6, A8 7, A9 8, A10 9);
arm_set!(11: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5, A7 6, A8 7, A9 8, A10 9, A11 10);
arm_set!(12: A1 0, A2 1, A3 2, A4 3, A5 4, A6 5, A7 6, A8 7, A9 8, A10 9, A11 10, A12 11);

/// The largest arm set ([`ArmSet`] is implemented for tuples of 2 to this many arms).
pub const MAX_ARMS: usize = 12;
