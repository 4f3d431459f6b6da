//! λ_min of a symmetric 3×3 matrix and its eigenvector, for H = tr(P)I − P: the
//! projection's singularity margin, tracked from pose to pose and proved by
//! Sylvester's criterion.

use nalgebra::{Matrix3, Vector3};

/// Rayleigh-quotient iterations from `v` (the last computed eigenvector of
/// λ_min) to convergence, then a proof that the result is λ_min:
/// P − (λ − δ)I positive definite, δ = 1e-13·Σ|P_ii|. `None` if the proof
/// fails (eigenvalues crossed, or a poor start).
#[inline]
pub(super) fn track_smallest_eigenpair(
    p: &Matrix3<f64>,
    v: &Vector3<f64>,
) -> Option<(f64, Vector3<f64>)> {
    let scale = p[(0, 0)].abs() + p[(1, 1)].abs() + p[(2, 2)].abs();
    let mut v = *v;
    let mut lambda = v.dot(&(p * v));
    for _ in 0..6 {
        // (P − λI)⁻¹v ∝ adj(P − λI)v; the adjugate stays finite at convergence.
        let (a, b, c) = (p[(0, 0)] - lambda, p[(1, 1)] - lambda, p[(2, 2)] - lambda);
        let (d, e, f) = (p[(0, 1)], p[(0, 2)], p[(1, 2)]);
        let (c01, c02, c12) = (e * f - d * c, d * f - e * b, d * e - a * f);
        let y = Vector3::new(
            (b * c - f * f) * v.x + c01 * v.y + c02 * v.z,
            c01 * v.x + (a * c - e * e) * v.y + c12 * v.z,
            c02 * v.x + c12 * v.y + (a * b - d * d) * v.z,
        );
        let n2 = y.norm_squared();
        if !n2.is_finite() || n2 <= f64::MIN_POSITIVE {
            break;
        }
        v = y * (1.0 / n2.sqrt());
        let previous = lambda;
        lambda = v.dot(&(p * v));
        // Cubic convergence: a change this small leaves an error far below it.
        if (previous - lambda).abs() <= 1e-9 * scale {
            break;
        }
    }
    let delta = 1e-13 * scale;
    above(p, lambda - delta).then_some((lambda, v))
}

/// λ_min and a unit eigenvector of a symmetric 3×3 matrix, to an absolute error
/// of a few ε‖P‖.
///
/// The trigonometric solution of the characteristic cubic, λ = q + 2ρ cos(φ + 2πk/3)
/// with cos 3φ = r, is accurate for the eigenvalue that stands apart, but loses
/// half the digits on a nearly double pair (near r = 1 for the two smallest, as for
/// a rod, W ≈ diag(0, 1, 1), whose H ≈ diag(2, 1, 1)). There the largest eigenvalue, which stands
/// apart, is deflated: its eigenvector from a cross product of two rows of
/// P − λ_max I, then the symmetric 2×2 compression on its orthogonal complement
/// gives the pair stably.
pub(super) fn smallest_eigenpair(p: &Matrix3<f64>) -> (f64, Vector3<f64>) {
    let q = p.trace() / 3.0;
    let (b00, b11, b22) = (p[(0, 0)] - q, p[(1, 1)] - q, p[(2, 2)] - q);
    let (b01, b02, b12) = (
        0.5 * (p[(0, 1)] + p[(1, 0)]),
        0.5 * (p[(0, 2)] + p[(2, 0)]),
        0.5 * (p[(1, 2)] + p[(2, 1)]),
    );
    let norm2 = b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (b01 * b01 + b02 * b02 + b12 * b12);
    let radius = (norm2 / 6.0).sqrt();
    if radius.is_nan() || radius <= f64::MIN_POSITIVE {
        return (q, Vector3::x());
    }
    let det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02)
        + b02 * (b01 * b12 - b11 * b02);
    let r = (0.5 * det / (radius * radius * radius)).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    if r <= 0.5 {
        let lambda = q + 2.0 * radius * crate::trig::cos(phi + 2.0 * std::f64::consts::FRAC_PI_3);
        let v = null_vector(
            b00 + q - lambda,
            b11 + q - lambda,
            b22 + q - lambda,
            b01,
            b02,
            b12,
        );
        return (lambda, v.unwrap_or_else(Vector3::x));
    }
    let lambda_max = q + 2.0 * radius * crate::trig::cos(phi);
    let Some(v) = null_vector(
        b00 + q - lambda_max,
        b11 + q - lambda_max,
        b22 + q - lambda_max,
        b01,
        b02,
        b12,
    ) else {
        return (q - radius, Vector3::x());
    };
    let [e1, e2] = orthonormal_complement(&v);
    let sym = Matrix3::new(b00 + q, b01, b02, b01, b11 + q, b12, b02, b12, b22 + q);
    let pe1 = sym * e1;
    let pe2 = sym * e2;
    let (c11, c22, c12) = (e1.dot(&pe1), e2.dot(&pe2), e1.dot(&pe2));
    let half = 0.5 * (c11 - c22);
    let lambda = 0.5 * (c11 + c22) - (half * half + c12 * c12).sqrt();
    // The 2×2 eigenvector: (c12, λ − c11) or (λ − c22, c12), whichever is larger.
    let (u1, u2) = (c12, lambda - c11);
    let (w1, w2) = (lambda - c22, c12);
    let (x1, x2) = if u1 * u1 + u2 * u2 >= w1 * w1 + w2 * w2 {
        (u1, u2)
    } else {
        (w1, w2)
    };
    let n = (x1 * x1 + x2 * x2).sqrt();
    let vector = if n > f64::MIN_POSITIVE {
        (e1 * x1 + e2 * x2) / n
    } else if c11 <= c22 {
        e1
    } else {
        e2
    };
    (lambda, vector)
}

/// An orthonormal basis (e1, e2) of the plane orthogonal to the unit vector
/// `v`, with (v, e1, e2) right-handed: e1 from the coordinate axis least
/// aligned with v, so that the cross product is well conditioned.
pub(super) fn orthonormal_complement(v: &Vector3<f64>) -> [Vector3<f64>; 2] {
    let axis = if v.x.abs() <= v.y.abs() && v.x.abs() <= v.z.abs() {
        Vector3::x()
    } else if v.y.abs() <= v.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = v.cross(&axis).normalize();
    [e1, v.cross(&e1)]
}

/// A unit vector spanning the null space of a rank-2 symmetric matrix, as
/// the largest cross product of two of its rows.
pub(super) fn null_vector(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) -> Option<Vector3<f64>> {
    let rows = [
        Vector3::new(a, d, e),
        Vector3::new(d, b, f),
        Vector3::new(e, f, c),
    ];
    let candidates = [
        rows[0].cross(&rows[1]),
        rows[0].cross(&rows[2]),
        rows[1].cross(&rows[2]),
    ];
    let mut v = candidates[0];
    for x in &candidates[1..] {
        if x.norm_squared() > v.norm_squared() {
            v = *x;
        }
    }
    let n2 = v.norm_squared();
    (n2.is_finite() && n2 > 0.0).then(|| v / n2.sqrt())
}

/// Whether P − mI is positive definite (Sylvester's criterion), i.e. λ_min(P) > m.
#[inline]
pub(super) fn above(p: &Matrix3<f64>, m: f64) -> bool {
    let (a, b, c) = (p[(0, 0)] - m, p[(1, 1)] - m, p[(2, 2)] - m);
    let (d, e, f) = (p[(0, 1)], p[(0, 2)], p[(1, 2)]);
    let minor = a * b - d * d;
    let det = a * (b * c - f * f) + d * (e * f - d * c) + e * (d * f - e * b);
    a > 0.0 && minor > 0.0 && det > 0.0
}
