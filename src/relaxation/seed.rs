//! A geodesic of a class seeded from a known motion of that class: the
//! axisymmetric closed form, whose long loops the relaxation's candidates
//! (the bi-invariant curves, and continuation from G = ḡI) can miss.
//!
//! Regression (review of the numerics, session 13): on a body with two equal
//! moments, `"branch": "long"` returned a long-class geodesic of E = 121.08
//! where the closed form's long precession has 63.29; 17 of 400 random
//! axisymmetric problems, up to 3.5× dearer.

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
            for j in 1..=steps {
                let s = from + (ti - from) * (j as f64 / steps as f64);
                let rotation = seed.state(s).rotation;
                tau = so3::nearest_equivalent(&so3::log(&(centre_t * rotation)), &tau);
                if tau.norm() > CHART_LIMIT {
                    return None;
                }
            }
            y.extend_from_slice(tau.as_slice());
            y.extend_from_slice(seed.state(ti).angular_velocity.as_slice());
        }
        let end: Vector3<f64> = Vector3::from_column_slice(&y[6 * last..6 * last + 3]);
        if (end - problem.tau1).norm() > 1e-6 * (1.0 + problem.tau1.norm()) {
            return None;
        }
        let coarse = solve_on_mesh(self.ode, self.inertia, &problem, t, y, &self.settings).ok()?;
        self.finish(coarse).ok()
    }
}
