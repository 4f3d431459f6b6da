//! The paper's section-5 examples as ready-made inputs: the cube of figure 2,
//! the slab of figure 3, and their boundary conditions.
//!
//! The inertias are the paper's (m/24 convention): with the physical m/12,
//! [`Body::from_box`] gives twice these moments and the same motions.
//!
//! ```
//! use se3_motion::{paper, relaxation, Kind};
//! let motion = relaxation::solve(Kind::Geodesic, &paper::slab(), &paper::boundary(),
//!                                &Default::default()).unwrap();
//! assert!(motion.energy > 0.0);
//! ```

use crate::body::Body;
use crate::boundary::{BoundaryConditions, Endpoint};
use crate::so3;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// Figure 2's cube, a = b = c = 2, m = 12: G = 4I.
pub fn cube() -> Body {
    Body::from_inertia([4.0, 4.0, 4.0], 12.0).expect("a valid body")
}

/// Figure 3's slab, a = c = 2, b = 10, m = 12: G = diag(52, 4, 52).
pub fn slab() -> Body {
    Body::from_inertia([52.0, 4.0, 52.0], 12.0).expect("a valid body")
}

/// Section 5's boundary conditions: σ(0) = 0, σ(1) = (π/6, π/3, π/2),
/// ω(0) = (1, 2, 3), ω(1) = (2, 1, 1), d(0) = 0, d(1) = (8, 10, 12),
/// ḋ(0) = (1, 1, 1), ḋ(1) = (1, 5, 3).
pub fn boundary() -> BoundaryConditions {
    BoundaryConditions {
        start: Endpoint {
            rotation: Matrix3::identity(),
            position: Vector3::zeros(),
            angular_velocity: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::new(1.0, 1.0, 1.0),
        },
        end: Endpoint {
            rotation: so3::exp(&Vector3::new(PI / 6.0, PI / 3.0, PI / 2.0)),
            position: Vector3::new(8.0, 10.0, 12.0),
            angular_velocity: Vector3::new(2.0, 1.0, 1.0),
            velocity: Vector3::new(1.0, 5.0, 3.0),
        },
    }
}
