//! Dispatch of a problem to its method.
//!
//! [`solve`] runs the method [`Problem::resolved_method`] names (the closed
//! form (15)–(18) or, for two equal principal moments, the regular precession,
//! the projection of section 4.2 or the relaxation of section 4.1) and samples its trajectory with [`Motion::sample`]. [`solve_poses_into`]
//! is the allocation-free twin that writes the poses only.

use crate::closed_form::{AxisymmetricGeodesic, ClosedFormGeodesic};
use crate::error::{Error, Result};
use crate::motion::{self, Branch, Kind, Method, Motion, MotionSummary, State, Trajectory};
use crate::problem::{MethodChoice, Problem};
use crate::projection::Projection;
use crate::relaxation::{self, RelaxedMotion};

/// A solved motion of whichever method ran, before sampling.
// One value per solve, on the stack: boxing the large variant would only add an allocation.
#[allow(clippy::large_enum_variant)]
enum Solved {
    ClosedForm(ClosedFormGeodesic),
    Axisymmetric(AxisymmetricGeodesic),
    Projection(Projection),
    Relaxation(RelaxedMotion),
}

impl Solved {
    fn new(problem: &Problem) -> Result<Solved> {
        let (body, boundary) = (problem.body(), problem.boundary());
        Ok(match (problem.resolved_method(), problem.kind()) {
            (Method::ClosedForm, Kind::Geodesic) => match body.symmetry_axis() {
                Some(_) => Solved::Axisymmetric(AxisymmetricGeodesic::new(
                    body,
                    boundary,
                    problem.branch(),
                )?),
                None => Solved::ClosedForm(ClosedFormGeodesic::on_branch(
                    body,
                    boundary,
                    problem.branch().unwrap_or(Branch::Short),
                )?),
            },
            (Method::ClosedForm, Kind::MinimumAcceleration) => {
                // Problem rejects this combination; kept total rather than trusting it.
                return Err(Error::unsupported(
                    "method",
                    "the closed form (15)-(18) exists for geodesics only; \
                     use \"relaxation\" or \"projection\"",
                ));
            }
            (Method::Projection, _) => Solved::Projection(Self::projection(problem)?),
            (Method::Relaxation, kind) => {
                let relaxed = relaxation::solve_class_or_other(
                    kind,
                    body,
                    boundary,
                    problem.relaxation_options(),
                    problem.branch(),
                );
                match relaxed {
                    Ok(r) => Self::cheaper_than_projection(problem, r),
                    Err((error, other)) if Self::falls_back(problem, &error) => {
                        Self::cheapest_found(problem, other).ok_or(error)?
                    }
                    Err((error, _)) => return Err(error),
                }
            }
        })
    }

    /// `auto`'s minimum acceleration of an anisotropic body: the relaxation's
    /// extremal, unless the projection (feasible, and cheap beside it) costs
    /// less. For G ≠ αI no lower bound excludes a class, so the search is
    /// weaker than for G = αI; on 480 random such problems the projection was
    /// the cheaper for 2 (for the rest it cost twice the relaxation's L_a at the median).
    fn cheaper_than_projection(problem: &Problem, relaxed: RelaxedMotion) -> Solved {
        let guarded = problem.method() == MethodChoice::Auto
            && problem.kind() == Kind::MinimumAcceleration
            && problem.branch().is_none()
            && !problem.body().is_isotropic();
        if guarded {
            if let Ok(p) = Self::projection(problem) {
                if p.energy() < relaxed.energy {
                    return Solved::Projection(p);
                }
            }
        }
        Solved::Relaxation(relaxed)
    }

    /// The projection of section 4.2 for the problem's kind.
    fn projection(problem: &Problem) -> Result<Projection> {
        let (body, boundary) = (problem.body(), problem.boundary());
        match problem.kind() {
            Kind::Geodesic => Projection::geodesic(body, boundary),
            Kind::MinimumAcceleration => Projection::minimum_acceleration(body, boundary),
        }
    }

    /// `auto` where the relaxation did not converge and no way round was asked
    /// for: the motion turns further than the exponential chart of (7) reaches,
    /// or Newton stalls (fast boundary spins, thin bodies turning the long way).
    fn falls_back(problem: &Problem, error: &Error) -> bool {
        problem.method() == MethodChoice::Auto
            && problem.branch().is_none()
            && matches!(error, Error::NotConverged { .. })
    }

    /// The cheaper of the class that converged (if one did) and the projection
    /// (section 4.2, which has no chart): both are feasible, so the cheaper is
    /// the best motion known. `method` and `branch` report which it is.
    fn cheapest_found(problem: &Problem, other: Option<Box<RelaxedMotion>>) -> Option<Solved> {
        match (other, Self::projection(problem).ok()) {
            (Some(r), Some(p)) if p.energy() < r.energy => Some(Solved::Projection(p)),
            (Some(r), _) => Some(Solved::Relaxation(*r)),
            (None, p) => p.map(Solved::Projection),
        }
    }

    /// The projection's singularity margin over the times evaluated so far.
    fn singularity_margin(&self) -> Option<f64> {
        match self {
            Solved::Projection(p) => Some(p.singularity_margin()),
            _ => None,
        }
    }

    /// The scalar figures. Call after sampling: the projection's singularity
    /// margin covers the times evaluated so far.
    fn summary(&self, kind: Kind) -> MotionSummary {
        match self {
            Solved::ClosedForm(g) => MotionSummary {
                energy: g.energy(),
                branch: Some(g.branch()),
                ..MotionSummary::new(kind, Method::ClosedForm)
            },
            Solved::Axisymmetric(g) => MotionSummary {
                energy: g.energy(),
                branch: Some(g.branch()),
                ..MotionSummary::new(kind, Method::ClosedForm)
            },
            Solved::Projection(p) => MotionSummary {
                energy: p.energy(),
                singularity_margin: self.singularity_margin(),
                ..MotionSummary::new(kind, Method::Projection)
            },
            Solved::Relaxation(r) => MotionSummary {
                energy: r.energy,
                iterations: r.iterations,
                residual: r.residual,
                mesh: Some(r.mesh),
                branch: Some(r.branch),
                ..MotionSummary::new(kind, Method::Relaxation)
            },
        }
    }
}

impl Trajectory for Solved {
    #[inline]
    fn state(&mut self, t: f64) -> State {
        match self {
            Solved::ClosedForm(g) => g.state(t),
            Solved::Axisymmetric(g) => g.state(t),
            Solved::Projection(p) => p.state(t),
            Solved::Relaxation(r) => r.state(t),
        }
    }

    fn sample_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        match self {
            Solved::ClosedForm(g) => g.sample_uniform(samples, visit),
            Solved::Axisymmetric(g) => g.sample_uniform(samples, visit),
            Solved::Projection(p) => p.sample_uniform(samples, visit),
            Solved::Relaxation(r) => r.sample_uniform(samples, visit),
        }
    }

    fn sample_poses_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        match self {
            Solved::ClosedForm(g) => g.sample_poses_uniform(samples, visit),
            Solved::Axisymmetric(g) => g.sample_poses_uniform(samples, visit),
            Solved::Projection(p) => p.sample_poses_uniform(samples, visit),
            Solved::Relaxation(r) => r.sample_poses_uniform(samples, visit),
        }
    }
}

/// Solves `problem` and samples the motion at its `samples` times.
///
/// ```no_run
/// let problem = se3_motion::Problem::from_json(
///     &std::fs::read_to_string("examples/paper-fig3-slab.json").unwrap(),
/// )?;
/// let motion = se3_motion::solve(&problem)?;
/// println!("{} after {} Newton iterations", motion.energy, motion.iterations);
/// # Ok::<(), se3_motion::Error>(())
/// ```
///
/// Errors: those of the method (`NotConverged` when Newton does not reach the
/// tolerance, e.g. for extreme boundary velocities; `auto` then returns the
/// cheapest motion found instead, see [`MethodChoice::Auto`]), and a
/// non-finite state (`method`), which is reported rather than returned as
/// numbers.
// Not inlined: every entry point (CLI, wasm exports) shares one copy.
#[inline(never)]
pub fn solve(problem: &Problem) -> Result<Motion> {
    let mut solved = Solved::new(problem)?;
    let kind = problem.kind();
    let summary = solved.summary(kind);
    let mut motion = Motion::sample(&mut solved, problem.samples(), summary)?;
    // Over the samples just taken; only this figure depends on them (not the energy's quadrature).
    motion.singularity_margin = solved.singularity_margin();
    Ok(motion)
}

/// Solves `problem` and writes only its poses, column-major 4×4 (stride 16),
/// into `out`, which must hold exactly `16 · problem.samples()` numbers.
/// Returns the scalar figures. Allocates nothing per sample: the fast path of
/// the JS `solveInto`.
#[inline(never)]
pub fn solve_poses_into(problem: &Problem, out: &mut [f64]) -> Result<MotionSummary> {
    let expected = 16 * problem.samples();
    if out.len() != expected {
        // Checked before solving: a wrong buffer should not cost a relaxation.
        return Err(Error::invalid(
            "out",
            format!(
                "expected a buffer of 16 × {} = {expected} numbers, got {}",
                problem.samples(),
                out.len()
            ),
        ));
    }
    let mut solved = Solved::new(problem)?;
    let samples = problem.samples();
    match &mut solved {
        // The paired sweep writes its matrices straight into `out`.
        Solved::Projection(p) => {
            motion::write_poses_into(samples, out, |w| p.write_poses_uniform(samples, w))?
        }
        other => motion::sample_poses_into(other, samples, out)?,
    }
    Ok(solved.summary(problem.kind()))
}
