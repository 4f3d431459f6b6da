//! Boundary conditions (14) of a motion: the pose, and for minimum-acceleration
//! motions the velocity, at t = 0 and t = 1.

use nalgebra::{Matrix3, Vector3};

/// The state of the body at one end of the motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Endpoint {
    /// R, an orthonormal matrix with det +1 (body to fixed frame).
    pub rotation: Matrix3<f64>,
    /// d, the position of the centroid in the fixed frame.
    pub position: Vector3<f64>,
    /// ω, the angular velocity in the body frame (ω̂ = RᵀṘ, eq. 1).
    /// Used by minimum-acceleration motions only.
    pub angular_velocity: Vector3<f64>,
    /// ḋ, the linear velocity in the fixed frame.
    /// Used by minimum-acceleration motions only.
    pub velocity: Vector3<f64>,
}

impl Endpoint {
    /// A pose at rest.
    pub fn at_rest(rotation: Matrix3<f64>, position: Vector3<f64>) -> Self {
        Endpoint {
            rotation,
            position,
            angular_velocity: Vector3::zeros(),
            velocity: Vector3::zeros(),
        }
    }
}

/// Both ends of the motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryConditions {
    /// The state at t = 0.
    pub start: Endpoint,
    /// The state at t = 1.
    pub end: Endpoint,
}
