//! The warm start of a sweep: each pose is predicted from the previous ones (a
//! Magnus step on their exact ω) and refined by [`super::polar::newton_polar`].

use super::polar::{
    hessian, newton_polar, procrustes_svd, reorthonormalize, rotation_of, Polar, SpdInverse,
};
use nalgebra::{Matrix3, Vector3};

/// Poses between re-orthonormalizations of the warm start (rounding drift).
pub(super) const REORTHONORMALIZE_EVERY: u32 = 32;

/// The previous poses, from which the next one starts.
#[derive(Debug, Clone, Default)]
pub(super) struct WarmStart {
    /// t, R and ω of the last pose.
    pub(super) previous: Option<(f64, Matrix3<f64>, Vector3<f64>)>,
    /// t and ω of the two poses before it (most recent first), for the predictor.
    pub(super) history: [Option<(f64, Vector3<f64>)>; 3],
    pub(super) since_reorthonormalized: u32,
    /// Where Newton starts for the first pose instead of an SVD.
    pub(super) seed: Option<Matrix3<f64>>,
}

impl WarmStart {
    /// A warm start whose first pose starts Newton from `rotation` rather than
    /// from an SVD: at t = 0 and t = 1, A = R W with W positive definite, so
    /// the boundary rotation is the maximizer itself.
    pub(super) fn seeded(rotation: Matrix3<f64>) -> Self {
        WarmStart {
            seed: Some(rotation),
            ..WarmStart::default()
        }
    }

    /// Records the pose just computed; forgets the history where ω is undefined.
    #[inline]
    pub(super) fn remember(
        &mut self,
        t: f64,
        rotation: Matrix3<f64>,
        w: Vector3<f64>,
        defined: bool,
    ) {
        if defined {
            self.history = [
                self.previous.map(|(tp, _, wp)| (tp, wp)),
                self.history[0],
                self.history[1],
            ];
            self.previous = Some((t, rotation, w));
        } else {
            self.history = [None; 3];
            self.previous = None;
        }
    }

    /// Ω with R(t_prev + Δ) ≈ R(t_prev) exp(Ω̂), from the Magnus expansion of
    /// Ṙ = Rω̂ with ω(t_prev + τ) ≈ ω + ω̇τ + ½ω̈τ² + ⅙ω⃛τ³:
    /// Ω = ωΔ + ½ω̇Δ² + Δ³(ω̈/6 + ω × ω̇/12) + Δ⁴(ω⃛/24 + ω × ω̈/24) + O(Δ⁵).
    /// ω̇, ω̈ and ω⃛ come from the cubic through the last four exact ω (lower
    /// order with less history), so that one corrected Newton step usually
    /// reaches full precision, also across the energy quadrature's nodes, up to
    /// 0.05 apart (with the cubic term alone most of them needed two). Time may
    /// run either way (the backward chain of [`super::Projection`]'s `sample_uniform`), as
    /// long as it keeps its direction and its steps stay comparable.
    // Out of line: one copy for every warm start's caller (the .wasm size).
    #[inline(never)]
    pub(super) fn predicted_step(
        &self,
        t_prev: f64,
        w_prev: Vector3<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        let step = w_prev * dt;
        let Some((t1, w1)) = self.history[0] else {
            return step;
        };
        let h1 = t_prev - t1;
        if !(h1 * dt > 0.0 && dt.abs() <= 4.0 * h1.abs()) {
            return step;
        }
        let d01 = (w_prev - w1) * (1.0 / h1);
        let Some((t2, w2)) = self.history[1]
            .filter(|&(t2, _)| (t1 - t2) * h1 > 0.0 && (t_prev - t2).abs() <= 3.0 * h1.abs())
        else {
            return step + d01 * (0.5 * dt * dt) + w_prev.cross(&d01) * (dt * dt * dt / 12.0);
        };
        // Newton's divided differences through (t_prev, ω), (t1, ω₁), (t2, ω₂), (t3, ω₃).
        let d12 = (w1 - w2) * (1.0 / (t1 - t2));
        let d012 = (d01 - d12) * (1.0 / (t_prev - t2));
        let h2 = t_prev - t2;
        let (w_dot, w_ddot, w_dddot) = match self.history[2]
            .filter(|&(t3, _)| (t2 - t3) * h1 > 0.0 && (t_prev - t3).abs() <= 4.5 * h1.abs())
        {
            Some((t3, w3)) => {
                let d23 = (w2 - w3) * (1.0 / (t2 - t3));
                let d123 = (d12 - d23) * (1.0 / (t1 - t3));
                let d0123 = (d012 - d123) * (1.0 / (t_prev - t3));
                (
                    d01 + d012 * h1 + d0123 * (h1 * h2),
                    (d012 + d0123 * (h1 + h2)) * 2.0,
                    d0123 * 6.0,
                )
            }
            None => (d01 + d012 * h1, d012 * 2.0, Vector3::zeros()),
        };
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        step + w_dot * (0.5 * dt2)
            + (w_ddot * (1.0 / 6.0) + w_prev.cross(&w_dot) * (1.0 / 12.0)) * dt3
            + (w_dddot + w_prev.cross(&w_ddot)) * (dt3 * dt * (1.0 / 24.0))
    }

    /// The projection of A(t), warm-started when possible.
    #[inline]
    pub(super) fn project(&mut self, t: f64, a: &Matrix3<f64>) -> Polar {
        if let Some((t_prev, r_prev, w_prev)) = self.previous {
            let step = self.predicted_step(t_prev, w_prev, t - t_prev);
            let mut r = if step.norm_squared() < 1.0 {
                r_prev * rotation_of(&step)
            } else {
                r_prev
            };
            self.since_reorthonormalized += 1;
            if self.since_reorthonormalized >= REORTHONORMALIZE_EVERY {
                reorthonormalize(&mut r);
                self.since_reorthonormalized = 0;
            }
            if let Some(polar) = newton_polar(&mut r, a) {
                return polar;
            }
        } else if let Some(mut r) = self.seed.take() {
            if let Some(polar) = newton_polar(&mut r, a) {
                return polar;
            }
        }
        self.project_cold(a)
    }

    /// The projection of A by SVD, polished by Newton.
    #[cold]
    pub(super) fn project_cold(&mut self, a: &Matrix3<f64>) -> Polar {
        self.since_reorthonormalized = 0;
        let Some(svd_rotation) = procrustes_svd(a) else {
            return Polar {
                rotation: Matrix3::repeat(f64::NAN),
                p: Matrix3::repeat(f64::NAN),
                h: None,
            };
        };
        // The SVD leaves a residual of order ε·σ₁/(σ_i − σ_j) when the singular
        // values cluster (at t = 0, M(0)W = R(0)W); Newton from it removes that.
        // Where Newton cannot run (no unique maximizer), the SVD stands.
        let mut rotation = svd_rotation;
        if let Some(polar) = newton_polar(&mut rotation, a) {
            return polar;
        }
        let s = svd_rotation.tr_mul(a);
        let p = (s + s.transpose()) * 0.5;
        let h = SpdInverse::new(&hessian(&p));
        Polar {
            rotation: svd_rotation,
            p,
            h,
        }
    }
}
