//! Branch-free input and output checks of the tick: finiteness of whole arrays and the URDF's
//! joint and effort limits of each arm as constant arrays (±∞ where the URDF gives none), built at
//! compile time from the arm's `MODEL`. A per-entry `Option` match or a short-circuit
//! `all` costs a branch per joint on every tick; these are straight loops of comparisons.

use crate::model::JointModel;

const EXPONENT: u64 = 0x7ff0_0000_0000_0000;

/// Every entry of every slice is finite (no NaN, no ±∞): one OR-reduction, no branch or
/// comparison per entry. An entry's exponent field plus one carries into the sign bit exactly when
/// the field is all ones (`0x7ff`), so the sign bit of the OR of `(bits & EXPONENT) + 2⁵²` over all
/// entries is set when one of them is not finite; integer OR and add vectorise (two entries per
/// SSE2 instruction), where a compare-and-set per entry does not.
#[inline]
pub fn all_finite(slices: &[&[f64]]) -> bool {
    const EXPONENT_ONE: u64 = 1 << 52;
    const SIGN: u64 = 1 << 63;
    let mut carry = 0u64;
    for s in slices {
        for x in s.iter() {
            carry |= (x.to_bits() & EXPONENT) + EXPONENT_ONE;
        }
    }
    carry & SIGN == 0
}

/// Position and effort limits of one arm's `N` joints.
#[derive(Clone, Copy, Debug)]
pub struct JointBounds<const N: usize> {
    /// Lower position limits (−∞ for continuous joints).
    pub lower: [f64; N],
    /// Upper position limits (+∞ for continuous joints).
    pub upper: [f64; N],
    /// Effort limits (+∞ when the URDF gives none or a non-positive one).
    pub effort: [f64; N],
}

impl<const N: usize> JointBounds<N> {
    /// From an arm's joints (`joints.len()` is `N`, checked where the arm enters a set; extra
    /// entries stay unbounded).
    pub const fn new(joints: &[JointModel]) -> Self {
        let mut out = JointBounds {
            lower: [f64::NEG_INFINITY; N],
            upper: [f64::INFINITY; N],
            effort: [f64::INFINITY; N],
        };
        let mut i = 0;
        while i < N && i < joints.len() {
            let joint = &joints[i];
            if let Some((lo, hi)) = joint.limits {
                out.lower[i] = lo;
                out.upper[i] = hi;
            }
            if let Some(e) = joint.effort
                && e > 0.0
            {
                out.effort[i] = e;
            }
            i += 1;
        }
        out
    }

    /// Some position of `q` (the arm's joints) lies outside its limits (NaN positions compare
    /// false: they are reported as non-finite input instead).
    #[inline]
    pub fn beyond_limits(&self, q: &[f64]) -> bool {
        let mut out = false;
        for ((q, lo), hi) in q.iter().zip(&self.lower).zip(&self.upper) {
            out |= (*q < *lo) | (*q > *hi);
        }
        out
    }

    /// Copy `t` to `tau` (the arm's joints); `true` when some entry exceeds its effort limit, and
    /// then, with `saturate`, that entry is clamped to the limit.
    #[inline]
    pub fn apply_effort(&self, t: &[f64], saturate: bool, tau: &mut [f64]) -> bool {
        let mut over_any = false;
        for ((out, t), e) in tau.iter_mut().zip(t).zip(&self.effort) {
            let over = !(t.abs() <= *e);
            over_any |= over;
            *out = if over & saturate { t.clamp(-e, *e) } else { *t };
        }
        over_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Inertia, JointKind, Pose};

    fn joint(limits: Option<(f64, f64)>, effort: Option<f64>) -> JointModel {
        JointModel {
            name: "j",
            kind: JointKind::Revolute,
            origin: Pose::IDENTITY,
            axis: [0.0, 0.0, 1.0],
            limits,
            effort,
            velocity: None,
            body: Inertia {
                mass: 0.0,
                com: [0.0; 3],
                inertia: [[0.0; 3]; 3],
            },
        }
    }

    #[test]
    fn finiteness_of_every_entry() {
        assert!(all_finite(&[
            &[0.0, -1.0, f64::MAX, f64::MIN_POSITIVE],
            &[]
        ]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
            assert!(!all_finite(&[&[1.0, 2.0], &[3.0, bad]]));
            assert!(!all_finite(&[&[bad]]));
        }
    }

    /// Against `f64::is_finite` on every exponent field (both signs, mantissas zero, one, all ones
    /// and random bits) alone and among finite entries, and on random bit patterns in slices of
    /// random lengths.
    #[test]
    fn finiteness_is_is_finite_on_every_exponent() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut bits = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for exponent in 0..=0x7ffu64 {
            for sign in [0, 1u64 << 63] {
                for mantissa in [0, 1, (1 << 52) - 1, bits() & ((1 << 52) - 1)] {
                    let x = f64::from_bits(sign | exponent << 52 | mantissa);
                    assert_eq!(all_finite(&[&[x]]), x.is_finite(), "{x:e}");
                    let among = [1.0, -2.5, x, 3.0, 0.0];
                    assert_eq!(all_finite(&[&among[..2], &among[2..]]), x.is_finite());
                }
            }
        }
        for _ in 0..20_000 {
            let len = (bits() % 9) as usize;
            let v: [f64; 8] = core::array::from_fn(|_| {
                let b = bits();
                // Mostly finite entries, so that both answers occur.
                if b % 16 == 0 {
                    f64::from_bits(b)
                } else {
                    f64::from_bits(b & !(1 << 62))
                }
            });
            let split = len / 2;
            assert_eq!(
                all_finite(&[&v[..split], &v[split..len]]),
                v[..len].iter().all(|x| x.is_finite())
            );
        }
    }

    #[test]
    fn limits_and_efforts_of_one_arm() {
        let a = [
            joint(Some((-1.0, 1.0)), Some(10.0)),
            joint(None, None),
            joint(Some((0.0, 2.0)), Some(-5.0)),
        ];
        const fn build(a: &[JointModel]) -> JointBounds<3> {
            JointBounds::new(a)
        }
        let bounds = build(&a);
        assert_eq!(bounds.lower, [-1.0, f64::NEG_INFINITY, 0.0]);
        assert_eq!(bounds.upper, [1.0, f64::INFINITY, 2.0]);
        assert_eq!(bounds.effort, [10.0, f64::INFINITY, f64::INFINITY]);
        assert!(!bounds.beyond_limits(&[1.0, 1e300, 0.0]));
        assert!(bounds.beyond_limits(&[1.0 + 1e-12, 0.0, 1.0]));
        assert!(bounds.beyond_limits(&[0.0, 0.0, -1e-12]));
        assert!(!bounds.beyond_limits(&[f64::NAN, 0.0, 1.0]));
        let mut tau = [0.0; 3];
        assert!(!bounds.apply_effort(&[10.0, 1e9, -1e9], true, &mut tau));
        assert_eq!(tau, [10.0, 1e9, -1e9]);
        assert!(bounds.apply_effort(&[-10.5, 1.0, 2.0], false, &mut tau));
        assert_eq!(tau, [-10.5, 1.0, 2.0]);
        assert!(bounds.apply_effort(&[-10.5, 1.0, 2.0], true, &mut tau));
        assert_eq!(tau, [-10.0, 1.0, 2.0]);
    }
}
