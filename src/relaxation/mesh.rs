//! Solving one branch on a mesh: a given mesh, or the automatic mesh that
//! refines until the estimated rotation error is below [`TARGET_ERROR`].
//!
//! The error estimate is Richardson's: the scheme is fourth order, so with
//! solutions on meshes of spacing h_c > h_f, e_f ≈ ‖y_f − y_c‖ / ((h_c/h_f)⁴ − 1),
//! measured at every fine node with y_c the coarse interpolant (which includes
//! points inside the coarse intervals, so the interpolation error is seen too).
//! Since ‖dexp‖ ≤ 1, an error in τ bounds the rotation error in radians; the
//! velocity components enter weighted (see `state_distance`).

use super::chart::ChartedProblem;
use super::collocation::Collocation;
use super::interpolation::{uniform_mesh, MeshSolution};
use super::newton::{newton, FailureReason, LinearSolver};
use super::ode::Ode;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// The automatic mesh aims at this rotation error (rad); the product promises 1e-6.
pub(crate) const TARGET_ERROR: f64 = 2.5e-7;
/// The automatic mesh gives up beyond this many points.
pub(crate) const MAX_AUTO_MESH: usize = 8193;
/// Results with ‖τ‖ beyond this anywhere are rejected: the chart of (7) breaks down at 2π.
pub(crate) const CHART_LIMIT: f64 = 2.0 * PI - 0.3;

/// Newton settings shared by every mesh level.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Settings {
    pub(crate) tolerance: f64,
    pub(crate) max_iterations: usize,
    pub(crate) solver: LinearSolver,
}

/// Why a branch has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BranchFailureReason {
    Newton(FailureReason),
    /// The solution reaches ‖τ‖ > [`CHART_LIMIT`].
    ChartBreakdown,
    /// The automatic mesh could not meet [`TARGET_ERROR`] within [`MAX_AUTO_MESH`].
    MeshLimit,
    /// The class asked for has no candidate to solve.
    NoCandidate,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BranchFailure {
    pub(crate) reason: BranchFailureReason,
    pub(crate) iterations: usize,
    pub(crate) residual: f64,
}

/// A converged branch.
#[derive(Debug, Clone)]
pub(crate) struct BranchSolution {
    pub(crate) problem: ChartedProblem,
    pub(crate) solution: MeshSolution,
    /// Newton iterations over all mesh levels.
    pub(crate) iterations: usize,
    pub(crate) residual: f64,
    /// The rotational part of (11) or (19).
    pub(crate) rotational: f64,
    /// Richardson estimate of the rotation error (automatic mesh only).
    pub(crate) error_estimate: Option<f64>,
}

/// ωᵀGω (geodesic, (11)) or AᵀGA (minimum acceleration, (19)) of a state, with the
/// covariant acceleration A = ω̇ + G⁻¹(ω × Gω) (A = ω̇ for G = αI).
#[inline]
fn integrand(ode: &Ode, inertia: &Vector3<f64>, x: &[f64]) -> f64 {
    let quadratic =
        |v: &[f64]| inertia[0] * v[0] * v[0] + inertia[1] * v[1] * v[1] + inertia[2] * v[2] * v[2];
    match ode {
        Ode::Geodesic(_) => quadratic(&x[3..6]),
        Ode::MinimumAcceleration(o) => match &o.anisotropy {
            None => quadratic(&x[6..9]),
            Some(c) => {
                let a = c.covariant_acceleration(&x[3..6], &x[6..9]);
                quadratic(a.as_slice())
            }
        },
    }
}

/// Damped Newton on the mesh `t` from `y` (boundary values are imposed here).
pub(crate) fn solve_on_mesh(
    ode: &Ode,
    inertia: &Vector3<f64>,
    problem: &ChartedProblem,
    t: Vec<f64>,
    mut y: Vec<f64>,
    settings: &Settings,
) -> Result<BranchSolution, BranchFailure> {
    let n = ode.dim();
    let ode = &ode.in_frame(problem.frame);
    problem.impose_boundary(&mut y, n);
    let mut colloc = Collocation::new(n, t, settings.solver == LinearSolver::Dense);
    let report = newton(
        ode,
        &mut colloc,
        settings.solver,
        &mut y,
        settings.tolerance,
        settings.max_iterations,
    );
    if let Some(reason) = report.failure {
        return Err(BranchFailure {
            reason: BranchFailureReason::Newton(reason),
            iterations: report.iterations,
            residual: report.residual,
        });
    }
    let m = colloc.mesh_len();
    // Simpson per interval with the stage y_m: fourth order, like the scheme.
    let mut rotational = 0.0;
    let mut max_tau = 0.0_f64;
    for k in 0..m - 1 {
        let h = colloc.t[k + 1] - colloc.t[k];
        let (y0, y1) = (&y[k * n..(k + 1) * n], &y[(k + 1) * n..(k + 2) * n]);
        let ym = &colloc.ym[k * n..(k + 1) * n];
        rotational += h / 6.0
            * (integrand(ode, inertia, y0)
                + 4.0 * integrand(ode, inertia, ym)
                + integrand(ode, inertia, y1));
        for x in [y0, ym] {
            max_tau = max_tau.max((x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt());
        }
    }
    if let Some(x) = y.get((m - 1) * n..m * n) {
        max_tau = max_tau.max((x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt());
    }
    if max_tau.is_nan() || max_tau > CHART_LIMIT {
        return Err(BranchFailure {
            reason: BranchFailureReason::ChartBreakdown,
            iterations: report.iterations,
            residual: report.residual,
        });
    }
    let f = std::mem::take(&mut colloc.f);
    Ok(BranchSolution {
        problem: *problem,
        solution: MeshSolution {
            n,
            t: colloc.t,
            y,
            f,
        },
        iterations: report.iterations,
        residual: report.residual,
        rotational,
        error_estimate: None,
    })
}

/// The distance of two states as it affects the rotation: ‖Δτ‖, and the
/// velocity components weighted by how far they turn the body in unit time
/// (ω by 1, ω̇ by ½, ω̈ by ⅙, the Taylor coefficients), so that the estimate
/// also bounds the drift of a motion shot from the solution's initial state.
fn state_distance(a: &[f64], b: &[f64]) -> f64 {
    const WEIGHTS: [f64; 4] = [1.0, 1.0, 0.5, 1.0 / 6.0];
    a.chunks_exact(3)
        .zip(b.chunks_exact(3))
        .zip(WEIGHTS)
        .map(|((u, v), w)| {
            w * ((u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2) + (u[2] - v[2]).powi(2)).sqrt()
        })
        .fold(0.0_f64, f64::max)
}

/// The first mesh of the automatic refinement.
pub(crate) fn initial_mesh(ode: &Ode) -> usize {
    match ode {
        Ode::Geodesic(_) => 13,
        Ode::MinimumAcceleration(_) => 33,
    }
}

/// The initial guess of the problem on nodes `t`.
pub(crate) fn guess(ode: &Ode, problem: &ChartedProblem, t: &[f64]) -> Vec<f64> {
    match ode {
        Ode::Geodesic(_) => problem.geodesic_guess(t),
        Ode::MinimumAcceleration(_) => problem.minimum_acceleration_guess(t),
    }
}

/// A branch on exactly `m` uniform mesh points, from the initial guess.
pub(crate) fn solve_fixed(
    ode: &Ode,
    inertia: &Vector3<f64>,
    problem: &ChartedProblem,
    m: usize,
    settings: &Settings,
) -> Result<BranchSolution, BranchFailure> {
    let t = uniform_mesh(m);
    let y = guess(ode, problem, &t);
    solve_on_mesh(ode, inertia, problem, t, y, settings)
}

/// A converged solution carried to `m` uniform points: Newton from its
/// interpolant, or from the initial guess should that fail.
pub(crate) fn transfer(
    ode: &Ode,
    inertia: &Vector3<f64>,
    coarse: BranchSolution,
    m: usize,
    settings: &Settings,
) -> Result<BranchSolution, BranchFailure> {
    let t = uniform_mesh(m);
    let start = coarse.solution.resample(&t);
    match solve_on_mesh(ode, inertia, &coarse.problem, t, start, settings) {
        Ok(mut s) => {
            s.iterations += coarse.iterations;
            Ok(s)
        }
        Err(first) => {
            solve_fixed(ode, inertia, &coarse.problem, m, settings).map_err(|e| BranchFailure {
                iterations: coarse.iterations + first.iterations + e.iterations,
                ..e
            })
        }
    }
}

/// Refines a converged solution until the estimated error meets [`TARGET_ERROR`].
pub(crate) fn refine(
    ode: &Ode,
    inertia: &Vector3<f64>,
    coarse: BranchSolution,
    settings: &Settings,
) -> Result<BranchSolution, BranchFailure> {
    let n = ode.dim();
    let mut coarse = coarse;
    let mut iterations = coarse.iterations;
    let mut m_fine = 2 * coarse.solution.t.len() - 1;
    loop {
        let t = uniform_mesh(m_fine);
        let start = coarse.solution.resample(&t);
        let mut fine = solve_on_mesh(ode, inertia, &coarse.problem, t, start.clone(), settings)
            .map_err(|e| BranchFailure {
                iterations: iterations + e.iterations,
                ..e
            })?;
        iterations += fine.iterations;
        let diff = fine
            .solution
            .y
            .chunks_exact(n)
            .zip(start.chunks_exact(n))
            .map(|(a, b)| state_distance(a, b))
            .fold(0.0_f64, f64::max);
        let ratio = (m_fine - 1) as f64 / (coarse.solution.t.len() - 1) as f64;
        let estimate = diff / (ratio.powi(4) - 1.0);
        fine.iterations = iterations;
        fine.error_estimate = Some(estimate);
        if estimate <= TARGET_ERROR {
            return Ok(fine);
        }
        if m_fine >= MAX_AUTO_MESH {
            return Err(BranchFailure {
                reason: BranchFailureReason::MeshLimit,
                iterations,
                residual: fine.residual,
            });
        }
        // h needed for the target, with a safety factor; at least 1.5× finer.
        let intervals = (m_fine - 1) as f64;
        // The fourth root as √√ (powf would link libm's pow into the wasm).
        let wanted = intervals * (estimate / TARGET_ERROR).sqrt().sqrt() * 1.25;
        // (Clamped as a float first: the estimate may be huge or NaN.)
        let next = (wanted.max(1.5 * intervals).min(MAX_AUTO_MESH as f64).ceil() as usize + 1)
            .min(MAX_AUTO_MESH);
        coarse = fine;
        m_fine = next;
    }
}
