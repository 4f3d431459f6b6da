//! The result format: a [`Motion`] as camelCase JSON with flat arrays.
//!
//! ```json
//! { "kind": "geodesic", "method": "relaxation", "energy": 1234.5, "iterations": 4,
//!   "residual": 1e-12, "mesh": 40, "branch": "short", "samples": 101,
//!   "times": [..], "poses": [..], "positions": [..], "quaternions": [..],
//!   "rotationVectors": [..], "angularVelocities": [..], "velocities": [..] }
//! ```
//!
//! `samples` is the length of `times` (as in the JS result). `mesh` and `branch` appear when the method reports them (relaxation; the
//! closed form reports its branch), `singularityMargin` for the projection.

use super::{Motion, MotionSummary};
use serde::ser::{Serialize, Serializer};

/// The scalar fields, shared by both results.
#[derive(serde::Serialize)]
#[serde(rename_all = "camelCase")]
struct SummaryJson {
    kind: &'static str,
    method: &'static str,
    energy: f64,
    iterations: usize,
    residual: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    mesh: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    branch: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    singularity_margin: Option<f64>,
}

impl From<&MotionSummary> for SummaryJson {
    fn from(summary: &MotionSummary) -> Self {
        SummaryJson {
            kind: summary.kind.as_str(),
            method: summary.method.as_str(),
            energy: summary.energy,
            iterations: summary.iterations,
            residual: summary.residual,
            mesh: summary.mesh,
            branch: summary.branch.map(|b| b.as_str()),
            singularity_margin: summary.singularity_margin,
        }
    }
}

#[derive(serde::Serialize)]
#[serde(rename_all = "camelCase")]
struct MotionJson<'a> {
    #[serde(flatten)]
    summary: SummaryJson,
    samples: usize,
    times: &'a [f64],
    poses: &'a [f64],
    positions: &'a [f64],
    quaternions: &'a [f64],
    rotation_vectors: &'a [f64],
    angular_velocities: &'a [f64],
    velocities: &'a [f64],
}

impl Serialize for Motion {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        MotionJson {
            summary: SummaryJson::from(&self.summary()),
            samples: self.times.len(),
            times: &self.times,
            poses: &self.poses,
            positions: &self.positions,
            quaternions: &self.quaternions,
            rotation_vectors: &self.rotation_vectors,
            angular_velocities: &self.angular_velocities,
            velocities: &self.velocities,
        }
        .serialize(serializer)
    }
}

impl Serialize for MotionSummary {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SummaryJson::from(self).serialize(serializer)
    }
}

impl Motion {
    /// The result format as a compact JSON string.
    pub fn to_json(&self) -> String {
        // Serializing numbers, strings and arrays into a String cannot fail;
        // the fallback only avoids a panic path.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Streams the result format to `writer` (compact, or indented when `pretty`).
    pub fn write_json<W: std::io::Write>(&self, writer: W, pretty: bool) -> std::io::Result<()> {
        let result = if pretty {
            serde_json::to_writer_pretty(writer, self)
        } else {
            serde_json::to_writer(writer, self)
        };
        result.map_err(std::io::Error::from)
    }
}
