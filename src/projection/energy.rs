//! The energy (11) or acceleration functional (19) of a projected motion, by
//! quadrature over its exact ω(t) and ω̇(t), independent of the samples.

use super::warm_start::WarmStart;
use super::Projection;
use crate::functionals;
use crate::golden_section::golden_section;
use crate::motion::Kind;

/// Relative tolerance of the energy quadrature.
pub(super) const ENERGY_TOLERANCE: f64 = 1e-10;

/// A quadrature node whose floor of λ_min(tr(P)I − P) is below this fraction of
/// the ends' sends [`Projection::energy`] to panels graded towards the dip.
pub(super) const DIP_RATIO: f64 = 1e-2;

impl Projection {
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
    /// λ_min(H) (det H/tr(P)²) is below 1e-2 of the ends' (where P = W)
    /// therefore sends the integral to panels graded towards the minimum of that
    /// floor.
    /// Does not change the warm start or [`Projection::singularity_margin`].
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
        let w = self.weight;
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

    /// [`super::polar::Polar::hessian_floor_unclipped`] at t, from a cold polar
    /// decomposition: positive down to rounding, so that a dip whose floor is
    /// below the factor's definiteness tolerance is still located.
    ///
    /// Regression: for G = (1, 1, 1e-6) turning 2e-6 rad short of a half-turn
    /// about its axis, the clipped floor was 0 for |t − ½| < 2e-4 while ω's peak
    /// is 1e-6 wide; the panels missed it and the energy came out 46% low.
    #[inline(never)]
    fn hessian_floor_at(&self, t: f64) -> f64 {
        WarmStart::default()
            .project(t, &self.curve.a(t))
            .hessian_floor_unclipped()
    }

    /// Breakpoints on [0, 1] graded towards t*, the minimum near `t` of the
    /// floor q(t) of λ_min(H) (golden-section search over t ± 0.1, each q from a
    /// cold polar decomposition): t* ± ε·2ʲ/16 for j = 0, 1, … with
    /// ε = q(t*)/‖Ȧ(t*)‖, the time in which A(t) moves by q(t*), which is the
    /// width of the peak of ω. Each panel is then a few times narrower than its
    /// distance to t*, across which the integrand varies.
    fn dip_breakpoints(&self, t: f64) -> Vec<f64> {
        let floor_at = |t: f64| self.hessian_floor_at(t);
        let centre = golden_section(&floor_at, (t - 0.1).max(0.0), (t + 0.1).min(1.0), 0.0);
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
}
