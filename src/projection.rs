//! The projection method (section 4.2).
//!
//! An optimal curve M(t) is built in the affine group GA(3), where the metric is
//! constant and optimal curves are polynomials: a line for the geodesic, the
//! cubic Hermite for the minimum-acceleration motion. It is projected onto SO(3)
//! by R(t) = UVᵀ from the SVD M(t)W = UΣVᵀ, W = ½tr(G)I − G, with the sign fix of
//! the special orthogonal Procrustes problem: R(t) maximizes tr(RᵀA) over SO(3)
//! for A = M(t)W. The translation is the polynomial (13) or (21) itself.
//!
//! Sampling is fast: instead of an SVD per pose, each rotation is predicted
//! from the previous poses (a Magnus step on their exact ω) and refined by a
//! Newton step for tr(RᵀA) on SO(3), corrected to second order so that it
//! converges cubically to the same Procrustes maximizer. [`Trajectory::sample_uniform`]
//! runs two such sweeps, forward from R(0) and backward from R(1) (both exact:
//! A = R W there, W positive definite), advanced together in two-wide lanes
//! (`paired`). A 3×3 SVD (`svd3`) is the cold start and the fallback.
//!
//! The body angular velocity is exact, not a finite difference: with
//! P = RᵀA symmetric (the optimality of R), differentiating A = RP gives
//! (tr(P)I − P) ω = vee(RᵀȦ − ȦᵀR). Its derivative gives ω̇ for (19).
//!
//! The singularity margin, the figure that shows how close the projection came
//! to degenerate, is λ_min(H), H = tr(P)I − P: σ₂ + sign(det A)·σ₃ for the
//! singular values σ₁ ≥ σ₂ ≥ σ₃ of A = M(t)W. It is 0 exactly where the
//! maximizer is not unique (rank A ≤ 1, or σ₂ = σ₃ with det A < 0), and ω
//! grows as its inverse. Over the samples it is exact (to ~1e-13 relative) and
//! cheap: a pose is only a candidate when Sylvester's criterion cannot show
//! H − mI positive definite for the running minimum m, and the candidates of a
//! sweep are resolved at its end, latest first. Between two samples where the
//! pose turned more than a quarter turn and more than twice their angular
//! speeds account for (ω spiked between them: the margin dipped, or the
//! maximizer jumped), the least margin between them is searched for as well.
//!
//! The energy, (11) or (19), is integrated over the exact ω(t) and ω̇(t),
//! independent of the samples: Clenshaw–Curtis with 33 (or 65) nodes, adaptive
//! Gauss–Kronrod where that does not resolve the integrand.
//!
//! ```
//! use se3_motion::motion::{State, Trajectory};
//! use se3_motion::projection::Projection;
//! use se3_motion::{functionals, paper, so3};
//!
//! // The paper's slab between the section-5 end poses (the geodesic ignores their velocities).
//! let (body, boundary) = (paper::slab(), paper::boundary());
//! let mut projection = Projection::geodesic(&body, &boundary)?;
//! // The two sweeps visit the samples from both ends: k says where each goes.
//! let (mut times, mut rotations) = (vec![0.0; 201], vec![nalgebra::Matrix3::zeros(); 201]);
//! let (mut omegas, mut velocities) = (vec![0.0; 3 * 201], vec![0.0; 3 * 201]);
//! projection.sample_uniform(201, &mut |k, t, state: &State| {
//!     times[k] = t;
//!     rotations[k] = state.rotation;
//!     omegas[3 * k..3 * k + 3].copy_from_slice(state.angular_velocity.as_slice());
//!     velocities[3 * k..3 * k + 3].copy_from_slice(state.velocity.as_slice());
//! });
//! // Every pose is a rotation, the ends are met, and the projection stayed far from singular.
//! for r in &rotations {
//!     assert!((r.transpose() * r).is_identity(1e-13) && r.determinant() > 0.0);
//! }
//! assert!(so3::angle_between(&rotations[200], &boundary.end.rotation) < 1e-13);
//! assert!(projection.singularity_margin() > 0.1);
//! // Its energy (quadrature of the exact ω) and Simpson's rule over the samples agree.
//! let sampled = functionals::energy_of_samples(&body, &times, &omegas, &velocities)?;
//! assert!((projection.energy() - sampled).abs() < 1e-6 * sampled);
//! # Ok::<(), se3_motion::Error>(())
//! ```
//!
//! Internals, one concern per file: `curve` (A(t) = M(t)W and d(t)), `polar`
//! (the Procrustes maximizer by Newton, and H = tr(P)I − P), `warm_start` (the
//! predictor from the previous poses), `smallest_eigenpair` (λ_min(H), the
//! singularity margin), `chain` (one sweep and its margin), `paired` and
//! `lanes` (two sweeps in two-wide lanes), `svd3` (the cold start), `energy`.

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::Result;
use crate::motion::{uniform_time, Kind, PoseWriter, State, Trajectory};
use crate::so3;
use nalgebra::{Matrix3, Vector3};

mod chain;
mod curve;
mod energy;
mod lanes;
mod paired;
mod polar;
mod smallest_eigenpair;
mod svd3;
mod warm_start;

use chain::{Chain, Exactness, Sink};
use curve::Curve;
use polar::{hessian, Polar};
use warm_start::WarmStart;

/// From this many samples on, a sweep starts from the margin at the middle sample
/// ([`Projection::middle_probe`]): its cold start (about 3,000 instructions)
/// costs what keeping and resolving the candidates of about 50 samples does.
const MIDDLE_PROBE_SAMPLES: usize = 64;

/// An optimal curve M(t) in GA(3) projected onto SE(3): R(t) = UVᵀ from the
/// SVD M(t)W = UΣVᵀ, W = ½tr(G)I − G.
#[derive(Debug, Clone)]
pub struct Projection {
    kind: Kind,
    body: Body,
    curve: Curve,
    /// The sweep of [`Trajectory::state`]; it also holds the smallest margin
    /// over every pose evaluated, by either entry point.
    chain: Chain,
    /// R(0) and R(1), the polar factors of A(0) = R(0)W and A(1) = R(1)W.
    end_rotations: [Matrix3<f64>; 2],
    /// W's diagonal divided by `scale` ([`unit_weight`]), as in `curve`.
    weight: Vector3<f64>,
    /// W's largest entry, which W was divided by; the margin is reported times it.
    scale: f64,
}

/// W's two smaller entries, summed, relative to its largest, at and below which
/// the body is a needle for the projection. For G = (1, 1, g) the cold SVD's
/// rank floor (ε·σ_max) takes M(t)W for rank 1 up to g = 4e-16, and the poses
/// missed the ends by up to π/2; from 5e-16 on they meet them.
const NEEDLE_RATIO: f64 = 4.0 * f64::EPSILON;

/// The largest boundary spin the minimum-acceleration projection takes. M(t)'s
/// monomial terms are of the size of |ω| and cancel to about ε·|ω|: at 1e10 rad
/// per unit time the poses missed R(1) by 1.5e-6 rad, and at 1e12 the energy's
/// peak (of width 1/|ω| at the end) was missed by 17 orders of magnitude.
const MAX_PROJECTED_SPIN: f64 = 1e6;

/// W = ½tr(G)I − G divided by its largest entry, and that entry. The
/// projection does not depend on W's scale, but the polar Newton steps' cubic
/// products underflow for moments near 1e-100 and below (the poses then missed
/// both ends) and overflow for huge ones.
///
/// Errors: `Unsupported` on `body.inertia` where W has rank 1 to within
/// [`NEEDLE_RATIO`] (a needle: one moment 0 beside two equal ones), since R(t)
/// about the needle is then undetermined.
#[inline(never)]
pub(crate) fn unit_weight(body: &Body) -> Result<(Matrix3<f64>, f64)> {
    let w = body.projection_weight().diagonal();
    let largest = w.max();
    // The two smaller entries, summed without the largest (which would absorb them).
    let smaller = match w.imax() {
        0 => w.y + w.z,
        1 => w.x + w.z,
        _ => w.x + w.y,
    };
    if smaller <= NEEDLE_RATIO * largest {
        return Err(crate::Error::unsupported(
            "body.inertia",
            "a needle (W = ½tr(G)I − G of rank 1): the projection cannot fix its turn about \
             its axis; use \"relaxation\" (geodesics)",
        ));
    }
    Ok((Matrix3::from_diagonal(&(w / largest)), largest))
}

impl Projection {
    /// Approximate geodesic: M(t) and d(t) linear, eq. (13).
    ///
    /// Errors: `InvalidInput` on the offending field for non-finite data or a
    /// boundary rotation that is not a rotation matrix; on `end.rotation` when
    /// R(0)ᵀR(1) is within 1e-6 rad of a half-turn. M(t) = R(0)((1 − t)I + tR(0)ᵀR(1))
    /// is singular exactly when that rotation is a half-turn (at t = ½, rank 1),
    /// and nowhere else. `Unsupported` on `body.inertia` for a needle, W of rank
    /// 1 to within 4ε (one moment 0 beside two equal ones), whose turn about its
    /// axis the projection leaves undetermined.
    pub fn geodesic(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        boundary.validate(true)?;
        boundary.check_projectable(Kind::Geodesic)?;
        let r0 = boundary.start.rotation;
        let r1 = boundary.end.rotation;
        let (w, scale) = unit_weight(body)?;
        let z = Matrix3::zeros();
        let d0 = boundary.start.position;
        let d1 = boundary.end.position - d0;
        Ok(Self::with_curve(
            Kind::Geodesic,
            body,
            boundary,
            (w, scale),
            Curve::new(
                [r0 * w, (r1 - r0) * w, z, z],
                [d0, d1, Vector3::zeros(), Vector3::zeros()],
                false,
            ),
        ))
    }

    /// Approximate minimum-acceleration motion: M(t) the cubic with
    /// Ṁ(0) = R(0)ω̂(0), Ṁ(1) = R(1)ω̂(1); d(t) the cubic Hermite, eq. (21).
    ///
    /// Errors as [`Projection::geodesic`], the half-turn only with no spin at
    /// either end (else M(½) is in general regular); and `InvalidInput` on
    /// `start.angularVelocity` or `end.angularVelocity` above 1e6 rad per unit
    /// time, where the cubic's terms cancel to ε·|ω| in double precision.
    /// Large boundary velocities can make M(t)W singular inside (0, 1); that is
    /// not an error: [`Projection::singularity_margin`] reports it.
    pub fn minimum_acceleration(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        boundary.validate(true)?;
        boundary.check_projectable(Kind::MinimumAcceleration)?;
        let (s, e) = (&boundary.start, &boundary.end);
        for (field, spin) in [
            ("start.angularVelocity", s.angular_velocity.norm()),
            ("end.angularVelocity", e.angular_velocity.norm()),
        ] {
            if spin > MAX_PROJECTED_SPIN {
                return Err(crate::Error::invalid(
                    field,
                    format!(
                        "at most 1e6 rad per unit time for the projection, got {}: the GA(3) \
                         cubic's terms grow with it and cancel to ε·|ω| (it would miss the \
                         end poses, and its energy peak is too narrow to integrate)",
                        crate::value::Plain(spin)
                    ),
                ));
            }
        }
        let (r0, r1) = (s.rotation, e.rotation);
        let v0 = r0 * so3::hat(&s.angular_velocity);
        let v1 = r1 * so3::hat(&e.angular_velocity);
        let m2 = (r1 - r0) * 3.0 - v0 * 2.0 - v1;
        let m3 = (r0 - r1) * 2.0 + v0 + v1;
        let (w, scale) = unit_weight(body)?;
        let (d0, d1) = (s.position, e.position);
        let (dd0, dd1) = (s.velocity, e.velocity);
        Ok(Self::with_curve(
            Kind::MinimumAcceleration,
            body,
            boundary,
            (w, scale),
            Curve::new(
                [r0 * w, v0 * w, m2 * w, m3 * w],
                [
                    d0,
                    dd0,
                    (d1 - d0) * 3.0 - dd0 * 2.0 - dd1,
                    (d0 - d1) * 2.0 + dd0 + dd1,
                ],
                true,
            ),
        ))
    }

    fn with_curve(
        kind: Kind,
        body: &Body,
        boundary: &BoundaryConditions,
        (w, scale): (Matrix3<f64>, f64),
        curve: Curve,
    ) -> Self {
        // At both ends M W = R W: P = W, and H's smallest eigenvalue is the
        // sum of W's two smaller entries.
        let weight = w.diagonal();
        let end_value = weight.sum() - weight.max();
        Projection {
            kind,
            body: *body,
            curve,
            chain: Chain::new(WarmStart::default(), end_value),
            end_rotations: [boundary.start.rotation, boundary.end.rotation],
            weight,
            scale,
        }
    }

    /// Which functional the underlying M(t) is optimal for in GA(3).
    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// R(t) by the warm start, RᵀȦ, and ω(t) in the body frame, exactly:
    /// Hω = b with H = tr(P)I − P and b = vee(RᵀȦ − ȦᵀR).
    fn angular_velocity(
        &self,
        warm: &mut WarmStart,
        t: f64,
    ) -> (Polar, Matrix3<f64>, Vector3<f64>) {
        let a = self.curve.a(t);
        let polar = warm.project(t, &a);
        let rt_a_dot = polar.rotation.tr_mul(&self.curve.a_dot(t));
        let w = polar.solve(&(so3::vee(&rt_a_dot) * 2.0));
        warm.remember(t, polar.rotation, w, polar.h.is_some());
        (polar, rt_a_dot, w)
    }

    /// ω̇(t) in the body frame, exactly, from what [`Projection::angular_velocity`]
    /// found at t: Hω̇ = ḃ − Ḣω where Ṗ = sym(RᵀȦ − ω̂P), ḃ = vee(X − Xᵀ),
    /// X = RᵀÄ − ω̂RᵀȦ.
    fn angular_acceleration_from(
        &self,
        polar: &Polar,
        rt_a_dot: &Matrix3<f64>,
        w: &Vector3<f64>,
        t: f64,
    ) -> Vector3<f64> {
        let w_hat = so3::hat(w);
        let p_dot = rt_a_dot - w_hat * polar.p;
        let h_dot = hessian(&p_dot);
        let x = polar.rotation.tr_mul(&self.curve.a_ddot(t)) - w_hat * rt_a_dot;
        polar.solve(&(so3::vee(&x) * 2.0 - h_dot * w))
    }

    /// ω̇(t) in the body frame, exactly (see [`Projection::energy`]). Does not
    /// change the warm start of [`Trajectory::state`].
    pub fn angular_acceleration(&self, t: f64) -> Vector3<f64> {
        let mut warm = WarmStart::default();
        let (polar, rt_a_dot, w) = self.angular_velocity(&mut warm, t);
        self.angular_acceleration_from(&polar, &rt_a_dot, &w, t)
    }

    /// d̈(t), fixed frame.
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        self.curve.d_ddot(t)
    }

    /// Two independent warm-started sweeps, one forward from t = 0 seeded with
    /// R(0) and one backward from t = 1 seeded with R(1), interleaved pose by
    /// pose: each pose depends on the one before it in its sweep, so two sweeps
    /// keep the processor busier, and neither needs an SVD to start.
    fn sweep(&mut self, samples: usize, exactness: Exactness, sink: &mut Sink<'_, '_>) {
        if samples < 2 {
            return;
        }
        let [r0, r1] = self.end_rotations;
        let mut floor = self.chain.min_margin;
        let last = samples - 1;
        if samples >= MIDDLE_PROBE_SAMPLES {
            floor = self.middle_probe(floor, uniform_time(last / 2, last));
        }
        let half = samples / 2 + 1;
        let mut forward = Chain::deferring(WarmStart::seeded(r0), floor);
        let mut backward = Chain::deferring(WarmStart::seeded(r1), floor);
        let (mut i, mut j) = (0, last);
        let mut paired: Option<paired::PairedSweep> = None;
        let mut pairs = paired::PairCandidates::with_capacity(half);
        while i < j {
            let (ti, tj) = (uniform_time(i, last), uniform_time(j, last));
            if paired.is_none() {
                paired = paired::PairedSweep::from_chains(&forward, &backward);
            }
            let paired_step = paired.as_mut().is_some_and(|sweep| {
                let curve = &self.curve;
                sweep
                    .advance(
                        &mut forward,
                        &mut backward,
                        curve,
                        (i, ti),
                        (j, tj),
                        exactness,
                        &mut pairs,
                        sink,
                    )
                    .is_some()
            });
            if !paired_step {
                if let Some(sweep) = paired.take() {
                    sweep.write_back(&mut forward, &mut backward);
                }
                sink.state(i, ti, &forward.state(&self.curve, ti));
                sink.state(j, tj, &backward.state(&self.curve, tj));
            }
            i += 1;
            j -= 1;
        }
        if let Some(sweep) = paired.take() {
            sweep.write_back(&mut forward, &mut backward);
        }
        if i == j {
            let t = uniform_time(i, last);
            sink.state(i, t, &forward.state(&self.curve, t));
        }
        // The latest candidates first: most of a sweep's are paired.
        pairs.resolve(&mut forward, &mut backward);
        forward.resolve_deferred();
        backward.resolve_deferred();
        self.chain.min_margin = floor
            .min(forward.min_margin)
            .min(backward.min_margin)
            .min(self.margin_where_the_sweeps_meet(&forward, &backward));
    }

    /// The least margin between the two sweeps' last poses (adjacent samples)
    /// where the pose jumped between them, unseen by either sweep; else infinity.
    fn margin_where_the_sweeps_meet(&self, forward: &Chain, backward: &Chain) -> f64 {
        match (forward.warm.previous, backward.warm.previous) {
            (Some(f), Some(b)) => chain::margin_across(&self.curve, f, b),
            _ => f64::INFINITY,
        }
    }

    /// `floor` lowered to the margin at the middle sample t, from a cold
    /// start. Where the margin dips towards the middle, as it does between two
    /// rotations (M(t) averages them), this floor proves nearly every pose of
    /// both sweeps above it on the spot, so none is kept as a candidate; and
    /// as a sample's value, it leaves the minimum over the samples exact.
    #[cold]
    fn middle_probe(&self, floor: f64, t: f64) -> f64 {
        let mut probe = Chain::new(WarmStart::default(), floor);
        probe.state(&self.curve, t);
        probe.min_margin
    }

    /// The poses of [`Trajectory::sample_poses_uniform`], written as column-major
    /// matrices straight from the sweeps (no [`State`] per pose).
    pub(crate) fn write_poses_uniform(&mut self, samples: usize, writer: &mut PoseWriter<'_>) {
        self.sweep(samples, Exactness::Rotation, &mut Sink::Poses(writer));
    }

    /// The singularity margin: the least λ_min(tr(P)I − P), P = RᵀM(t)W, over
    /// the times evaluated so far by [`Trajectory::state`] or a sampling, and
    /// the two ends (where it is the sum of W's two smaller entries). With
    /// M(t)W's singular values σ₁ ≥ σ₂ ≥ σ₃ it is σ₂ + σ₃ where det M(t)W > 0 and
    /// σ₂ − σ₃ where det M(t)W < 0. Where it is 0 the Procrustes maximizer is not
    /// unique and R(t) can jump (by π, about an axis of the tied pair); near 0,
    /// ω(t) is of the order of its inverse. Between two consecutive samples
    /// where the pose turned more than a quarter turn and more than twice their
    /// angular speeds times the step, this is also the least margin found between
    /// them (a golden-section search), so a jump between samples that resolve
    /// the motion otherwise shows as a margin near 0. Steps too coarse for that
    /// (|ω|·Δt of a quarter turn or more at their ends) can hide a dip.
    pub fn singularity_margin(&self) -> f64 {
        self.chain.min_margin * self.scale
    }
}

impl Trajectory for Projection {
    fn state(&mut self, t: f64) -> State {
        self.chain.state(&self.curve, t)
    }

    /// Two interleaved sweeps, from t = 0 and from t = 1 (see the module docs).
    fn sample_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        self.sweep(samples, Exactness::Full, &mut Sink::States(visit));
    }

    /// As [`Trajectory::sample_uniform`]; ω is then only what the predictor needs.
    fn sample_poses_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        self.sweep(samples, Exactness::Rotation, &mut Sink::States(visit));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper;

    /// R(t) and ω(t) exactly: a cold start (SVD, then Newton to convergence).
    fn exact(p: &Projection, t: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let (polar, _, w) = p.angular_velocity(&mut WarmStart::default(), t);
        (polar.rotation, w)
    }

    /// The warm start's predictor from four exact poses h apart: its error at
    /// the fifth is O(h⁵) (the Δ⁴ Magnus terms of `predicted_step`; a wrong sign
    /// of ω × ω̈ leaves O(h⁴)), so halving h divides it by 32, not 16.
    #[test]
    fn the_predictor_is_fifth_order() {
        for p in [
            Projection::geodesic(&paper::slab(), &paper::boundary()).expect("projection"),
            Projection::minimum_acceleration(&paper::cube(), &paper::boundary())
                .expect("projection"),
        ] {
            let error = |h: f64| {
                let mut warm = WarmStart::default();
                for k in 0..4 {
                    let t = 0.3 + h * k as f64;
                    let (r, w) = exact(&p, t);
                    warm.remember(t, r, w, true);
                }
                let (t3, r3, w3) = warm.previous.expect("remembered");
                let step = warm.predicted_step(t3, w3, h);
                so3::angle_between(&(r3 * so3::exp(&step)), &exact(&p, t3 + h).0)
            };
            let (coarse, fine) = (error(0.01), error(0.005));
            assert!(fine > 1e-13, "{fine:e}: too small to measure the order");
            let ratio = coarse / fine;
            assert!(
                (28.0..36.0).contains(&ratio),
                "error ratio {ratio} ({coarse:e} / {fine:e})"
            );
        }
    }
}
