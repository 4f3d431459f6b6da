//! Homotopy continuation, the fallback when Newton from the initial guess fails.
//!
//! The problem is deformed into one whose initial guess is exact and walked
//! back to the given one in adaptive steps λ: 0 → 1, each solve starting from
//! the previous solution.
//! - Geodesics: G_λ = (1 − λ)ḡI + λG with ḡ = tr(G)/3. At λ = 0 the geodesic
//!   is the one-parameter subgroup (16), which the guess reproduces exactly.
//! - Minimum acceleration: boundary velocities λω(0), λω(1). At λ = 0 the
//!   solution is the geodesic reparametrized by the cubic 3t² − 2t³
//!   (then ω × ω̈ = 0 and ω⁽³⁾ = 0, so (20) holds), close to the guess. An
//!   anisotropic G is blended from ḡI as for geodesics at the same time, since
//!   only for G = αI is that curve the solution.

use super::chart::ChartedProblem;
use super::geodesic::GeodesicOde;
use super::interpolation::uniform_mesh;
use super::mesh::{guess, solve_on_mesh, BranchFailure, BranchSolution, Settings};
use super::minimum_acceleration::{Anisotropy, MinimumAccelerationOde};
use super::ode::Ode;
use nalgebra::Vector3;

/// Smallest continuation step before giving up.
const MIN_STEP: f64 = 1.0 / 64.0;
/// At most this many continuation solves.
const MAX_SOLVES: usize = 24;
/// Newton iterations allowed per continuation step (steps are small, so
/// Newton either converges fast or the step is too long).
const STEP_ITERATIONS: usize = 12;

/// The deformed problem at λ.
fn deform(
    ode: &Ode,
    inertia: &Vector3<f64>,
    problem: &ChartedProblem,
    lambda: f64,
) -> (Ode, Vector3<f64>, ChartedProblem) {
    match ode {
        Ode::Geodesic(g) => {
            let mean = inertia.sum() / 3.0;
            let blended = Vector3::repeat(mean) * (1.0 - lambda) + inertia * lambda;
            (
                Ode::Geodesic(GeodesicOde::new(&blended, g.kinematics)),
                blended,
                *problem,
            )
        }
        Ode::MinimumAcceleration(o) => {
            let mut p = *problem;
            p.omega0 *= lambda;
            p.omega1 *= lambda;
            match o.anisotropy {
                None => (*ode, *inertia, p),
                Some(_) => {
                    let mean = inertia.sum() / 3.0;
                    let blended = Vector3::repeat(mean) * (1.0 - lambda) + inertia * lambda;
                    let anisotropy = (lambda > 0.0).then(|| Anisotropy::new(&blended));
                    (
                        Ode::MinimumAcceleration(MinimumAccelerationOde { anisotropy, ..*o }),
                        blended,
                        p,
                    )
                }
            }
        }
    }
}

/// Solves `problem` on `m` uniform points by continuation from λ = 0.
/// If the continuation cannot reach λ = 1, `first_failure` is returned (with
/// all iterations counted), or, when that has no finite residual (the guess
/// left the chart), the failure of the last continuation step.
pub(crate) fn solve_by_continuation(
    ode: &Ode,
    inertia: &Vector3<f64>,
    problem: &ChartedProblem,
    m: usize,
    settings: &Settings,
    first_failure: BranchFailure,
) -> Result<BranchSolution, BranchFailure> {
    let t = uniform_mesh(m);
    let settings = &Settings {
        max_iterations: settings.max_iterations.min(STEP_ITERATIONS),
        ..*settings
    };
    let (ode0, inertia0, problem0) = deform(ode, inertia, problem, 0.0);
    let mut iterations = first_failure.iterations;
    let mut reported = first_failure;
    let y0 = guess(&ode0, &problem0, &t);
    let mut current = match solve_on_mesh(&ode0, &inertia0, &problem0, t.clone(), y0, settings) {
        Ok(s) => s,
        Err(e) => {
            return Err(BranchFailure {
                iterations: iterations + e.iterations,
                ..first_failure
            })
        }
    };
    iterations += current.iterations;
    let mut lambda = 0.0;
    let mut step = 0.25;
    let mut solves = 1;
    while lambda < 1.0 {
        if solves >= MAX_SOLVES || step < MIN_STEP {
            return Err(BranchFailure {
                iterations,
                ..reported
            });
        }
        solves += 1;
        let next = (lambda + step).min(1.0);
        let (ode_l, inertia_l, problem_l) = deform(ode, inertia, problem, next);
        let start = current.solution.y.clone();
        match solve_on_mesh(&ode_l, &inertia_l, &problem_l, t.clone(), start, settings) {
            Ok(s) => {
                iterations += s.iterations;
                current = s;
                lambda = next;
                step *= 2.0;
            }
            Err(e) => {
                iterations += e.iterations;
                if !reported.residual.is_finite() && e.residual.is_finite() {
                    reported = e;
                }
                step *= 0.5;
            }
        }
    }
    // At λ = 1 the deformed problem is the given one (ω scaled by exactly 1).
    current.problem = *problem;
    current.iterations = iterations;
    Ok(current)
}
