//! The ODE (22) being relaxed, with its chart guard.

use super::geodesic::GeodesicOde;
use super::minimum_acceleration::MinimumAccelerationOde;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Inside Newton, states with ‖σ‖ beyond this are refused (B of (7) is
/// singular at 2π); the line search then shortens the step.
pub(crate) const CHART_GUARD: f64 = 2.0 * PI - 0.05;

/// One of the two systems of (23).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ode {
    /// x_g, N = 6.
    Geodesic(GeodesicOde),
    /// x_a, N = 12.
    MinimumAcceleration(MinimumAccelerationOde),
}

impl Ode {
    /// The same system in the moving frame of spin `frame` (see [`super::chart`]);
    /// only minimum-acceleration problems are solved in one.
    pub(crate) fn in_frame(mut self, frame: Vector3<f64>) -> Ode {
        if let Ode::MinimumAcceleration(o) = &mut self {
            o.frame = frame;
        }
        self
    }

    /// N, the number of first-order equations.
    #[inline]
    pub(crate) fn dim(&self) -> usize {
        match self {
            Ode::Geodesic(_) => GeodesicOde::DIM,
            Ode::MinimumAcceleration(_) => MinimumAccelerationOde::DIM,
        }
    }

    /// f(x) (and ∂f/∂x, row-major); `false` when x is outside the chart or not finite.
    #[inline]
    pub(crate) fn eval(&self, x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>) -> bool {
        let s2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        if s2.is_nan() || s2 >= CHART_GUARD * CHART_GUARD || x.iter().any(|v| !v.is_finite()) {
            return false;
        }
        match self {
            Ode::Geodesic(o) => o.eval(x, f, jac),
            Ode::MinimumAcceleration(o) => o.eval(x, f, jac),
        }
        f.iter().all(|v| v.is_finite())
    }
}
