//! The energy (11) and the acceleration functional (19) of a motion under metric (8).
//!
//! Conventions (as in the paper, no ½):
//! - energy density ⟨V, V⟩ = ωᵀGω + m‖ḋ‖², eq. (9), integrated over [0, 1] in (11);
//! - acceleration density ⟨∇_V V, ∇_V V⟩ = aᵀGa + m‖d̈‖², integrated in (19), with
//!   the covariant acceleration a = ω̇ + G⁻¹(ω × Gω) of the Levi-Civita connection
//!   of the left-invariant metric (8). a = 0 is exactly the geodesic equation (12),
//!   and a = ω̇ when G = αI.
//!
//! ω is the body angular velocity, ḋ the velocity in the fixed frame (‖ḋ‖ = ‖Rᵀḋ‖,
//! so the translational term needs no rotation).

mod clenshaw_curtis;
pub use clenshaw_curtis::integrate_smooth;

use crate::body::Body;
use crate::error::{Error, Result};
use crate::value::Plain;
use nalgebra::Vector3;

/// ωᵀGω + m‖ḋ‖², the integrand of (11).
#[inline]
pub fn energy_density(
    body: &Body,
    angular_velocity: &Vector3<f64>,
    velocity: &Vector3<f64>,
) -> f64 {
    let g = body.inertia();
    angular_velocity.component_mul(&g).dot(angular_velocity) + body.mass() * velocity.norm_squared()
}

/// a = ω̇ + G⁻¹(ω × Gω), the covariant derivative ∇_V V (rotational part) in body
/// coordinates. Zero along a geodesic, eq. (12).
#[inline]
pub fn covariant_acceleration(body: &Body, w: &Vector3<f64>, w_dot: &Vector3<f64>) -> Vector3<f64> {
    w_dot - crate::body::euler_rate(&body.euler_coefficients(), w)
}

/// aᵀGa + m‖d̈‖², the integrand of (19).
#[inline]
pub fn acceleration_density(
    body: &Body,
    w: &Vector3<f64>,
    w_dot: &Vector3<f64>,
    d_ddot: &Vector3<f64>,
) -> f64 {
    let a = covariant_acceleration(body, w, w_dot);
    a.component_mul(&body.inertia()).dot(&a) + body.mass() * d_ddot.norm_squared()
}

/// Panels of the composite Gauss–Legendre rule of [`integrate`].
pub const GAUSS_PANELS: usize = 16;

/// Nodes (positive half, on [−1, 1]) and weights of the 8-point Gauss–Legendre rule.
const GAUSS_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GAUSS_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// The times at which [`integrate`] evaluates its integrand, in increasing order
/// (16 panels × 8 Gauss–Legendre points on [0, 1]).
pub fn gauss_nodes() -> impl Iterator<Item = (f64, f64)> {
    let h = 1.0 / GAUSS_PANELS as f64;
    (0..GAUSS_PANELS).flat_map(move |p| {
        let mid = (p as f64 + 0.5) * h;
        let half = 0.5 * h;
        (0..8).map(move |i| {
            // i = 0..3: left of the midpoint, outermost first; 4..7: right, innermost first.
            let (x, w) = if i < 4 {
                (-GAUSS_NODES[3 - i], GAUSS_WEIGHTS[3 - i])
            } else {
                (GAUSS_NODES[i - 4], GAUSS_WEIGHTS[i - 4])
            };
            (mid + half * x, half * w)
        })
    })
}

/// ∫₀¹ f(t) dt by composite 8-point Gauss–Legendre on 16 panels (exact for
/// polynomials of degree 15 on each panel; ~1e-13 relative for smooth integrands).
/// `f` is called 128 times with increasing t, so a warm-started trajectory can be
/// evaluated inside it.
pub fn integrate(mut f: impl FnMut(f64) -> f64) -> f64 {
    // Panel by panel, compensated across panels, to keep rounding near ε.
    let h = 1.0 / GAUSS_PANELS as f64;
    let mut sum = 0.0;
    let mut compensation = 0.0;
    for p in 0..GAUSS_PANELS {
        let value = gauss_panel(&mut f, p as f64 * h, (p + 1) as f64 * h);
        let y = value - compensation;
        let t = sum + y;
        compensation = (t - sum) - y;
        sum = t;
    }
    sum
}

/// The 8-point Gauss–Legendre rule on [a, b].
fn gauss_panel(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    let mid = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let mut sum = 0.0;
    for i in (0..4).rev() {
        sum += GAUSS_WEIGHTS[i] * f(mid - half * GAUSS_NODES[i]);
    }
    for i in 0..4 {
        sum += GAUSS_WEIGHTS[i] * f(mid + half * GAUSS_NODES[i]);
    }
    half * sum
}

/// Deepest bisection of [`integrate_adaptive`] (panels down to 2⁻⁴³).
const MAX_BISECTIONS: u32 = 40;

/// Panels of the first sweep of [`integrate_adaptive`].
const KRONROD_PANELS: usize = 4;

/// The 15-point Gauss–Kronrod rule on [−1, 1] (QUADPACK's qk15): nodes
/// (positive half, outermost first; the last is the centre) and weights, and the
/// weights of the embedded 7-point Gauss rule on nodes 1, 3, 5 and the centre.
const KRONROD_NODES: [f64; 8] = [
    0.9914553711208126,
    0.9491079123427585,
    0.8648644233597691,
    0.7415311855993945,
    0.5860872354676911,
    0.4058451513773972,
    0.20778495500789848,
    0.0,
];
const KRONROD_WEIGHTS: [f64; 8] = [
    0.022935322010529224,
    0.06309209262997856,
    0.10479001032225019,
    0.14065325971552592,
    0.1690047266392679,
    0.19035057806478542,
    0.20443294007529889,
    0.20948214108472782,
];
const GAUSS7_WEIGHTS: [f64; 4] = [
    0.1294849661688697,
    0.27970539148927664,
    0.3818300505051189,
    0.4179591836734694,
];

/// One Gauss–Kronrod 7–15 panel: (integral, error estimate, ∫|f|), evaluating f
/// at increasing t. The error estimate is QUADPACK's: the Kronrod–Gauss
/// difference, scaled down by (200·|K − G|/∫|f − f̄|)^1.5 since K15 is far more
/// accurate than G7, and at least 50ε∫|f|.
fn kronrod_panel(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> (f64, f64, f64) {
    let centre = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let mut values = [0.0; 15];
    for j in 0..7 {
        values[j] = f(centre - half * KRONROD_NODES[j]);
    }
    values[7] = f(centre);
    for j in (0..7).rev() {
        values[14 - j] = f(centre + half * KRONROD_NODES[j]);
    }
    let mut kronrod = KRONROD_WEIGHTS[7] * values[7];
    let mut gauss = GAUSS7_WEIGHTS[3] * values[7];
    let mut absolute = KRONROD_WEIGHTS[7] * values[7].abs();
    for j in 0..7 {
        let pair = values[j] + values[14 - j];
        kronrod += KRONROD_WEIGHTS[j] * pair;
        absolute += KRONROD_WEIGHTS[j] * (values[j].abs() + values[14 - j].abs());
        if j % 2 == 1 {
            gauss += GAUSS7_WEIGHTS[j / 2] * pair;
        }
    }
    let mean = 0.5 * kronrod;
    let mut spread = KRONROD_WEIGHTS[7] * (values[7] - mean).abs();
    for j in 0..7 {
        spread += KRONROD_WEIGHTS[j] * ((values[j] - mean).abs() + (values[14 - j] - mean).abs());
    }
    let (kronrod, gauss, absolute, spread) =
        (kronrod * half, gauss * half, absolute * half, spread * half);
    let mut error = (kronrod - gauss).abs();
    if spread > 0.0 && error > 0.0 {
        // QUADPACK's (200 e/s)^1.5, as x·√x (powf would link libm's pow into the wasm).
        let x = 200.0 * error / spread;
        error = spread * (x * x.sqrt()).min(1.0);
    }
    error = error.max(50.0 * f64::EPSILON * absolute);
    (kronrod, error, absolute)
}

/// ∫₀¹ f(t) dt to a relative accuracy of about `tolerance` (of ∫|f|), by
/// adaptive Gauss–Kronrod 7–15: 4 panels first, then bisection
/// of every panel whose error estimate exceeds its share of the tolerance.
/// Integrands with sharp peaks (a projection passing near a singular M(t)W) are
/// resolved; smooth ones cost 60 evaluations. `f` is evaluated panel by panel
/// with increasing t in each, in two left-to-right sweeps (the second over the
/// panels being refined).
pub fn integrate_adaptive(f: impl FnMut(f64) -> f64, tolerance: f64) -> f64 {
    let h = 1.0 / KRONROD_PANELS as f64;
    let breakpoints: [f64; KRONROD_PANELS + 1] = std::array::from_fn(|p| p as f64 * h);
    integrate_adaptive_on(f, &breakpoints, tolerance)
}

/// [`integrate_adaptive`] with the first panels between consecutive
/// `breakpoints` (increasing; the integral runs from the first to the last).
/// Panels graded towards a point resolve a peak there that is far narrower
/// than any uniform first panel would see.
pub fn integrate_adaptive_on(
    mut f: impl FnMut(f64) -> f64,
    breakpoints: &[f64],
    tolerance: f64,
) -> f64 {
    let first: Vec<(f64, f64, f64)> = breakpoints
        .windows(2)
        .map(|w| kronrod_panel(&mut f, w[0], w[1]))
        .collect();
    let scale: f64 = first.iter().map(|x| x.2).sum();
    let tolerance = Tolerance {
        relative: tolerance.abs(),
        density: tolerance.abs() * scale,
    };
    let mut budget = MAX_REFINEMENTS;
    let mut total = 0.0;
    for (w, &(value, error, _)) in breakpoints.windows(2).zip(&first) {
        let (a, b) = (w[0], w[1]);
        total += if tolerance.accepts(value, error, b - a) {
            value
        } else {
            bisect(&mut f, a, b, &tolerance, MAX_BISECTIONS, &mut budget)
        };
    }
    total
}

/// At most this many bisections in all (30 evaluations each), so that noise or a
/// non-integrable singularity cannot make [`integrate_adaptive`] run away.
const MAX_REFINEMENTS: usize = 4096;

struct Tolerance {
    relative: f64,
    density: f64,
}

impl Tolerance {
    /// Whether a panel of `width` with this value and error estimate is done:
    /// relative to its own value, or to its share of ∫|f| over [0, 1].
    fn accepts(&self, value: f64, error: f64, width: f64) -> bool {
        !value.is_finite() || error <= (self.relative * value.abs()).max(self.density * width)
    }
}

/// ∫ over [a, b] as the sum over its halves, each bisected further until accepted.
fn bisect(
    f: &mut impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tolerance: &Tolerance,
    depth: u32,
    budget: &mut usize,
) -> f64 {
    let m = 0.5 * (a + b);
    let (left, left_error, _) = kronrod_panel(f, a, m);
    let (right, right_error, _) = kronrod_panel(f, m, b);
    if depth == 0 || *budget == 0 {
        return left + right;
    }
    *budget -= 1;
    let left = if tolerance.accepts(left, left_error, m - a) {
        left
    } else {
        bisect(f, a, m, tolerance, depth - 1, budget)
    };
    let right = if tolerance.accepts(right, right_error, b - m) {
        right
    } else {
        bisect(f, m, b, tolerance, depth - 1, budget)
    };
    left + right
}

/// E (11) of a sampled motion: composite Simpson (on non-uniform times too) of
/// ωᵀGω + m‖ḋ‖². `angular_velocities` (body frame) and `velocities` are flat,
/// stride 3, one triple per entry of `times`. Needs at least 2 samples (with 2,
/// the trapezoid rule).
///
/// ```
/// use se3_motion::{functionals, paper, solve, Problem};
///
/// // The cube's geodesic has constant ω and ḋ, so Simpson's rule is exact on it.
/// let problem = Problem::geodesic(paper::cube(), paper::boundary())?.with_samples(21)?;
/// let m = solve(&problem)?;
/// let sampled = functionals::energy_of_samples(problem.body(), &m.times, &m.angular_velocities, &m.velocities)?;
/// assert!((sampled - m.energy).abs() < 1e-12 * m.energy);
/// // Mismatched lengths are an error, not a panic.
/// assert!(functionals::energy_of_samples(problem.body(), &m.times, &m.angular_velocities[3..], &m.velocities).is_err());
/// # Ok::<(), se3_motion::Error>(())
/// ```
pub fn energy_of_samples(
    body: &Body,
    times: &[f64],
    angular_velocities: &[f64],
    velocities: &[f64],
) -> Result<f64> {
    check_samples(times, angular_velocities, velocities, 2)?;
    let density: Vec<f64> = (0..times.len())
        .map(|k| energy_density(body, &triple(angular_velocities, k), &triple(velocities, k)))
        .collect();
    Ok(simpson(times, &density))
}

/// L_a (19) of a sampled motion: ω̇ and d̈ by finite differences of the samples
/// (fourth order: five-point stencils on the actual, possibly non-uniform, times,
/// shifted at the ends), then composite Simpson of aᵀGa + m‖d̈‖². Needs at least
/// 3 samples; the order drops to n − 1 for n < 5 samples.
pub fn acceleration_of_samples(
    body: &Body,
    times: &[f64],
    angular_velocities: &[f64],
    velocities: &[f64],
) -> Result<f64> {
    check_samples(times, angular_velocities, velocities, 3)?;
    let w_dot = derivative_of_samples(times, angular_velocities);
    let d_ddot = derivative_of_samples(times, velocities);
    let density: Vec<f64> = (0..times.len())
        .map(|k| {
            acceleration_density(
                body,
                &triple(angular_velocities, k),
                &triple(&w_dot, k),
                &triple(&d_ddot, k),
            )
        })
        .collect();
    Ok(simpson(times, &density))
}

fn triple(values: &[f64], k: usize) -> Vector3<f64> {
    match values.get(3 * k..3 * k + 3) {
        Some(s) => Vector3::new(s[0], s[1], s[2]),
        None => Vector3::repeat(f64::NAN),
    }
}

fn check_samples(
    times: &[f64],
    angular_velocities: &[f64],
    velocities: &[f64],
    minimum: usize,
) -> Result<()> {
    let n = times.len();
    if n < minimum {
        return Err(Error::invalid(
            "times",
            format!("need at least {minimum} samples, got {n}"),
        ));
    }
    for (field, values) in [
        ("angularVelocities", angular_velocities),
        ("velocities", velocities),
    ] {
        if values.len() != 3 * n {
            return Err(Error::invalid(
                field,
                format!(
                    "expected 3 × {n} = {} numbers (one triple per time), got {}",
                    3 * n,
                    values.len()
                ),
            ));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("expected a finite number, got {}", Plain(values[i])),
            ));
        }
    }
    if let Some(i) = times.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid(
            format!("times[{i}]"),
            format!("expected a finite number, got {}", Plain(times[i])),
        ));
    }
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            format!("times[{}]", i + 1),
            format!(
                "times must increase strictly, got {} after {}",
                Plain(times[i + 1]),
                Plain(times[i])
            ),
        ));
    }
    Ok(())
}

/// Composite Simpson on (possibly non-uniform) strictly increasing `x`, pairing
/// intervals; an odd last interval integrates the parabola through the last three
/// points. Two points: the trapezoid rule.
fn simpson(x: &[f64], f: &[f64]) -> f64 {
    let n = x.len().min(f.len());
    if n < 2 {
        return 0.0;
    }
    if n == 2 {
        return 0.5 * (x[1] - x[0]) * (f[0] + f[1]);
    }
    let intervals = n - 1;
    let mut sum = 0.0;
    let mut i = 0;
    while i + 2 < n {
        let h0 = x[i + 1] - x[i];
        let h1 = x[i + 2] - x[i + 1];
        let hs = h0 + h1;
        sum += hs / 6.0
            * ((2.0 - h1 / h0) * f[i]
                + hs * hs / (h0 * h1) * f[i + 1]
                + (2.0 - h0 / h1) * f[i + 2]);
        i += 2;
    }
    if intervals % 2 == 1 {
        // ∫ over [x_{n−2}, x_{n−1}] of the parabola through the last three points.
        let h0 = x[n - 2] - x[n - 3];
        let h1 = x[n - 1] - x[n - 2];
        sum += f[n - 1] * (2.0 * h1 * h1 + 3.0 * h0 * h1) / (6.0 * (h0 + h1))
            + f[n - 2] * (h1 * h1 + 3.0 * h0 * h1) / (6.0 * h0)
            - f[n - 3] * h1 * h1 * h1 / (6.0 * h0 * (h0 + h1));
    }
    sum
}

/// d/dt of stride-3 samples at every time, by the first-derivative weights of
/// the interpolating polynomial on up to five neighbouring points (Fornberg).
fn derivative_of_samples(times: &[f64], values: &[f64]) -> Vec<f64> {
    let n = times.len();
    let width = n.min(5);
    let mut out = vec![0.0; 3 * n];
    let mut weights = [0.0; 5];
    for k in 0..n {
        let first = k.saturating_sub(width / 2).min(n - width);
        let stencil = &times[first..first + width];
        first_derivative_weights(times[k], stencil, &mut weights[..width]);
        for c in 0..3 {
            out[3 * k + c] = (0..width)
                .map(|j| weights[j] * values[3 * (first + j) + c])
                .sum();
        }
    }
    out
}

/// Weights w_j with f'(z) ≈ Σ w_j f(x_j): Fornberg's recursion for the
/// derivatives of the Lagrange basis, first derivative only. `x.len() ≤ 5`.
fn first_derivative_weights(z: f64, x: &[f64], w: &mut [f64]) {
    let n = x.len().min(w.len()).min(5);
    // c[j][m]: weight of x_j for the m-th derivative (m = 0, 1).
    let mut c = [[0.0f64; 2]; 5];
    c[0][0] = 1.0;
    let mut c1 = 1.0;
    let mut c4 = x[0] - z;
    for i in 1..n {
        let mn = i.min(1);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = x[i] - z;
        for j in 0..i {
            let c3 = x[i] - x[j];
            c2 *= c3;
            if j == i - 1 {
                for m in (1..=mn).rev() {
                    c[i][m] = c1 * (m as f64 * c[i - 1][m - 1] - c5 * c[i - 1][m]) / c2;
                }
                c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
            }
            for m in (1..=mn).rev() {
                c[j][m] = (c4 * c[j][m] - m as f64 * c[j][m - 1]) / c3;
            }
            c[j][0] = c4 * c[j][0] / c3;
        }
        c1 = c2;
    }
    for j in 0..n {
        w[j] = c[j][1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kronrod_rule_is_exact_to_degree_22_and_gauss_to_13() {
        let mut sum_k = KRONROD_WEIGHTS[7];
        let mut sum_g = GAUSS7_WEIGHTS[3];
        for j in 0..7 {
            sum_k += 2.0 * KRONROD_WEIGHTS[j];
            if j % 2 == 1 {
                sum_g += 2.0 * GAUSS7_WEIGHTS[j / 2];
            }
        }
        assert!((sum_k - 2.0).abs() < 1e-15 && (sum_g - 2.0).abs() < 1e-15);
        for k in [2, 10, 22] {
            let (value, _, _) = kronrod_panel(&mut |t: f64| t.powi(k), -1.0, 1.0);
            assert!((value - 2.0 / (k as f64 + 1.0)).abs() < 1e-14, "k {k}");
        }
    }

    #[test]
    fn gauss_weights_sum_to_one_and_nodes_increase() {
        let nodes: Vec<(f64, f64)> = gauss_nodes().collect();
        assert_eq!(nodes.len(), 8 * GAUSS_PANELS);
        let total: f64 = nodes.iter().map(|n| n.1).sum();
        assert!((total - 1.0).abs() < 1e-14, "{total}");
        assert!(nodes.windows(2).all(|w| w[1].0 > w[0].0));
        assert!(nodes[0].0 > 0.0 && nodes[nodes.len() - 1].0 < 1.0);
    }

    #[test]
    fn fornberg_weights_differentiate_quartics_exactly() {
        let x = [0.0, 0.1, 0.25, 0.3, 0.5];
        let f = |t: f64| 1.0 - 2.0 * t + 3.0 * t * t - t * t * t + 0.5 * t.powi(4);
        let df = |t: f64| -2.0 + 6.0 * t - 3.0 * t * t + 2.0 * t.powi(3);
        let mut w = [0.0; 5];
        for z in [0.0, 0.17, 0.5] {
            first_derivative_weights(z, &x, &mut w);
            let approx: f64 = (0..5).map(|j| w[j] * f(x[j])).sum();
            assert!((approx - df(z)).abs() < 1e-11, "{approx} vs {}", df(z));
        }
    }

    #[test]
    fn adaptive_quadrature_resolves_a_narrow_peak() {
        // ∫₀¹ ε/((t − ½)² + ε²) dt = 2 atan(1/(2ε)): a Lorentzian of width 1e-6.
        let eps = 1e-6;
        let f = |t: f64| eps / ((t - 0.5) * (t - 0.5) + eps * eps);
        let exact = 2.0 * (0.5 / eps).atan();
        assert!(
            (integrate(f) - exact).abs() > 0.1,
            "the fixed rule misses it"
        );
        let mut calls = 0;
        let value = integrate_adaptive(
            |t| {
                calls += 1;
                f(t)
            },
            1e-12,
        );
        assert!((value - exact).abs() < 1e-9 * exact, "{value} vs {exact}");
        assert!(calls < 20_000, "{calls}");
        // Smooth: exact to rounding in the first sweep of 8 × 15 evaluations.
        let mut calls = 0;
        let v = integrate_adaptive(
            |t| {
                calls += 1;
                (3.0 * t).exp()
            },
            1e-12,
        );
        assert!((v - ((3f64).exp() - 1.0) / 3.0).abs() < 1e-13);
        assert_eq!(calls, 15 * KRONROD_PANELS);
    }

    #[test]
    fn simpson_is_exact_for_quadratics_on_uneven_grids() {
        let f = |t: f64| 2.0 + t - 3.0 * t * t;
        let exact = 2.0 + 0.5 - 1.0;
        for x in [
            vec![0.0, 0.3, 1.0],
            vec![0.0, 0.1, 0.5, 1.0],
            vec![0.0, 0.2, 0.25, 0.7, 0.8, 1.0],
        ] {
            let y: Vec<f64> = x.iter().map(|&t| f(t)).collect();
            assert!((simpson(&x, &y) - exact).abs() < 1e-14, "{x:?}");
        }
    }
}
