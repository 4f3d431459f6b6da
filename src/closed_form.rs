//! Closed-form geodesic for G = αI, eqs. (15)–(18).
//!
//! CONTRACT STUB: signatures fixed; bodies to be implemented.

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::Result;
use crate::motion::{State, Trajectory};
use nalgebra::Vector3;

/// The geodesic R(t) = R(0) exp(t ω̂₀), d(t) = d(0) + t (d(1) − d(0)), eqs. (15)–(18).
#[derive(Debug, Clone)]
pub struct ClosedFormGeodesic {
    _private: (),
}

impl ClosedFormGeodesic {
    /// The geodesic of an isotropic body (G = αI).
    ///
    /// Errors: `Unsupported` (field `method`) when G ≠ αI; `InvalidInput`
    /// (field `end.rotation`) when R(0)ᵀR(1) is a half-turn, where the
    /// geodesic is not unique.
    pub fn new(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        let _ = (body, boundary);
        unimplemented!()
    }

    /// The same bi-invariant interpolant for any body. For G ≠ αI it is not a
    /// geodesic of metric (8); its energy is still evaluated under the body's metric.
    pub fn bi_invariant(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        let _ = (body, boundary);
        unimplemented!()
    }

    /// ω₀ of eq. (18), constant along the motion.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        unimplemented!()
    }

    /// E, eq. (11), exactly: ω₀ᵀGω₀ + m‖d(1) − d(0)‖².
    pub fn energy(&self) -> f64 {
        unimplemented!()
    }
}

impl Trajectory for ClosedFormGeodesic {
    fn state(&mut self, t: f64) -> State {
        let _ = t;
        unimplemented!()
    }
}
