//! The projection method (section 4.2).
//!
//! An optimal curve M(t) is built in the affine group GA(3), where the metric is
//! constant and optimal curves are polynomials: a line for the geodesic, the
//! cubic Hermite for the minimum-acceleration motion. It is projected onto SO(3)
//! by R(t) = UVᵀ from the SVD M(t)W = UΣVᵀ, W = ½tr(G)I − G, with the sign fix of
//! the special orthogonal Procrustes problem: R(t) maximizes tr(RᵀA) over SO(3)
//! for A = M(t)W. The translation is the polynomial (13) or (21) itself.
//!
//! Sampling is fast: instead of an SVD per pose, each rotation is predicted
//! from the previous poses (a Magnus step on their exact ω) and refined by a
//! Newton step for tr(RᵀA) on SO(3), corrected to second order so that it
//! converges cubically to the same Procrustes maximizer. [`Trajectory::sample_uniform`]
//! runs two such sweeps, forward from R(0) and backward from R(1) (both exact:
//! A = R W there, W positive definite), advanced together in two-wide lanes
//! (`paired`). A 3×3 SVD (`svd3`) is the cold start and the fallback.
//!
//! The body angular velocity is exact, not a finite difference: with
//! P = RᵀA symmetric (the optimality of R), differentiating A = RP gives
//! (tr(P)I − P) ω = vee(RᵀȦ − ȦᵀR). Its derivative gives ω̇ for (19).
//!
//! The smallest singular value of M(t)W, the figure that shows how close the
//! projection came to degenerate, is |λ_min(P)|: exact (to ~1e-13 relative),
//! cheap because a pose is only a candidate when Sylvester's criterion cannot
//! show P − mI positive definite for the running minimum m, and the candidates
//! of a sweep are resolved at its end, latest first.
//!
//! The energy, (11) or (19), is integrated over the exact ω(t) and ω̇(t),
//! independent of the samples: Clenshaw–Curtis with 33 (or 65) nodes, adaptive
//! Gauss–Kronrod where that does not resolve the integrand.

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::Result;
use crate::functionals;
use crate::motion::{uniform_time, Kind, PoseWriter, State, Trajectory};
use crate::so3;
use nalgebra::{Matrix3, Vector3};

mod lanes;
mod paired;
mod svd3;

/// Newton steps allowed per pose before falling back to the SVD.
const MAX_NEWTON_STEPS: usize = 8;

/// A Newton step of this norm (rad) or less ends the iteration: by quadratic
/// convergence the remaining error is of order its square, below 1e-15.
const NEWTON_STEP_TOLERANCE: f64 = 1e-8;

/// A corrected step of this norm (rad) or less ends the iteration: the
/// remaining error is about ‖φ‖³·tr(P)/λ_min(H) (third-order terms, and the
/// quadratic terms taken at φ₁ rather than φ), ~1e-14 rad for the slab.
const CUBIC_STEP_TOLERANCE: f64 = 1e-5;

/// A final Newton step this small (rad) changes R by 1e-13 rad and P = RᵀA by a
/// relative 1e-13 or less, so R, P and its Hessian factor are kept as they are.
const NEGLIGIBLE_STEP: f64 = 1e-13;

/// The LDLᵀ pivots of tr(P)I − P (from its leading minors) must exceed this fraction of its trace for the
/// warm start to be trusted: below it the Procrustes maximizer is nearly
/// non-unique and the SVD decides.
const DEFINITENESS_TOLERANCE: f64 = 1e-10;

/// Relative tolerance of the energy quadrature.
const ENERGY_TOLERANCE: f64 = 1e-10;

/// A quadrature node whose floor of λ_min(tr(P)I − P) is below this fraction of
/// the ends' sends [`Projection::energy`] to panels graded towards the dip.
const DIP_RATIO: f64 = 1e-2;

/// From this many samples on, a sweep starts from σ_min at the middle sample
/// ([`Projection::middle_probe`]): its cold start (about 3,000 instructions)
/// costs what keeping and resolving the candidates of about 50 samples does.
const MIDDLE_PROBE_SAMPLES: usize = 64;

/// Poses between re-orthonormalizations of the warm start (rounding drift).
const REORTHONORMALIZE_EVERY: u32 = 32;

/// An optimal curve M(t) in GA(3) projected onto SE(3): R(t) = UVᵀ from the
/// SVD M(t)W = UΣVᵀ, W = ½tr(G)I − G.
#[derive(Debug, Clone)]
pub struct Projection {
    kind: Kind,
    body: Body,
    curve: Curve,
    /// The sweep of [`Trajectory::state`]; it also holds the smallest singular
    /// value over every pose evaluated, by either entry point.
    chain: Chain,
    /// R(0) and R(1), the polar factors of A(0) = R(0)W and A(1) = R(1)W.
    end_rotations: [Matrix3<f64>; 2],
}

/// A(t) = M(t)W = Σ A_k t^k and d(t) = Σ d_k t^k, of degree 1 or 3.
#[derive(Debug, Clone)]
struct Curve {
    a: [Matrix3<f64>; 4],
    /// Ȧ's coefficients (A₁, 2A₂, 3A₃), for Horner without rescaling.
    a_dot: [Matrix3<f64>; 3],
    d: [Vector3<f64>; 4],
    /// ḋ's coefficients, as `a_dot`.
    d_dot: [Vector3<f64>; 3],
    cubic: bool,
}

/// The previous poses, from which the next one starts.
#[derive(Debug, Clone, Default)]
struct WarmStart {
    /// t, R and ω of the last pose.
    previous: Option<(f64, Matrix3<f64>, Vector3<f64>)>,
    /// t and ω of the two poses before it (most recent first), for the predictor.
    history: [Option<(f64, Vector3<f64>)>; 3],
    since_reorthonormalized: u32,
    /// Where Newton starts for the first pose instead of an SVD.
    seed: Option<Matrix3<f64>>,
}

/// The projection of A at one time, with what the derivatives need.
struct Polar {
    rotation: Matrix3<f64>,
    /// P = RᵀA, symmetrized.
    p: Matrix3<f64>,
    /// tr(P)I − P, factored; `None` where the Procrustes maximizer is not unique.
    h: Option<SpdInverse>,
}

impl Polar {
    #[inline]
    fn exact(rotation: Matrix3<f64>, p: Matrix3<f64>, h: SpdInverse) -> Polar {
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
    fn hessian_floor(&self) -> f64 {
        match &self.h {
            Some(h) => {
                let trace = self.p.trace();
                1.0 / (h.inv_det * trace * trace)
            }
            None => 0.0,
        }
    }

    /// (tr(P)I − P)⁻¹ b; the least-norm solution where the factor is missing.
    #[inline]
    fn solve(&self, b: &Vector3<f64>) -> Vector3<f64> {
        match &self.h {
            Some(h) => h.solve(b),
            None => least_norm_solve(&hessian(&self.p), b),
        }
    }
}

impl Curve {
    fn new(a: [Matrix3<f64>; 4], d: [Vector3<f64>; 4], cubic: bool) -> Curve {
        Curve {
            a_dot: [a[1], a[2] * 2.0, a[3] * 3.0],
            a,
            d_dot: [d[1], d[2] * 2.0, d[3] * 3.0],
            d,
            cubic,
        }
    }

    #[inline]
    fn a(&self, t: f64) -> Matrix3<f64> {
        if self.cubic {
            ((self.a[3] * t + self.a[2]) * t + self.a[1]) * t + self.a[0]
        } else {
            self.a[1] * t + self.a[0]
        }
    }

    #[inline]
    fn a_dot(&self, t: f64) -> Matrix3<f64> {
        if self.cubic {
            (self.a_dot[2] * t + self.a_dot[1]) * t + self.a_dot[0]
        } else {
            self.a[1]
        }
    }

    #[inline]
    fn a_ddot(&self, t: f64) -> Matrix3<f64> {
        if self.cubic {
            self.a[3] * (6.0 * t) + self.a[2] * 2.0
        } else {
            Matrix3::zeros()
        }
    }

    #[inline]
    fn d(&self, t: f64) -> Vector3<f64> {
        ((self.d[3] * t + self.d[2]) * t + self.d[1]) * t + self.d[0]
    }

    #[inline]
    fn d_dot(&self, t: f64) -> Vector3<f64> {
        (self.d_dot[2] * t + self.d_dot[1]) * t + self.d_dot[0]
    }

    #[inline]
    fn d_ddot(&self, t: f64) -> Vector3<f64> {
        self.d[3] * (6.0 * t) + self.d[2] * 2.0
    }
}

/// The inverse of a symmetric positive definite 3×3 matrix H, by its adjugate.
///
/// Definiteness is Sylvester's criterion on the leading minors, i.e. the LDLᵀ
/// pivots d₁ = h₁₁, d₂ = Δ₂/Δ₁, d₃ = det/Δ₂ must all exceed
/// `DEFINITENESS_TOLERANCE`·tr(H). The cofactors are independent, so this is
/// much shorter in latency than a sequential factorization.
#[derive(Debug, Clone, Copy)]
struct SpdInverse {
    /// The six distinct cofactors of H, (00, 11, 22, 01, 02, 12): H⁻¹ = adj(H)/det H.
    adj: [f64; 6],
    /// 1/det H. Kept apart so that adj(H)b runs alongside the division.
    inv_det: f64,
}

impl SpdInverse {
    #[inline]
    fn new(h: &Matrix3<f64>) -> Option<SpdInverse> {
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
    fn solve(&self, b: &Vector3<f64>) -> Vector3<f64> {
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
fn hessian(s: &Matrix3<f64>) -> Matrix3<f64> {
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
fn cayley(phi: &Vector3<f64>) -> Matrix3<f64> {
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
fn rotation_of(phi: &Vector3<f64>) -> Matrix3<f64> {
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
fn newton_polar(r: &mut Matrix3<f64>, a: &Matrix3<f64>) -> Option<Polar> {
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
fn corrected_step(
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
fn skew_of_tr_mul(r: &Matrix3<f64>, m: &Matrix3<f64>) -> Vector3<f64> {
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
fn skew_product(r: &Matrix3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    // φ × e₁ = (0, φz, −φy), φ × e₂ = (−φz, 0, φx), φ × e₃ = (φy, −φx, 0).
    let k0 = c1 * phi.z - c2 * phi.y;
    let k1 = c2 * phi.x - c0 * phi.z;
    let k2 = c0 * phi.y - c1 * phi.x;
    Matrix3::from_columns(&[k0, k1, k2])
}

/// sym((I − φ̂)S) = sym(S) − sym(φ̂S), the 6 distinct entries only.
#[inline]
fn symmetric_part_after_step(s: &Matrix3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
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
fn reorthonormalize(r: &mut Matrix3<f64>) {
    let rtr = r.tr_mul(r);
    *r *= Matrix3::identity() * 1.5 - rtr * 0.5;
}

/// Rayleigh-quotient iterations from `v` (the last computed eigenvector of
/// λ_min) to convergence, then a proof that the result is λ_min:
/// P − (λ − δ)I positive definite, δ = 1e-13·Σ|P_ii|. `None` if the proof
/// fails (eigenvalues crossed, or a poor start).
#[inline]
fn track_smallest_eigenpair(p: &Matrix3<f64>, v: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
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
/// half the digits on a nearly double pair (near r = 1 for the two smallest, as in
/// the slab, W = diag(2, 50, 2)). There the largest eigenvalue, which stands
/// apart, is deflated: its eigenvector from a cross product of two rows of
/// P − λ_max I, then the symmetric 2×2 compression on its orthogonal complement
/// gives the pair stably.
fn smallest_eigenpair(p: &Matrix3<f64>) -> (f64, Vector3<f64>) {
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
        let lambda = q + 2.0 * radius * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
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
    let lambda_max = q + 2.0 * radius * phi.cos();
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
fn orthonormal_complement(v: &Vector3<f64>) -> [Vector3<f64>; 2] {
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
fn null_vector(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) -> Option<Vector3<f64>> {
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
fn above(p: &Matrix3<f64>, m: f64) -> bool {
    let (a, b, c) = (p[(0, 0)] - m, p[(1, 1)] - m, p[(2, 2)] - m);
    let (d, e, f) = (p[(0, 1)], p[(0, 2)], p[(1, 2)]);
    let minor = a * b - d * d;
    let det = a * (b * c - f * f) + d * (e * f - d * c) + e * (d * f - e * b);
    a > 0.0 && minor > 0.0 && det > 0.0
}

/// The least-norm solution of a singular (or non-finite) symmetric system; zero if
/// even that fails, so that a degenerate pose never produces NaN from finite data.
fn least_norm_solve(h: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    if h.iter().chain(b.iter()).any(|x| !x.is_finite()) {
        return Vector3::zeros();
    }
    let scale = h.abs().max().max(f64::MIN_POSITIVE);
    svd3::svd3(h)
        .map(|(u, sv, v)| {
            // x = V Σ⁺ Uᵀ b, dropping singular values below 1e-10 of the scale.
            let c = u.tr_mul(b);
            let inverted = Vector3::from_fn(|i, _| {
                if sv[i] > 1e-10 * scale {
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

impl WarmStart {
    /// A warm start whose first pose starts Newton from `rotation` rather than
    /// from an SVD: at t = 0 and t = 1, A = R W with W positive definite, so
    /// the boundary rotation is the maximizer itself.
    fn seeded(rotation: Matrix3<f64>) -> Self {
        WarmStart {
            seed: Some(rotation),
            ..WarmStart::default()
        }
    }

    /// Records the pose just computed; forgets the history where ω is undefined.
    #[inline]
    fn remember(&mut self, t: f64, rotation: Matrix3<f64>, w: Vector3<f64>, defined: bool) {
        if defined {
            self.history = [
                self.previous.map(|(tp, _, wp)| (tp, wp)),
                self.history[0],
                self.history[1],
            ];
            self.previous = Some((t, rotation, w));
        } else {
            self.history = [None; 3];
            self.previous = None;
        }
    }

    /// Ω with R(t_prev + Δ) ≈ R(t_prev) exp(Ω̂), from the Magnus expansion of
    /// Ṙ = Rω̂ with ω(t_prev + τ) ≈ ω + ω̇τ + ½ω̈τ² + ⅙ω⃛τ³:
    /// Ω = ωΔ + ½ω̇Δ² + Δ³(ω̈/6 + ω × ω̇/12) + Δ⁴(ω⃛/24 + ω × ω̈/24) + O(Δ⁵).
    /// ω̇, ω̈ and ω⃛ come from the cubic through the last four exact ω (lower
    /// order with less history), so that one corrected Newton step usually
    /// reaches full precision, also across the energy quadrature's nodes, up to
    /// 0.05 apart (with the cubic term alone most of them needed two). Time may
    /// run either way (the backward chain of [`Projection::sample_uniform`]), as
    /// long as it keeps its direction and its steps stay comparable.
    // Out of line: one copy for every warm start's caller (the .wasm size).
    #[inline(never)]
    fn predicted_step(&self, t_prev: f64, w_prev: Vector3<f64>, dt: f64) -> Vector3<f64> {
        let step = w_prev * dt;
        let Some((t1, w1)) = self.history[0] else {
            return step;
        };
        let h1 = t_prev - t1;
        if !(h1 * dt > 0.0 && dt.abs() <= 4.0 * h1.abs()) {
            return step;
        }
        let d01 = (w_prev - w1) * (1.0 / h1);
        let Some((t2, w2)) = self.history[1]
            .filter(|&(t2, _)| (t1 - t2) * h1 > 0.0 && (t_prev - t2).abs() <= 3.0 * h1.abs())
        else {
            return step + d01 * (0.5 * dt * dt) + w_prev.cross(&d01) * (dt * dt * dt / 12.0);
        };
        // Newton's divided differences through (t_prev, ω), (t1, ω₁), (t2, ω₂), (t3, ω₃).
        let d12 = (w1 - w2) * (1.0 / (t1 - t2));
        let d012 = (d01 - d12) * (1.0 / (t_prev - t2));
        let h2 = t_prev - t2;
        let (w_dot, w_ddot, w_dddot) = match self.history[2]
            .filter(|&(t3, _)| (t2 - t3) * h1 > 0.0 && (t_prev - t3).abs() <= 4.5 * h1.abs())
        {
            Some((t3, w3)) => {
                let d23 = (w2 - w3) * (1.0 / (t2 - t3));
                let d123 = (d12 - d23) * (1.0 / (t1 - t3));
                let d0123 = (d012 - d123) * (1.0 / (t_prev - t3));
                (
                    d01 + d012 * h1 + d0123 * (h1 * h2),
                    (d012 + d0123 * (h1 + h2)) * 2.0,
                    d0123 * 6.0,
                )
            }
            None => (d01 + d012 * h1, d012 * 2.0, Vector3::zeros()),
        };
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        step + w_dot * (0.5 * dt2)
            + (w_ddot * (1.0 / 6.0) + w_prev.cross(&w_dot) * (1.0 / 12.0)) * dt3
            + (w_dddot + w_prev.cross(&w_ddot)) * (dt3 * dt * (1.0 / 24.0))
    }

    /// The projection of A(t), warm-started when possible.
    #[inline]
    fn project(&mut self, t: f64, a: &Matrix3<f64>) -> Polar {
        if let Some((t_prev, r_prev, w_prev)) = self.previous {
            let step = self.predicted_step(t_prev, w_prev, t - t_prev);
            let mut r = if step.norm_squared() < 1.0 {
                r_prev * rotation_of(&step)
            } else {
                r_prev
            };
            self.since_reorthonormalized += 1;
            if self.since_reorthonormalized >= REORTHONORMALIZE_EVERY {
                reorthonormalize(&mut r);
                self.since_reorthonormalized = 0;
            }
            if let Some(polar) = newton_polar(&mut r, a) {
                return polar;
            }
        } else if let Some(mut r) = self.seed.take() {
            if let Some(polar) = newton_polar(&mut r, a) {
                return polar;
            }
        }
        self.project_cold(a)
    }

    /// The projection of A by SVD, polished by Newton.
    #[cold]
    fn project_cold(&mut self, a: &Matrix3<f64>) -> Polar {
        self.since_reorthonormalized = 0;
        let Some(svd_rotation) = procrustes_svd(a) else {
            return Polar {
                rotation: Matrix3::repeat(f64::NAN),
                p: Matrix3::repeat(f64::NAN),
                h: None,
            };
        };
        // The SVD leaves a residual of order ε·σ₁/(σ_i − σ_j) when the singular
        // values cluster (at t = 0, M(0)W = R(0)W); Newton from it removes that.
        // Where Newton cannot run (no unique maximizer), the SVD stands.
        let mut rotation = svd_rotation;
        if let Some(polar) = newton_polar(&mut rotation, a) {
            return polar;
        }
        let s = svd_rotation.tr_mul(a);
        let p = (s + s.transpose()) * 0.5;
        let h = SpdInverse::new(&hessian(&p));
        Polar {
            rotation: svd_rotation,
            p,
            h,
        }
    }
}

/// How much of a state a sweep must deliver exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Exactness {
    /// R, ω, d and ḋ, all exact.
    Full,
    /// R, d and ḋ exact; ω good enough to predict the next pose.
    Rotation,
}

/// Where a sweep puts its samples: a caller's visitor, or a pose buffer.
enum Sink<'s, 'o> {
    States(&'s mut dyn FnMut(usize, f64, &State)),
    Poses(&'s mut PoseWriter<'o>),
}

impl Sink<'_, '_> {
    // Out of line: only the scalar steps (the ends of each sweep) come here.
    #[inline(never)]
    fn state(&mut self, k: usize, t: f64, state: &State) {
        match self {
            Sink::States(visit) => visit(k, t, state),
            Sink::Poses(writer) => writer.write_state(k, t, state),
        }
    }
}

/// One warm-started sweep through the motion: the previous poses, and the
/// smallest singular value of M(t)W met so far with its eigenvector.
#[derive(Debug, Clone)]
struct Chain {
    warm: WarmStart,
    min_singular_value: f64,
    /// The eigenvector of λ_min(P) at the last pose where it was computed.
    min_eigenvector: Option<Vector3<f64>>,
    /// When deferring: P (entries 00, 11, 22, 01, 02, 12) of every pose that
    /// may lower the running minimum, resolved by [`Chain::resolve_deferred`].
    deferred: Option<Vec<[f64; 6]>>,
}

impl Chain {
    fn new(warm: WarmStart, min_singular_value: f64) -> Self {
        Chain {
            warm,
            min_singular_value,
            min_eigenvector: None,
            deferred: None,
        }
    }

    /// A chain that defers λ_min to the end of its sweep: along a run of poses
    /// each below the last, the last is the lowest, so resolving the candidates
    /// latest first computes one λ_min and proves the rest above it. (Only the
    /// scalar steps land here, a few per sweep; the paired ones go to
    /// [`paired::PairCandidates`], so the list starts empty.)
    fn deferring(warm: WarmStart, min_singular_value: f64) -> Self {
        Chain {
            deferred: Some(Vec::new()),
            ..Chain::new(warm, min_singular_value)
        }
    }

    /// Accounts for P at a new pose in the running minimum of σ_min(M(t)W).
    ///
    /// σ_min(A) = |λ_min(P)| ≥ the running minimum m when P − mI is positive
    /// definite (Sylvester, a few flops); only otherwise is λ_min computed (or
    /// deferred). The Procrustes sign fix leaves at most the smallest-magnitude
    /// eigenvalue of P negative, so σ_min(A) = |λ_min(P)|.
    #[inline]
    fn account(&mut self, p: &Matrix3<f64>, defined: bool) {
        if defined && above(p, self.min_singular_value) {
            return;
        }
        if !defined {
            self.record_singular_value(f64::NAN, false);
            return;
        }
        self.account_unproven(p);
    }

    /// Lowers the running minimum to σ_min of a defined P, now.
    #[inline]
    fn account_unproven_now(&mut self, p: &Matrix3<f64>) {
        let sigma = self.lower_singular_value(p);
        self.record_singular_value(sigma, true);
    }

    /// [`Chain::account`] for a defined P that the caller could not prove
    /// above the running minimum.
    #[inline]
    fn account_unproven(&mut self, p: &Matrix3<f64>) {
        if let Some(list) = &mut self.deferred {
            list.push([
                p[(0, 0)],
                p[(1, 1)],
                p[(2, 2)],
                p[(0, 1)],
                p[(0, 2)],
                p[(1, 2)],
            ]);
            return;
        }
        self.account_unproven_now(p);
    }

    /// Resolves the deferred candidates, latest first (see [`Chain::deferring`]).
    fn resolve_deferred(&mut self) {
        let Some(list) = self.deferred.take() else {
            return;
        };
        for &[a, b, c, d, e, f] in list.iter().rev() {
            let p = Matrix3::new(a, d, e, d, b, f, e, f, c);
            if !above(&p, self.min_singular_value) {
                self.account_unproven_now(&p);
            }
        }
    }

    /// The state at `t`: R(t) by the warm-started projection, ω(t) exactly.
    // Not inlined: one copy serves every sampler (and keeps the .wasm small).
    #[inline(never)]
    fn state(&mut self, curve: &Curve, t: f64) -> State {
        if !t.is_finite() {
            // No pose at a non-finite time; the warm start and σ_min are untouched.
            let nan = Vector3::repeat(f64::NAN);
            return State {
                rotation: Matrix3::repeat(f64::NAN),
                angular_velocity: nan,
                position: nan,
                velocity: nan,
            };
        }
        let a = curve.a(t);
        let a_dot = curve.a_dot(t);
        let polar = self.warm.project(t, &a);
        // (tr(P)I − P) ω = vee(RᵀȦ − ȦᵀR). Where the maximizer is not unique
        // (M(t)W rank ≤ 1, or σ₂ = σ₃ with det < 0) R is one maximizer and ω is
        // undefined: it is the least-norm solution and the next pose restarts by SVD.
        let angular_velocity = polar.solve(&skew_of_tr_mul(&polar.rotation, &a_dot));
        let (rotation, p, defined) = (polar.rotation, polar.p, polar.h.is_some());
        self.account(&p, defined);
        self.warm.remember(t, rotation, angular_velocity, defined);
        State {
            rotation,
            angular_velocity,
            position: curve.d(t),
            velocity: curve.d_dot(t),
        }
    }

    /// Lowers the running minimum to `sigma`; to 0 where the projection is
    /// undefined (no unique maximizer, or a NaN).
    #[inline]
    fn record_singular_value(&mut self, sigma: f64, defined: bool) {
        if sigma.is_nan() || !defined {
            self.min_singular_value = 0.0;
        } else if sigma < self.min_singular_value {
            self.min_singular_value = sigma;
        }
    }

    /// |λ_min(P)|, where it may lie below the running minimum: tracked by
    /// Rayleigh quotients from the last eigenvector, with the trigonometric
    /// solution as the fallback.
    #[cold]
    fn lower_singular_value(&mut self, p: &Matrix3<f64>) -> f64 {
        let tracked = self
            .min_eigenvector
            .and_then(|v| track_smallest_eigenpair(p, &v));
        let (lambda, v) = tracked.unwrap_or_else(|| smallest_eigenpair(p));
        self.min_eigenvector = Some(v);
        lambda.abs()
    }
}

impl Projection {
    /// Approximate geodesic: M(t) and d(t) linear, eq. (13).
    ///
    /// Errors: `InvalidInput` on the offending field for non-finite data or a
    /// boundary rotation that is not a rotation matrix; on `end.rotation` when
    /// R(0)ᵀR(1) is within 1e-6 rad of a half-turn. M(t) = R(0)((1 − t)I + tR(0)ᵀR(1))
    /// is singular exactly when that rotation is a half-turn (at t = ½, rank 1),
    /// and nowhere else.
    pub fn geodesic(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        boundary.validate(true)?;
        boundary.check_projectable()?;
        let r0 = boundary.start.rotation;
        let r1 = boundary.end.rotation;
        let w = body.projection_weight();
        let z = Matrix3::zeros();
        let d0 = boundary.start.position;
        let d1 = boundary.end.position - d0;
        Ok(Self::with_curve(
            Kind::Geodesic,
            body,
            boundary,
            Curve::new(
                [r0 * w, (r1 - r0) * w, z, z],
                [d0, d1, Vector3::zeros(), Vector3::zeros()],
                false,
            ),
        ))
    }

    /// Approximate minimum-acceleration motion: M(t) the cubic with
    /// Ṁ(0) = R(0)ω̂(0), Ṁ(1) = R(1)ω̂(1); d(t) the cubic Hermite, eq. (21).
    ///
    /// Errors as [`Projection::geodesic`] (the half-turn is rejected for both kinds).
    /// Large boundary velocities can make M(t)W singular inside (0, 1); that is
    /// not an error: [`Projection::min_singular_value`] reports it.
    pub fn minimum_acceleration(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        boundary.validate(true)?;
        boundary.check_projectable()?;
        let (s, e) = (&boundary.start, &boundary.end);
        let (r0, r1) = (s.rotation, e.rotation);
        let v0 = r0 * so3::hat(&s.angular_velocity);
        let v1 = r1 * so3::hat(&e.angular_velocity);
        let m2 = (r1 - r0) * 3.0 - v0 * 2.0 - v1;
        let m3 = (r0 - r1) * 2.0 + v0 + v1;
        let w = body.projection_weight();
        let (d0, d1) = (s.position, e.position);
        let (dd0, dd1) = (s.velocity, e.velocity);
        Ok(Self::with_curve(
            Kind::MinimumAcceleration,
            body,
            boundary,
            Curve::new(
                [r0 * w, v0 * w, m2 * w, m3 * w],
                [
                    d0,
                    dd0,
                    (d1 - d0) * 3.0 - dd0 * 2.0 - dd1,
                    (d0 - d1) * 2.0 + dd0 + dd1,
                ],
                true,
            ),
        ))
    }

    fn with_curve(kind: Kind, body: &Body, boundary: &BoundaryConditions, curve: Curve) -> Self {
        // At both ends M W = R W, whose singular values are W's diagonal.
        let w = body.projection_weight();
        let end_value = w[(0, 0)].min(w[(1, 1)]).min(w[(2, 2)]).abs();
        Projection {
            kind,
            body: *body,
            curve,
            chain: Chain::new(WarmStart::default(), end_value),
            end_rotations: [boundary.start.rotation, boundary.end.rotation],
        }
    }

    /// Which functional the underlying M(t) is optimal for in GA(3).
    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// The functional of the kind, (11) or (19), by quadrature independent of the samples.
    ///
    /// Evaluated by [`functionals::integrate_smooth`] (Clenshaw–Curtis, at most
    /// 65 nodes), or where that does not resolve the integrand, by
    /// [`functionals::integrate_adaptive`] (relative tolerance 1e-10, so that a
    /// peak near a nearly singular M(t)W is resolved), over the exact ω(t), and for (19)
    /// the exact ω̇(t): differentiating (tr(P)I − P)ω = vee(RᵀȦ − ȦᵀR) once more.
    ///
    /// Where H = tr(P)I − P nearly degenerates (a half-turn within 1e-2 rad or so),
    /// R(t) turns through about π in a time of the order of λ_min(H)/‖Ȧ‖, and that
    /// peak of ω can be far narrower than the gaps between nodes, so that both
    /// Clenshaw–Curtis levels agree without seeing it. A node whose floor of
    /// λ_min(H) ([`Polar::hessian_floor`]) is below [`DIP_RATIO`] of the ends' (where P = W)
    /// therefore sends the integral to panels graded towards the minimum of that
    /// floor ([`Projection::dip_breakpoints`]).
    /// Does not change the warm start or [`Projection::min_singular_value`].
    pub fn energy(&self) -> f64 {
        // Each sweep of the quadrature starts from R(0), the maximizer at t = 0.
        let start = || WarmStart::seeded(self.end_rotations[0]);
        let mut warm = start();
        let mut last = f64::NEG_INFINITY;
        let body = &self.body;
        // (floor, t) at the lowest node.
        let lowest = std::cell::Cell::new((f64::INFINITY, 0.5));
        let mut density = |t: f64| {
            if t < last {
                warm = start();
            }
            last = t;
            let (polar, rt_a_dot, w) = self.angular_velocity(&mut warm, t);
            let floor = polar.hessian_floor();
            if floor.is_nan() || floor < lowest.get().0 {
                lowest.set((floor, t));
            }
            match self.kind {
                Kind::Geodesic => functionals::energy_density(body, &w, &self.curve.d_dot(t)),
                Kind::MinimumAcceleration => {
                    let w_dot = self.angular_acceleration_from(&polar, &rt_a_dot, &w, t);
                    functionals::acceleration_density(body, &w, &w_dot, &self.curve.d_ddot(t))
                }
            }
        };
        let smooth = functionals::integrate_smooth(&mut density, ENERGY_TOLERANCE);
        // At both ends A = RW, so P = W and H = tr(W)I − W.
        let w = self.body.projection_weight().diagonal();
        let end_floor = (w.y + w.z) * (w.x + w.z) * (w.x + w.y) / (w.sum() * w.sum());
        let (floor, t) = lowest.get();
        if floor.is_nan() || floor < DIP_RATIO * end_floor {
            let breakpoints = self.dip_breakpoints(t);
            return functionals::integrate_adaptive_on(
                &mut density,
                &breakpoints,
                ENERGY_TOLERANCE,
            );
        }
        smooth.unwrap_or_else(|| functionals::integrate_adaptive(&mut density, ENERGY_TOLERANCE))
    }

    /// [`Polar::hessian_floor`] at t, from a cold polar decomposition.
    #[inline(never)]
    fn hessian_floor_at(&self, t: f64) -> f64 {
        WarmStart::default()
            .project(t, &self.curve.a(t))
            .hessian_floor()
    }

    /// Breakpoints on [0, 1] graded towards t*, the minimum near `t` of the
    /// floor q(t) of λ_min(H) (golden-section search over t ± 0.1, each q from a
    /// cold polar decomposition): t* ± ε·2ʲ/16 for j = 0, 1, … with
    /// ε = q(t*)/‖Ȧ(t*)‖, the time in which A(t) moves by q(t*), which is the
    /// width of the peak of ω. Each panel is then a few times narrower than its
    /// distance to t*, across which the integrand varies.
    fn dip_breakpoints(&self, t: f64) -> Vec<f64> {
        let floor_at = |t: f64| self.hessian_floor_at(t);
        const GOLDEN: f64 = 0.618_033_988_749_894_9;
        let (mut lo, mut hi) = ((t - 0.1).max(0.0), (t + 0.1).min(1.0));
        let mut x1 = hi - GOLDEN * (hi - lo);
        let mut x2 = lo + GOLDEN * (hi - lo);
        let (mut f1, mut f2) = (floor_at(x1), floor_at(x2));
        for _ in 0..80 {
            // NaN compares false: it moves the bracket away from itself.
            if f1 < f2 || f2.is_nan() {
                (hi, x2, f2) = (x2, x1, f1);
                x1 = hi - GOLDEN * (hi - lo);
                f1 = floor_at(x1);
            } else {
                (lo, x1, f1) = (x1, x2, f2);
                x2 = lo + GOLDEN * (hi - lo);
                f2 = floor_at(x2);
            }
            if hi - lo <= 4.0 * f64::EPSILON * hi.max(1.0) {
                break;
            }
        }
        let centre = 0.5 * (lo + hi);
        let speed = self.curve.a_dot(centre).norm();
        let width = (floor_at(centre) / speed)
            .max(f64::EPSILON * centre.max(1e-300))
            .min(1.0);
        // In increasing order: 0, then t* − ε·2ʲ/16 outwards in, t*, t* + ε·2ʲ/16, 1.
        let steps: Vec<f64> = std::iter::successors(Some(width / 16.0), |s| Some(s * 2.0))
            .take_while(|&s| s < 1.0)
            .collect();
        let mut points = vec![0.0];
        points.extend(steps.iter().rev().map(|s| centre - s).filter(|&x| x > 0.0));
        if centre > 0.0 && centre < 1.0 {
            points.push(centre);
        }
        points.extend(steps.iter().map(|s| centre + s).filter(|&x| x < 1.0));
        points.push(1.0);
        points
    }

    /// R(t) by the warm start, RᵀȦ, and ω(t) in the body frame, exactly:
    /// Hω = b with H = tr(P)I − P and b = vee(RᵀȦ − ȦᵀR).
    fn angular_velocity(
        &self,
        warm: &mut WarmStart,
        t: f64,
    ) -> (Polar, Matrix3<f64>, Vector3<f64>) {
        let a = self.curve.a(t);
        let polar = warm.project(t, &a);
        let rt_a_dot = polar.rotation.tr_mul(&self.curve.a_dot(t));
        let w = polar.solve(&(so3::vee(&rt_a_dot) * 2.0));
        warm.remember(t, polar.rotation, w, polar.h.is_some());
        (polar, rt_a_dot, w)
    }

    /// ω̇(t) in the body frame, exactly, from what [`Projection::angular_velocity`]
    /// found at t: Hω̇ = ḃ − Ḣω where Ṗ = sym(RᵀȦ − ω̂P), ḃ = vee(X − Xᵀ),
    /// X = RᵀÄ − ω̂RᵀȦ.
    fn angular_acceleration_from(
        &self,
        polar: &Polar,
        rt_a_dot: &Matrix3<f64>,
        w: &Vector3<f64>,
        t: f64,
    ) -> Vector3<f64> {
        let w_hat = so3::hat(w);
        let p_dot = rt_a_dot - w_hat * polar.p;
        let h_dot = hessian(&p_dot);
        let x = polar.rotation.tr_mul(&self.curve.a_ddot(t)) - w_hat * rt_a_dot;
        polar.solve(&(so3::vee(&x) * 2.0 - h_dot * w))
    }

    /// ω̇(t) in the body frame, exactly (see [`Projection::energy`]). Does not
    /// change the warm start of [`Trajectory::state`].
    pub fn angular_acceleration(&self, t: f64) -> Vector3<f64> {
        let mut warm = WarmStart::default();
        let (polar, rt_a_dot, w) = self.angular_velocity(&mut warm, t);
        self.angular_acceleration_from(&polar, &rt_a_dot, &w, t)
    }

    /// d̈(t), fixed frame.
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        self.curve.d_ddot(t)
    }

    /// Two independent warm-started sweeps, one forward from t = 0 seeded with
    /// R(0) and one backward from t = 1 seeded with R(1), interleaved pose by
    /// pose: each pose depends on the one before it in its sweep, so two sweeps
    /// keep the processor busier, and neither needs an SVD to start.
    fn sweep(&mut self, samples: usize, exactness: Exactness, sink: &mut Sink<'_, '_>) {
        if samples < 2 {
            return;
        }
        let [r0, r1] = self.end_rotations;
        let mut floor = self.chain.min_singular_value;
        let last = samples - 1;
        if samples >= MIDDLE_PROBE_SAMPLES {
            floor = self.middle_probe(floor, uniform_time(last / 2, last));
        }
        let half = samples / 2 + 1;
        let mut forward = Chain::deferring(WarmStart::seeded(r0), floor);
        let mut backward = Chain::deferring(WarmStart::seeded(r1), floor);
        let (mut i, mut j) = (0, last);
        let mut paired: Option<paired::PairedSweep> = None;
        let mut pairs = paired::PairCandidates::with_capacity(half);
        while i < j {
            let (ti, tj) = (uniform_time(i, last), uniform_time(j, last));
            if paired.is_none() {
                paired = paired::PairedSweep::from_chains(&forward, &backward);
            }
            let paired_step = paired.as_mut().is_some_and(|sweep| {
                let curve = &self.curve;
                sweep
                    .advance(
                        &mut forward,
                        &mut backward,
                        curve,
                        (i, ti),
                        (j, tj),
                        exactness,
                        &mut pairs,
                        sink,
                    )
                    .is_some()
            });
            if !paired_step {
                if let Some(sweep) = paired.take() {
                    sweep.write_back(&mut forward, &mut backward);
                }
                sink.state(i, ti, &forward.state(&self.curve, ti));
                sink.state(j, tj, &backward.state(&self.curve, tj));
            }
            i += 1;
            j -= 1;
        }
        if let Some(sweep) = paired.take() {
            sweep.write_back(&mut forward, &mut backward);
        }
        if i == j {
            let t = uniform_time(i, last);
            sink.state(i, t, &forward.state(&self.curve, t));
        }
        // The latest candidates first: most of a sweep's are paired.
        pairs.resolve(&mut forward, &mut backward);
        forward.resolve_deferred();
        backward.resolve_deferred();
        self.chain.min_singular_value = floor
            .min(forward.min_singular_value)
            .min(backward.min_singular_value);
    }

    /// `floor` lowered to σ_min(M(t)W) at the middle sample t, from a cold
    /// start. Where σ_min dips towards the middle, as it does between two
    /// rotations (M(t) averages them), this floor proves nearly every pose of
    /// both sweeps above it on the spot, so none is kept as a candidate; and
    /// as a sample's value, it leaves the minimum over the samples exact.
    #[cold]
    fn middle_probe(&self, floor: f64, t: f64) -> f64 {
        let mut probe = Chain::new(WarmStart::default(), floor);
        probe.state(&self.curve, t);
        probe.min_singular_value
    }

    /// The poses of [`Trajectory::sample_poses_uniform`], written as column-major
    /// matrices straight from the sweeps (no [`State`] per pose).
    pub(crate) fn write_poses_uniform(&mut self, samples: usize, writer: &mut PoseWriter<'_>) {
        self.sweep(samples, Exactness::Rotation, &mut Sink::Poses(writer));
    }

    /// The smallest singular value of M(t)W over the times evaluated so far
    /// by [`Trajectory::state`] (and the two ends, where it is W's smallest entry).
    /// Near 0 the projection degenerates. Where the Procrustes maximizer is not
    /// unique (M(t)W of rank ≤ 1, or σ₂ = σ₃ with det M(t)W < 0) the projection is
    /// undefined, and this is 0.
    pub fn min_singular_value(&self) -> f64 {
        self.chain.min_singular_value
    }
}

impl Trajectory for Projection {
    fn state(&mut self, t: f64) -> State {
        self.chain.state(&self.curve, t)
    }

    /// Two interleaved sweeps, from t = 0 and from t = 1 (see the module docs).
    fn sample_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        self.sweep(samples, Exactness::Full, &mut Sink::States(visit));
    }

    /// As [`Trajectory::sample_uniform`]; ω is then only what the predictor needs.
    fn sample_poses_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        self.sweep(samples, Exactness::Rotation, &mut Sink::States(visit));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper;

    /// R(t) and ω(t) exactly: a cold start (SVD, then Newton to convergence).
    fn exact(p: &Projection, t: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let (polar, _, w) = p.angular_velocity(&mut WarmStart::default(), t);
        (polar.rotation, w)
    }

    /// The warm start's predictor from four exact poses h apart: its error at
    /// the fifth is O(h⁵) (the Δ⁴ Magnus terms of `predicted_step`; a wrong sign
    /// of ω × ω̈ leaves O(h⁴)), so halving h divides it by 32, not 16.
    #[test]
    fn the_predictor_is_fifth_order() {
        for p in [
            Projection::geodesic(&paper::slab(), &paper::boundary()).expect("projection"),
            Projection::minimum_acceleration(&paper::cube(), &paper::boundary())
                .expect("projection"),
        ] {
            let error = |h: f64| {
                let mut warm = WarmStart::default();
                for k in 0..4 {
                    let t = 0.3 + h * k as f64;
                    let (r, w) = exact(&p, t);
                    warm.remember(t, r, w, true);
                }
                let (t3, r3, w3) = warm.previous.expect("remembered");
                let step = warm.predicted_step(t3, w3, h);
                so3::angle_between(&(r3 * so3::exp(&step)), &exact(&p, t3 + h).0)
            };
            let (coarse, fine) = (error(0.01), error(0.005));
            assert!(fine > 1e-13, "{fine:e}: too small to measure the order");
            let ratio = coarse / fine;
            assert!(
                (28.0..36.0).contains(&ratio),
                "error ratio {ratio} ({coarse:e} / {fine:e})"
            );
        }
    }
}
