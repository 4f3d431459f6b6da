//! Boundary conditions (14) of a motion: the pose, and for minimum-acceleration
//! motions the velocity, at t = 0 and t = 1.

use crate::error::{Error, Result};
use crate::motion::Kind;
use crate::so3;
use crate::value::{format_exponential, format_significant};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// Relative rotations within this angle (rad) of π count as a half-turn: there the
/// logarithm (18) is not unique, and neither is the geodesic of an isotropic body.
pub const HALF_TURN_TOLERANCE: f64 = 1e-6;

/// Largest entry of |RᵀR − I| accepted for a boundary rotation.
const ROTATION_TOLERANCE: f64 = 1e-9;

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

impl BoundaryConditions {
    /// Rejects non-finite data and end rotations that are not rotation matrices
    /// (to 1e-9), naming the field. Velocities are checked when `with_velocities`.
    pub fn validate(&self, with_velocities: bool) -> Result<()> {
        for (name, end) in [("start", &self.start), ("end", &self.end)] {
            let mut fields: [(&str, &[f64]); 4] = [
                ("rotation", end.rotation.as_slice()),
                ("position", end.position.as_slice()),
                ("angularVelocity", end.angular_velocity.as_slice()),
                ("velocity", end.velocity.as_slice()),
            ];
            let used = if with_velocities { 4 } else { 2 };
            for (field, values) in &mut fields[..used] {
                if values.iter().any(|v| !v.is_finite()) {
                    return Err(Error::invalid(
                        format!("{name}.{field}"),
                        "expected finite numbers",
                    ));
                }
            }
            let r = &end.rotation;
            let defect = (r.transpose() * r - Matrix3::identity()).abs().max();
            if defect > ROTATION_TOLERANCE || r.determinant() <= 0.0 {
                return Err(Error::invalid(
                    format!("{name}.rotation"),
                    format!(
                        "not a rotation matrix (|RᵀR − I| = {}, det = {})",
                        format_significant(defect, 3),
                        format_significant(r.determinant(), 7)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// R(0)ᵀR(1), or an error on `end.rotation` when it is within
    /// [`HALF_TURN_TOLERANCE`] of a half-turn.
    pub fn relative_rotation_off_half_turn(&self) -> Result<Matrix3<f64>> {
        let relative = self.start.rotation.transpose() * self.end.rotation;
        match half_turn_angle(&relative) {
            Some(theta) => Err(half_turn_error(theta)),
            None => Ok(relative),
        }
    }

    /// The projection's check: M(t) = R(0)((1 − t)I + tR(0)ᵀR(1)) has rank 1 at
    /// t = ½ when R(0)ᵀR(1) is a half-turn, for any body, and so has the cubic
    /// of a minimum-acceleration motion with no spin at either end. Only an
    /// isotropic body's geodesic is then not unique (that is checked with the
    /// problem), so this message says why the projection fails and what still
    /// works. With a boundary spin the cubic's M(½) = ½(R(0) + R(1)) + (Ṁ(0) −
    /// Ṁ(1))/8 is in general regular, and the half-turn is solved (the sampled
    /// smallest singular value reports how close M(t)W comes to singular).
    pub(crate) fn check_projectable(&self, kind: Kind) -> Result<()> {
        let spinning = self.start.angular_velocity != Vector3::zeros()
            || self.end.angular_velocity != Vector3::zeros();
        if kind == Kind::MinimumAcceleration && spinning {
            return Ok(());
        }
        let consequence = "the projection's M(t) is singular at t = 0.5; use \"relaxation\", \
                           spin an end (minimum acceleration), or";
        match half_turn_angle(&(self.start.rotation.transpose() * self.end.rotation)) {
            Some(theta) => Err(half_turn(theta, consequence)),
            None => Ok(()),
        }
    }
}

/// The angle of `relative` if it is within [`HALF_TURN_TOLERANCE`] of π.
fn half_turn_angle(relative: &Matrix3<f64>) -> Option<f64> {
    let theta = so3::angle(relative);
    (theta > PI - HALF_TURN_TOLERANCE).then_some(theta)
}

/// The error for a half-turn between the ends of an isotropic body's geodesic,
/// the same from every method.
pub(crate) fn half_turn_error(theta: f64) -> Error {
    half_turn(theta, "the geodesic is not unique;")
}

/// `end.rotation`: a half-turn of angle `theta`, then `consequence`, then the way out.
fn half_turn(theta: f64, consequence: &str) -> Error {
    Error::invalid(
        "end.rotation",
        format!(
            "the rotation from start to end is a half-turn ({} rad, within \
             {tolerance} of π): {consequence} move the end rotation off the half-turn",
            format_significant(theta, 10),
            tolerance = format_exponential(HALF_TURN_TOLERANCE),
        ),
    )
}
