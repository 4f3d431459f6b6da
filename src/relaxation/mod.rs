//! The relaxation method (section 4.1).
//!
//! CONTRACT STUB: signatures fixed; bodies to be implemented.

mod options;

pub use options::{Kinematics, RelaxationOptions};

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::Result;
use crate::motion::{Branch, Kind, State, Trajectory};

/// A motion solved by relaxation, with its solver figures.
#[derive(Debug, Clone)]
pub struct RelaxedMotion {
    /// The minimized functional, (11) or (19).
    pub energy: f64,
    /// Newton iterations of the returned branch's solve.
    pub iterations: usize,
    /// Final max-norm collocation residual.
    pub residual: f64,
    /// Mesh points used.
    pub mesh: usize,
    /// The branch of the logarithm the returned motion follows.
    pub branch: Branch,
}

/// Solves the Euler–Lagrange boundary-value problem of `kind`: (12)+(7) for
/// geodesics (any valid G), (20)+(7) for minimum acceleration (G = αI only;
/// otherwise `Unsupported` on field `method`, pointing to the projection).
pub fn solve(
    kind: Kind,
    body: &Body,
    boundary: &BoundaryConditions,
    options: &RelaxationOptions,
) -> Result<RelaxedMotion> {
    let _ = (kind, body, boundary, options);
    unimplemented!()
}

impl Trajectory for RelaxedMotion {
    fn state(&mut self, t: f64) -> State {
        let _ = t;
        unimplemented!()
    }
}
