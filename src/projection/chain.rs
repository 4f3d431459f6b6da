//! One warm-started sweep through the motion, with the smallest singularity
//! margin λ_min(tr(P)I − P) met so far.

use super::curve::Curve;
use super::polar::hessian;
use super::polar::skew_of_tr_mul;
use super::smallest_eigenpair::{above, smallest_eigenpair, track_smallest_eigenpair};
use super::svd3::svd3;
use super::warm_start::WarmStart;
use crate::motion::{PoseWriter, State};
use nalgebra::{Matrix3, Vector3};

/// How much of a state a sweep must deliver exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Exactness {
    /// R, ω, d and ḋ, all exact.
    Full,
    /// R, d and ḋ exact; ω good enough to predict the next pose.
    Rotation,
}

/// Where a sweep puts its samples: a caller's visitor, or a pose buffer.
pub(super) enum Sink<'s, 'o> {
    States(&'s mut dyn FnMut(usize, f64, &State)),
    Poses(&'s mut PoseWriter<'o>),
}

impl Sink<'_, '_> {
    // Out of line: only the scalar steps (the ends of each sweep) come here.
    #[inline(never)]
    pub(super) fn state(&mut self, k: usize, t: f64, state: &State) {
        match self {
            Sink::States(visit) => visit(k, t, state),
            Sink::Poses(writer) => writer.write_state(k, t, state),
        }
    }
}

/// One warm-started sweep through the motion: the previous poses, and the
/// smallest margin λ_min(H), H = tr(P)I − P, met so far with its eigenvector.
#[derive(Debug, Clone)]
pub(super) struct Chain {
    pub(super) warm: WarmStart,
    pub(super) min_margin: f64,
    /// The eigenvector of λ_min(H) at the last pose where it was computed.
    pub(super) min_eigenvector: Option<Vector3<f64>>,
    /// When deferring: H (entries 00, 11, 22, 01, 02, 12) of every pose that
    /// may lower the running minimum, resolved by [`Chain::resolve_deferred`].
    pub(super) deferred: Option<Vec<[f64; 6]>>,
}

impl Chain {
    pub(super) fn new(warm: WarmStart, min_margin: f64) -> Self {
        Chain {
            warm,
            min_margin,
            min_eigenvector: None,
            deferred: None,
        }
    }

    /// A chain that defers λ_min to the end of its sweep: along a run of poses
    /// each below the last, the last is the lowest, so resolving the candidates
    /// latest first computes one λ_min and proves the rest above it. (Only the
    /// scalar steps land here, a few per sweep; the paired ones go to
    /// [`super::paired::PairCandidates`], so the list starts empty.)
    pub(super) fn deferring(warm: WarmStart, min_margin: f64) -> Self {
        Chain {
            deferred: Some(Vec::new()),
            ..Chain::new(warm, min_margin)
        }
    }

    /// Accounts for H = tr(P)I − P at a new pose in the running minimum of
    /// the margin λ_min(H).
    ///
    /// λ_min(H) ≥ the running minimum m when H − mI is positive definite
    /// (Sylvester, a few flops); only otherwise is λ_min computed (or deferred).
    #[inline]
    pub(super) fn account(&mut self, p: &Matrix3<f64>, defined: bool) {
        let h = hessian(p);
        if defined && above(&h, self.min_margin) {
            return;
        }
        if !defined {
            self.record_margin(f64::NAN, false);
            return;
        }
        self.account_unproven(&h);
    }

    /// Lowers the running minimum to λ_min of a defined H, now.
    #[inline]
    pub(super) fn account_unproven_now(&mut self, h: &Matrix3<f64>) {
        let margin = self.lower_margin(h);
        self.record_margin(margin, true);
    }

    /// [`Chain::account`] for a defined H that the caller could not prove
    /// above the running minimum.
    #[inline]
    pub(super) fn account_unproven(&mut self, h: &Matrix3<f64>) {
        if let Some(list) = &mut self.deferred {
            list.push([
                h[(0, 0)],
                h[(1, 1)],
                h[(2, 2)],
                h[(0, 1)],
                h[(0, 2)],
                h[(1, 2)],
            ]);
            return;
        }
        self.account_unproven_now(h);
    }

    /// Resolves the deferred candidates, latest first (see [`Chain::deferring`]).
    pub(super) fn resolve_deferred(&mut self) {
        let Some(list) = self.deferred.take() else {
            return;
        };
        for &[a, b, c, d, e, f] in list.iter().rev() {
            let h = Matrix3::new(a, d, e, d, b, f, e, f, c);
            if !above(&h, self.min_margin) {
                self.account_unproven_now(&h);
            }
        }
    }

    /// The state at `t`: R(t) by the warm-started projection, ω(t) exactly.
    // Not inlined: one copy serves every sampler (and keeps the .wasm small).
    #[inline(never)]
    pub(super) fn state(&mut self, curve: &Curve, t: f64) -> State {
        if !t.is_finite() {
            // No pose at a non-finite time; the warm start and the margin are untouched.
            let nan = Vector3::repeat(f64::NAN);
            return State {
                rotation: Matrix3::repeat(f64::NAN),
                angular_velocity: nan,
                position: nan,
                velocity: nan,
            };
        }
        let a = curve.a(t);
        let a_dot = curve.a_dot(t);
        let previous = self.warm.previous;
        let polar = self.warm.project(t, &a);
        // (tr(P)I − P) ω = vee(RᵀȦ − ȦᵀR). Where the maximizer is not unique
        // (M(t)W rank ≤ 1, or σ₂ = σ₃ with det < 0) R is one maximizer and ω is
        // undefined: it is the least-norm solution and the next pose restarts by SVD.
        let angular_velocity = polar.solve(&skew_of_tr_mul(&polar.rotation, &a_dot));
        let (rotation, p, defined) = (polar.rotation, polar.p, polar.h.is_some());
        self.account(&p, defined);
        if let Some(previous) = previous {
            let margin = margin_across(curve, previous, (t, rotation, angular_velocity));
            self.record_margin(margin, true);
        }
        self.warm.remember(t, rotation, angular_velocity, defined);
        State {
            rotation,
            angular_velocity,
            position: curve.d(t),
            velocity: curve.d_dot(t),
        }
    }

    /// Lowers the running minimum to `margin`; to 0 where the projection is
    /// undefined (no unique maximizer, or a NaN).
    #[inline]
    pub(super) fn record_margin(&mut self, margin: f64, defined: bool) {
        if margin.is_nan() || !defined {
            self.min_margin = 0.0;
        } else if margin < self.min_margin {
            self.min_margin = margin;
        }
    }

    /// λ_min(H), where it may lie below the running minimum: tracked by
    /// Rayleigh quotients from the last eigenvector, with the trigonometric
    /// solution as the fallback. H is positive semidefinite at the maximizer,
    /// so a negative value is rounding.
    #[cold]
    pub(super) fn lower_margin(&mut self, h: &Matrix3<f64>) -> f64 {
        let tracked = self
            .min_eigenvector
            .and_then(|v| track_smallest_eigenpair(h, &v));
        let (lambda, v) = tracked.unwrap_or_else(|| smallest_eigenpair(h));
        self.min_eigenvector = Some(v);
        lambda.max(0.0)
    }
}

/// The margin σ₂ + sign(det A)·σ₃ of A = M(t)W, from its singular values
/// σ₁ ≥ σ₂ ≥ σ₃: λ_min(tr(P)I − P) at the Procrustes maximizer, where P has
/// the eigenvalues σ₁, σ₂ and sign(det A)·σ₃. NaN where the SVD fails.
pub(super) fn margin_of(a: &Matrix3<f64>) -> f64 {
    let Some((_, s, _)) = svd3(a) else {
        return f64::NAN;
    };
    let (smallest, largest) = (s.min(), s.max());
    let middle = s.sum() - smallest - largest;
    middle + smallest.copysign(a.determinant())
}

/// The least margin between two consecutive poses (t, R, ω) where the pose
/// [`jumped`] between them (by [`margin_between`]); else infinity.
pub(super) fn margin_across(
    curve: &Curve,
    (t0, r0, w0): (f64, Matrix3<f64>, Vector3<f64>),
    (t1, r1, w1): (f64, Matrix3<f64>, Vector3<f64>),
) -> f64 {
    if jumped(&r0, &r1, (t1 - t0).abs() * w0.norm().max(w1.norm())) {
        margin_between(curve, t0, t1)
    } else {
        f64::INFINITY
    }
}

/// Whether two consecutive poses `a` and `b` lie further apart than a quarter
/// turn and than twice `reach`, the larger of their angular speeds times the
/// time between them. A smooth motion turns by at most the time times its
/// largest speed in between; past twice the ends' speeds, ω spiked between the
/// two samples, and since |ω| grows as the inverse of the margin, the margin
/// dipped there (to 0 where the maximizer jumped by π).
#[inline]
fn jumped(a: &Matrix3<f64>, b: &Matrix3<f64>, reach: f64) -> bool {
    // tr(aᵀb) = 1 + 2cos θ: above 1, θ is under a quarter turn.
    let trace = a.dot(b);
    if trace >= 1.0 {
        return false;
    }
    let allowed = 2.0 * reach;
    allowed < std::f64::consts::PI && trace < 1.0 + 2.0 * crate::trig::cos(allowed)
}

/// The least margin of A(τ) for τ between `t0` and `t1`, by golden-section
/// search on the cold SVD's margin, where the pose [`jumped`] between those
/// two samples: the samples on either side see only the flanks of the dip.
#[cold]
#[inline(never)]
fn margin_between(curve: &Curve, t0: f64, t1: f64) -> f64 {
    let least = std::cell::Cell::new(f64::INFINITY);
    let margin = |t: f64| {
        let m = margin_of(&curve.a(t));
        if m < least.get() || m.is_nan() {
            least.set(m);
        }
        m
    };
    let (lo, hi) = (t0.min(t1), t0.max(t1));
    margin(crate::golden_section::golden_section(&margin, lo, hi, 0.0));
    least.get()
}
