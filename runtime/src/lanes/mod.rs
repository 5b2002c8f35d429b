//! Several arms' values computed together: [`Lanes<L>`] holds one `f64` per lane and its operators
//! act lane by lane, so a generated `_x2` kernel (the scalar kernel's straight-line text with every
//! temporary a `Lanes<2>`) computes two arms of one chain at once. Each lane performs the scalar
//! kernel's IEEE operations in the same order, so lane `l` is bit-identical to the scalar kernel on
//! arm `l`'s inputs (tested); on x86-64 the lane-wise arithmetic compiles to packed SSE2
//! (`addpd`, `mulpd`, …) without any `unsafe` or target feature.
//!
//! [`tip_kinematics_x2`] and [`inverse_dynamics_x2`] are what generated arms call from
//! [`Arm::tip_kinematics_x2`] and [`Arm::inverse_dynamics_x2`]: gather two arms' inputs into lanes,
//! run the chain's `_x2` kernel, scatter the lanes back (and apply each arm's mount). Arms of two
//! chains that differ only in the first joint's origin on the base link (dual_panda's Pandas on the
//! torso) share their inverse dynamics from that joint on ([`inverse_dynamics_root_x2`], the
//! generated `dynamicsK` kernel with each arm's [`Arm::ROOT_ACCELERATION`]: the chain's torques to
//! rounding). The joints' sines and cosines come from [`trig::sincos`], branch-free in lanes as
//! well, for every arm of the tick (libm's values to rounding: with the root dynamics, the only
//! steps that are not bit for bit the scalar path).

use crate::arm::{Arm, TipKinematics, Trig};
use crate::model::JointKind;
use core::ops::{Add, Div, Mul, Neg, Sub};

pub mod trig;

/// `L` values, one per lane, with lane-wise arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// Every lane `x` (the generated kernels' constant outputs).
    #[inline(always)]
    pub const fn splat(x: f64) -> Self {
        Lanes([x; L])
    }

    /// `f` on every lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Lanes(self.0.map(f))
    }

    /// `√x` per lane (libm, as the scalar kernels).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(libm::sqrt)
    }

    /// `sin x` per lane.
    #[inline(always)]
    pub fn sin(self) -> Self {
        self.map(libm::sin)
    }

    /// `cos x` per lane.
    #[inline(always)]
    pub fn cos(self) -> Self {
        self.map(libm::cos)
    }

    /// `(sin x, cos x)` per lane (libm's `sincos`, as the scalar kernels).
    #[inline(always)]
    pub fn sincos(self) -> (Self, Self) {
        let mut s = [0.0; L];
        let mut c = [0.0; L];
        for l in 0..L {
            (s[l], c[l]) = libm::sincos(self.0[l]);
        }
        (Lanes(s), Lanes(c))
    }

    /// Entry `k` of the result holds entry `k` of `x[l]` in lane `l`.
    #[inline(always)]
    pub fn gather<const N: usize>(x: [&[f64; N]; L]) -> [Self; N] {
        core::array::from_fn(|k| Lanes(core::array::from_fn(|l| x[l][k])))
    }
}

/// `Lanes ∘ Lanes`, `Lanes ∘ f64` and `f64 ∘ Lanes`, lane by lane.
macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, rhs: Self) -> Self {
                let mut out = self.0;
                for l in 0..L {
                    out[l] = self.0[l] $op rhs.0[l];
                }
                Lanes(out)
            }
        }
        impl<const L: usize> $trait<f64> for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, rhs: f64) -> Self {
                let mut out = self.0;
                for l in 0..L {
                    out[l] = self.0[l] $op rhs;
                }
                Lanes(out)
            }
        }
        impl<const L: usize> $trait<Lanes<L>> for f64 {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: Lanes<L>) -> Lanes<L> {
                let mut out = rhs.0;
                for l in 0..L {
                    out[l] = self $op rhs.0[l];
                }
                Lanes(out)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

/// Two lanes of a chain's `tip_kinematics_trig` outputs: `(p, R, J, J̇q̇)` in the chain's base frame.
pub type TipKinematicsX2<const N: usize> = (
    [Lanes<2>; 3],
    [[Lanes<2>; 3]; 3],
    [[Lanes<2>; N]; 6],
    [Lanes<2>; 6],
);

/// A chain's `tip_kinematics_trig_x2` kernel: `(q, sin q, cos q, q̇)` of two arms in lanes.
pub type TipKinematicsKernelX2<const N: usize> =
    fn(&[Lanes<2>; N], &[Lanes<2>; N], &[Lanes<2>; N], &[Lanes<2>; N]) -> TipKinematicsX2<N>;

/// A chain's `inverse_dynamics_trig_x2` kernel: `(q, sin q, cos q, q̇, q̈)` of two arms in lanes.
pub type InverseDynamicsKernelX2<const N: usize> = fn(
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; N],
) -> [Lanes<2>; N];

/// Arms `A` and `B` share their base-frame kernels (the same nonzero [`Arm::CHAIN`]).
#[inline(always)]
pub const fn same_chain<A: Arm<N>, B: Arm<N>, const N: usize>() -> bool {
    A::CHAIN != 0 && A::CHAIN == B::CHAIN
}

/// The joints' trigonometry of arm `A` at `q[0]` and arm `B` at `q[1]` together in lanes
/// ([`trig::sincos_each`], libm's to rounding), then [`Arm::tip_kinematics_trig`] of each, one
/// after the other (what [`Arm::tip_kinematics_x2`] does for arms of different chains).
#[inline(always)]
pub fn tip_kinematics_one_by_one<A: Arm<N>, B: Arm<N>, const N: usize>(
    q: [&[f64; N]; 2],
    qd: [&[f64; N]; 2],
) -> [(Trig<N>, TipKinematics<N>); 2] {
    let [ta, tb] = joint_trig_x2::<A, B, N>(q);
    let ka = A::tip_kinematics_trig(q[0], &ta, qd[0]);
    let kb = B::tip_kinematics_trig(q[1], &tb, qd[1]);
    [(ta, ka), (tb, kb)]
}

/// [`tip_kinematics_one_by_one`] with the chain's two-lane kernel `kernel` when `A` and `B` share
/// it ([`same_chain`]): both arms' joint trigonometry in lanes ([`trig::sincos`]: libm's to
/// rounding), both arms' base-frame tip kinematics in one call (bit for bit the scalar kernel's on
/// those sines and cosines), then each arm's mount ([`Arm::mount_tip_kinematics`]).
#[inline(always)]
pub fn tip_kinematics_x2<A: Arm<N>, B: Arm<N>, const N: usize>(
    q: [&[f64; N]; 2],
    qd: [&[f64; N]; 2],
    kernel: TipKinematicsKernelX2<N>,
) -> [(Trig<N>, TipKinematics<N>); 2] {
    if !same_chain::<A, B, N>() {
        return tip_kinematics_one_by_one::<A, B, N>(q, qd);
    }
    let q_lanes = Lanes::gather(q);
    let (sin, cos) = joint_trig::<A, B, N>(&q_lanes);
    let (p, rot, jacobian, jdqd) = kernel(&q_lanes, &sin, &cos, &Lanes::gather(qd));
    let [mut ka, mut kb] = split_tip_kinematics(&p, &rot, &jacobian, &jdqd);
    A::mount_tip_kinematics(&mut ka);
    B::mount_tip_kinematics(&mut kb);
    let ([sa, sb], [ca, cb]) = (split(&sin), split(&cos));
    [
        (Trig { sin: sa, cos: ca }, ka),
        (Trig { sin: sb, cos: cb }, kb),
    ]
}

/// One arm's joint trigonometry (`Arm::trig` of arm `A`) in lanes, two joints to a lane pair
/// ([`trig::sincos_pairs`]; libm's values to rounding), 0 and 1 for the prismatic joints: the
/// tick's for an arm it runs alone.
#[inline(always)]
pub fn joint_trig_one<A: Arm<N>, const N: usize>(q: &[f64; N]) -> Trig<N> {
    let (mut sin, mut cos) = trig::sincos_pairs(q);
    for k in 0..N {
        if !revolute::<A, N>(k) {
            (sin[k], cos[k]) = (0.0, 1.0);
        }
    }
    Trig { sin, cos }
}

/// The joints' trigonometry of arm `A` at `q[0]` and of arm `B` at `q[1]`, computed together in
/// lanes (libm's to rounding; any two arms of one size).
#[inline(always)]
pub fn joint_trig_x2<A: Arm<N>, B: Arm<N>, const N: usize>(q: [&[f64; N]; 2]) -> [Trig<N>; 2] {
    let (sin, cos) = joint_trig::<A, B, N>(&Lanes::gather(q));
    let ([sa, sb], [ca, cb]) = (split(&sin), split(&cos));
    [Trig { sin: sa, cos: ca }, Trig { sin: sb, cos: cb }]
}

/// Two arms' joint trigonometry (`Arm::trig` of arm `A` in lane 0, of `B` in lane 1) in lanes:
/// [`trig::sincos_each`] (libm's values to rounding), 0 and 1 for the prismatic joints.
#[inline(always)]
fn joint_trig<A: Arm<N>, B: Arm<N>, const N: usize>(
    q: &[Lanes<2>; N],
) -> ([Lanes<2>; N], [Lanes<2>; N]) {
    let (mut sin, mut cos) = trig::sincos_each(q);
    for k in 0..N {
        for (l, revolute) in [revolute::<A, N>(k), revolute::<B, N>(k)]
            .into_iter()
            .enumerate()
        {
            if !revolute {
                (sin[k].0[l], cos[k].0[l]) = (0.0, 1.0);
            }
        }
    }
    (sin, cos)
}

/// Joint `k` of arm `A` is revolute (prismatic joints have no trigonometry: sin 0, cos 1).
#[inline(always)]
fn revolute<A: Arm<N>, const N: usize>(k: usize) -> bool {
    matches!(A::MODEL.joints.get(k), Some(j) if j.kind == JointKind::Revolute)
}

/// The two lanes of a `tip_kinematics_trig_x2` result as two `TipKinematics`, in one pass over
/// the entries (each read once, written to both).
#[inline(always)]
fn split_tip_kinematics<const N: usize>(
    p: &[Lanes<2>; 3],
    rot: &[[Lanes<2>; 3]; 3],
    jacobian: &[[Lanes<2>; N]; 6],
    jdqd: &[Lanes<2>; 6],
) -> [TipKinematics<N>; 2] {
    let mut out = [TipKinematics {
        p: [0.0; 3],
        rot: [[0.0; 3]; 3],
        jacobian: [[0.0; N]; 6],
        jacobian_dot_qd: [0.0; 6],
    }; 2];
    let [a, b] = &mut out;
    for i in 0..3 {
        [a.p[i], b.p[i]] = p[i].0;
        for j in 0..3 {
            [a.rot[i][j], b.rot[i][j]] = rot[i][j].0;
        }
    }
    for r in 0..6 {
        for c in 0..N {
            [a.jacobian[r][c], b.jacobian[r][c]] = jacobian[r][c].0;
        }
        [a.jacobian_dot_qd[r], b.jacobian_dot_qd[r]] = jdqd[r].0;
    }
    out
}

/// Both lanes of `x` as two arrays.
#[inline(always)]
fn split<const N: usize>(x: &[Lanes<2>; N]) -> [[f64; N]; 2] {
    let mut out = [[0.0; N]; 2];
    for k in 0..N {
        [out[0][k], out[1][k]] = x[k].0;
    }
    out
}

/// [`Arm::inverse_dynamics_trig`] of arm `A` (lane 0 of every argument) and arm `B` (lane 1), one
/// after the other (what [`Arm::inverse_dynamics_x2`] does by default).
#[inline(always)]
pub fn inverse_dynamics_one_by_one<A: Arm<N>, B: Arm<N>, const N: usize>(
    q: [&[f64; N]; 2],
    t: [&Trig<N>; 2],
    qd: [&[f64; N]; 2],
    qdd: [&[f64; N]; 2],
) -> [[f64; N]; 2] {
    [
        A::inverse_dynamics_trig(q[0], t[0], qd[0], qdd[0]),
        B::inverse_dynamics_trig(q[1], t[1], qd[1], qdd[1]),
    ]
}

/// The same as [`inverse_dynamics_one_by_one`] (bit for bit) with the chain's two-lane kernel
/// `kernel` when `A` and `B` share it (joint space: no mount step).
#[inline(always)]
pub fn inverse_dynamics_x2<A: Arm<N>, B: Arm<N>, const N: usize>(
    q: [&[f64; N]; 2],
    t: [&Trig<N>; 2],
    qd: [&[f64; N]; 2],
    qdd: [&[f64; N]; 2],
    kernel: InverseDynamicsKernelX2<N>,
) -> [[f64; N]; 2] {
    if !same_chain::<A, B, N>() {
        return inverse_dynamics_one_by_one::<A, B, N>(q, t, qd, qdd);
    }
    let [q, sin, cos, qd, qdd] = joint_space_lanes(q, t, qd, qdd);
    split(&kernel(&q, &sin, &cos, &qd, &qdd))
}

/// Two arms' inverse-dynamics inputs `(q, sin q, cos q, q̇, q̈)` in lanes.
#[inline(always)]
fn joint_space_lanes<const N: usize>(
    q: [&[f64; N]; 2],
    t: [&Trig<N>; 2],
    qd: [&[f64; N]; 2],
    qdd: [&[f64; N]; 2],
) -> [[Lanes<2>; N]; 5] {
    [
        Lanes::gather(q),
        Lanes::gather([&t[0].sin, &t[1].sin]),
        Lanes::gather([&t[0].cos, &t[1].cos]),
        Lanes::gather(qd),
        Lanes::gather(qdd),
    ]
}

/// The two-lane kernel of root dynamics shared by arms of different chains (a generated
/// `dynamicsK::inverse_dynamics_root_trig_x2`): `(q, sin q, cos q, q̇, q̈, root acceleration)`.
pub type InverseDynamicsRootKernelX2<const N: usize> = fn(
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; N],
    &[Lanes<2>; 3],
) -> [Lanes<2>; N];

/// Arms `A` and `B` share their inverse dynamics from the first joint on (the same nonzero
/// [`Arm::DYNAMICS`]).
#[inline(always)]
pub const fn same_dynamics<A: Arm<N>, B: Arm<N>, const N: usize>() -> bool {
    A::DYNAMICS != 0 && A::DYNAMICS == B::DYNAMICS
}

/// [`inverse_dynamics_one_by_one`] to rounding, with the shared root-dynamics kernel `kernel` in
/// lanes when `A` and `B` share it ([`same_dynamics`]), each lane at its arm's
/// [`Arm::ROOT_ACCELERATION`].
#[inline(always)]
pub fn inverse_dynamics_root_x2<A: Arm<N>, B: Arm<N>, const N: usize>(
    q: [&[f64; N]; 2],
    t: [&Trig<N>; 2],
    qd: [&[f64; N]; 2],
    qdd: [&[f64; N]; 2],
    kernel: InverseDynamicsRootKernelX2<N>,
) -> [[f64; N]; 2] {
    if !same_dynamics::<A, B, N>() {
        return inverse_dynamics_one_by_one::<A, B, N>(q, t, qd, qdd);
    }
    let [q, sin, cos, qd, qdd] = joint_space_lanes(q, t, qd, qdd);
    let root = Lanes::gather([&A::ROOT_ACCELERATION, &B::ROOT_ACCELERATION]);
    split(&kernel(&q, &sin, &cos, &qd, &qdd, &root))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every operator, lane by lane, is the scalar operation bit for bit (NaN, ±0 and infinities
    /// included), whichever side the scalar is on.
    #[test]
    fn lanes_are_the_scalar_operations() {
        let mut u = crate::test_uniform_source(7);
        let specials = [
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e-310,
        ];
        for i in 0..4000 {
            let pick = |k: usize, x: f64| {
                if (i + k) % 37 < specials.len() {
                    specials[(i + k) % 37]
                } else {
                    x
                }
            };
            let (a, b, c, d) = (
                pick(0, u() * 1e3),
                pick(1, u()),
                pick(2, u() * 1e-3),
                pick(3, u()),
            );
            let (x, y) = (Lanes([a, b]), Lanes([c, d]));
            let same = |l: Lanes<2>, r: [f64; 2]| {
                l.0.iter()
                    .zip(r)
                    .all(|(p, q)| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan()))
            };
            assert!(same(x + y, [a + c, b + d]));
            assert!(same(x - y, [a - c, b - d]));
            assert!(same(x * y, [a * c, b * d]));
            assert!(same(x / y, [a / c, b / d]));
            assert!(same(-x, [-a, -b]));
            assert!(same(x * c, [a * c, b * c]));
            assert!(same(c - x, [c - a, c - b]));
            assert!(same(x / d, [a / d, b / d]));
            assert!(same(d + x, [d + a, d + b]));
            assert!(same(x.sqrt(), [libm::sqrt(a), libm::sqrt(b)]));
            let (s, co) = x.sincos();
            assert!(same(s, [libm::sincos(a).0, libm::sincos(b).0]));
            assert!(same(co, [libm::sincos(a).1, libm::sincos(b).1]));
            assert!(same(x.sin(), [libm::sin(a), libm::sin(b)]));
            assert!(same(x.cos(), [libm::cos(a), libm::cos(b)]));
        }
    }

    #[test]
    fn gather_and_split_are_inverse() {
        let (a, b) = ([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
        let g = Lanes::gather([&a, &b]);
        assert_eq!(g[1], Lanes([2.0, 5.0]));
        assert_eq!(split(&g), [a, b]);
    }
}
