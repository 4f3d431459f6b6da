//! The projection method (section 4.2).
//!
//! CONTRACT STUB: signatures fixed; bodies to be implemented.

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::Result;
use crate::motion::{State, Trajectory};

/// An optimal curve M(t) in GA(3) projected onto SE(3): R(t) = UVᵀ from the
/// SVD M(t)W = UΣVᵀ, W = ½tr(G)I − G.
#[derive(Debug, Clone)]
pub struct Projection {
    _private: (),
}

impl Projection {
    /// Approximate geodesic: M(t) and d(t) linear, eq. (13).
    pub fn geodesic(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        let _ = (body, boundary);
        unimplemented!()
    }

    /// Approximate minimum-acceleration motion: M(t) the cubic with
    /// Ṁ(0) = R(0)ω̂(0), Ṁ(1) = R(1)ω̂(1); d(t) the cubic Hermite, eq. (21).
    pub fn minimum_acceleration(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        let _ = (body, boundary);
        unimplemented!()
    }

    /// The functional of the kind, (11) or (19), by quadrature independent of the samples.
    pub fn energy(&self) -> f64 {
        unimplemented!()
    }

    /// The smallest singular value of M(t)W over the times evaluated so far
    /// (and the two ends). Near 0 the projection degenerates.
    pub fn min_singular_value(&self) -> f64 {
        unimplemented!()
    }
}

impl Trajectory for Projection {
    fn state(&mut self, t: f64) -> State {
        let _ = t;
        unimplemented!()
    }
}
