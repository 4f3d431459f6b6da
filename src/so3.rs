//! The rotation group SO(3): hat and vee, the exponential map (Rodrigues'
//! formula, the SO(3) case of eq. 6), its inverse, and conversions between
//! rotation vectors, matrices and unit quaternions `[x, y, z, w]`.
//!
//! ```
//! use nalgebra::Vector3;
//! use se3_motion::so3;
//! let sigma = Vector3::new(0.3, -1.2, 2.0);
//! let r = so3::exp(&sigma);
//! assert!((so3::log(&r) - sigma).norm() < 1e-12);
//! ```

mod half_angle;

pub use half_angle::half_angle;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// Below this angle, the Taylor series replace the trigonometric ratios.
const SMALL_ANGLE: f64 = 1e-4;

/// ‖vee(R)‖ = sin θ below which θ counts as exactly π.
const AT_PI_SKEW: f64 = 1e-12;

/// ω̂, the skew-symmetric matrix with ω̂x = ω × x.
#[inline]
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The inverse of [`hat`] on the skew-symmetric part of `m`: vee(½(m − mᵀ)).
#[inline]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// sin θ / θ and (1 − cos θ)/θ², accurate for every θ ≥ 0.
#[inline]
fn rodrigues_coefficients(theta: f64) -> (f64, f64) {
    if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0)
    } else {
        let (s, c) = crate::trig::sin_cos(theta);
        (s / theta, (1.0 - c) / (theta * theta))
    }
}

/// exp(−σ̂)v and the right Jacobian of exp, J(σ) = I − ((1 − cos θ)/θ²) σ̂ +
/// ((θ − sin θ)/θ³) σ̂² (ω = J(σ)σ̇ for R = exp(σ̂), so J = B(σ)⁻¹ of eq. (7)),
/// from one sine and cosine.
#[inline(never)]
pub(crate) fn rotate_back_and_right_jacobian(
    sigma: &Vector3<f64>,
    v: &Vector3<f64>,
) -> (Vector3<f64>, Matrix3<f64>) {
    let theta = sigma.norm();
    let (a, b) = rodrigues_coefficients(theta);
    // (1 − sin θ/θ)/θ², by its series where the difference cancels.
    let c = if theta < 1e-3 {
        1.0 / 6.0 - theta * theta / 120.0
    } else {
        (1.0 - a) / (theta * theta)
    };
    let k = hat(sigma);
    let sv = sigma.cross(v);
    (
        v - sv * a + sigma.cross(&sv) * b,
        Matrix3::identity() - k * b + k * k * c,
    )
}

/// exp(σ̂) by Rodrigues' formula: I + (sin θ/θ) σ̂ + ((1 − cos θ)/θ²) σ̂², θ = ‖σ‖.
pub fn exp(sigma: &Vector3<f64>) -> Matrix3<f64> {
    let theta = sigma.norm();
    let (a, b) = rodrigues_coefficients(theta);
    let k = hat(sigma);
    Matrix3::identity() + k * a + k * k * b
}

/// The principal logarithm: σ with exp(σ̂) = R and ‖σ‖ ∈ [0, π].
///
/// Accurate near 0 (series) and near π (the axis is read from the symmetric
/// part of R, where the skew part carries no information). At exactly π the
/// axis is defined only up to sign; there (and within ~1e-12 rad of π, where
/// the sign of R − Rᵀ is rounding noise) this returns the vector whose
/// largest-magnitude component is positive (ties: the first such component).
///
/// `r` is assumed orthonormal with det +1; it is not re-orthonormalised.
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let skew = vee(r); // sin θ · n
    let s = skew.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let theta = s.atan2(c);
    if c > -0.9 {
        // θ < ~2.69 rad: the skew part determines the axis well.
        let ratio = if theta < SMALL_ANGLE {
            1.0 + theta * theta / 6.0
        } else {
            theta / s
        };
        return skew * ratio;
    }
    // Near π: n nᵀ = (sym(R) − cos θ I)/(1 − cos θ); take the best-conditioned column.
    let sym = (r + r.transpose()) * 0.5;
    let one_minus_c = 1.0 - c;
    let mut diag = [0.0; 3];
    for (i, d) in diag.iter_mut().enumerate() {
        *d = (sym[(i, i)] - c) / one_minus_c;
    }
    let i = if diag[0] >= diag[1] && diag[0] >= diag[2] {
        0
    } else if diag[1] >= diag[2] {
        1
    } else {
        2
    };
    let mut n = Vector3::new(
        (sym[(0, i)] - if i == 0 { c } else { 0.0 }) / one_minus_c,
        (sym[(1, i)] - if i == 1 { c } else { 0.0 }) / one_minus_c,
        (sym[(2, i)] - if i == 2 { c } else { 0.0 }) / one_minus_c,
    );
    n /= n.norm();
    let along = n.dot(&skew);
    if s <= AT_PI_SKEW {
        // The sign of the skew part is rounding noise: use the documented branch.
        if !largest_component_positive(&n) {
            n = -n;
        }
    } else if along < 0.0 {
        n = -n;
    }
    n * theta
}

fn largest_component_positive(n: &Vector3<f64>) -> bool {
    let mut best = 0;
    for i in 1..3 {
        if n[i].abs() > n[best].abs() {
            best = i;
        }
    }
    n[best] > 0.0
}

/// The rotation angle θ ∈ [0, π] of R, accurate at every angle.
pub fn angle(r: &Matrix3<f64>) -> f64 {
    vee(r).norm().atan2(0.5 * (r.trace() - 1.0))
}

/// The angle of R_aᵀR_b: the bi-invariant distance between two rotations.
pub fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    angle(&(a.transpose() * b))
}

/// Among the vectors σ + 2πk·σ/‖σ‖ (all representing exp(σ̂)), the one nearest
/// to `reference`. Keeps exponential coordinates continuous along a motion.
pub fn nearest_equivalent(sigma: &Vector3<f64>, reference: &Vector3<f64>) -> Vector3<f64> {
    let theta = sigma.norm();
    if theta < SMALL_ANGLE {
        // Near the identity the equivalents are 2πk·n for any unit n; follow the reference's axis.
        let r = reference.norm();
        if r < PI {
            return *sigma;
        }
        let n = reference / r;
        let k = (r / (2.0 * PI)).round();
        return sigma + n * (2.0 * PI * k);
    }
    let n = sigma / theta;
    let k = ((reference.dot(&n) - theta) / (2.0 * PI)).round();
    let mut best = sigma + n * (2.0 * PI * k);
    // The axis may also have flipped: σ ≡ −(2π − θ)n.
    let flipped_theta = theta - 2.0 * PI;
    let k2 = ((reference.dot(&n) - flipped_theta) / (2.0 * PI)).round();
    let alt = n * (flipped_theta + 2.0 * PI * k2);
    if (alt - reference).norm() < (best - reference).norm() {
        best = alt;
    }
    best
}

/// Unit quaternion `[x, y, z, w]` of R (Shepperd's method), with w ≥ 0.
pub fn to_quaternion(r: &Matrix3<f64>) -> [f64; 4] {
    let q = quaternion_multiple(r);
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let sign = if q[3] < 0.0 { -1.0 / n } else { 1.0 / n };
    [q[0] * sign, q[1] * sign, q[2] * sign, q[3] * sign]
}

/// 4|c|·q for the unit quaternion q of R, c its largest component (Shepperd's
/// choice): no square root or division, as normalising removes the factor.
/// Either sign of q.
#[inline]
pub(crate) fn quaternion_multiple(r: &Matrix3<f64>) -> [f64; 4] {
    let t = r.trace();
    if t > r[(0, 0)] && t > r[(1, 1)] && t > r[(2, 2)] {
        [
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
            1.0 + t, // 4w²
        ]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        [
            1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)], // 4x²
            r[(0, 1)] + r[(1, 0)],
            r[(0, 2)] + r[(2, 0)],
            r[(2, 1)] - r[(1, 2)],
        ]
    } else if r[(1, 1)] >= r[(2, 2)] {
        [
            r[(0, 1)] + r[(1, 0)],
            1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)], // 4y²
            r[(1, 2)] + r[(2, 1)],
            r[(0, 2)] - r[(2, 0)],
        ]
    } else {
        [
            r[(0, 2)] + r[(2, 0)],
            r[(1, 2)] + r[(2, 1)],
            1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)], // 4z²
            r[(1, 0)] - r[(0, 1)],
        ]
    }
}

/// R of a unit quaternion `[x, y, z, w]`. The caller normalises; see
/// `problem` for the accepted tolerance.
pub fn from_quaternion(q: &[f64; 4]) -> Matrix3<f64> {
    let [x, y, z, w] = *q;
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// The rotation vector of a unit quaternion `[x, y, z, w]`, ‖σ‖ ∈ [0, π].
pub fn quaternion_to_rotation_vector(q: &[f64; 4]) -> Vector3<f64> {
    let (v, w) = if q[3] < 0.0 {
        (Vector3::new(-q[0], -q[1], -q[2]), -q[3])
    } else {
        (Vector3::new(q[0], q[1], q[2]), q[3])
    };
    let s = v.norm();
    if s < 1e-12 {
        v * 2.0
    } else {
        v * (2.0 * s.atan2(w) / s)
    }
}

/// The unit quaternion `[x, y, z, w]` of a rotation vector, w ≥ 0 for ‖σ‖ ≤ π.
pub fn rotation_vector_to_quaternion(sigma: &Vector3<f64>) -> [f64; 4] {
    let theta = sigma.norm();
    let half_sinc = if theta < SMALL_ANGLE {
        0.5 - theta * theta / 48.0
    } else {
        crate::trig::sin(0.5 * theta) / theta
    };
    let v = sigma * half_sinc;
    [v.x, v.y, v.z, crate::trig::cos(0.5 * theta)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel_rot(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
        angle_between(a, b)
    }

    #[test]
    fn exp_log_round_trip_across_angles() {
        let axis = Vector3::new(0.2, -0.5, 0.84).normalize();
        for &t in &[
            0.0,
            1e-12,
            1e-8,
            1e-5,
            1e-3,
            0.5,
            2.0,
            3.0,
            PI - 1e-6,
            PI - 1e-9,
        ] {
            let s = axis * t;
            let back = log(&exp(&s));
            assert!((back - s).norm() < 1e-9 * (1.0 + t), "t = {t}: {back:?}");
        }
    }

    #[test]
    fn log_at_pi_is_deterministic_and_valid() {
        for axis in [
            Vector3::x(),
            -Vector3::y(),
            Vector3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let r = exp(&(axis * PI));
            let s = log(&r);
            assert!((s.norm() - PI).abs() < 1e-12);
            assert!(rel_rot(&exp(&s), &r) < 1e-12);
            assert!(largest_component_positive(&s));
        }
    }

    #[test]
    fn exp_is_orthonormal_with_unit_determinant() {
        let r = exp(&Vector3::new(1.0, 2.0, -3.0));
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
        assert!((r.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn quaternion_conversions_agree() {
        for s in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(0.1, 0.2, -0.3),
            Vector3::new(PI - 1e-3, 0.0, 0.0),
            Vector3::new(-1.0, 2.0, 1.5) * 0.7,
        ] {
            let r = exp(&s);
            let q = to_quaternion(&r);
            assert!(rel_rot(&from_quaternion(&q), &r) < 1e-13);
            let q2 = rotation_vector_to_quaternion(&s);
            let dot: f64 = (0..4).map(|i| q[i] * q2[i]).sum();
            assert!((dot.abs() - 1.0).abs() < 1e-13);
            assert!((quaternion_to_rotation_vector(&q) - log(&r)).norm() < 1e-12);
        }
    }

    #[test]
    fn nearest_equivalent_unwraps_through_pi() {
        let n = Vector3::new(0.0, 0.6, 0.8);
        let beyond = n * (PI + 0.1);
        let principal = log(&exp(&beyond));
        assert!((principal.norm() - (PI - 0.1)).abs() < 1e-12);
        let continued = nearest_equivalent(&principal, &(n * PI));
        assert!((continued - beyond).norm() < 1e-12);
    }
}
