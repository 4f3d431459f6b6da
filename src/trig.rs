//! Sine and cosine. Natively the platform's; in wasm fdlibm's kernels and its
//! Cody–Waite reduction, written here because libm's `sin` and `cos` bring a
//! Payne–Hanek reduction for huge arguments that is 5 KB of the `.wasm`.
//! Below 2²⁰·π/2 the reduction is fdlibm's; above it, where only an input
//! rotation vector reaches (at most about 1.7e15, [`crate::problem::MAX_MAGNITUDE`]),
//! x − n·π/2 is taken with Dekker's exact products against π/2 in three parts.
//! The tests hold both within an ulp (2e-16 above 2²⁰) of the platform's.

#[cfg(not(target_arch = "wasm32"))]
mod platform {
    /// (sin x, cos x).
    #[inline]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    /// sin x.
    #[inline]
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }
    /// cos x.
    #[inline]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
}

#[cfg(target_arch = "wasm32")]
pub use fdlibm::{cos, sin, sin_cos};
#[cfg(not(target_arch = "wasm32"))]
pub use platform::{cos, sin, sin_cos};

/// Compiled natively too, so that the tests compare it with the platform's.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub(crate) mod fdlibm {
    use std::f64::consts::FRAC_PI_4;

    const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
    const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
    const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
    const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
    const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
    const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
    const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
    const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
    const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
    const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
    const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
    const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

    /// 2/π, and π/2 as fdlibm splits it for n·(π/2) below 2²⁰: 33-bit heads
    /// (n times each is exact) and their tails.
    const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
    const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
    const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
    const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
    const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
    const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
    const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
    /// π/2 = P1 + P2 + P3 + O(2⁻¹⁶³), each the nearest double to what is left.
    const P1: f64 = f64::from_bits(0x3FF9_21FB_5444_2D18);
    const P2: f64 = f64::from_bits(0x3C91_A626_3314_5C07);
    const P3: f64 = f64::from_bits(0xB91F_1976_B7ED_8FBC);
    /// 2²⁰·π/2: below it, fdlibm's three-round reduction is exact enough.
    const MEDIUM: f64 = 1_647_099.344_849_813_2;

    /// sin on [−π/4, π/4], of x + y with |y| ≤ ulp(x)/2 (fdlibm's `__sin`).
    fn k_sin(x: f64, y: f64) -> f64 {
        if y == 0.0 && x.abs() < f64::from_bits(0x3E50_0000_0000_0000) {
            return x; // below 2⁻²⁶ (and −0 stays −0)
        }
        let z = x * x;
        let w = z * z;
        let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
        let v = z * x;
        if y == 0.0 {
            x + v * (S1 + z * r)
        } else {
            x - ((z * (0.5 * y - v * r) - y) - v * S1)
        }
    }

    /// cos on [−π/4, π/4], of x + y (fdlibm's `__cos`).
    fn k_cos(x: f64, y: f64) -> f64 {
        let z = x * x;
        let w = z * z;
        let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        w + (((1.0 - w) - hz) + (z * r - x * y))
    }

    /// The biased binary exponent.
    fn exponent(x: f64) -> i64 {
        ((x.to_bits() >> 52) & 0x7ff) as i64
    }

    /// Dekker's exact product: a·b = p + e (no overflow for |a| ≤ 2⁹⁹⁵).
    fn two_product(a: f64, b: f64) -> (f64, f64) {
        let split = |v: f64| {
            let c = 134_217_729.0 * v; // 2²⁷ + 1
            let high = c - (c - v);
            (high, v - high)
        };
        let p = a * b;
        let ((ah, al), (bh, bl)) = (split(a), split(b));
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    /// Knuth's exact sum: a + b = s + e.
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    /// f mod 4 for an integral f, without a cast beyond the integers' range.
    fn quadrant_of(f: f64) -> u32 {
        (f - 4.0 * (0.25 * f).floor()) as u32
    }

    /// x = n·π/2 + (y0 + y1) with |y0 + y1| ≲ π/4; returns (n mod 4, y0, y1).
    /// NaN and ±∞ give NaN. Out of line: the callers inline only |x| ≤ π/4.
    #[inline(never)]
    pub(crate) fn reduce(x: f64) -> (u32, f64, f64) {
        if x.abs() <= FRAC_PI_4 {
            return (0, x, 0.0);
        }
        // fdlibm's shortcut for n = ±1, ±2, except next to π/2 and π, where
        // the one-round remainder cancels (the top 20 bits of the mantissa match).
        let high = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
        if high <= 0x400f_6a7a && high & 0xf_ffff != 0x9_21fb {
            let n = if high <= 0x4002_d97c { 1.0 } else { 2.0 };
            let (n, quadrant) = if x > 0.0 {
                (n, n as u32)
            } else {
                (-n, 4 - n as u32)
            };
            let z = x - n * PIO2_1;
            let y0 = z - n * PIO2_1T;
            return (quadrant, y0, (z - y0) - n * PIO2_1T);
        }
        let f = (x * INV_PIO2).round_ties_even();
        if x.abs() < MEDIUM {
            // fdlibm's __rem_pio2: each round subtracts f times 33 more bits of π/2.
            let mut r = x - f * PIO2_1;
            let mut w = f * PIO2_1T;
            let mut y0 = r - w;
            let ex = exponent(x);
            if ex - exponent(y0) > 16 {
                let t = r;
                w = f * PIO2_2;
                r = t - w;
                w = f * PIO2_2T - ((t - r) - w);
                y0 = r - w;
                if ex - exponent(y0) > 49 {
                    let t = r;
                    w = f * PIO2_3;
                    r = t - w;
                    w = f * PIO2_3T - ((t - r) - w);
                    y0 = r - w;
                }
            }
            return (quadrant_of(f), y0, (r - y0) - w);
        }
        if x.abs() > 1e290 {
            // Dekker's split would overflow; nothing exact is left to keep there.
            let (n, z0, z1) = reduce(x - f * P1);
            return ((quadrant_of(f) + n) & 3, z0, z1);
        }
        // x − f·(P1 + P2 + P3): f·P1 and f·P2 exactly, x − p1 exactly (p1 ≈ x).
        let remainder = |f: f64| {
            let (p1, e1) = two_product(f, P1);
            let (p2, e2) = two_product(f, P2);
            let (a, a_err) = two_sum(x - p1, -e1);
            let (b, b_err) = two_sum(a, -p2);
            let tail = ((a_err + b_err) - e2) - f * P3;
            let y0 = b + tail;
            (y0, tail - (y0 - b))
        };
        let (mut f, (mut y0, mut y1)) = (f, remainder(f));
        // Near 2⁵³, x·(2/π) rounds to a neighbour of the nearest multiple.
        if y0.abs() > FRAC_PI_4 && f + y0.signum() != f {
            f += y0.signum();
            (y0, y1) = remainder(f);
        }
        let quadrant = quadrant_of(f);
        if y0.abs() > FRAC_PI_4 {
            // Beyond 2⁵³·π/2 f is not the nearest multiple: reduce what is left.
            let (n, z0, z1) = reduce(y0);
            return ((quadrant + n) & 3, z0, z1);
        }
        (quadrant, y0, y1)
    }

    /// (sin x, cos x) from one reduction.
    #[inline]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        if x.abs() <= FRAC_PI_4 {
            return (k_sin(x, 0.0), k_cos(x, 0.0));
        }
        let (n, y0, y1) = reduce(x);
        let (s, c) = (k_sin(y0, y1), k_cos(y0, y1));
        match n {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }

    /// sin x.
    #[inline]
    pub fn sin(x: f64) -> f64 {
        if x.abs() <= FRAC_PI_4 {
            return k_sin(x, 0.0);
        }
        let (n, y0, y1) = reduce(x);
        match n {
            0 => k_sin(y0, y1),
            1 => k_cos(y0, y1),
            2 => -k_sin(y0, y1),
            _ => -k_cos(y0, y1),
        }
    }

    /// cos x.
    #[inline]
    pub fn cos(x: f64) -> f64 {
        if x.abs() <= FRAC_PI_4 {
            return k_cos(x, 0.0);
        }
        let (n, y0, y1) = reduce(x);
        match n {
            0 => k_cos(y0, y1),
            1 => -k_sin(y0, y1),
            2 => -k_cos(y0, y1),
            _ => k_sin(y0, y1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fdlibm;
    use crate::test_random::Xorshift;
    use std::f64::consts::FRAC_PI_2;

    /// |a − b| in units of the last place of b (the platform's value).
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp.max(f64::MIN_POSITIVE)
    }

    /// Checks sin, cos and sin_cos at x against the platform's; returns the worst ulps.
    fn check(x: f64) -> f64 {
        let (s, c) = fdlibm::sin_cos(x);
        assert_eq!(s.to_bits(), fdlibm::sin(x).to_bits(), "sin({x:e})");
        assert_eq!(c.to_bits(), fdlibm::cos(x).to_bits(), "cos({x:e})");
        ulps(s, x.sin()).max(ulps(c, x.cos()))
    }

    #[test]
    fn within_an_ulp_of_the_platform_below_two_to_the_twenty_times_half_pi() {
        let mut random = Xorshift::new(0x5eed_7215);
        let mut worst: f64 = 0.0;
        for range in [0.8, 4.0, 40.0, 1e3, 1e5, 1.6e6] {
            for _ in 0..200_000 {
                let x = range * (2.0 * random.unit() - 1.0);
                worst = worst.max(check(x));
            }
        }
        assert!(worst <= 1.0, "{worst} ulps");
    }

    /// Where the reduction cancels most: the doubles nearest to multiples of π/2.
    #[test]
    fn multiples_of_half_pi_keep_their_small_remainder() {
        let mut worst_small: f64 = 0.0;
        let mut worst_large: f64 = 0.0;
        for k in (1..=4000_u64).chain((0..60).map(|j| 1_000_003 * (j + 1) * (j + 1) * (j + 1))) {
            let x = k as f64 * FRAC_PI_2;
            for x in [
                x,
                -x,
                f64::from_bits(x.to_bits() + 1),
                f64::from_bits(x.to_bits() - 1),
            ] {
                let (s, c) = fdlibm::sin_cos(x);
                // sin(kπ/2 + δ) is ±δ or ±1: compare in absolute terms at the large end.
                if x.abs() < 1.6e6 {
                    worst_small = worst_small.max(check(x));
                } else {
                    worst_large = worst_large.max((s - x.sin()).abs().max((c - x.cos()).abs()));
                }
            }
        }
        assert!(worst_small <= 1.0, "{worst_small} ulps");
        assert!(worst_large <= 2e-16, "{worst_large}");
    }

    /// Up to what a rotation vector can be (1e15 per component): the exact products.
    #[test]
    fn large_arguments_agree_with_the_platform() {
        let mut random = Xorshift::new(0x1a76e);
        let mut worst: f64 = 0.0;
        for _ in 0..200_000 {
            let x = 10f64.powf(6.2 + 9.3 * random.unit())
                * if random.unit() < 0.5 { -1.0 } else { 1.0 };
            let (s, c) = fdlibm::sin_cos(x);
            worst = worst.max((s - x.sin()).abs().max((c - x.cos()).abs()));
        }
        assert!(worst <= 2e-16, "{worst}");
    }

    #[test]
    fn zeros_specials_and_huge_arguments() {
        assert_eq!(fdlibm::sin(0.0).to_bits(), 0.0_f64.to_bits());
        assert_eq!(fdlibm::sin(-0.0).to_bits(), (-0.0_f64).to_bits());
        assert_eq!(fdlibm::cos(-0.0), 1.0);
        for x in [f64::MIN_POSITIVE, 5e-324, 1e-300, 1e-9] {
            assert_eq!(fdlibm::sin(x), x);
            assert_eq!(fdlibm::cos(x), 1.0);
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = fdlibm::sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        // Past 2⁵³·π/2 no double has a fractional turn left, and the answer need
        // not match; it must still be a sine and a cosine.
        let mut x: f64 = 1e16;
        while x.is_finite() {
            let (s, c) = fdlibm::sin_cos(x);
            assert!((s * s + c * c - 1.0).abs() < 1e-15, "{x:e}: {s}, {c}");
            x *= 7.3;
        }
        let (s, c) = fdlibm::sin_cos(f64::MAX);
        assert!((s * s + c * c - 1.0).abs() < 1e-15);
    }
}
