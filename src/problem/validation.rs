//! The checks every [`Problem`](super::Problem) passes, whether it was parsed or built.

use super::fields::endpoint_path;
use super::{
    MAX_ITERATIONS, MAX_MAGNITUDE, MAX_TOLERANCE, MIN_TOLERANCE, ORTHONORMALITY_TOLERANCE,
};
use crate::body::Body;
use crate::boundary::{BoundaryConditions, Endpoint};
use crate::error::{Error, Result};
use crate::relaxation::{RelaxationOptions, MAX_MESH};
use crate::value::{format_exponential, format_number};
use nalgebra::{Matrix3, Vector3};

/// Errors on `end.rotation` when R(0)ᵀR(1) is within [`HALF_TURN_TOLERANCE`](crate::boundary::HALF_TURN_TOLERANCE) of a
/// half-turn, with the closed form's message.
pub(super) fn check_not_half_turn(boundary: &BoundaryConditions) -> Result<()> {
    boundary.relative_rotation_off_half_turn().map(|_| ())
}

pub(super) fn check_tolerance(tolerance: f64) -> Result<()> {
    if !tolerance.is_finite() {
        return Err(Error::invalid(
            "tolerance",
            format!("expected a finite number, got {}", format_number(tolerance)),
        ));
    }
    if tolerance < MIN_TOLERANCE {
        return Err(Error::invalid(
            "tolerance",
            format!(
                "must be at least {}, got {}",
                format_exponential(MIN_TOLERANCE),
                format_number(tolerance)
            ),
        ));
    }
    if tolerance > MAX_TOLERANCE {
        return Err(Error::invalid(
            "tolerance",
            format!(
                "must be at most {}, got {}",
                format_exponential(MAX_TOLERANCE),
                format_number(tolerance)
            ),
        ));
    }
    Ok(())
}

pub(super) fn check_range(field: &str, value: usize, min: usize, max: usize) -> Result<()> {
    if value < min {
        return Err(Error::invalid(
            field,
            format!("must be at least {min}, got {value}"),
        ));
    }
    if value > max {
        return Err(Error::invalid(
            field,
            format!("must be at most {max}, got {value}"),
        ));
    }
    Ok(())
}

pub(super) fn check_relaxation_options(options: &RelaxationOptions) -> Result<()> {
    if let Some(mesh) = options.mesh {
        check_range("mesh", mesh, 3, MAX_MESH)?;
    }
    check_tolerance(options.tolerance)?;
    check_range("maxIterations", options.max_iterations, 1, MAX_ITERATIONS)
}

pub(super) fn check_finite(field: &str, x: f64) -> Result<f64> {
    if !x.is_finite() {
        return Err(Error::invalid(
            field,
            format!("expected a finite number, got {}", format_number(x)),
        ));
    }
    if x.abs() > MAX_MAGNITUDE {
        return Err(Error::invalid(
            field,
            format!(
                "magnitude must be at most {}, got {}",
                format_exponential(MAX_MAGNITUDE),
                format_number(x)
            ),
        ));
    }
    Ok(x)
}

pub(super) fn check_vector(field: &str, v: &Vector3<f64>) -> Result<()> {
    for (i, &x) in v.iter().enumerate() {
        // The element's path is formatted only for its error.
        if !(x.is_finite() && x.abs() <= MAX_MAGNITUDE) {
            check_finite(&format!("{field}[{i}]"), x)?;
        }
    }
    Ok(())
}

pub(super) fn check_body(body: &Body) -> Result<()> {
    check_vector("body.inertia", &body.inertia())?;
    check_finite("body.mass", body.mass())?;
    Ok(())
}

/// Checks an endpoint given through the builder and replaces its rotation by the
/// nearest rotation matrix.
pub(super) fn checked_endpoint(name: &str, end: &Endpoint) -> Result<Endpoint> {
    let field = endpoint_path(name, "rotation");
    let r = end.rotation;
    for (i, &x) in r.iter().enumerate() {
        if !x.is_finite() {
            // Column-major storage: element i is at row i % 3, column i / 3.
            return Err(Error::invalid(
                field,
                format!(
                    "expected a finite rotation matrix, entry ({}, {}) is {}",
                    i % 3,
                    i / 3,
                    format_number(x)
                ),
            ));
        }
    }
    let deviation = (r.transpose() * r - Matrix3::identity()).abs().max();
    if deviation > ORTHONORMALITY_TOLERANCE || r.determinant() <= 0.0 {
        return Err(Error::invalid(
            field,
            format!(
                "not a rotation matrix: max |RᵀR − I| = {}, det R = {}",
                format_number(deviation),
                format_number(r.determinant())
            ),
        ));
    }
    check_vector(endpoint_path(name, "position"), &end.position)?;
    check_vector(
        endpoint_path(name, "angularVelocity"),
        &end.angular_velocity,
    )?;
    check_vector(endpoint_path(name, "velocity"), &end.velocity)?;
    Ok(Endpoint {
        rotation: nearest_rotation(&r),
        ..*end
    })
}

/// The orthogonal polar factor of a near-rotation R by Newton's iteration
/// R ← ½(R + R⁻ᵀ), quadratically convergent: a 1e-6 deviation is 1e-24 after two steps.
pub(super) fn nearest_rotation(r: &Matrix3<f64>) -> Matrix3<f64> {
    let mut r = *r;
    for _ in 0..3 {
        match r.try_inverse() {
            Some(inv) => r = (r + inv.transpose()) * 0.5,
            None => break, // unreachable: det R > 0 was checked
        }
    }
    r
}
