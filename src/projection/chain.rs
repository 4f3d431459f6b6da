//! One warm-started sweep through the motion, with the smallest singular value
//! of M(t)W met so far.

use super::curve::Curve;
use super::polar::skew_of_tr_mul;
use super::smallest_eigenpair::{above, smallest_eigenpair, track_smallest_eigenpair};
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
/// smallest singular value of M(t)W met so far with its eigenvector.
#[derive(Debug, Clone)]
pub(super) struct Chain {
    pub(super) warm: WarmStart,
    pub(super) min_singular_value: f64,
    /// The eigenvector of λ_min(P) at the last pose where it was computed.
    pub(super) min_eigenvector: Option<Vector3<f64>>,
    /// When deferring: P (entries 00, 11, 22, 01, 02, 12) of every pose that
    /// may lower the running minimum, resolved by [`Chain::resolve_deferred`].
    pub(super) deferred: Option<Vec<[f64; 6]>>,
}

impl Chain {
    pub(super) fn new(warm: WarmStart, min_singular_value: f64) -> Self {
        Chain {
            warm,
            min_singular_value,
            min_eigenvector: None,
            deferred: None,
        }
    }

    /// A chain that defers λ_min to the end of its sweep: along a run of poses
    /// each below the last, the last is the lowest, so resolving the candidates
    /// latest first computes one λ_min and proves the rest above it. (Only the
    /// scalar steps land here, a few per sweep; the paired ones go to
    /// [`super::paired::PairCandidates`], so the list starts empty.)
    pub(super) fn deferring(warm: WarmStart, min_singular_value: f64) -> Self {
        Chain {
            deferred: Some(Vec::new()),
            ..Chain::new(warm, min_singular_value)
        }
    }

    /// Accounts for P at a new pose in the running minimum of σ_min(M(t)W).
    ///
    /// σ_min(A) = |λ_min(P)| ≥ the running minimum m when P − mI is positive
    /// definite (Sylvester, a few flops); only otherwise is λ_min computed (or
    /// deferred). The Procrustes sign fix leaves at most the smallest-magnitude
    /// eigenvalue of P negative, so σ_min(A) = |λ_min(P)|.
    #[inline]
    pub(super) fn account(&mut self, p: &Matrix3<f64>, defined: bool) {
        if defined && above(p, self.min_singular_value) {
            return;
        }
        if !defined {
            self.record_singular_value(f64::NAN, false);
            return;
        }
        self.account_unproven(p);
    }

    /// Lowers the running minimum to σ_min of a defined P, now.
    #[inline]
    pub(super) fn account_unproven_now(&mut self, p: &Matrix3<f64>) {
        let sigma = self.lower_singular_value(p);
        self.record_singular_value(sigma, true);
    }

    /// [`Chain::account`] for a defined P that the caller could not prove
    /// above the running minimum.
    #[inline]
    pub(super) fn account_unproven(&mut self, p: &Matrix3<f64>) {
        if let Some(list) = &mut self.deferred {
            list.push([
                p[(0, 0)],
                p[(1, 1)],
                p[(2, 2)],
                p[(0, 1)],
                p[(0, 2)],
                p[(1, 2)],
            ]);
            return;
        }
        self.account_unproven_now(p);
    }

    /// Resolves the deferred candidates, latest first (see [`Chain::deferring`]).
    pub(super) fn resolve_deferred(&mut self) {
        let Some(list) = self.deferred.take() else {
            return;
        };
        for &[a, b, c, d, e, f] in list.iter().rev() {
            let p = Matrix3::new(a, d, e, d, b, f, e, f, c);
            if !above(&p, self.min_singular_value) {
                self.account_unproven_now(&p);
            }
        }
    }

    /// The state at `t`: R(t) by the warm-started projection, ω(t) exactly.
    // Not inlined: one copy serves every sampler (and keeps the .wasm small).
    #[inline(never)]
    pub(super) fn state(&mut self, curve: &Curve, t: f64) -> State {
        if !t.is_finite() {
            // No pose at a non-finite time; the warm start and σ_min are untouched.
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
        let polar = self.warm.project(t, &a);
        // (tr(P)I − P) ω = vee(RᵀȦ − ȦᵀR). Where the maximizer is not unique
        // (M(t)W rank ≤ 1, or σ₂ = σ₃ with det < 0) R is one maximizer and ω is
        // undefined: it is the least-norm solution and the next pose restarts by SVD.
        let angular_velocity = polar.solve(&skew_of_tr_mul(&polar.rotation, &a_dot));
        let (rotation, p, defined) = (polar.rotation, polar.p, polar.h.is_some());
        self.account(&p, defined);
        self.warm.remember(t, rotation, angular_velocity, defined);
        State {
            rotation,
            angular_velocity,
            position: curve.d(t),
            velocity: curve.d_dot(t),
        }
    }

    /// Lowers the running minimum to `sigma`; to 0 where the projection is
    /// undefined (no unique maximizer, or a NaN).
    #[inline]
    pub(super) fn record_singular_value(&mut self, sigma: f64, defined: bool) {
        if sigma.is_nan() || !defined {
            self.min_singular_value = 0.0;
        } else if sigma < self.min_singular_value {
            self.min_singular_value = sigma;
        }
    }

    /// |λ_min(P)|, where it may lie below the running minimum: tracked by
    /// Rayleigh quotients from the last eigenvector, with the trigonometric
    /// solution as the fallback.
    #[cold]
    pub(super) fn lower_singular_value(&mut self, p: &Matrix3<f64>) -> f64 {
        let tracked = self
            .min_eigenvector
            .and_then(|v| track_smallest_eigenpair(p, &v));
        let (lambda, v) = tracked.unwrap_or_else(|| smallest_eigenpair(p));
        self.min_eigenvector = Some(v);
        lambda.abs()
    }
}
