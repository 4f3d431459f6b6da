//! Nested Clenshaw–Curtis quadrature on [0, 1] with an error estimate from
//! the geometric convergence of successive levels: the fast first try for the
//! functionals (11) and (19) of smooth motions, before adaptive Gauss–Kronrod.
//!
//! The nodes t_k = (1 − cos(πk/N))/2 increase with k, so a warm-started
//! integrand (the projection's polar decomposition) walks them in order, and
//! the nodes of N are among those of 2N, so each level costs only its new ones.

use std::sync::OnceLock;

/// N of the levels tried; level i has N + 1 nodes, N = 8·2^i.
const LEVELS: [usize; 4] = [8, 16, 32, 64];
const FINEST: usize = 64;

/// One level's nodes and weights on [0, 1].
struct Level {
    n: usize,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl Level {
    fn new(n: usize) -> Level {
        let cosines: Vec<f64> = (0..2 * n)
            .map(|m| crate::trig::cos(std::f64::consts::PI * m as f64 / n as f64))
            .collect();
        let nodes = (0..=n).map(|k| 0.5 * (1.0 - cosines[k])).collect();
        // w_k = (c_k/N)(1 − Σ_{j=1}^{N/2} b_j cos(2πjk/N)/(4j² − 1)), halved for [0, 1].
        let weights = (0..=n)
            .map(|k| {
                let c = if k == 0 || k == n { 1.0 } else { 2.0 };
                let sum: f64 = (1..=n / 2)
                    .map(|j| {
                        let b = if 2 * j == n { 1.0 } else { 2.0 };
                        b * cosines[(2 * j * k) % (2 * n)] / (4.0 * (j * j) as f64 - 1.0)
                    })
                    .sum();
                0.5 * c / n as f64 * (1.0 - sum)
            })
            .collect();
        Level { n, nodes, weights }
    }
}

fn levels() -> &'static [Level] {
    static LEVEL_TABLE: OnceLock<Vec<Level>> = OnceLock::new();
    LEVEL_TABLE.get_or_init(|| LEVELS.iter().map(|&n| Level::new(n)).collect())
}

/// ∫₀¹ f(t) dt by Clenshaw–Curtis: the 33 nodes of N = 32 in one sweep of
/// increasing t (which also give N = 8 and 16), then if needed the 32 new
/// nodes of N = 64 in a second sweep.
///
/// For the analytic integrands of the functionals the error decays
/// geometrically, e_N ≈ Cρ^(−N), so with d_N = |I_N − I_(N/2)| ≈ e_(N/2) the
/// error of I_N is about d_N²/d_(N/2). I_N is accepted once that estimate is
/// below `tolerance` times ∫|f|, with d_N itself below √tolerance·∫|f| and
/// decreasing (the decay must already be under way). `None` when 65 nodes
/// do not resolve f (a sharp peak) or f is not finite: then use
/// [`super::integrate_adaptive`].
pub fn integrate_smooth(mut f: impl FnMut(f64) -> f64, tolerance: f64) -> Option<f64> {
    let tolerance = tolerance.abs();
    let levels = levels();
    let mut values = [0.0; FINEST + 1];
    let sweep = |values: &mut [f64; FINEST + 1],
                 f: &mut dyn FnMut(f64) -> f64,
                 level: &Level,
                 odd: bool| {
        let stride = FINEST / level.n;
        for k in (0..=level.n).filter(|k| !odd || k % 2 == 1) {
            values[k * stride] = f(level.nodes[k]);
        }
    };
    let rule = |values: &[f64; FINEST + 1], level: &Level| -> (f64, f64) {
        let stride = FINEST / level.n;
        (0..=level.n).fold((0.0, 0.0), |(sum, abs), k| {
            let v = values[k * stride];
            (sum + level.weights[k] * v, abs + level.weights[k] * v.abs())
        })
    };
    let accepts = |d: f64, d_coarse: f64, scale: f64| {
        let converging = d < d_coarse || d <= tolerance * scale;
        let estimate = if d_coarse > 0.0 { d * d / d_coarse } else { d };
        converging && d <= tolerance.sqrt() * scale && estimate <= tolerance * scale
    };
    let [eight, sixteen, thirty_two, sixty_four] = [0, 1, 2, 3].map(|i| &levels[i]);
    sweep(&mut values, &mut f, thirty_two, false);
    let (i8, _) = rule(&values, eight);
    let (i16, _) = rule(&values, sixteen);
    let (i32, scale) = rule(&values, thirty_two);
    if !(i8 + i16 + i32).is_finite() {
        return None;
    }
    let (d16, d32) = ((i16 - i8).abs(), (i32 - i16).abs());
    if accepts(d32, d16, scale) {
        return Some(i32);
    }
    sweep(&mut values, &mut f, sixty_four, true);
    let (i64, scale) = rule(&values, sixty_four);
    if !i64.is_finite() {
        return None;
    }
    accepts((i64 - i32).abs(), d32, scale).then_some(i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_integrate_polynomials_exactly() {
        for level in levels() {
            let total: f64 = level.weights.iter().sum();
            assert!((total - 1.0).abs() < 1e-14);
            for p in 1..=level.n {
                let q: f64 = level
                    .nodes
                    .iter()
                    .zip(&level.weights)
                    .map(|(t, w)| w * t.powi(p as i32))
                    .sum();
                let exact = 1.0 / (p as f64 + 1.0);
                assert!(
                    (q - exact).abs() < 1e-13,
                    "N {} t^{p}: {q} vs {exact}",
                    level.n
                );
            }
        }
    }

    #[test]
    fn smooth_integrands_are_accepted_with_few_nodes() {
        let mut calls = 0;
        let v = integrate_smooth(
            |t| {
                calls += 1;
                (3.0 * t).exp() + 1.0 / (1.0 + t * t)
            },
            1e-12,
        )
        .expect("resolved");
        let exact = ((3f64).exp() - 1.0) / 3.0 + std::f64::consts::FRAC_PI_4;
        assert!((v - exact).abs() < 1e-13 * exact, "{v} vs {exact}");
        assert_eq!(calls, 33);
    }

    #[test]
    fn calls_come_in_increasing_order_within_each_level() {
        let mut last = -1.0;
        let mut restarts = 0;
        let _ = integrate_smooth(
            |t| {
                if t < last {
                    restarts += 1;
                }
                last = t;
                1.0 / (1e-3 + (t - 0.3) * (t - 0.3))
            },
            1e-12,
        );
        assert!(restarts <= 1, "{restarts}");
    }

    #[test]
    fn a_narrow_peak_is_refused() {
        let eps = 1e-4;
        let f = |t: f64| eps / ((t - 0.5) * (t - 0.5) + eps * eps);
        assert!(integrate_smooth(f, 1e-10).is_none());
        assert!(integrate_smooth(|_| f64::NAN, 1e-10).is_none());
    }
}
