//! Decimal digits → the nearest `f64` (ties to even), in little code.
//!
//! `str::parse::<f64>` is exact too, but it links about 18 KiB of tables and
//! code into the wasm binary, which has a size budget. This is the textbook
//! exact method: the value D·10ᵉ as a fraction P/Q of big integers, scaled by
//! 2⁻ᵇ so that the quotient has 53 bits, then one division and a comparison
//! of the remainder with Q/2 for the rounding. The numbers a JS problem
//! carries (at most 17 digits, small exponents) take one `u128` division
//! ([`short`]); long or extreme inputs take the big-integer path ([`long`]),
//! slower (a bit-by-bit division) but rare. Tested against
//! `str::parse::<f64>` on random and adversarial inputs (see the tests).

/// Significant digits kept; beyond them only whether any was nonzero matters
/// (a halfway point between two doubles has at most 767 significant digits, so
/// a nonzero tail can be replaced by one final `1` without changing the rounding).
const MAX_DIGITS: usize = 800;

/// The powers of ten that are exact in `f64`.
const EXACT_POWERS: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The nearest `f64` to `±(integer.fraction) × 10^exponent`, where `integer`
/// and `fraction` are ASCII digits. Overflow gives ±∞, underflow ±0.
pub(crate) fn to_f64(negative: bool, integer: &[u8], fraction: &[u8], exponent: i64) -> f64 {
    let magnitude = magnitude(integer, fraction, exponent);
    if negative {
        -magnitude
    } else {
        magnitude
    }
}

fn magnitude(integer: &[u8], fraction: &[u8], exponent: i64) -> f64 {
    let e = exponent.saturating_sub(fraction.len() as i64);
    // Up to 19 significant digits (every number JS writes): D fits in a u64.
    let mut d = 0u64;
    let mut count = 0;
    for &c in integer.iter().chain(fraction) {
        let digit = u64::from(c.wrapping_sub(b'0'));
        if count > 0 || digit != 0 {
            count += 1;
            d = d.wrapping_mul(10).wrapping_add(digit);
        }
    }
    if count <= 19 {
        if let Some(x) = short(d, e) {
            return x;
        }
    }
    long(integer, fraction, e)
}

/// D·10^e for a D of at most 19 digits, with native integers when they
/// suffice (None otherwise).
fn short(d: u64, e: i64) -> Option<f64> {
    if d == 0 {
        return Some(0.0);
    }
    // Clinger's fast path: D and 10^|e| exact, so one correctly rounded operation.
    if d <= 1 << 53 && (-22..=22).contains(&e) {
        let power = EXACT_POWERS.get(e.unsigned_abs() as usize).copied()?;
        return Some(if e >= 0 {
            d as f64 * power
        } else {
            d as f64 / power
        });
    }
    if !(-38..0).contains(&e) {
        return None;
    }
    // D/10^|e| ≥ 1e-38: a normal number, so the quotient always has 53 bits.
    let (p, q) = (u128::from(d), 10u128.pow(e.unsigned_abs() as u32));
    let bits = |x: u128| 128 - i64::from(x.leading_zeros());
    let mut b = bits(p) - bits(q) - 53;
    loop {
        let (numerator, denominator) = if b >= 0 {
            (p, q.checked_shl(b as u32).filter(|_| bits(q) + b <= 126)?)
        } else {
            let shift = b.unsigned_abs() as u32;
            (p.checked_shl(shift).filter(|_| bits(p) - b <= 126)?, q)
        };
        let mut quotient = numerator / denominator;
        if quotient >= 1 << 53 {
            b += 1;
            continue;
        }
        let twice_remainder = (numerator % denominator) << 1;
        if twice_remainder > denominator || (twice_remainder == denominator && quotient & 1 == 1) {
            quotient += 1;
        }
        return Some(quotient as f64 * power_of_two(b));
    }
}

/// The general case, with big integers; `e` is the exponent of the last digit.
#[cold]
#[inline(never)]
fn long(integer: &[u8], fraction: &[u8], mut e: i64) -> f64 {
    // D: the significant digits (at most MAX_DIGITS, then a sticky 1), nine at a time.
    let mut d = Big::from_u32(0);
    let (mut n, mut chunk, mut chunk_digits, mut sticky) = (0i64, 0u32, 0u32, false);
    for &c in integer.iter().chain(fraction) {
        let digit = u32::from(c.wrapping_sub(b'0'));
        if n == 0 && digit == 0 {
            continue;
        }
        if n >= MAX_DIGITS as i64 {
            e = e.saturating_add(1);
            sticky |= digit != 0;
            continue;
        }
        n += 1;
        chunk = chunk * 10 + digit;
        chunk_digits += 1;
        if chunk_digits == 9 {
            d.multiply_add(1_000_000_000, chunk);
            (chunk, chunk_digits) = (0, 0);
        }
    }
    d.multiply_add(10u32.pow(chunk_digits), chunk);
    if n == 0 {
        return 0.0;
    }
    if sticky {
        d.multiply_add(10, 1);
        (n, e) = (n + 1, e.saturating_sub(1));
    }
    // 10^(n+e-1) ≤ value < 10^(n+e): far outside the range of f64, or not.
    if n.saturating_add(e) > 310 {
        return f64::INFINITY;
    }
    if n.saturating_add(e) < -325 {
        return 0.0;
    }
    // Now D < 10^802 and 10^|e| < 10^1128: every operand below is under 3,800 bits.
    let (p, q) = if e >= 0 {
        let mut p = d;
        p.times_pow10(e as u32);
        (p, Big::from_u32(1))
    } else {
        let mut q = Big::from_u32(1);
        q.times_pow10(e.unsigned_abs() as u32);
        (d, q)
    };
    // P/Q ∈ (2^(lp−lq−1), 2^(lp−lq+1)), so P/(Q·2^b) ∈ (2^52, 2^54) for this b.
    let mut b = p.bits() - q.bits() - 53;
    loop {
        // Subnormals have fewer bits: the scale stops at 2^-1074.
        let scale = b.max(-1074);
        if scale > 971 {
            return f64::INFINITY; // ≥ 2^52 · 2^972 = 2^1024
        }
        let (numerator, denominator) = if scale >= 0 {
            (p, q.shifted_left(scale as u32))
        } else {
            (p.shifted_left(scale.unsigned_abs() as u32), q)
        };
        let (mut quotient, twice_remainder) = divide(numerator, &denominator);
        if quotient >= 1 << 53 && scale == b {
            b += 1; // the quotient has 54 bits: one more halving
            continue;
        }
        match twice_remainder.compare(&denominator) {
            std::cmp::Ordering::Greater => quotient += 1,
            std::cmp::Ordering::Equal => quotient += quotient & 1,
            std::cmp::Ordering::Less => {}
        }
        // quotient ≤ 2^53 and quotient · 2^scale is representable (or overflows
        // to ∞ as it should), so both conversions and the product are exact.
        return quotient as f64 * power_of_two(scale);
    }
}

/// 2^k for −1074 ≤ k ≤ 1023, built from its bits.
fn power_of_two(k: i64) -> f64 {
    if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (k + 1074))
    }
}

/// ⌊N/D⌋ (which is below 2^55 here) and 2·(N mod D), for the rounding:
/// shift and subtract, one quotient bit at a time.
fn divide(numerator: Big, denominator: &Big) -> (u64, Big) {
    let mut remainder = numerator;
    let mut shifted = denominator.shifted_left(54);
    let mut quotient = 0u64;
    for bit in (0..=54).rev() {
        if remainder.compare(&shifted) != std::cmp::Ordering::Less {
            remainder.subtract(&shifted);
            quotient |= 1 << bit;
        }
        shifted.halve();
    }
    (quotient, remainder.shifted_left(1))
}

/// Limbs of [`Big`]: 4,096 bits, above the 3,800 the operands of [`long`] can reach.
const LIMBS: usize = 128;

/// A non-negative integer below 2^4096, little-endian 32-bit limbs. Fixed
/// size, so no allocation; the methods are kept out of line (this is the rare
/// path, and inlined copies of its loops cost kilobytes of wasm).
#[derive(Clone, Copy)]
struct Big([u32; LIMBS]);

impl Big {
    fn from_u32(x: u32) -> Big {
        let mut limbs = [0; LIMBS];
        limbs[0] = x;
        Big(limbs)
    }

    /// The number of significant bits (0 for zero).
    fn bits(&self) -> i64 {
        let top = self.0.iter().enumerate().rev().find(|(_, &limb)| limb != 0);
        top.map_or(0, |(i, limb)| {
            32 * i as i64 + 32 - i64::from(limb.leading_zeros())
        })
    }

    /// self ← self·m + a.
    #[inline(never)]
    fn multiply_add(&mut self, m: u32, a: u32) {
        let mut carry = u64::from(a);
        for limb in &mut self.0 {
            let product = u64::from(*limb) * u64::from(m) + carry;
            *limb = product as u32;
            carry = product >> 32;
        }
    }

    #[inline(never)]
    fn times_pow10(&mut self, mut k: u32) {
        while k >= 9 {
            self.multiply_add(1_000_000_000, 0);
            k -= 9;
        }
        self.multiply_add(10u32.pow(k), 0);
    }

    #[inline(never)]
    fn shifted_left(&self, n: u32) -> Big {
        let (words, bits) = ((n / 32) as usize, n % 32);
        let mut out = [0u32; LIMBS];
        for (i, slot) in out.iter_mut().enumerate().skip(words) {
            let high = self.0.get(i - words).copied().unwrap_or(0) << bits;
            let low = match (bits, i.checked_sub(words + 1)) {
                (1..=31, Some(j)) => self.0.get(j).copied().unwrap_or(0) >> (32 - bits),
                _ => 0,
            };
            *slot = high | low;
        }
        Big(out)
    }

    #[inline(never)]
    fn halve(&mut self) {
        let mut carry = 0u32;
        for limb in self.0.iter_mut().rev() {
            let low = *limb & 1;
            *limb = (*limb >> 1) | (carry << 31);
            carry = low;
        }
    }

    #[inline(never)]
    fn compare(&self, other: &Big) -> std::cmp::Ordering {
        self.0.iter().rev().cmp(other.0.iter().rev())
    }

    /// self ← self − other, for self ≥ other.
    #[inline(never)]
    fn subtract(&mut self, other: &Big) {
        let mut borrow = 0u64;
        for (limb, &o) in self.0.iter_mut().zip(&other.0) {
            let (difference, under) = limb.overflowing_sub(o);
            let (difference, under_borrow) = difference.overflowing_sub(borrow as u32);
            *limb = difference;
            borrow = u64::from(under || under_borrow);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::to_f64;

    /// Our conversion of `text` (a JSON number) against `str::parse::<f64>`.
    fn check(text: &str) {
        let (negative, rest) = match text.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, text),
        };
        let (mantissa, exponent) = match rest.split_once(['e', 'E']) {
            Some((m, e)) => (m, e.parse::<i64>().unwrap_or(0)),
            None => (rest, 0),
        };
        let (integer, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        let ours = to_f64(negative, integer.as_bytes(), fraction.as_bytes(), exponent);
        let core: f64 = text.parse().expect("a valid number");
        assert_eq!(
            ours.to_bits(),
            core.to_bits(),
            "{text}: {ours:e} vs {core:e}"
        );
    }

    struct Xorshift(u64);

    impl Xorshift {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
    }

    #[test]
    fn shortest_digits_of_random_doubles_round_trip() {
        let mut random = Xorshift(0x853c_49e6_748f_ea9b);
        for _ in 0..200_000 {
            let x = f64::from_bits(random.next());
            if x.is_finite() {
                check(&format!("{x:e}"));
                check(&format!("{x}"));
            }
        }
    }

    #[test]
    fn random_digit_strings_at_every_scale() {
        let mut random = Xorshift(0xdead_beef_cafe_f00d);
        for _ in 0..100_000 {
            let length = 1 + random.next() % 40;
            let digits: String = (0..length)
                .map(|_| char::from(b'0' + (random.next() % 10) as u8))
                .collect();
            let exponent = (random.next() % 720) as i64 - 360;
            let point = (random.next() % (length + 1)) as usize;
            let (integer, fraction) = digits.split_at(point);
            let integer = if integer.is_empty() { "0" } else { integer };
            if fraction.is_empty() {
                check(&format!("{integer}e{exponent}"));
            } else {
                check(&format!("{integer}.{fraction}e{exponent}"));
            }
        }
    }

    #[test]
    fn edges_of_the_range_and_halfway_points() {
        for text in [
            "0",
            "-0",
            "0.000",
            "0e999999999999",
            "5e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "4.9406564584124654e-324",
            "2.2250738585072011e-308",
            "2.2250738585072014e-308",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1e309",
            "1e-400",
            "9007199254740993",
            "9007199254740995",
            "9007199254740992.5",
            "123456789012345678901234567890",
            "1e22",
            "1e23",
            "8.98846567431158e307",
            "0.1",
            "0.30000000000000004",
            "1e+21",
            "1.5e-7",
            "100000000000000000000000000e-26",
            "3.141592653589793238462643383279502884197169399375105820974944592307816406286",
        ] {
            check(text);
        }
        // Exact halfway points between consecutive doubles, and their neighbours
        // just above and below (the 800-digit cut must not change the rounding).
        let mut random = Xorshift(0x1234_5678_9abc_def1);
        for _ in 0..400 {
            let r = random.next();
            let x = f64::from_bits((r & ((1 << 52) - 1)) | (((r >> 52) % 1075) << 52));
            let (digits, exponent) = halfway_above(x, 0, false);
            check(&format!("{digits}e{exponent}"));
            check(&format!("{digits}0000001e{}", exponent - 7));
            check(&format!("{digits}{}1e{}", "0".repeat(900), exponent - 901));
            let (below, exponent) = halfway_above(x, 7, true);
            check(&format!("{below}e{exponent}"));
            check(&format!("{below}{}e{}", "9".repeat(900), exponent - 900));
        }
        check(&format!("1{}e-900", "0".repeat(900)));
        check(&format!("0.{}1", "0".repeat(330)));
        check(&format!("{}e-1000", "9".repeat(1200)));
    }

    /// The exact decimal digits and exponent of the midpoint between `x`
    /// (0 ≤ x < 2^52) and the next double, times 10^`extra`, minus 1 if
    /// `below`. (Its own little big-integer arithmetic, not the module's.)
    fn halfway_above(x: f64, extra: u32, below: bool) -> (String, i64) {
        // x = m·2^k with integer m; the midpoint is (2m+1)·2^(k−1) = (2m+1)·5^(1−k) · 10^(k−1).
        let bits = x.to_bits();
        let (exponent, fraction) = ((bits >> 52) as i64, bits & ((1 << 52) - 1));
        let (m, k) = if exponent == 0 {
            (fraction, -1074)
        } else {
            (fraction | 1 << 52, exponent - 1075)
        };
        assert!(k < 1, "{x}");
        // Little-endian base-10^9 digits.
        let mut n: Vec<u64> = vec![(2 * m + 1) % 1_000_000_000, (2 * m + 1) / 1_000_000_000];
        let multiply = |n: &mut Vec<u64>, by: u64| {
            let mut carry = 0;
            for d in n.iter_mut() {
                let v = *d * by + carry;
                *d = v % 1_000_000_000;
                carry = v / 1_000_000_000;
            }
            while carry > 0 {
                n.push(carry % 1_000_000_000);
                carry /= 1_000_000_000;
            }
        };
        for _ in 0..(1 - k) {
            multiply(&mut n, 5);
        }
        for _ in 0..extra {
            multiply(&mut n, 10);
        }
        if below {
            for d in n.iter_mut() {
                if *d > 0 {
                    *d -= 1;
                    break;
                }
                *d = 999_999_999;
            }
        }
        while n.len() > 1 && n.last() == Some(&0) {
            n.pop();
        }
        let mut text = n.last().map(|d| d.to_string()).unwrap_or_default();
        for d in n.iter().rev().skip(1) {
            text.push_str(&format!("{d:09}"));
        }
        (text, k - 1 - i64::from(extra))
    }
}
