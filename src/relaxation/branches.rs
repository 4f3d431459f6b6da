//! Choosing the branch of the logarithm: the minimizer, not merely an extremal.
//!
//! Paths from R(0) to R(1) fall into two homotopy classes (π₁(SO(3)) = ℤ₂).
//! In the centred chart a candidate is fixed by its winding k, s = (θ + 2πk)n:
//! k = 0 is the short branch (θ), k = −1 the long branch (−(2π − θ)n, turning
//! the other way), and for minimum acceleration also k = +1 (turning on
//! through θ + 2π, the long class again: the cheaper long-class motion when
//! the body already spins along n). Where the ends' rotations nearly coincide
//! (θ < [`SPIN_TURN_ANGLE`]) a minimum-acceleration motion's long class is also
//! tried as k = ±1 full turns about the boundary spin's axis, and below
//! [`LONG_MIN_ANGLE`], where n is undefined, only so. Where the ends' mean
//! spin turns the body at least once, a minimum-acceleration motion is also
//! tried as the two nearest whole numbers of turns about that spin, in the
//! moving frame (one of each class). Each candidate is solved
//! and the cheapest returned, its class reported as [`Branch`].
//!
//! A candidate is skipped when a lower bound for its whole class exceeds the
//! best energy found:
//! - geodesics: any curve of the long class has bi-invariant length ≥ 2π − θ,
//!   so its rotational energy (11) is ≥ G_min(2π − θ)² (Cauchy–Schwarz);
//! - minimum acceleration, G = αI (none for another G): with the spatial angular velocity w = Rω,
//!   ẇ = Rω̇, so ∫‖ω̇‖² = ∫‖ẇ‖² with w(0), w(1) fixed. Writing
//!   w = w_lin + u (w_lin linear, u(0) = u(1) = 0) gives
//!   ∫‖ẇ‖² = ‖w(1) − w(0)‖² + ∫‖u̇‖², and ∫‖u‖ ≤ ‖u‖₂ ≤ ‖u̇‖₂/π (Wirtinger).
//!   The curve R_lin of spatial spin w_lin from R(0) ends, lifted to SU(2), at
//!   some p; R_linᵀR has body spin Rᵀu, so a curve R of spin w ends within
//!   ∫‖u‖ of p (bi-invariant distance, in rotation angle: 2π between −q and q).
//!   Reaching R(1) in the long class needs ∫‖u‖ ≥ d_L, the distance from p to
//!   that class's lift of R(1), so (19) ≥ α(‖w(1) − w(0)‖² + π²d_L²). Since
//!   d_L ≥ 2π − θ − ∫‖w_lin‖, this is no weaker than the bound from the long
//!   class's length alone (∫‖w‖ ≥ 2π − θ), and far stronger where the boundary
//!   spins carry the body the short way round.
//!
//! A geodesic that costs more than one of the bi-invariant curves R(0)exp(t·s_k)
//! (feasible, so the minimizer costs no more) is another extremal, which Newton can
//! reach near a half-turn: then every candidate is solved again by continuation
//! from G = mean·I, where those curves are the geodesics, and the cheapest kept.
//!
//! Every candidate is first solved on the initial mesh; the converged ones are
//! then carried to the final mesh (the requested one, or the automatic
//! refinement) cheapest first, a further one only when its energy there is
//! within [`SCREEN_MARGIN`] of the best (where the bound may exclude a long
//! candidate, those waiting are refined before it: the bound compares with
//! refined energies). A candidate whose Newton iteration fails (also after continuation)
//! is an error unless its class is excluded by the bound or represented by
//! another candidate that converged. For minimum
//! acceleration, a short class that failed at k = 0 is tried once more at
//! k = −2 (4π − θ the other way round) when that fits the chart.

use super::chart::{branch_of, ChartedProblem};
use super::continuation::solve_by_continuation;
use super::mesh::{
    initial_mesh, refine, solve_fixed, transfer, BranchFailure, BranchFailureReason,
    BranchSolution, Settings, CHART_LIMIT,
};
use super::ode::Ode;
use super::options::Kinematics;
use crate::boundary::BoundaryConditions;
use crate::motion::Branch;
use crate::so3;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// The product ab of quaternions `[x, y, z, w]`.
fn quaternion_product(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    let (u, v) = (
        Vector3::new(a[0], a[1], a[2]),
        Vector3::new(b[0], b[1], b[2]),
    );
    let vector = v * a[3] + u * b[3] + u.cross(&v);
    [vector.x, vector.y, vector.z, a[3] * b[3] - u.dot(&v)]
}

/// The cheaper of two solutions (by the rotational functional), if any.
fn cheapest(solutions: [Option<BranchSolution>; 2]) -> Option<BranchSolution> {
    solutions
        .into_iter()
        .flatten()
        .min_by(|a, b| a.rotational.total_cmp(&b.rotational))
}

/// Relative margin by which a coarse candidate's energy must exceed the best
/// to be discarded without refinement (the coarse energy is far more accurate).
pub(crate) const SCREEN_MARGIN: f64 = 1e-2;

/// Below this relative angle the relative rotation defines no axis for the
/// long class (a full turn). A geodesic then has no long class; a
/// minimum-acceleration motion turns about its boundary spin's axis. The
/// closed forms' threshold for coinciding ends, so that every method agrees.
pub(crate) const LONG_MIN_ANGLE: f64 = crate::closed_form::COINCIDING_ENDS;

/// Below this relative angle a minimum-acceleration motion's long class is also
/// tried as a full turn about the boundary spin's axis: about the nearly
/// arbitrary axis of a tiny relative rotation, Newton can fail (leaving the chart)
/// where the turn about the spin converges.
pub(crate) const SPIN_TURN_ANGLE: f64 = 1e-2;

/// From this boundary spin (rad per unit time) on, a minimum-acceleration
/// motion's windings are also solved in the moving frame (see [`super::chart`]).
pub(crate) const FAST_SPIN: f64 = 2.0 * PI;

// Tests compare the search with the same search unpruned: no bound, no screening.
#[cfg(test)]
thread_local! {
    static UNPRUNED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether candidates may be skipped by [`BranchRequest::long_class_bound`]
/// or by [`SCREEN_MARGIN`] (always, but in a test's unpruned reference).
fn pruning() -> bool {
    #[cfg(test)]
    return !UNPRUNED.with(std::cell::Cell::get);
    #[cfg(not(test))]
    true
}

/// The failure of a candidate that was not solved (no iterate, no residual).
const UNSOLVED: BranchFailure = BranchFailure {
    reason: super::mesh::BranchFailureReason::Newton(super::newton::FailureReason::Stalled),
    iterations: 0,
    residual: f64::INFINITY,
};

/// The failure of a class with nothing to solve.
const NO_CANDIDATE: BranchFailure = BranchFailure {
    reason: BranchFailureReason::NoCandidate,
    iterations: 0,
    residual: 0.0,
};

/// What a candidate's winding k turns about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum About {
    /// The relative rotation's axis: s = (θ + 2πk)n.
    RelativeAxis,
    /// The boundary spin's axis, for nearly coinciding ends ([`BranchRequest::spin_axis`]).
    SpinAxis,
    /// The ends' mean spin, k full turns in the moving frame ([`BranchRequest::mean_spin`]).
    MeanSpin,
}

/// A candidate of the branch search: winding k about the relative rotation's
/// axis (in the centred chart, or with `moving`, in the moving frame), k
/// full turns about the boundary spin's axis, or k full turns about the mean
/// spin in the moving frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Candidate {
    winding: i32,
    about: About,
    moving: bool,
}

impl Candidate {
    fn about_relative_axis(winding: i32) -> Self {
        Candidate {
            winding,
            about: About::RelativeAxis,
            moving: false,
        }
    }

    fn branch(&self) -> Branch {
        branch_of(self.winding)
    }
}

/// A class that neither converged nor was excluded: which, why, and the
/// cheapest solution of the other class if that one converged.
pub(crate) type BranchesFailure = (Branch, BranchFailure, Option<Box<BranchSolution>>);

/// What to solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BranchRequest<'a> {
    pub(crate) ode: &'a Ode,
    pub(crate) inertia: &'a Vector3<f64>,
    pub(crate) boundary: &'a BoundaryConditions,
    /// The principal logarithm of R(0)ᵀR(1).
    pub(crate) short: Vector3<f64>,
    pub(crate) kinematics: Kinematics,
    pub(crate) mesh: Option<usize>,
    pub(crate) settings: Settings,
}

impl BranchRequest<'_> {
    fn problem(&self, c: Candidate) -> ChartedProblem {
        match (c.about, self.spin_axis()) {
            (About::MeanSpin, _) => ChartedProblem::turns_in_moving_frame(
                self.boundary,
                &self.mean_spin().normalize(),
                &self.short,
                c.winding,
            ),
            (About::SpinAxis, Some(axis)) => {
                ChartedProblem::full_turn(self.boundary, &axis, c.winding, self.kinematics)
            }
            _ => ChartedProblem::new(
                self.boundary,
                &self.short,
                c.winding,
                self.kinematics,
                c.moving,
            ),
        }
    }

    /// Where the ends' rotations nearly coincide, θ < [`SPIN_TURN_ANGLE`], a
    /// minimum-acceleration motion's long class may turn once about the axis of
    /// the boundary spin ω(0) + ω(1) (the ends' body frames nearly coincide), or of
    /// ω(0) or ω(1) alone when they cancel. `None` otherwise, and when nothing spins.
    ///
    /// Regressions: without it a body spinning at 4 rad/s with equal end
    /// rotations was wound back (L_a = 192) instead of turned on (62.6); and
    /// with end rotations 1e-6 to 1e-4 rad apart, where only the turns about the
    /// relative axis were tried, both failed and so did the solve.
    fn spin_axis(&self) -> Option<Vector3<f64>> {
        if self.short.norm() >= SPIN_TURN_ANGLE || !matches!(self.ode, Ode::MinimumAcceleration(_))
        {
            return None;
        }
        let (w0, w1) = (
            self.boundary.start.angular_velocity,
            self.boundary.end.angular_velocity,
        );
        [w0 + w1, w0, w1]
            .into_iter()
            .find(|w| w.norm() > 1e-9 * (w0.norm() + w1.norm()) && w.norm() > 0.0)
            .map(|w| w.normalize())
    }

    /// The ends' mean spatial spin (R(0)ω(0) + R(1)ω(1))/2: the spin of the
    /// one-parameter subgroup that a minimum-acceleration motion between fast,
    /// similar spins follows. Its turns ‖·‖/2π are how often the motion winds,
    /// which the windings about the relative axis (k = −2 … 1) do not reach
    /// beyond one turn.
    ///
    /// Regression: a cube spinning freely at 10 rad/s about z (ω(0) = ω(1),
    /// R(1) = exp(10ẑ), L_a = 0) was returned with L_a = 1895, wound −1 turns
    /// about the relative axis instead of 2 about z.
    fn mean_spin(&self) -> Vector3<f64> {
        let (start, end) = (&self.boundary.start, &self.boundary.end);
        (start.rotation * start.angular_velocity + end.rotation * end.angular_velocity) * 0.5
    }

    /// The candidates to consider for a class (`None`: both classes).
    fn candidates(&self, class: Option<Branch>, moving: bool) -> Vec<Candidate> {
        let about_relative_axis = |winding| Candidate {
            moving,
            ..Candidate::about_relative_axis(winding)
        };
        let mut out = Vec::new();
        if class != Some(Branch::Long) {
            out.push(about_relative_axis(0));
        }
        // The paper's truncated series (25) is kept only to reproduce the
        // paper, which solved the short branch alone.
        if self.kinematics != Kinematics::Exact {
            return out;
        }
        if class != Some(Branch::Short) {
            let long: &[i32] = match self.ode {
                Ode::Geodesic(_) => &[-1],
                Ode::MinimumAcceleration(_) => &[-1, 1],
            };
            // Below LONG_MIN_ANGLE the relative rotation has no axis.
            if self.short.norm() >= LONG_MIN_ANGLE {
                out.extend(long.iter().map(|&k| about_relative_axis(k)));
            }
            // The full turns about the spin axis have no moving-frame twin.
            if self.spin_axis().is_some() && !moving {
                out.extend(long.iter().map(|&winding| Candidate {
                    winding,
                    about: About::SpinAxis,
                    moving: false,
                }));
            }
        }
        // The two turn counts either side of the mean spin's, one of each
        // class, where it turns at least once.
        let turns = self.mean_spin().norm() / (2.0 * PI);
        if moving && matches!(self.ode, Ode::MinimumAcceleration(_)) && turns >= 1.0 {
            let below = turns.min(f64::from(i32::MAX - 1)) as i32;
            out.extend(
                [below, below + 1]
                    .into_iter()
                    .filter(|&k| class.is_none_or(|c| branch_of(k) == c))
                    .map(|winding| Candidate {
                        winding,
                        about: About::MeanSpin,
                        moving: true,
                    }),
            );
        }
        out
    }

    /// A minimum-acceleration problem whose faster boundary spin is at least
    /// [`FAST_SPIN`] (a turn per unit time or more), or whose long class alone
    /// is asked for: where the boundary-value problem (20) has several
    /// extremals per class and the centred chart's Newton iteration finds one
    /// of them, not always the cheapest.
    fn searches_moving_frame(&self, class: Option<Branch>) -> bool {
        matches!(self.ode, Ode::MinimumAcceleration(_))
            && self.kinematics == Kinematics::Exact
            && (class == Some(Branch::Long)
                || self
                    .boundary
                    .start
                    .angular_velocity
                    .norm()
                    .max(self.boundary.end.angular_velocity.norm())
                    >= FAST_SPIN)
    }

    /// A lower bound of the rotational functional over the whole long class
    /// (see the module's docs).
    fn long_class_bound(&self) -> f64 {
        let theta = self.short.norm();
        match self.ode {
            Ode::Geodesic(_) => {
                let length = 2.0 * PI - theta;
                self.inertia.min() * length * length
            }
            // The bound below is (19)'s for A = ω̇; for another G none is known that
            // excludes anything: torque-free motion has A = 0, so spin costs nothing.
            // (From A = G⁻¹RᵀL̇, L = RGω, (19) ≥ (‖ΔL‖² + π²·max(0, G_min(2π − θ) −
            // ∫‖L_lin‖)²)/G_max is a bound, but it excluded no candidate of the
            // slab or of the 480 anisotropic problems of tests/auto_random.rs.)
            Ode::MinimumAcceleration(o) if o.anisotropy.is_some() => 0.0,
            Ode::MinimumAcceleration(_) => {
                let r0 = self.boundary.start.rotation;
                let w0 = r0 * self.boundary.start.angular_velocity;
                let w1 = self.boundary.end.rotation * self.boundary.end.angular_velocity;
                // p for the spin constant on each panel (w_lin at its midpoint), a
                // product of exact steps. That spin is within ∫‖·‖ = ‖Δw‖/(4·PANELS)
                // of w_lin, subtracted from d_L to keep the bound a bound.
                const PANELS: usize = 32;
                let h = 1.0 / PANELS as f64;
                let mut p = [0.0, 0.0, 0.0, 1.0];
                for k in 0..PANELS {
                    let step = (w0 + (w1 - w0) * ((k as f64 + 0.5) * h)) * h;
                    p = quaternion_product(&so3::rotation_vector_to_quaternion(&step), &p);
                }
                // R(1) = exp(R(0)·short)R(0): the short class's lift of R(1)R(0)ᵀ
                // is q = (R(0)·short) as a quaternion (w ≥ 0), the long one's −q,
                // and d_L is the angle of (−q)⁻¹p.
                let q = so3::rotation_vector_to_quaternion(&(r0 * self.short));
                let e = quaternion_product(&[-q[0], -q[1], -q[2], q[3]], &p);
                let d_long = 2.0 * Vector3::new(e[0], e[1], e[2]).norm().atan2(-e[3]);
                let reach = (d_long - (w1 - w0).norm() * (0.25 * h)).max(0.0);
                self.inertia.min() * ((w1 - w0).norm_squared() + PI * PI * reach * reach)
            }
        }
    }

    /// For geodesics, the least rotational energy (11) of the bi-invariant curves
    /// R(0)exp(t·s_k), ω = s_k constant, over the candidates' windings: feasible
    /// curves, so the minimizer costs no more. `None` for minimum acceleration
    /// (they miss the boundary velocities) and without a relative axis.
    fn bi_invariant_bound(&self, candidates: &[Candidate]) -> Option<f64> {
        let theta = self.short.norm();
        if !matches!(self.ode, Ode::Geodesic(_)) || theta < LONG_MIN_ANGLE {
            return None;
        }
        let n = self.short / theta;
        // The first candidate's curve is the cheapest: k = 0 (θ ≤ π) unless only
        // the long class is asked for.
        candidates.first().map(|c| {
            let s = theta + 2.0 * PI * f64::from(c.winding);
            s * s * n.component_mul(self.inertia).dot(&n)
        })
    }

    /// A candidate on the given or initial mesh, Newton from the guess.
    fn coarse(&self, candidate: Candidate) -> Result<BranchSolution, BranchFailure> {
        let m = self.coarse_mesh();
        solve_fixed(
            self.ode,
            self.inertia,
            &self.problem(candidate),
            m,
            &self.settings,
        )
    }

    /// The same by continuation, after Newton from the guess failed with `failure`.
    fn coarse_by_continuation(
        &self,
        candidate: Candidate,
        failure: BranchFailure,
    ) -> Result<BranchSolution, BranchFailure> {
        let m = self.coarse_mesh();
        solve_by_continuation(
            self.ode,
            self.inertia,
            &self.problem(candidate),
            m,
            &self.settings,
            failure,
        )
    }

    /// Candidates are compared on this mesh: the initial mesh, or the
    /// requested one if that is smaller.
    fn coarse_mesh(&self) -> usize {
        let initial = initial_mesh(self.ode);
        self.mesh.map_or(initial, |m| m.min(initial))
    }

    /// A screened candidate on its final mesh: the requested one, or the
    /// automatic refinement.
    pub(crate) fn finish(&self, coarse: BranchSolution) -> Result<BranchSolution, BranchFailure> {
        match self.mesh {
            Some(m) if m == coarse.solution.t.len() => Ok(coarse),
            Some(m) => transfer(self.ode, self.inertia, coarse, m, &self.settings),
            None => refine(self.ode, self.inertia, coarse, &self.settings),
        }
    }

    /// The cheapest candidate of `class` (`None`: of both classes): the search
    /// in the centred chart, and where the boundary spins are fast
    /// ([`FAST_SPIN`]) or the long class alone is asked for, the same windings
    /// about the relative axis searched again in the moving frame, from its own
    /// guess (the long one-parameter subgroup, deviating to meet the boundary
    /// spins). The cheapest converged motion wins, and a class the centred
    /// search failed on is represented by the moving frame's. A moving-frame
    /// failure is no error: the centred result stands.
    ///
    /// Without a class asked for and with slow spins, a short winner of the
    /// centred search is also challenged by the moving frame's long windings
    /// where [`Self::long_class_bound`] is below its cost (19). Either way the
    /// moving frame's coarse candidates are screened against the centred
    /// winner's cost, so only one that may win is refined.
    ///
    /// Regressions: with boundary spins of 17 and 11 rad/s, the centred search
    /// returned L_a = 2556 (short class), where the moving frame finds 817
    /// (long class). With spins of 2.0 and 0.5 rad/s and θ = 0.3 (review 14,
    /// F1), `"branch": "long"` returned 645.31: the centred k = −1 left the
    /// chart and k = +1 reached a dearer extremal; the moving frame's k = −1
    /// reaches the long class's cheapest, 343.20. With spins of 6.2 and 6.0
    /// rad/s and θ = 0.34 (review 16), the default returned the short class's
    /// 659.31 where the moving frame's k = +1 reaches a long extremal of 576.94.
    pub(crate) fn solve(&self, class: Option<Branch>) -> Result<BranchSolution, BranchesFailure> {
        let long_bound = self.long_class_bound();
        let centred = self.search(class, false, f64::INFINITY, long_bound);
        // The moving frame's candidates need only beat the centred winner.
        let ceiling = centred.as_ref().map_or(f64::INFINITY, |b| b.rotational);
        let moving_class = match &centred {
            _ if self.searches_moving_frame(class) => class,
            Ok(b) if self.challenges_short_winner(class, b, long_bound) => Some(Branch::Long),
            _ => return centred,
        };
        let (moving, moving_failure) = match self.search(moving_class, true, ceiling, long_bound) {
            Ok(e) => (Some(e), None),
            Err((failed, failure, other)) => (other.map(|o| *o), Some((failed, failure))),
        };
        let centred = match centred {
            Ok(b) => Some(b),
            Err((failed, failure, other)) => {
                let other = other.map(|o| *o);
                let moving_found_failed =
                    moving.as_ref().is_some_and(|m| m.problem.branch == failed);
                match moving_failure {
                    // A complete moving-frame search represents (or excludes) every
                    // class asked for, the one the centred search failed on too.
                    None => {}
                    // Each search represents the class the other failed on.
                    Some(_) if other.is_some() && moving_found_failed => {}
                    // The moving frame found the centred search's failed class and
                    // failed on the other, which the centred search did not find
                    // either. Regression: its motion was dropped, and `auto` fell
                    // back to a dearer projection.
                    Some((moving_failed, moving_failure)) if moving_found_failed => {
                        return Err((moving_failed, moving_failure, moving.map(Box::new)));
                    }
                    Some(_) => {
                        // The cheapest motion of the other class either search found.
                        let other =
                            cheapest([other, moving.filter(|m| m.problem.branch != failed)]);
                        return Err((failed, failure, other.map(Box::new)));
                    }
                }
                other
            }
        };
        cheapest([centred, moving]).ok_or((class.unwrap_or(Branch::Short), UNSOLVED, None))
    }

    /// Whether the moving frame's long windings are searched after the
    /// centred search of both classes (slow spins) found `winner`: a
    /// minimum-acceleration motion (exact kinematics) of the short class that
    /// the long class's lower bound does not exclude. The centred chart's
    /// long guesses can leave the chart or reach a dearer extremal of (20)
    /// while a cheaper one exists (review 16).
    fn challenges_short_winner(
        &self,
        class: Option<Branch>,
        winner: &BranchSolution,
        long_bound: f64,
    ) -> bool {
        class.is_none()
            && matches!(self.ode, Ode::MinimumAcceleration(_))
            && self.kinematics == Kinematics::Exact
            && winner.problem.branch == Branch::Short
            && long_bound < winner.rotational
    }

    /// The cheapest candidate of `class` (`None`: of both classes) in the
    /// centred chart, or with `moving` in the moving frame (there without the
    /// continuation and k = −2 passes, which cost much and found little more).
    /// Candidates are screened against `ceiling` as against the best found, so
    /// that only one that may cost less than the caller's motion is refined;
    /// `long_bound` is [`Self::long_class_bound`].
    ///
    /// Newton from the guess is tried on every candidate first; the (costly)
    /// continuation only on failed candidates whose class is neither
    /// represented by a converged candidate nor excluded by the bound. An error
    /// names the class that failed and whether the other class converged; a
    /// class with no candidate at all (the long one of a geodesic between
    /// coinciding rotations, or of the truncated series) fails with
    /// [`BranchFailureReason::NoCandidate`].
    #[inline(never)]
    fn search(
        &self,
        class: Option<Branch>,
        moving: bool,
        ceiling: f64,
        long_bound: f64,
    ) -> Result<BranchSolution, BranchesFailure> {
        let mut best: Option<BranchSolution> = None;
        // The cost to beat: the best found, or the caller's.
        let cap = |best: &Option<BranchSolution>| {
            best.as_ref().map_or(ceiling, |b| b.rotational.min(ceiling))
        };
        let mut converged = [false; 2];
        let mut failures: Vec<(Branch, BranchFailure)> = Vec::new();
        let mut pending: Vec<(Candidate, BranchFailure)> = Vec::new();
        let candidates = self.candidates(class, moving);
        if candidates.is_empty() {
            return Err((Branch::Long, NO_CANDIDATE, None));
        }
        for pass in 0..if moving { 1 } else { 3 } {
            let todo: Vec<(Candidate, Option<BranchFailure>)> = match pass {
                0 => candidates.iter().map(|&c| (c, None)).collect(),
                1 => std::mem::take(&mut pending)
                    .into_iter()
                    .filter(|(c, _)| !converged[class_index(c.branch())])
                    .map(|(c, f)| (c, Some(f)))
                    .collect(),
                // Last resort for the short class: turning on the other way
                // through 4π − θ (k = −2), where the chart has room for it.
                _ => {
                    let theta = self.short.norm();
                    let fits = 4.0 * PI - theta <= 2.0 * (CHART_LIMIT - 0.5);
                    let wanted = class != Some(Branch::Long) && !converged[0];
                    if fits
                        && wanted
                        && matches!(self.ode, Ode::MinimumAcceleration(_))
                        && candidates.contains(&Candidate::about_relative_axis(-1))
                    {
                        vec![(Candidate::about_relative_axis(-2), None)]
                    } else {
                        Vec::new()
                    }
                }
            };
            // Converged coarse candidates wait here to be refined cheapest first
            // (see `refine_cheapest_first`).
            let mut screened: Vec<(Branch, BranchSolution)> = Vec::new();
            for (candidate, earlier) in todo {
                let branch = candidate.branch();
                if branch == Branch::Long && long_bound > 0.0 && pruning() {
                    // The bound compares with refined energies: refine the waiting first.
                    self.refine_cheapest_first(
                        &mut screened,
                        ceiling,
                        &mut best,
                        &mut converged,
                        &mut failures,
                    );
                    if long_bound > cap(&best) {
                        continue;
                    }
                }
                let attempt = match (earlier, pass) {
                    (None, 2) => self
                        .coarse(candidate)
                        .or_else(|f| self.coarse_by_continuation(candidate, f)),
                    (None, _) => self.coarse(candidate),
                    (Some(f), _) => self.coarse_by_continuation(candidate, f),
                };
                match attempt {
                    Ok(c) => screened.push((branch, c)),
                    Err(e) => {
                        // Without the later passes (the moving frame's search), a
                        // candidate that failed in the first is a failure of its class.
                        if pass == 0 && !moving {
                            pending.push((candidate, e));
                        } else {
                            failures.push((branch, e));
                        }
                    }
                }
            }
            self.refine_cheapest_first(
                &mut screened,
                ceiling,
                &mut best,
                &mut converged,
                &mut failures,
            );
        }
        // Newton can converge to a geodesic of the class that is not its minimizer
        // (the boundary-value problem has several solutions for an anisotropic body
        // near a half-turn). One costing more than a bi-invariant curve certainly is
        // not: then each candidate is solved again by continuation from G = mean·I,
        // where that curve is the geodesic, and the cheaper kept.
        // Regression: the relaxation returned E = 944.96 (long branch) where the
        // short branch's minimizer has 903.23 and the bi-invariant curve 914.89.
        if let (Some(b), Some(feasible)) = (&best, self.bi_invariant_bound(&candidates)) {
            // The margin keeps rounding from re-solving where the bi-invariant
            // curve is the geodesic (rotation about a principal axis, G = αI).
            if b.rotational > feasible * (1.0 + 1e-6) {
                for &candidate in &candidates {
                    let Ok(coarse) = self.coarse_by_continuation(candidate, UNSOLVED) else {
                        continue;
                    };
                    if let Ok(s) = self.finish(coarse) {
                        converged[class_index(candidate.branch())] = true;
                        if best.as_ref().is_none_or(|b| s.rotational < b.rotational) {
                            best = Some(s);
                        }
                    }
                }
            }
        }
        // A failed candidate is tolerable only if its class is represented or
        // excluded: by the long class's bound, or by a motion that costs nothing
        // (to rounding; a free motion between its own ends, (19) = 0), which no
        // motion undercuts.
        let (w0, w1) = (
            self.boundary.start.angular_velocity.norm(),
            self.boundary.end.angular_velocity.norm(),
        );
        let rounding = 1e-12 * self.inertia.max() * w0.max(w1).max(self.short.norm()).powi(2);
        for (branch, failure) in failures {
            let excluded = match (&best, branch) {
                (Some(b), _) if b.rotational <= rounding => true,
                (Some(b), Branch::Long) => long_bound > b.rotational,
                _ => false,
            };
            if !converged[class_index(branch)] && !excluded {
                // `best` is then of the other class, if that converged.
                return Err((branch, failure, best.map(Box::new)));
            }
        }
        best.ok_or((class.unwrap_or(Branch::Short), UNSOLVED, None))
    }

    /// Carries the `screened` coarse candidates (emptied) to their final mesh
    /// cheapest first, each only if its coarse energy is within
    /// [`SCREEN_MARGIN`] of the best refined one (or of `ceiling`), keeping the
    /// cheapest in `best`. In the order solved, a candidate beaten by a later one
    /// of the same pass was refined first: the short class's k = 0 in most
    /// anisotropic problems of `tests/auto_random.rs` where a long winding won.
    fn refine_cheapest_first(
        &self,
        screened: &mut Vec<(Branch, BranchSolution)>,
        ceiling: f64,
        best: &mut Option<BranchSolution>,
        converged: &mut [bool; 2],
        failures: &mut Vec<(Branch, BranchFailure)>,
    ) {
        // Selection, not sort: a few candidates, and less code in the `.wasm`.
        while let Some(i) = (0..screened.len()).min_by(|&a, &b| {
            screened[a]
                .1
                .rotational
                .total_cmp(&screened[b].1.rotational)
        }) {
            let last = screened.len() - 1;
            screened.swap(i, last);
            let Some((branch, coarse)) = screened.pop() else {
                break;
            };
            let cap = best.as_ref().map_or(ceiling, |b| b.rotational.min(ceiling));
            if coarse.rotational > cap * (1.0 + SCREEN_MARGIN) && pruning() {
                converged[class_index(branch)] = true;
                continue;
            }
            match self.finish(coarse) {
                Ok(s) => {
                    converged[class_index(branch)] = true;
                    if best.as_ref().is_none_or(|b| s.rotational < b.rotational) {
                        *best = Some(s);
                    }
                }
                Err(e) => failures.push((branch, e)),
            }
        }
    }
}

/// 0 for the short class, 1 for the long.
fn class_index(b: Branch) -> usize {
    usize::from(b == Branch::Long)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Endpoint;
    use crate::relaxation::minimum_acceleration::{Anisotropy, MinimumAccelerationOde};
    use crate::relaxation::newton::LinearSolver;
    use crate::test_random::Xorshift;

    /// [`BranchRequest::long_class_bound`] of G = αI between R(0), R(1)
    /// (rotation vectors) with body spins ω(0), ω(1), and (19) of the long
    /// class's answer (both charts), if it converged.
    fn bound_and_long_answer(alpha: f64, ends: [Vector3<f64>; 4]) -> (f64, Option<f64>) {
        with_request(Vector3::repeat(alpha), ends, |request| {
            let long = request.solve(Some(Branch::Long)).ok().map(|s| s.rotational);
            (request.long_class_bound(), long)
        })
    }

    /// `f` of the minimum-acceleration branch search of the body G between
    /// R(0), R(1) (rotation vectors) with body spins ω(0), ω(1), at rest in
    /// position, with the default settings.
    fn with_request<T>(
        g: Vector3<f64>,
        [r0, w0, r1, w1]: [Vector3<f64>; 4],
        f: impl FnOnce(&BranchRequest) -> T,
    ) -> T {
        let at = |r: &Vector3<f64>, w: Vector3<f64>| Endpoint {
            angular_velocity: w,
            ..Endpoint::at_rest(so3::exp(r), Vector3::zeros())
        };
        let boundary = BoundaryConditions {
            start: at(&r0, w0),
            end: at(&r1, w1),
        };
        let isotropic = g.x == g.y && g.y == g.z;
        let ode = Ode::MinimumAcceleration(MinimumAccelerationOde {
            kinematics: Kinematics::Exact,
            frame: Vector3::zeros(),
            anisotropy: (!isotropic).then(|| Anisotropy::new(&g)),
        });
        f(&BranchRequest {
            ode: &ode,
            inertia: &g,
            boundary: &boundary,
            short: so3::log(&(boundary.start.rotation.transpose() * boundary.end.rotation)),
            kinematics: Kinematics::Exact,
            mesh: None,
            settings: Settings {
                tolerance: 1e-10,
                max_iterations: 50,
                solver: LinearSolver::BlockBanded,
            },
        })
    }

    #[test]
    fn the_long_class_bound_is_below_its_answers() {
        // Two where the bound was tightest in 9,000 random problems (98.8% of
        // the answer: the linear spatial spin nearly reaches R(1) the long way
        // round), then random ones (slow and fast spins, any relative turn).
        let mut cases = vec![
            (
                1.0677307699993985,
                [
                    [-1.455749217242293, -0.5621111124191028, 0.23948904446166247],
                    [-1.826630114498645, -0.6770310891307342, 0.8446519057335109],
                    [-0.24534912740384138, 1.459862032587681, -1.2917371099428958],
                    [-3.2427147220770154, -4.642742626153492, -0.4766894609028843],
                ]
                .map(Vector3::from),
            ),
            (
                1.2486549181131132,
                [
                    [-1.3794684920814364, 0.44920955210150637, -1.540748791101673],
                    [
                        -0.35056191739524467,
                        0.15221713403106507,
                        0.13836081991905208,
                    ],
                    [0.5589105879490303, 2.9705187728369915, 0.6680722163594894],
                    [-3.954243571287711, 2.5211134852655728, 3.8320627422293527],
                ]
                .map(Vector3::from),
            ),
        ];
        let mut random = Xorshift::new(0x16_b0_0d);
        let mut vector = |size: f64| {
            Vector3::new(random.unit(), random.unit(), random.unit())
                .map(|c| size * (2.0 * c - 1.0))
        };
        for k in 0..24 {
            let spin = if k % 3 == 0 { 12.0 } else { 3.5 };
            cases.push((
                0.5 + vector(2.0).x.abs(),
                [vector(1.8), vector(spin), vector(1.8), vector(spin)],
            ));
        }
        let mut solved = 0;
        for (i, (alpha, ends)) in cases.into_iter().enumerate() {
            let (bound, long) = bound_and_long_answer(alpha, ends);
            assert!(bound.is_finite() && bound > 0.0, "case {i}: bound {bound}");
            if let Some(long) = long {
                solved += 1;
                assert!(
                    bound <= long,
                    "case {i}: bound {bound} above the answer {long}"
                );
                if i < 2 {
                    assert!(
                        bound > 0.95 * long,
                        "case {i}: bound {bound}, answer {long}"
                    );
                }
            }
        }
        assert!(solved >= 20, "only {solved} long answers");
    }

    /// A minimum-acceleration request for body `g` between rotation vectors
    /// r0, r1 with body spins w0, w1, at the default settings.
    fn solve_minimum_acceleration(g: Vector3<f64>, ends: [Vector3<f64>; 4]) -> Option<f64> {
        with_request(g, ends, |request| {
            request.solve(None).ok().map(|s| s.rotational)
        })
    }

    /// Refining the screened candidates cheapest first, the screening margin and
    /// the long-class bound lose no cheaper answer: over random bodies (most
    /// anisotropic) and boundary values, the search returns the same energy as,
    /// or less than, the same search with every converged candidate refined
    /// and nothing excluded.
    #[test]
    fn the_pruned_search_returns_no_dearer_motion_than_the_unpruned() {
        let mut random = Xorshift::new(0x5ea_2c4);
        let mut vector = |size: f64| {
            Vector3::new(random.unit(), random.unit(), random.unit())
                .map(|c| size * (2.0 * c - 1.0))
        };
        let (mut compared, mut equal) = (0, 0);
        for k in 0..30 {
            // Box-like moments (the triangle inequality), every fifth G = αI.
            let size = vector(1.0).map(|c| 10f64.powf(1.5 * c));
            let g = if k % 5 == 0 {
                Vector3::repeat(size.x)
            } else {
                Vector3::new(size.y + size.z, size.x + size.z, size.x + size.y)
            };
            let spin = [0.5, 2.0, 7.0][k % 3];
            let ends = [vector(1.8), vector(spin), vector(1.8), vector(spin)];
            let pruned = solve_minimum_acceleration(g, ends);
            UNPRUNED.with(|u| u.set(true));
            let unpruned = solve_minimum_acceleration(g, ends);
            UNPRUNED.with(|u| u.set(false));
            if let (Some(p), Some(u)) = (pruned, unpruned) {
                compared += 1;
                assert!(
                    p <= u * (1.0 + 1e-9),
                    "case {k}, G = {g:?}: pruned {p}, unpruned {u}"
                );
                if p == u {
                    equal += 1;
                }
            } else {
                // The pruned search solves whatever the unpruned one does.
                assert!(pruned.is_some() || unpruned.is_none(), "case {k}");
            }
        }
        assert!(compared >= 25, "only {compared} compared");
        assert!(equal >= 20, "only {equal} equal");
    }
}
