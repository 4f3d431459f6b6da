//! atan2(y, x) for y ≥ 0: the half-angle of a unit quaternion (‖v‖, w), which
//! the sampling turns into exponential coordinates at every pose.
//!
//! The reduction and the polynomial are fdlibm's `atan` (as in `f64::atan2`
//! on most platforms and in Rust's libm for wasm), without its special cases:
//! y ≥ 0 and (y, x) ≠ (0, 0) here, so no NaN, infinity, −0 or sign logic is
//! needed, and the function inlines. In wasm, where `f64::atan2` is a libm
//! call, this is about half its cost.
//
// The constants are fdlibm's (s_atan.c, e_atan2.c): "Copyright (C) 1993 by Sun
// Microsystems, Inc. All rights reserved. Developed at SunPro, a Sun
// Microsystems, Inc. business. Permission to use, copy, modify, and distribute
// this software is freely granted, provided that this notice is preserved."

/// atan of the reduction points 0.5, 1, 1.5 and ∞, split high + low (by bit
/// pattern, as fdlibm gives them).
const ATAN_HI: [f64; 4] = [
    f64::from_bits(0x3FDD_AC67_0561_BB4F),
    f64::from_bits(0x3FE9_21FB_5444_2D18),
    f64::from_bits(0x3FEF_730B_D281_F69B),
    f64::from_bits(0x3FF9_21FB_5444_2D18),
];
const ATAN_LO: [f64; 4] = [
    f64::from_bits(0x3C7A_2B7F_222F_65E2),
    f64::from_bits(0x3C81_A626_3314_5C07),
    f64::from_bits(0x3C70_0788_7AF0_CBBD),
    f64::from_bits(0x3C91_A626_3314_5C07),
];
/// atan(x) ≈ x − x·(x²·P(x²)) on |x| < 7/16.
const AT: [f64; 11] = [
    f64::from_bits(0x3FD5_5555_5555_550D),
    f64::from_bits(0xBFC9_9999_9998_EBC4),
    f64::from_bits(0x3FC2_4924_9200_83FF),
    f64::from_bits(0xBFBC_71C6_FE23_1671),
    f64::from_bits(0x3FB7_45CD_C54C_206E),
    f64::from_bits(0xBFB3_B0F2_AF74_9A6D),
    f64::from_bits(0x3FB1_0D66_A0D0_3D51),
    f64::from_bits(0xBFAD_DE2D_52DE_FD9A),
    f64::from_bits(0x3FA9_7B4B_2476_0DEB),
    f64::from_bits(0xBFA2_B444_2C6A_6C2F),
    f64::from_bits(0x3F90_AD3A_E322_DA11),
];
/// π − fl(π).
const PI_LO: f64 = f64::from_bits(0x3CA1_A626_3314_5C07);

/// atan(x) for x ≥ 0 (including +∞).
#[inline(always)]
fn atan_nonnegative(x: f64) -> f64 {
    // Reduce to |x| < 7/16 around 0.5, 1, 1.5 or ∞.
    let (id, x) = if x < 0.4375 {
        (None, x)
    } else if x < 0.6875 {
        (Some(0), (2.0 * x - 1.0) / (2.0 + x))
    } else if x < 1.1875 {
        (Some(1), (x - 1.0) / (x + 1.0))
    } else if x < 2.4375 {
        (Some(2), (x - 1.5) / (1.0 + 1.5 * x))
    } else {
        (Some(3), -1.0 / x)
    };
    let z = x * x;
    let w = z * z;
    // Odd and even coefficients apart, for two shorter dependency chains.
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    match id {
        None => x - x * (s1 + s2),
        Some(i) => ATAN_HI[i] - ((x * (s1 + s2) - ATAN_LO[i]) - x),
    }
}

/// atan2(y, x) ∈ [0, π] for y ≥ 0 and (y, x) ≠ (0, 0), within an ulp of
/// `f64::atan2` (the tests below compare them); NaN for a NaN.
#[inline(always)]
pub fn half_angle(y: f64, x: f64) -> f64 {
    if x > 0.0 {
        atan_nonnegative(y / x)
    } else if x < 0.0 {
        // π − atan(y/|x|), with π's low part added back.
        std::f64::consts::PI - (atan_nonnegative(y / -x) - PI_LO)
    } else if x == 0.0 {
        std::f64::consts::FRAC_PI_2
    } else {
        f64::NAN // x is NaN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn agrees_with_atan2_to_an_ulp() {
        // A deterministic spread over angles and magnitudes, and the reduction boundaries.
        let mut random = crate::test_random::Xorshift::new(0x9e37_79b9_7f4a_7c15);
        let mut next = || random.unit();
        let mut worst = 0;
        for _ in 0..200_000 {
            let angle = std::f64::consts::PI * next();
            let scale = 10f64.powf(8.0 * next() - 4.0);
            let (y, x) = (scale * angle.sin().abs(), scale * angle.cos());
            worst = worst.max(ulps(half_angle(y, x), y.atan2(x)));
        }
        for &r in &[0.4375, 0.6875, 1.1875, 2.4375, 1.0, 0.5, 1.5, 1e-20, 1e20] {
            for &(y, x) in &[(r, 1.0), (r, -1.0), (1.0, r), (1.0, -r)] {
                let (a, b) = (half_angle(y, x), f64::atan2(y, x));
                worst = worst.max(ulps(a, b));
            }
        }
        assert!(worst <= 1, "worst {worst} ulps");
        assert_eq!(half_angle(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(half_angle(0.0, 1.0), 0.0);
        assert_eq!(half_angle(0.0, -1.0), std::f64::consts::PI);
        assert!(half_angle(1.0, f64::NAN).is_nan() && half_angle(f64::NAN, 1.0).is_nan());
    }
}
