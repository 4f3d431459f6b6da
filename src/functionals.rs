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

use crate::body::Body;
use crate::error::{Error, Result};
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
    let g = body.inertia();
    w_dot + w.cross(&w.component_mul(&g)).component_div(&g)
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

/// Deepest bisection of [`integrate_adaptive`] (panels down to 2⁻⁴⁴).
const MAX_BISECTIONS: u32 = 40;

/// ∫₀¹ f(t) dt to a relative accuracy of about `tolerance` (of ∫|f|): the
/// 16 panels of [`integrate`] first, then adaptive bisection of every panel
/// whose 8-point result disagrees with that of its halves by more than its
/// share of the tolerance. Integrands with sharp peaks (a projection passing
/// near a singular M(t)W) are resolved; smooth ones cost 24 evaluations per
/// panel. `f` is evaluated in two left-to-right sweeps, not monotonically.
pub fn integrate_adaptive(mut f: impl FnMut(f64) -> f64, tolerance: f64) -> f64 {
    let h = 1.0 / GAUSS_PANELS as f64;
    let panel = |p: usize| (p as f64 * h, (p + 1) as f64 * h);
    let mut coarse = [0.0; GAUSS_PANELS];
    for (p, c) in coarse.iter_mut().enumerate() {
        let (a, b) = panel(p);
        *c = gauss_panel(&mut f, a, b);
    }
    let scale: f64 = coarse.iter().map(|c| c.abs()).sum();
    let density_tolerance = tolerance.abs() * scale.max(f64::MIN_POSITIVE);
    let mut budget = MAX_REFINEMENTS;
    let mut total = 0.0;
    for (p, &c) in coarse.iter().enumerate() {
        let (a, b) = panel(p);
        let panel_tolerance = Tolerance {
            relative: tolerance.abs(),
            density: density_tolerance,
        };
        total += refine(
            &mut f,
            a,
            b,
            c,
            &panel_tolerance,
            MAX_BISECTIONS,
            &mut budget,
        );
    }
    total
}

/// At most this many bisections in all (16 evaluations each), so that noise or a
/// non-integrable singularity cannot make [`integrate_adaptive`] run away.
const MAX_REFINEMENTS: usize = 4096;

struct Tolerance {
    relative: f64,
    density: f64,
}

/// The integral over [a, b] from its coarse estimate, bisecting until the
/// halves agree with it relative to the panel's value or to its share
/// `density`·(b − a) of the whole.
fn refine(
    f: &mut impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    coarse: f64,
    tolerance: &Tolerance,
    depth: u32,
    budget: &mut usize,
) -> f64 {
    let m = 0.5 * (a + b);
    let left = gauss_panel(f, a, m);
    let right = gauss_panel(f, m, b);
    let fine = left + right;
    let allowed = (tolerance.relative * fine.abs()).max(tolerance.density * (b - a));
    if depth == 0 || *budget == 0 || !fine.is_finite() || (fine - coarse).abs() <= allowed {
        return fine;
    }
    *budget -= 1;
    refine(f, a, m, left, tolerance, depth - 1, budget)
        + refine(f, m, b, right, tolerance, depth - 1, budget)
}

/// E (11) of a sampled motion: composite Simpson (on non-uniform times too) of
/// ωᵀGω + m‖ḋ‖². `angular_velocities` (body frame) and `velocities` are flat,
/// stride 3, one triple per entry of `times`. Needs at least 2 samples (with 2,
/// the trapezoid rule).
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
                format!("expected a finite number, got {}", values[i]),
            ));
        }
    }
    if let Some(i) = times.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid(
            format!("times[{i}]"),
            format!("expected a finite number, got {}", times[i]),
        ));
    }
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            format!("times[{}]", i + 1),
            format!(
                "times must increase strictly, got {} after {}",
                times[i + 1],
                times[i]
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
        // Smooth: exact to rounding, 24 evaluations per panel.
        let mut calls = 0;
        let v = integrate_adaptive(
            |t| {
                calls += 1;
                (3.0 * t).exp()
            },
            1e-12,
        );
        assert!((v - ((3f64).exp() - 1.0) / 3.0).abs() < 1e-13);
        assert_eq!(calls, 24 * GAUSS_PANELS);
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
