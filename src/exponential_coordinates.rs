//! Exponential coordinates σ of SO(3) and their kinematics, eq. (7).
//!
//! With R = exp(σ̂) and ω the body angular velocity (ω̂ = RᵀṘ),
//!
//! σ̇ = B(σ)ω,  B(σ) = I + ½σ̂ + c(‖σ‖)σ̂²,  c(y) = (1 − α(y))/y²,  α(y) = (y/2)cot(y/2),
//!
//! which is eq. (7) with (1 − α)/‖σ‖² written as one function c that stays
//! finite at σ = 0 (c(0) = 1/12). B is singular at ‖σ‖ = 2π (the pole of
//! cot(y/2)); callers keep ‖σ‖ well below it.
//!
//! Also the paper's truncated series (25), B₂₅ = I + ½σ̂ + σ̂²/12 + σ̂⁴/720,
//! kept only to reproduce the paper. Since σ̂⁴ = −‖σ‖²σ̂², it is the same
//! formula with c₂₅(y) = 1/12 − y²/720. The exact series is
//! c(y) = 1/12 + y²/720 + y⁴/30240 + …: the paper's (24) takes B₄ = +1/30 where
//! B₄ = −1/30, so (25) has the sign of its last term reversed as well as being
//! truncated.
//!
//! ```
//! use nalgebra::Vector3;
//! use se3_motion::exponential_coordinates::{sigma_dot, Kinematics};
//! // Along the axis of σ, B(σ)ω = ω.
//! let s = Vector3::new(0.3, -0.2, 0.9);
//! assert!((sigma_dot(Kinematics::Exact, &s, &s) - s).norm() < 1e-15);
//! ```

use crate::so3::hat;
use nalgebra::{Matrix3, Vector3};

pub use crate::relaxation::Kinematics;

/// Below this ‖σ‖ the series of c and c'/y replace the closed forms, which
/// lose digits to cancellation (1 − α ≈ y²/12).
const SERIES_BELOW: f64 = 0.25;

/// Coefficients c_k of c(y) = Σ c_k y^{2k}: c_k = (−1)^k B_{2k+2}/(2k+2)!
/// with the Bernoulli numbers B₂ = 1/6, B₄ = −1/30, B₆ = 1/42, B₈ = −1/30,
/// B₁₀ = 5/66, B₁₂ = −691/2730, B₁₄ = 7/6. The ratio of successive terms is
/// about (y/2π)², so at y = 0.25 seven terms reach 1e-20.
const C_SERIES: [f64; 7] = [
    1.0 / 12.0,
    1.0 / 720.0,
    1.0 / 30240.0,
    1.0 / 1209600.0,
    1.0 / 47900160.0,
    691.0 / (2730.0 * 479001600.0),
    7.0 / (6.0 * 87178291200.0),
];

/// c(y) = (1 − α(y))/y², α(y) = (y/2)cot(y/2), for 0 ≤ y < 2π.
#[inline]
pub fn c(y: f64) -> f64 {
    c_and_c_prime_over_y(y).0
}

/// c'(y)/y, finite at y = 0 (= 1/360), for 0 ≤ y < 2π.
///
/// Closed form: with α' = ½cot(y/2) − y/(4 sin²(y/2)),
/// c'(y)/y = −α'/y³ − 2(1 − α)/y⁴.
#[inline]
pub fn c_prime_over_y(y: f64) -> f64 {
    c_and_c_prime_over_y(y).1
}

/// ([`c`], [`c_prime_over_y`]) from one sine and cosine of y/2.
#[inline]
pub fn c_and_c_prime_over_y(y: f64) -> (f64, f64) {
    let y2 = y * y;
    if y < SERIES_BELOW {
        let c = C_SERIES.iter().rev().fold(0.0, |acc, &ck| acc * y2 + ck);
        // d/dy Σ c_k y^{2k} / y = Σ 2k c_k y^{2k−2}.
        let mut acc = 0.0;
        for k in (1..C_SERIES.len()).rev() {
            acc = acc * y2 + 2.0 * k as f64 * C_SERIES[k];
        }
        (c, acc)
    } else {
        let half = 0.5 * y;
        let (s, co) = crate::trig::sin_cos(half);
        let cot = co / s;
        let alpha = half * cot;
        let alpha_prime = 0.5 * cot - y / (4.0 * s * s);
        (
            (1.0 - half * co / s) / y2,
            -alpha_prime / (y2 * y) - 2.0 * (1.0 - alpha) / (y2 * y2),
        )
    }
}

/// The coefficient of σ̂² in B and its derivative over y, for a kinematics model.
#[inline]
fn coefficients(kinematics: Kinematics, y: f64) -> (f64, f64) {
    match kinematics {
        Kinematics::Exact => c_and_c_prime_over_y(y),
        // (25): I + ½σ̂ + σ̂²/12 + σ̂⁴/720 = I + ½σ̂ + (1/12 − y²/720)σ̂².
        Kinematics::TruncatedSeries => (1.0 / 12.0 - y * y / 720.0, -1.0 / 360.0),
    }
}

/// B(σ) of eq. (7) (or of (25) for [`Kinematics::TruncatedSeries`]).
pub fn b_matrix(kinematics: Kinematics, sigma: &Vector3<f64>) -> Matrix3<f64> {
    let (cy, _) = coefficients(kinematics, sigma.norm());
    let k = hat(sigma);
    Matrix3::identity() + k * 0.5 + k * k * cy
}

/// σ̇ = B(σ)ω, eq. (7), without forming B:
/// ω + ½σ×ω + c(‖σ‖)(σ(σ·ω) − ‖σ‖²ω).
#[inline]
pub fn sigma_dot(
    kinematics: Kinematics,
    sigma: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> Vector3<f64> {
    let y2 = sigma.norm_squared();
    let (cy, _) = coefficients(kinematics, y2.sqrt());
    omega + sigma.cross(omega) * 0.5 + (sigma * sigma.dot(omega) - omega * y2) * cy
}

/// σ̇ = B(σ)ω and its exact Jacobians (∂σ̇/∂σ, ∂σ̇/∂ω = B(σ)).
///
/// With σ̂²ω = σ(σ·ω) − ‖σ‖²ω and ∂‖σ‖/∂σ = σᵀ/‖σ‖:
///
/// ∂(B(σ)ω)/∂σ = −½ω̂ + c·[(σ·ω)I + σωᵀ − 2ωσᵀ] + (σ̂²ω)(c'(y)/y)σᵀ.
pub fn sigma_dot_with_jacobians(
    kinematics: Kinematics,
    sigma: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> (Vector3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let y2 = sigma.norm_squared();
    let (cy, cpy) = coefficients(kinematics, y2.sqrt());
    let sw = sigma.dot(omega);
    let s2w = sigma * sw - omega * y2;
    let value = omega + sigma.cross(omega) * 0.5 + s2w * cy;
    let d_sigma = hat(omega) * (-0.5)
        + (Matrix3::identity() * sw + sigma * omega.transpose() - omega * sigma.transpose() * 2.0)
            * cy
        + s2w * sigma.transpose() * cpy;
    let k = hat(sigma);
    let d_omega = Matrix3::identity() + k * 0.5 + k * k * cy;
    (value, d_sigma, d_omega)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3;

    /// c from its definition, without any series: (1 − (y/2)cot(y/2))/y².
    fn c_direct(y: f64) -> f64 {
        (1.0 - 0.5 * y / (0.5 * y).tan()) / (y * y)
    }

    #[test]
    fn c_series_and_closed_form_agree_at_the_switch() {
        for y in [0.2, 0.24, 0.2499, 0.25, 0.26, 0.3] {
            let a = c(y);
            let b = c_direct(y);
            assert!((a - b).abs() < 1e-13, "y = {y}: {a} vs {b}");
        }
        assert!((c(0.0) - 1.0 / 12.0).abs() < 1e-18);
        assert!((c_prime_over_y(0.0) - 1.0 / 360.0).abs() < 1e-18);
    }

    #[test]
    fn c_prime_matches_finite_differences() {
        for y in [0.05, 0.2, 0.2499, 0.2501, 0.7, 2.0, 3.1, 5.0] {
            let h = 1e-5;
            let fd = (c_direct(y + h) - c_direct(y - h)) / (2.0 * h) / y;
            let an = c_prime_over_y(y);
            assert!(
                (fd - an).abs() < 1e-7 * (1.0 + an.abs()),
                "y = {y}: {fd} vs {an}"
            );
        }
    }

    /// σ̇ from the definition ω̂ = exp(σ̂)ᵀ d/dt exp(σ̂(t)): with σ(t) = σ + tB(σ)ω,
    /// the body velocity of t ↦ exp(σ̂(t)) at t = 0 must be ω.
    #[test]
    fn kinematics_reproduce_body_velocity() {
        let omega = Vector3::new(0.3, -1.1, 0.7);
        for sigma in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1e-3, 2e-3, -1e-3),
            Vector3::new(0.4, -0.9, 1.3),
            Vector3::new(2.0, 1.5, -1.0),
            Vector3::new(0.0, 3.1, 0.1),
            Vector3::new(-3.0, 2.5, 1.5),
        ] {
            let sd = sigma_dot(Kinematics::Exact, &sigma, &omega);
            let h = 1e-5;
            let rp = so3::exp(&(sigma + sd * h));
            let rm = so3::exp(&(sigma - sd * h));
            let r = so3::exp(&sigma);
            let w = so3::vee(&(r.transpose() * (rp - rm) / (2.0 * h)));
            assert!((w - omega).norm() < 1e-8, "σ = {sigma:?}: {w:?}");
        }
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let omega = Vector3::new(0.8, 0.2, -1.4);
        for kin in [Kinematics::Exact, Kinematics::TruncatedSeries] {
            for sigma in [
                Vector3::new(0.0, 0.0, 0.0),
                Vector3::new(0.05, -0.1, 0.12),
                Vector3::new(0.14, 0.14, 0.14),
                Vector3::new(0.4, -0.9, 1.3),
                Vector3::new(-3.0, 2.5, 1.5),
            ] {
                let (v, ds, dw) = sigma_dot_with_jacobians(kin, &sigma, &omega);
                assert!((v - sigma_dot(kin, &sigma, &omega)).norm() < 1e-15);
                assert!((dw - b_matrix(kin, &sigma)).norm() < 1e-15);
                let h = 1e-6;
                for j in 0..3 {
                    let mut e = Vector3::zeros();
                    e[j] = h;
                    let fd = (sigma_dot(kin, &(sigma + e), &omega)
                        - sigma_dot(kin, &(sigma - e), &omega))
                        / (2.0 * h);
                    let col = ds.column(j).into_owned();
                    assert!((fd - col).norm() < 1e-8, "{kin:?} σ = {sigma:?} col {j}");
                    let fdw = (sigma_dot(kin, &sigma, &(omega + e))
                        - sigma_dot(kin, &sigma, &(omega - e)))
                        / (2.0 * h);
                    assert!((fdw - dw.column(j)).norm() < 1e-8);
                }
            }
        }
    }

    #[test]
    fn truncated_series_is_the_papers_formula() {
        let sigma = Vector3::new(0.5, 1.0, 1.5);
        let omega = Vector3::new(1.0, 2.0, 3.0);
        let k = hat(&sigma);
        let b25 = Matrix3::identity() + k * 0.5 + k * k / 12.0 + k * k * k * k / 720.0;
        let v = sigma_dot(Kinematics::TruncatedSeries, &sigma, &omega);
        assert!((b25 * omega - v).norm() < 1e-14);
    }
}
