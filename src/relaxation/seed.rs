//! A geodesic of a class seeded from a known motion of that class: the
//! closed form of a body with two equal moments (the body's own, or a
//! neighbour's), whose loops about a cheap axis the relaxation's candidates
//! (the bi-invariant curves, and continuation from G = ḡI) can miss.
//!
//! Regressions (reviews of the numerics, session 13): `"branch": "long"`
//! returned a long-class geodesic that was not the cheapest, in 17 of 400
//! random problems on bodies with two equal moments (E = 121.08 where the
//! closed form's long precession has 63.29) and in 28 of 150 with three
//! distinct moments (up to 20× dearer: G = (1, 2, 2.5) a half-radian turn
//! about z, 83.61 where a near-full turn about x costs 39.58).

use super::branches::BranchRequest;
use super::chart::ChartedProblem;
use super::interpolation::uniform_mesh;
use super::mesh::{initial_mesh, solve_on_mesh, BranchSolution, CHART_LIMIT};
use crate::motion::{Branch, Trajectory};
use crate::so3;
use nalgebra::Vector3;

/// Lifting steps per mesh interval: the lift follows the logarithm's nearest
/// equivalent, so each step must turn through well under π.
const LIFT_STEPS: usize = 8;

impl BranchRequest<'_> {
    /// The geodesic of `class` from Newton started at `seed` (a motion of that
    /// class meeting the ends) in the centred chart of the class's winding, on
    /// the initial mesh and then the final one; `None` when the seed leaves the
    /// chart, ends at another lift of R(1), or Newton fails.
    pub(crate) fn seeded(
        &self,
        class: Branch,
        seed: &mut impl Trajectory,
    ) -> Option<BranchSolution> {
        let winding = match class {
            Branch::Short => 0,
            Branch::Long => -1,
        };
        let problem =
            ChartedProblem::new(self.boundary, &self.short, winding, self.kinematics, false);
        let t = uniform_mesh(initial_mesh(self.ode));
        let last = t.len() - 1;
        let centre_t = problem.centre.transpose();
        let mut y = Vec::with_capacity(6 * t.len());
        let mut tau = problem.tau0;
        for (i, &ti) in t.iter().enumerate() {
            let steps = if i == 0 { 1 } else { LIFT_STEPS };
            let from = if i == 0 { 0.0 } else { t[i - 1] };
            let mut omega = Vector3::zeros();
            for j in 1..=steps {
                // The last step lands on t_i exactly (j = steps).
                let state = seed.state(from + (ti - from) * (j as f64 / steps as f64));
                tau = so3::nearest_equivalent(&so3::log(&(centre_t * state.rotation)), &tau);
                if tau.norm() > CHART_LIMIT {
                    return None;
                }
                omega = state.angular_velocity;
            }
            y.extend_from_slice(tau.as_slice());
            y.extend_from_slice(omega.as_slice());
        }
        let end: Vector3<f64> = Vector3::from_column_slice(&y[6 * last..6 * last + 3]);
        if (end - problem.tau1).norm() > 1e-6 * (1.0 + problem.tau1.norm()) {
            return None;
        }
        let coarse = solve_on_mesh(self.ode, self.inertia, &problem, t, y, &self.settings).ok()?;
        self.finish(coarse).ok()
    }
}
