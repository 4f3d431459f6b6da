//! The relaxation method (section 4.1): the Euler–Lagrange boundary-value
//! problem, (12) with (7) for geodesics and, for minimum-acceleration motions,
//! (20) with (7) for G = αI and its extension to any G derived in
//! `minimum_acceleration` (beyond the paper), solved by fourth-order collocation
//! and damped Newton with a block-banded linear solver.
//!
//! Internals, one concern per file:
//! - `chart`: the rotation is solved in exponential coordinates τ about the
//!   midpoint of the branch, R(t) = R_c exp(τ̂(t)), so any start rotation and
//!   relative rotations up to (and through) π stay far from the singularity of (7);
//! - `geodesic`, `minimum_acceleration`: the right-hand sides (23) and their exact Jacobians;
//! - `collocation`: Lobatto IIIA / Hermite–Simpson equations and their Jacobian blocks;
//! - `block_banded`: the O(M·N³) Newton step; `dense`: the O((MN)³) reference of section 6;
//! - `newton`: damped Newton, with `continuation` as its fallback;
//! - `mesh`: the automatic mesh by Richardson estimates;
//! - `branches`: the short and long branch of the logarithm, the cheaper returned;
//! - `interpolation`: the fourth-order Hermite interpolant between mesh points.
//!
//! The translation is polynomial, (13) linear and (21) cubic Hermite, and is not relaxed.
//!
//! ```
//! use nalgebra::Vector3;
//! use se3_motion::{relaxation, so3, Body, BoundaryConditions, Endpoint, Kind, Trajectory};
//! let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0).unwrap();
//! let end = so3::exp(&Vector3::new(0.5, 1.0, 1.5));
//! let boundary = BoundaryConditions {
//!     start: Endpoint::at_rest(nalgebra::Matrix3::identity(), Vector3::zeros()),
//!     end: Endpoint::at_rest(end, Vector3::new(8.0, 10.0, 12.0)),
//! };
//! let mut motion = relaxation::solve(Kind::Geodesic, &slab, &boundary, &Default::default()).unwrap();
//! assert!(so3::angle_between(&motion.state(1.0).rotation, &end) < 1e-9);
//! ```

mod block_banded;
mod branches;
mod chart;
mod collocation;
mod continuation;
mod dense;
mod geodesic;
mod interpolation;
mod mesh;
mod minimum_acceleration;
mod newton;
mod ode;
mod options;
mod seed;

pub use options::{Kinematics, RelaxationOptions};

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::{Error, Result};
use crate::motion::{Branch, Kind, State, Trajectory};
use crate::so3;
use crate::value::Plain;
use branches::BranchRequest;
use geodesic::GeodesicOde;
use interpolation::MeshSolution;
use mesh::{BranchFailure, BranchFailureReason, BranchSolution, Settings, MAX_AUTO_MESH};
use minimum_acceleration::{Anisotropy, MinimumAccelerationOde};
use nalgebra::{Matrix3, Vector3};
use newton::{FailureReason, LinearSolver};
use ode::Ode;
use std::f64::consts::PI;

pub use crate::boundary::HALF_TURN_TOLERANCE;

/// Largest mesh accepted in `options.mesh` (memory grows as M·N², about
/// 5 kB per point for minimum acceleration).
pub const MAX_MESH: usize = 20_000;

/// The polynomial translation: (13) for geodesics, the cubic Hermite (21) otherwise.
#[derive(Debug, Clone, Copy)]
struct Translation {
    /// d(t) = c₀ + c₁t + c₂t² + c₃t³.
    coefficients: [Vector3<f64>; 4],
}

impl Translation {
    fn new(kind: Kind, boundary: &BoundaryConditions) -> Self {
        let (d0, d1) = (boundary.start.position, boundary.end.position);
        let coefficients = match kind {
            Kind::Geodesic => [d0, d1 - d0, Vector3::zeros(), Vector3::zeros()],
            Kind::MinimumAcceleration => {
                let (v0, v1) = (boundary.start.velocity, boundary.end.velocity);
                [
                    d0,
                    v0,
                    (d1 - d0) * 3.0 - v0 * 2.0 - v1,
                    (d0 - d1) * 2.0 + v0 + v1,
                ]
            }
        };
        Translation { coefficients }
    }

    /// ∫₀¹ m‖ḋ‖² (geodesic) or ∫₀¹ m‖d̈‖² dt (minimum acceleration), exactly.
    fn functional(&self, kind: Kind, mass: f64) -> f64 {
        let [_, c1, c2, c3] = self.coefficients;
        match kind {
            Kind::Geodesic => mass * c1.norm_squared(),
            // d̈ = 2c₂ + 6c₃t: ∫‖d̈‖² = 4‖c₂‖² + 12 c₂·c₃ + 12‖c₃‖².
            Kind::MinimumAcceleration => {
                mass * (4.0 * c2.norm_squared() + 12.0 * c2.dot(&c3) + 12.0 * c3.norm_squared())
            }
        }
    }

    fn at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let [c0, c1, c2, c3] = self.coefficients;
        (
            c0 + (c1 + (c2 + c3 * t) * t) * t,
            c1 + (c2 * 2.0 + c3 * (3.0 * t)) * t,
        )
    }
}

/// A motion solved by relaxation, with its solver figures.
#[derive(Debug, Clone)]
pub struct RelaxedMotion {
    /// The minimized functional, (11) or (19).
    pub energy: f64,
    /// Newton iterations of the returned branch's solve (over all mesh levels).
    pub iterations: usize,
    /// Final max-norm collocation residual.
    pub residual: f64,
    /// Mesh points used.
    pub mesh: usize,
    /// The branch of the logarithm the returned motion follows.
    pub branch: Branch,
    /// Richardson estimate of the rotation error (rad) of the automatic mesh;
    /// `None` for a fixed mesh.
    pub error_estimate: Option<f64>,
    solution: MeshSolution,
    centre: Matrix3<f64>,
    frame: Vector3<f64>,
    translation: Translation,
    cursor: usize,
}

impl RelaxedMotion {
    /// The chart centre R_c: R(t) = R_c exp((t − ½)ŝ) exp(τ̂(t)), with s the
    /// spin of the moving frame ([`RelaxedMotion::frame_spin`]).
    pub fn chart_centre(&self) -> Matrix3<f64> {
        self.centre
    }

    /// The spin s of the moving frame R_c exp((t − ½)ŝ) in which τ is solved:
    /// the branch's relative rotation vector where the moving frame's search
    /// gave the motion (fast boundary spins), zero in the centred chart.
    pub fn frame_spin(&self) -> Vector3<f64> {
        self.frame
    }

    /// The mesh nodes t_k.
    pub fn mesh_times(&self) -> &[f64] {
        &self.solution.t
    }

    /// (ω̇(t), ω̈(t)) of a minimum-acceleration motion (states x₃, x₄ of (22)),
    /// `None` for geodesics.
    pub fn angular_derivatives(&mut self, t: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        if self.solution.n != 12 {
            return None;
        }
        let mut x = [0.0; 12];
        self.solution.eval(t, &mut self.cursor, &mut x);
        Some((
            Vector3::new(x[6], x[7], x[8]),
            Vector3::new(x[9], x[10], x[11]),
        ))
    }

    /// The largest ‖τ‖ over the mesh nodes: the chart's distance from its
    /// singularity at 2π.
    pub fn max_chart_radius(&self) -> f64 {
        self.solution
            .y
            .chunks_exact(self.solution.n)
            .map(|x| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt())
            .fold(0.0, f64::max)
    }
}

/// Solves the Euler–Lagrange boundary-value problem of `kind`: (12)+(7) for
/// geodesics, (20)+(7) for minimum acceleration (for G ≠ αI the
/// Euler–Lagrange equations of (19) derived in `minimum_acceleration`); any valid G.
///
/// Both branches of the logarithm are considered and the cheaper motion is
/// returned (see [`RelaxedMotion::branch`]).
///
/// Errors: `InvalidInput` for a bad option (`mesh`, `tolerance`,
/// `maxIterations`), non-finite or non-rotation boundary data, or (isotropic
/// geodesics) a half-turn between the ends; `NotConverged` when Newton or the
/// automatic mesh fails on a branch that cannot be excluded.
pub fn solve(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
) -> Result<RelaxedMotion> {
    solve_class(kind, body, boundary, options, None)
}

/// Solves one given branch only (no comparison with the other), e.g. to
/// cross-check [`solve`]'s choice. Errors as [`solve`].
pub fn solve_branch(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
    branch: Branch,
) -> Result<RelaxedMotion> {
    solve_class(kind, body, boundary, options, Some(branch))
}

/// [`solve`] of both classes (`None`) or [`solve_branch`] of one; the dispatch
/// of [`crate::solve`] calls this alone (one copy of the solver in the `.wasm`).
pub(crate) fn solve_class(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
    class: Option<Branch>,
) -> Result<RelaxedMotion> {
    solve_class_or_other(kind, body, boundary, options, class).map_err(|(error, _)| error)
}

/// [`solve_class`], whose error also carries the other class's motion where
/// only one class failed (the cheaper of the two is then unknown), for `auto`.
pub(crate) fn solve_class_or_other(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
    class: Option<Branch>,
) -> std::result::Result<RelaxedMotion, (Error, Option<Box<RelaxedMotion>>)> {
    solve_with(
        kind,
        body,
        boundary,
        options,
        class,
        LinearSolver::BlockBanded,
    )
}

/// [`solve`] with every Newton step solved by dense Gaussian elimination on the
/// whole (M−1)N × (M−1)N system, the paper's O((MN)³) approach (section 6).
/// For the benchmark's comparison only.
#[doc(hidden)]
pub fn solve_dense(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
) -> Result<RelaxedMotion> {
    solve_with(kind, body, boundary, options, None, LinearSolver::Dense).map_err(|(error, _)| error)
}

/// `InvalidInput` on `branch` where the long way round was asked for and there
/// is none: the end rotations coincide (a geodesic, or a minimum-acceleration
/// motion with nothing spinning at the ends), or the kinematics is the
/// truncated series (25), kept for the paper's short-branch solves.
fn no_long_way() -> Error {
    Error::invalid(
        "branch",
        "no long way round: the end rotations coincide (within 1e-6 rad) with no spin at \
         the ends, or the kinematics is the truncated series (25)",
    )
}

fn check_options(options: &RelaxationOptions) -> Result<()> {
    if let Some(m) = options.mesh {
        if m < 3 {
            return Err(Error::invalid(
                "mesh",
                format!("expected at least 3 mesh points, got {m}"),
            ));
        }
        if m > MAX_MESH {
            return Err(Error::invalid(
                "mesh",
                format!("at most {MAX_MESH} mesh points, got {m}"),
            ));
        }
    }
    let tol = options.tolerance;
    if !(tol.is_finite() && (1e-14..=1e-3).contains(&tol)) {
        return Err(Error::invalid(
            "tolerance",
            format!("expected a number in [1e-14, 1e-3], got {}", Plain(tol)),
        ));
    }
    if options.max_iterations == 0 {
        return Err(Error::invalid("maxIterations", "must be at least 1, got 0"));
    }
    Ok(())
}

/// The error of a branch that failed, on the field it is most likely due to.
/// `other_converged`: the other class converged, so only the comparison is
/// missing, and the problem's `branch` can take the class that did.
fn failure_error(
    kind: Kind,
    branch: Branch,
    failure: BranchFailure,
    other_converged: bool,
) -> Error {
    let velocity_field = match kind {
        Kind::Geodesic => "end.rotation",
        Kind::MinimumAcceleration => "start.angularVelocity",
    };
    let which = match branch {
        Branch::Short => "short",
        Branch::Long => "long",
    };
    // Only a minimum-acceleration problem has boundary velocities to reduce.
    let or_reduce = match kind {
        Kind::Geodesic => "",
        Kind::MinimumAcceleration => ", or reduce the boundary velocities",
    };
    let (field, hint) = match failure.reason {
        BranchFailureReason::Newton(FailureReason::MaxIterations) => (
            "maxIterations",
            format!(
                "the {which} branch needs more Newton iterations: raise maxIterations \
                 (the limit of each Newton solve){or_reduce}"
            ),
        ),
        BranchFailureReason::Newton(FailureReason::Stalled) => (
            velocity_field,
            format!(
                "Newton's line search found no descent on the {which} branch; use \
                 \"projection\"{or_reduce}"
            ),
        ),
        BranchFailureReason::Newton(FailureReason::Chart) | BranchFailureReason::ChartBreakdown => {
            (
                velocity_field,
                format!(
                    "the {which}-branch motion turns further than the exponential chart of (7) \
                 reaches (‖τ‖ must stay below 2π − 0.3 ≈ 5.983); use \"projection\"{or_reduce}"
                ),
            )
        }
        BranchFailureReason::NoCandidate => return no_long_way(),
        BranchFailureReason::MeshLimit => (
            "mesh",
            format!(
                "the automatic mesh reached {MAX_AUTO_MESH} points on the {which} branch without \
                 meeting its accuracy target; set mesh explicitly{or_reduce}"
            ),
        ),
    };
    let mut hint = hint;
    if branch == Branch::Long && other_converged {
        hint.push_str("; or \"branch\": \"short\" (the short way round converged)");
    }
    Error::NotConverged {
        field: field.to_string(),
        iterations: failure.iterations,
        residual: failure.residual,
        hint,
    }
}

fn solve_with(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
    only: Option<Branch>,
    solver: LinearSolver,
) -> std::result::Result<RelaxedMotion, (Error, Option<Box<RelaxedMotion>>)> {
    let alone = |error| (error, None);
    check_options(options).map_err(alone)?;
    boundary
        .validate(kind == Kind::MinimumAcceleration)
        .map_err(alone)?;
    let inertia = body.inertia();
    let ode = match kind {
        Kind::Geodesic => Ode::Geodesic(GeodesicOde::new(&inertia, options.kinematics)),
        Kind::MinimumAcceleration => Ode::MinimumAcceleration(MinimumAccelerationOde {
            kinematics: options.kinematics,
            frame: Vector3::zeros(),
            anisotropy: (!body.is_isotropic()).then(|| Anisotropy::new(&inertia)),
        }),
    };
    let relative = boundary.start.rotation.transpose() * boundary.end.rotation;
    let short = so3::log(&relative);
    let theta = short.norm();
    if kind == Kind::Geodesic && body.is_isotropic() && theta > PI - HALF_TURN_TOLERANCE {
        return Err(alone(crate::boundary::half_turn_error(theta)));
    }
    let request = BranchRequest {
        ode: &ode,
        inertia: &inertia,
        boundary,
        short,
        kinematics: options.kinematics,
        mesh: options.mesh,
        settings: Settings {
            tolerance: options.tolerance,
            max_iterations: options.max_iterations,
            solver,
        },
    };
    let motion = |solved: BranchSolution| relaxed_motion(kind, body, boundary, solved);
    let seeded = |class: Option<Branch>, bound: f64| {
        class.and_then(|class| cheapest_seeded(&request, body, class, bound))
    };
    match request.solve(only) {
        Ok(solved) => Ok(motion(match seeded(only, solved.rotational) {
            Some(mut cheaper) => {
                cheaper.iterations += solved.iterations;
                cheaper
            }
            None => solved,
        })),
        // The class that failed is seeded, also where both were asked for and
        // the other converged: then the cheaper of the two is known again.
        Err((branch, failure, other)) => {
            match seeded(only.or(other.as_ref().map(|_| branch)), f64::INFINITY) {
                Some(seeded) => {
                    let mut rescued = match other {
                        Some(other) if other.rotational < seeded.rotational => *other,
                        _ => seeded,
                    };
                    rescued.iterations += failure.iterations;
                    Ok(motion(rescued))
                }
                None => Err((
                    failure_error(kind, branch, failure, other.is_some()),
                    other.map(|solved| Box::new(motion(*solved))),
                )),
            }
        }
    }
}

/// Simpson panels of the seed curves' energy screen (an even number).
const SEED_PANELS: usize = 64;

/// Where a class was asked for of a geodesic (exact kinematics), a solution of
/// that class cheaper than `bound` seeded from the closed form of a body with
/// two equal moments next to `body` ([`seed`]), if one is found: the cheapest.
///
/// For each principal axis the neighbour has the other two moments replaced by
/// their mean (`body` itself where those are equal). Its closed-form precession
/// of the class is a feasible curve of that class for `body`; only one that
/// costs less than `bound` under `body`'s own metric (so that the relaxation's
/// answer cannot be the class's minimizer) is solved for.
// Out of line: its two call sites (a converged and a failed search) each had a copy.
#[inline(never)]
fn cheapest_seeded(
    request: &BranchRequest<'_>,
    body: &Body,
    class: Branch,
    bound: f64,
) -> Option<BranchSolution> {
    if !matches!(request.ode, Ode::Geodesic(_))
        || request.kinematics != Kinematics::Exact
        || body.is_isotropic()
    {
        return None;
    }
    let g = body.inertia();
    let mut best: Option<BranchSolution> = None;
    for axis in 0..3 {
        let (j, l) = ((axis + 1) % 3, (axis + 2) % 3);
        let mut moments = [g.x, g.y, g.z];
        moments[j] = 0.5 * (g[j] + g[l]);
        moments[l] = moments[j];
        let Ok(neighbour) = Body::from_inertia(moments, body.mass()) else {
            continue;
        };
        let Ok(mut seed) = crate::closed_form::AxisymmetricGeodesic::new(
            &neighbour,
            request.boundary,
            Some(class),
        ) else {
            continue;
        };
        // The seed curve's rotational energy (11) under `body`'s metric, an upper
        // bound of the class's minimum, by Simpson's rule: only a screen, the
        // seeded solution's own energy decides. Uniform weights written here:
        // functionals' non-uniform `simpson` is not otherwise in the .wasm and
        // would add 417 bytes, over its budget.
        let mut feasible = 0.0;
        for k in 0..=SEED_PANELS {
            let w = seed.state(k as f64 / SEED_PANELS as f64).angular_velocity;
            let weight = match k {
                0 | SEED_PANELS => 1.0,
                _ => 2.0 + 2.0 * (k % 2) as f64,
            };
            feasible += weight * w.component_mul(&g).dot(&w);
        }
        feasible /= 3.0 * SEED_PANELS as f64;
        let cap = best.as_ref().map_or(bound, |b| b.rotational);
        if feasible.is_nan() || feasible >= cap * (1.0 - 1e-6) {
            continue;
        }
        if let Some(seeded) = request.seeded(class, &mut seed) {
            if seeded.rotational < cap {
                best = Some(seeded);
            }
        }
    }
    best
}

/// The motion of a converged class: its mesh solution and the translation.
fn relaxed_motion(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    solved: BranchSolution,
) -> RelaxedMotion {
    let translation = Translation::new(kind, boundary);
    RelaxedMotion {
        energy: solved.rotational + translation.functional(kind, body.mass()),
        iterations: solved.iterations,
        residual: solved.residual,
        mesh: solved.solution.t.len(),
        branch: solved.problem.branch,
        error_estimate: solved.error_estimate,
        centre: solved.problem.centre,
        frame: solved.problem.frame,
        solution: solved.solution,
        translation,
        cursor: 0,
    }
}

impl Trajectory for RelaxedMotion {
    fn state(&mut self, t: f64) -> State {
        let mut x = [0.0; 12];
        let n = self.solution.n.min(12);
        self.solution.eval(t, &mut self.cursor, &mut x[..n]);
        let tau = Vector3::new(x[0], x[1], x[2]);
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let (position, velocity) = self.translation.at(t);
        // The fixed chart (nearly every motion) skips the frame's exp: 10% of a
        // 10,001-sample relaxation's sampling.
        let frame = if self.frame == Vector3::zeros() {
            self.centre
        } else {
            self.centre * so3::exp(&(self.frame * (t - 0.5)))
        };
        State {
            rotation: frame * so3::exp(&tau),
            angular_velocity: Vector3::new(x[3], x[4], x[5]),
            position,
            velocity,
        }
    }
}
