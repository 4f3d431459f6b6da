//! The optimal curve in GA(3): A(t) = M(t)W and d(t), polynomials of degree 1
//! (geodesic, (13)) or 3 (minimum acceleration, the cubic Hermite (21)).

use nalgebra::{Matrix3, Vector3};

/// A(t) = M(t)W = Σ A_k t^k and d(t) = Σ d_k t^k, of degree 1 or 3.
#[derive(Debug, Clone)]
pub(super) struct Curve {
    pub(super) a: [Matrix3<f64>; 4],
    /// Ȧ's coefficients (A₁, 2A₂, 3A₃), for Horner without rescaling.
    pub(super) a_dot: [Matrix3<f64>; 3],
    pub(super) d: [Vector3<f64>; 4],
    /// ḋ's coefficients, as `a_dot`.
    pub(super) d_dot: [Vector3<f64>; 3],
    pub(super) cubic: bool,
}

impl Curve {
    pub(super) fn new(a: [Matrix3<f64>; 4], d: [Vector3<f64>; 4], cubic: bool) -> Curve {
        Curve {
            a_dot: [a[1], a[2] * 2.0, a[3] * 3.0],
            a,
            d_dot: [d[1], d[2] * 2.0, d[3] * 3.0],
            d,
            cubic,
        }
    }

    #[inline]
    pub(super) fn a(&self, t: f64) -> Matrix3<f64> {
        if self.cubic {
            ((self.a[3] * t + self.a[2]) * t + self.a[1]) * t + self.a[0]
        } else {
            self.a[1] * t + self.a[0]
        }
    }

    #[inline]
    pub(super) fn a_dot(&self, t: f64) -> Matrix3<f64> {
        if self.cubic {
            (self.a_dot[2] * t + self.a_dot[1]) * t + self.a_dot[0]
        } else {
            self.a[1]
        }
    }

    #[inline]
    pub(super) fn a_ddot(&self, t: f64) -> Matrix3<f64> {
        if self.cubic {
            self.a[3] * (6.0 * t) + self.a[2] * 2.0
        } else {
            Matrix3::zeros()
        }
    }

    #[inline]
    pub(super) fn d(&self, t: f64) -> Vector3<f64> {
        ((self.d[3] * t + self.d[2]) * t + self.d[1]) * t + self.d[0]
    }

    #[inline]
    pub(super) fn d_dot(&self, t: f64) -> Vector3<f64> {
        (self.d_dot[2] * t + self.d_dot[1]) * t + self.d_dot[0]
    }

    #[inline]
    pub(super) fn d_ddot(&self, t: f64) -> Vector3<f64> {
        self.d[3] * (6.0 * t) + self.d[2] * 2.0
    }
}
