//! [`Problem::to_json`]: a problem written back in the problem format.

use super::*; // GLOB

use super::{Problem, KINEMATICS};
use crate::boundary::Endpoint;
use crate::relaxation::Kinematics;
use crate::so3;

impl Problem {
    /// The problem in the problem format, compact JSON. Rotations are written as
    /// principal rotation vectors (so3::log), a box body as its inertia, and
    /// every field explicitly, so that [`Problem::from_json`] reads back the same
    /// problem (rotations to rounding, ~1e-16).
    pub fn to_json(&self) -> String {
        // Serializing numbers and strings into a String cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }
}

#[derive(serde::Serialize)]
#[serde(rename_all = "camelCase")]
struct EndpointJson {
    rotation: [f64; 3],
    position: [f64; 3],
    angular_velocity: [f64; 3],
    velocity: [f64; 3],
}

impl From<&Endpoint> for EndpointJson {
    fn from(e: &Endpoint) -> Self {
        EndpointJson {
            rotation: so3::log(&e.rotation).into(),
            position: e.position.into(),
            angular_velocity: e.angular_velocity.into(),
            velocity: e.velocity.into(),
        }
    }
}

#[derive(serde::Serialize)]
struct BodyJson {
    inertia: [f64; 3],
    mass: f64,
}

#[derive(serde::Serialize)]
#[serde(rename_all = "camelCase")]
struct ProblemJson {
    kind: &'static str,
    method: &'static str,
    body: BodyJson,
    start: EndpointJson,
    end: EndpointJson,
    samples: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    mesh: Option<usize>,
    tolerance: f64,
    max_iterations: usize,
    kinematics: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    branch: Option<&'static str>,
}

impl serde::Serialize for Problem {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ProblemJson {
            kind: self.kind.as_str(),
            method: self.method.as_str(),
            body: BodyJson {
                inertia: self.body.inertia().into(),
                mass: self.body.mass(),
            },
            start: (&self.boundary.start).into(),
            end: (&self.boundary.end).into(),
            samples: self.samples,
            mesh: self.relaxation.mesh,
            tolerance: self.relaxation.tolerance,
            max_iterations: self.relaxation.max_iterations,
            kinematics: match self.relaxation.kinematics {
                Kinematics::Exact => KINEMATICS[0],
                Kinematics::TruncatedSeries => KINEMATICS[1],
            },
            branch: self.branch.map(|b| b.as_str()),
        }
        .serialize(serializer)
    }
}
