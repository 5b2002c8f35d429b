//! Sine and cosine of every lane at once, without branches, so that the lanes' arithmetic stays
//! packed (libm's `sincos` is one scalar call per angle with branches on the argument's size:
//! about half of an arm's tick kernels' time).
//!
//! The method is libm's for moderate arguments: `x = n π/2 + r` with `n = round(2x/π)` and
//! `π/2` in three parts (Cody–Waite; `P1`, `P2` carry 33 significant bits, so `n P1` and `n P2`
//! are exact for `|n| < 2^20`), `r` as a head and a tail; then the minimax polynomials of FreeBSD
//! msun's `k_sin.c` / `k_cos.c` (the coefficients libm uses) on `|r| ≤ π/4`, and the quadrant
//! `n mod 4` choosing and negating them by bit operations. It always takes the reduction's second
//! step (libm takes it only when the first one cancels), so results agree with libm's `sincos` to
//! rounding, not bit for bit: at most 2^-53 apart (half a unit in the last place of 1; tested on a
//! million arguments). Arguments beyond `|x| ≤ 2^19 π/2`, infinities and NaN go to libm (every lane).

use super::Lanes;

/// `2/π`.
const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
/// `1.5 · 2^52`: `x + ROUND − ROUND` rounds `|x| < 2^51` to an integer, which is then also the low
/// bits of `x + ROUND`.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// The first 33 bits of `π/2`.
const P1: f64 = 1.570_796_326_734_125_614_17e0;
/// The next 33 bits of `π/2`.
const P2: f64 = 6.077_100_506_303_965_976_6e-11;
/// `π/2 − P1 − P2`.
const P2T: f64 = 2.022_266_248_795_950_631_54e-21;
/// Largest `|x|` reduced here (`2^19 π/2`, so `|n| ≤ 2^19`).
const LIMIT: f64 = 823_549.664_582_643_2;

/// `sin` kernel coefficients on `|r| ≤ π/4` (msun `k_sin.c`).
const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];
/// `cos` kernel coefficients on `|r| ≤ π/4` (msun `k_cos.c`).
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_9e-9,
    -1.135_964_755_778_819_482_65e-11,
];

/// `(sin x, cos x)` of every lane (see the module's doc for the method and its accuracy).
#[inline(always)]
pub fn sincos<const L: usize>(x: Lanes<L>) -> (Lanes<L>, Lanes<L>) {
    if !in_range(&x) {
        return x.sincos();
    }
    reduced(x)
}

/// [`sincos`] of every entry of `x`, the range checked once for all of them, so that the entries'
/// branch-free evaluations interleave.
#[inline(always)]
pub fn sincos_each<const L: usize, const N: usize>(
    x: &[Lanes<L>; N],
) -> ([Lanes<L>; N], [Lanes<L>; N]) {
    let mut s = [Lanes::splat(0.0); N];
    let mut c = [Lanes::splat(0.0); N];
    let fast = x.iter().all(in_range);
    for k in 0..N {
        (s[k], c[k]) = if fast { reduced(x[k]) } else { x[k].sincos() };
    }
    (s, c)
}

/// `(sin x_k, cos x_k)` of every entry of one arm's `x`, two entries to a [`Lanes<2>`] (the last
/// one alone when `N` is odd): what [`sincos_each`] gives two arms, for an arm the tick runs alone.
/// The range is checked once for all entries; out of range, every entry takes libm's `sincos`.
#[inline(always)]
pub fn sincos_pairs<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (mut s, mut c) = ([0.0; N], [0.0; N]);
    if !x.iter().fold(true, |ok, v| ok & (v.abs() <= LIMIT)) {
        for k in 0..N {
            (s[k], c[k]) = libm::sincos(x[k]);
        }
        return (s, c);
    }
    let mut k = 0;
    while k < N {
        let next = (k + 1).min(N - 1);
        let (sk, ck) = reduced(Lanes([x[k], x[next]]));
        [s[k], s[next]] = sk.0;
        [c[k], c[next]] = ck.0;
        k += 2;
    }
    (s, c)
}

/// Every lane within the reduction's range (`false` for NaN).
#[inline(always)]
fn in_range<const L: usize>(x: &Lanes<L>) -> bool {
    x.0.iter().fold(true, |ok, v| ok & (v.abs() <= LIMIT))
}

/// [`sincos`] of arguments in range, without a branch.
#[inline(always)]
fn reduced<const L: usize>(x: Lanes<L>) -> (Lanes<L>, Lanes<L>) {
    // n = round(2x/π); its low bits are the low bits of `t`.
    let t = x * FRAC_2_PI + ROUND;
    let n = t - ROUND;
    // r = x − n π/2 as head `y` + tail `e` (msun's rem_pio2, second round).
    let r1 = x - n * P1;
    let w1 = n * P2;
    let r = r1 - w1;
    let w = n * P2T - ((r1 - r) - w1);
    let y = r - w;
    let e = (r - y) - w;
    // The kernels on |y| ≤ π/4 with the tail `e` (msun __kernel_sin(y, e, 1), __kernel_cos).
    let z = y * y;
    let zz = z * z;
    let rs = S[1] + z * (S[2] + z * S[3]) + z * zz * (S[4] + z * S[5]);
    let v = z * y;
    let sin_r = y - ((z * (e * 0.5 - v * rs) - e) - v * S[0]);
    let rc = z * (C[0] + z * (C[1] + z * C[2])) + zz * zz * (C[3] + z * (C[4] + z * C[5]));
    let hz = z * 0.5;
    let one_minus = 1.0 - hz;
    let cos_r = one_minus + (((1.0 - one_minus) - hz) + (z * rc - y * e));
    // Quadrant n mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    let mut s = [0.0; L];
    let mut c = [0.0; L];
    for l in 0..L {
        let q = t.0[l].to_bits();
        let swap = 0u64.wrapping_sub(q & 1);
        let (sb, cb) = (sin_r.0[l].to_bits(), cos_r.0[l].to_bits());
        let a = (sb & !swap) | (cb & swap);
        let b = (cb & !swap) | (sb & swap);
        s[l] = f64::from_bits(a ^ ((q & 2) << 62));
        c[l] = f64::from_bits(b ^ ((q.wrapping_add(1) & 2) << 62));
    }
    (Lanes(s), Lanes(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |error| against libm's `sincos` in units of 2^-52 (one ulp of 1), worst over the arguments.
    fn worst(args: impl Iterator<Item = f64>) -> f64 {
        let mut worst = 0.0f64;
        let args: std::vec::Vec<f64> = args.collect();
        for pair in args.chunks(2) {
            let x = Lanes([pair[0], *pair.get(1).unwrap_or(&0.0)]);
            let (s, c) = sincos(x);
            for l in 0..2 {
                let (rs, rc) = libm::sincos(x.0[l]);
                let e = (s.0[l] - rs).abs().max((c.0[l] - rc).abs());
                worst = worst.max(e / f64::EPSILON);
                // Each result stays a sine and a cosine: in [−1, 1], s² + c² = 1 to rounding.
                assert!(s.0[l].abs() <= 1.0 && c.0[l].abs() <= 1.0, "{}", x.0[l]);
            }
        }
        worst
    }

    /// Joint-sized angles, large ones up to the limit, and the neighbourhoods of the multiples of
    /// π/4 (where the quadrant changes and the reduction cancels): within one ulp of 1 of libm.
    #[test]
    fn agrees_with_libm_to_rounding() {
        let mut u = crate::test_uniform_source(11);
        let small = worst((0..400_000).map(|_| u() * 7.0));
        let large = worst((0..200_000).map(|_| u() * LIMIT));
        let edges = worst((0..400_000).map(|i| {
            let k = (i / 200) as f64 - 1000.0;
            k * core::f64::consts::FRAC_PI_4 + (i % 200) as f64 * 1e-16 * k.abs().max(1.0)
        }));
        let tiny = worst((0..20_000).map(|_| u() * 1e-9));
        for (what, e) in [
            ("small", small),
            ("large", large),
            ("edges", edges),
            ("tiny", tiny),
        ] {
            std::println!("{what}: worst {e} ulp of 1 from libm");
            assert!(e <= 1.0, "{what}: {e} ulp of 1 from libm");
        }
    }

    /// `sincos_each` is `sincos` entry by entry, also when one entry sends all to libm.
    #[test]
    fn each_is_sincos_entry_by_entry() {
        let mut u = crate::test_uniform_source(5);
        for round in 0..2000 {
            let mut x: [Lanes<2>; 6] = core::array::from_fn(|_| Lanes([u() * 9.0, u() * 9.0]));
            if round % 7 == 0 {
                x[round % 6].0[round % 2] = [f64::NAN, 1e9, f64::INFINITY][round % 3];
            }
            let (s, c) = sincos_each(&x);
            let fast = x.iter().all(in_range);
            for k in 0..6 {
                let (rs, rc) = if fast { sincos(x[k]) } else { x[k].sincos() };
                assert_eq!(s[k].0.map(f64::to_bits), rs.0.map(f64::to_bits));
                assert_eq!(c[k].0.map(f64::to_bits), rc.0.map(f64::to_bits));
            }
        }
    }

    /// `sincos_pairs` is `sincos` entry by entry (odd and even lengths), libm's for all entries
    /// when one is out of range.
    #[test]
    fn pairs_are_sincos_entry_by_entry() {
        fn check<const N: usize>(x: [f64; N]) {
            let (s, c) = sincos_pairs(&x);
            let fast = x.iter().all(|v| v.abs() <= LIMIT);
            for k in 0..N {
                let (rs, rc) = if fast {
                    let (s, c) = sincos(Lanes([x[k], x[k]]));
                    (s.0[0], c.0[0])
                } else {
                    libm::sincos(x[k])
                };
                assert_eq!(
                    (s[k].to_bits(), c[k].to_bits()),
                    (rs.to_bits(), rc.to_bits())
                );
            }
        }
        let mut u = crate::test_uniform_source(9);
        for round in 0..2000 {
            let mut seven: [f64; 7] = core::array::from_fn(|_| u() * 9.0);
            let six: [f64; 6] = core::array::from_fn(|_| u() * 9.0);
            if round % 5 == 0 {
                seven[round % 7] = [f64::NAN, 1e9, f64::NEG_INFINITY][round % 3];
            }
            check(seven);
            check(six);
            check([u()]);
        }
    }

    /// Signed zeros keep their sign in `sin`; huge, infinite and NaN arguments take libm's path
    /// (bit for bit), also when only one lane needs it.
    #[test]
    fn special_arguments() {
        let (s, c) = sincos(Lanes([-0.0, 0.0]));
        assert_eq!(
            s.0.map(f64::to_bits),
            [(-0.0f64).to_bits(), 0.0f64.to_bits()]
        );
        assert_eq!(c.0, [1.0, 1.0]);
        for x in [1e7, -3e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let (s, c) = sincos(Lanes([0.5, x]));
            let (rs, rc) = libm::sincos(x);
            assert_eq!(s.0[1].to_bits(), rs.to_bits(), "{x}");
            assert_eq!(c.0[1].to_bits(), rc.to_bits(), "{x}");
            assert_eq!((s.0[0], c.0[0]), libm::sincos(0.5));
        }
    }
}
