//! The polar factor R of A = M(t)W: the special orthogonal Procrustes
//! maximizer of tr(RᵀA) over SO(3), by a cubically convergent Newton iteration
//! from a warm start (or by SVD), with P = RᵀA and the factored Hessian
//! H = tr(P)I − P that ω and ω̇ need.

use super::svd3;
use crate::so3;
use nalgebra::{Matrix3, Vector3};

/// Newton steps allowed per pose before falling back to the SVD.
pub(super) const MAX_NEWTON_STEPS: usize = 8;

/// A Newton step of this norm (rad) or less ends the iteration: by quadratic
/// convergence the remaining error is of order its square, below 1e-15.
pub(super) const NEWTON_STEP_TOLERANCE: f64 = 1e-8;

/// A corrected step of this norm (rad) or less ends the iteration: the
/// remaining error is about ‖φ‖³·tr(P)/λ_min(H) (third-order terms, and the
/// quadratic terms taken at φ₁ rather than φ), ~1e-14 rad for the slab.
pub(super) const CUBIC_STEP_TOLERANCE: f64 = 1e-5;

/// A final Newton step this small (rad) changes R by 1e-13 rad and P = RᵀA by a
/// relative 1e-13 or less, so R, P and its Hessian factor are kept as they are.
pub(super) const NEGLIGIBLE_STEP: f64 = 1e-13;

/// The LDLᵀ pivots of tr(P)I − P (from its leading minors) must exceed this fraction of its trace for the
/// warm start to be trusted: below it the Procrustes maximizer is nearly
/// non-unique and the SVD decides.
pub(super) const DEFINITENESS_TOLERANCE: f64 = 1e-10;

/// The projection of A at one time, with what the derivatives need.
pub(super) struct Polar {
    pub(super) rotation: Matrix3<f64>,
    /// P = RᵀA, symmetrized.
    pub(super) p: Matrix3<f64>,
    /// tr(P)I − P, factored; `None` where the Procrustes maximizer is not unique.
    pub(super) h: Option<SpdInverse>,
}

impl Polar {
    #[inline]
    pub(super) fn exact(rotation: Matrix3<f64>, p: Matrix3<f64>, h: SpdInverse) -> Polar {
        Polar {
            rotation,
            p,
            h: Some(h),
        }
    }

    /// A floor of λ_min(H), H = tr(P)I − P, the matrix that maps the Procrustes
    /// residual to ω: det H/tr(P)², since λ₁λ₂ ≤ (tr H/2)² = tr(P)² for the two
    /// larger eigenvalues. 0 where H is not definite. R(t) turns fast where it is small.
    #[inline]
    pub(super) fn hessian_floor(&self) -> f64 {
        match &self.h {
            Some(h) => {
                let trace = self.p.trace();
                1.0 / (h.inv_det * trace * trace)
            }
            None => 0.0,
        }
    }

    /// det H/tr(P)², as [`Self::hessian_floor`] but also where H is too near
    /// singular for its factor (a pivot below `DEFINITENESS_TOLERANCE`·tr):
    /// there that floor is 0 on a plateau, on which no minimum can be located.
    #[inline(never)]
    pub(super) fn hessian_floor_unclipped(&self) -> f64 {
        let trace = self.p.trace();
        hessian(&self.p).determinant() / (trace * trace)
    }

    /// (tr(P)I − P)⁻¹ b; the least-norm solution where the factor is missing.
    #[inline]
    pub(super) fn solve(&self, b: &Vector3<f64>) -> Vector3<f64> {
        match &self.h {
            Some(h) => h.solve(b),
            None => least_norm_solve(&hessian(&self.p), b),
        }
    }
}

/// The inverse of a symmetric positive definite 3×3 matrix H, by its adjugate.
///
/// Definiteness is Sylvester's criterion on the leading minors, i.e. the LDLᵀ
/// pivots d₁ = h₁₁, d₂ = Δ₂/Δ₁, d₃ = det/Δ₂ must all exceed
/// `DEFINITENESS_TOLERANCE`·tr(H). The cofactors are independent, so this is
/// much shorter in latency than a sequential factorization.
#[derive(Debug, Clone, Copy)]
pub(super) struct SpdInverse {
    /// The six distinct cofactors of H, (00, 11, 22, 01, 02, 12): H⁻¹ = adj(H)/det H.
    pub(super) adj: [f64; 6],
    /// 1/det H. Kept apart so that adj(H)b runs alongside the division.
    pub(super) inv_det: f64,
}

impl SpdInverse {
    #[inline]
    pub(super) fn new(h: &Matrix3<f64>) -> Option<SpdInverse> {
        let (a, b, c) = (h[(0, 0)], h[(1, 1)], h[(2, 2)]);
        let (d, e, f) = (h[(0, 1)], h[(0, 2)], h[(1, 2)]);
        // Cofactors of the symmetric matrix [[a, d, e], [d, b, f], [e, f, c]].
        let c00 = b * c - f * f;
        let c11 = a * c - e * e;
        let c22 = a * b - d * d;
        let c01 = e * f - d * c;
        let c02 = d * f - e * b;
        let c12 = d * e - a * f;
        let det = a * c00 + d * c01 + e * c02;
        let floor = DEFINITENESS_TOLERANCE * (a + b + c).abs();
        // d₁ = a, d₂ = c22/a, d₃ = det/c22, each > floor (NaN fails every test).
        let definite = a > floor && c22 > floor * a && det > floor * c22;
        if !definite {
            return None;
        }
        Some(SpdInverse {
            adj: [c00, c11, c22, c01, c02, c12],
            inv_det: 1.0 / det,
        })
    }

    #[inline]
    pub(super) fn solve(&self, b: &Vector3<f64>) -> Vector3<f64> {
        let [i00, i11, i22, i01, i02, i12] = self.adj;
        Vector3::new(
            i00 * b.x + i01 * b.y + i02 * b.z,
            i01 * b.x + i11 * b.y + i12 * b.z,
            i02 * b.x + i12 * b.y + i22 * b.z,
        ) * self.inv_det
    }
}

/// tr(S)I − sym(S), the Hessian of −tr(RᵀA) in R exp(φ̂) at S = RᵀA.
#[inline]
pub(super) fn hessian(s: &Matrix3<f64>) -> Matrix3<f64> {
    let tr = s.trace();
    let o01 = -0.5 * (s[(0, 1)] + s[(1, 0)]);
    let o02 = -0.5 * (s[(0, 2)] + s[(2, 0)]);
    let o12 = -0.5 * (s[(1, 2)] + s[(2, 1)]);
    Matrix3::new(
        tr - s[(0, 0)],
        o01,
        o02,
        o01,
        tr - s[(1, 1)],
        o12,
        o02,
        o12,
        tr - s[(2, 2)],
    )
}

/// The rotation of the quaternion (φ/2, 1): exp(φ̂) to second order, exactly orthonormal.
#[inline]
pub(super) fn cayley(phi: &Vector3<f64>) -> Matrix3<f64> {
    let (x, y, z) = (0.5 * phi.x, 0.5 * phi.y, 0.5 * phi.z);
    let s = 2.0 / (1.0 + x * x + y * y + z * z);
    Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - z),
        s * (x * z + y),
        s * (x * y + z),
        1.0 - s * (x * x + z * z),
        s * (y * z - x),
        s * (x * z - y),
        s * (y * z + x),
        1.0 - s * (x * x + y * y),
    )
}

/// exp(φ̂) for ‖φ‖ < 1: the unit quaternion (sin(θ/2)/θ · φ, cos(θ/2)) by its
/// series (to x⁸, x = θ/2, relative error < 3e-13 at θ = 0.4) below θ = 0.4,
/// Rodrigues above.
#[inline]
pub(super) fn rotation_of(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta2 = phi.norm_squared();
    if theta2 >= 0.16 {
        return so3::exp(phi);
    }
    let x2 = 0.25 * theta2;
    // cos x and (sin x)/x, x = θ/2.
    // Reciprocal constants fold at compile time: multiplications, not divisions.
    let c = 1.0
        - x2 * (1.0 / 2.0)
            * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * (1.0 - x2 * (1.0 / 56.0))));
    let sx = 1.0
        - x2 * (1.0 / 6.0)
            * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0))));
    let k = 0.5 * sx;
    let (x, y, z, w) = (k * phi.x, k * phi.y, k * phi.z, c);
    // 2/n for n = |q|² = 1 + O(3e-13): one Newton step for the reciprocal from 1,
    // 2(2 − n), is exact to 2(1 − n)² < 1e-24 and spares the division.
    let s = 2.0 * (2.0 - (x * x + y * y + z * z + w * w));
    Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - z * w),
        s * (x * z + y * w),
        s * (x * y + z * w),
        1.0 - s * (x * x + z * z),
        s * (y * z - x * w),
        s * (x * z - y * w),
        s * (y * z + x * w),
        1.0 - s * (x * x + y * y),
    )
}

/// The special orthogonal Procrustes solution by SVD: R = U diag(1, 1, det(UVᵀ)) Vᵀ,
/// negating the column of U of the smallest singular value when det(UVᵀ) < 0.
/// `None` if the SVD fails (non-finite input).
pub(crate) fn procrustes_svd(a: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let (mut u, sv, v) = svd3::svd3(a)?;
    if (u * v.transpose()).determinant() < 0.0 {
        let smallest = if sv[0] <= sv[1] && sv[0] <= sv[2] {
            0
        } else if sv[1] <= sv[2] {
            1
        } else {
            2
        };
        u.column_mut(smallest).neg_mut();
    }
    Some(u * v.transpose())
}

/// Newton's method for max tr(RᵀA) on SO(3) from `r`, with a second-order
/// correction that makes each step cubically convergent at the cost of a few
/// products (no second factorization).
///
/// With S = RᵀA = P₀ + K (P₀ symmetric, k = vee K) and R ← R exp(φ̂), the
/// optimality condition skew(exp(−φ̂)S) = 0 expands to
/// Hφ = 2k − φ × k + ½(P₀φ) × φ + O(‖φ‖³), H = tr(P₀)I − P₀.
/// The Newton step φ₁ = 2H⁻¹k is the linear part; evaluating the quadratic terms
/// at φ₁ gives φ with a residual of O(‖φ₁‖³). A Newton step of up to
/// `CUBIC_STEP_TOLERANCE` is therefore corrected and ends the iteration, one of
/// at most `NEWTON_STEP_TOLERANCE` is applied to first order (R ← R(I + φ̂),
/// P = sym((I − φ̂)S)), exact to O(‖φ‖²), and a larger one is taken as it is.
/// The test is on φ₁, not on the corrected φ: far away the quadratic terms
/// can cancel the linear one and make φ small without R being near.
///
/// Returns R with P = sym(RᵀA) and the factored H at it. `None` if H is not
/// safely positive definite or the iteration does not settle.
#[inline]
pub(super) fn newton_polar(r: &mut Matrix3<f64>, a: &Matrix3<f64>) -> Option<Polar> {
    for _ in 0..MAX_NEWTON_STEPS {
        let s = r.tr_mul(a);
        let h = SpdInverse::new(&hessian(&s))?;
        let k = so3::vee(&s);
        let phi1 = h.solve(&(k * 2.0));
        let step2 = phi1.norm_squared();
        if step2 <= NEGLIGIBLE_STEP * NEGLIGIBLE_STEP {
            // R, P and H would move by O(‖φ‖) ≤ 1e-13 (relative): keep them.
            return Some(Polar::exact(*r, (s + s.transpose()) * 0.5, h));
        }
        if step2 <= NEWTON_STEP_TOLERANCE * NEWTON_STEP_TOLERANCE {
            *r += skew_product(r, &phi1);
            let p = symmetric_part_after_step(&s, &phi1);
            let h = SpdInverse::new(&hessian(&p))?;
            return Some(Polar::exact(*r, p, h));
        }
        if step2 <= CUBIC_STEP_TOLERANCE * CUBIC_STEP_TOLERANCE {
            *r *= cayley(&corrected_step(&s, &k, &phi1, &h));
            let s = r.tr_mul(a);
            let p = (s + s.transpose()) * 0.5;
            let h = SpdInverse::new(&hessian(&p))?;
            return Some(Polar::exact(*r, p, h));
        }
        // Far from the maximizer the quadratic terms are no better than the
        // linear one (and may cancel it): a plain Newton step, then again.
        *r *= cayley(&phi1);
    }
    None
}

/// The Newton step φ₁ = 2H⁻¹k at S = P₀ + K corrected by the quadratic terms:
/// φ = H⁻¹(2k − φ₁ × k + ½(P₀φ₁) × φ₁) (see [`newton_polar`]).
#[inline]
pub(super) fn corrected_step(
    s: &Matrix3<f64>,
    k: &Vector3<f64>,
    phi1: &Vector3<f64>,
    h: &SpdInverse,
) -> Vector3<f64> {
    let p0 = (s + s.transpose()) * 0.5;
    h.solve(&(k * 2.0 - phi1.cross(k) + (p0 * phi1).cross(phi1) * 0.5))
}

/// vee(RᵀM − MᵀR) = 2 vee(RᵀM): only the six off-diagonal products r_i·m_j.
#[inline]
pub(super) fn skew_of_tr_mul(r: &Matrix3<f64>, m: &Matrix3<f64>) -> Vector3<f64> {
    let (r0, r1, r2) = (r.column(0), r.column(1), r.column(2));
    let (m0, m1, m2) = (m.column(0), m.column(1), m.column(2));
    Vector3::new(
        r2.dot(&m1) - r1.dot(&m2),
        r0.dot(&m2) - r2.dot(&m0),
        r1.dot(&m0) - r0.dot(&m1),
    )
}

/// R φ̂, column by column: (Rφ̂)e_j = R(φ × e_j).
#[inline]
pub(super) fn skew_product(r: &Matrix3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    // φ × e₁ = (0, φz, −φy), φ × e₂ = (−φz, 0, φx), φ × e₃ = (φy, −φx, 0).
    let k0 = c1 * phi.z - c2 * phi.y;
    let k1 = c2 * phi.x - c0 * phi.z;
    let k2 = c0 * phi.y - c1 * phi.x;
    Matrix3::from_columns(&[k0, k1, k2])
}

/// sym((I − φ̂)S) = sym(S) − sym(φ̂S), the 6 distinct entries only.
#[inline]
pub(super) fn symmetric_part_after_step(s: &Matrix3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
    // Row i of φ̂S is (φ × column… ) : (φ̂S)_ij = Σ_k φ̂_ik S_kj.
    let (x, y, z) = (phi.x, phi.y, phi.z);
    let m = |i: usize, j: usize| -> f64 {
        match i {
            0 => -z * s[(1, j)] + y * s[(2, j)],
            1 => z * s[(0, j)] - x * s[(2, j)],
            _ => -y * s[(0, j)] + x * s[(1, j)],
        }
    };
    let sym = |i: usize, j: usize| 0.5 * ((s[(i, j)] + s[(j, i)]) - (m(i, j) + m(j, i)));
    let (p00, p11, p22) = (sym(0, 0), sym(1, 1), sym(2, 2));
    let (p01, p02, p12) = (sym(0, 1), sym(0, 2), sym(1, 2));
    Matrix3::new(p00, p01, p02, p01, p11, p12, p02, p12, p22)
}

/// R ← R (3I − RᵀR)/2: one Newton–Schulz step back onto O(3).
#[inline]
pub(super) fn reorthonormalize(r: &mut Matrix3<f64>) {
    let rtr = r.tr_mul(r);
    *r *= Matrix3::identity() * 1.5 - rtr * 0.5;
}

/// The least-norm solution of a singular (or non-finite) symmetric system; zero if
/// even that fails, so that a degenerate pose never produces NaN from finite data.
pub(super) fn least_norm_solve(h: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    if h.iter().chain(b.iter()).any(|x| !x.is_finite()) {
        return Vector3::zeros();
    }
    let scale = h.abs().max().max(f64::MIN_POSITIVE);
    svd3::svd3(h)
        .map(|(u, sv, v)| {
            // x = V Σ⁺ Uᵀ b, dropping singular values near the rounding level of
            // the scale (a true zero comes out at a few ε): a small but resolved one
            // carries the fast turn near a half-turn (ω of 3e6 rad/s where λ_min(H)
            // is 1.5e-11 of tr(H)).
            let c = u.tr_mul(b);
            let inverted = Vector3::from_fn(|i, _| {
                if sv[i] > 1e-13 * scale {
                    c[i] / sv[i]
                } else {
                    0.0
                }
            });
            v * inverted
        })
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .unwrap_or_else(Vector3::zeros)
}
