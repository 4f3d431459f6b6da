//! # se3-motion
//!
//! Energy-optimal rigid-body motions on SE(3) after Belta & Kumar, *On the
//! Computation of Rigid Body Motion*. Equation numbers refer to that paper.
//!
//! Given a start and an end pose (and, for minimum-acceleration motions, the
//! body's velocity at each end), the crate computes the motion A(t) ∈ SE(3),
//! t ∈ [0, 1], that minimizes the kinetic energy (11) (a **geodesic**) or the
//! covariant acceleration (19) (a **minimum-acceleration** motion) under the
//! left-invariant metric (8) of a body with inertia G and mass m.
//!
//! Three methods:
//! - [`closed_form`]: the geodesic when G = αI, eqs. (15)–(18), and beyond the
//!   paper, when two principal moments are equal (the regular precession,
//!   [`closed_form::AxisymmetricGeodesic`]);
//! - [`relaxation`]: the Euler–Lagrange boundary-value problem (12)/(20) with the
//!   exact kinematics (7), solved by fourth-order collocation and Newton (section 4.1);
//! - [`projection`]: the optimal curve in GA(3) projected onto SE(3) (section 4.2).
//!
//! [`solve`] runs the method a [`Problem`] asks for ([`MethodChoice::Auto`] by
//! default) and samples it into a [`Motion`]; [`solve_poses_into`] writes the
//! poses only, allocating nothing per sample. Every fallible function returns
//! [`Result`] with a typed [`Error`] that names the offending field.
//!
//! ```
//! use nalgebra::Vector3;
//! use se3_motion::{so3, solve, Body, BoundaryConditions, Endpoint, Method, Problem};
//!
//! // The paper's slab, G = diag(52, 4, 52), m = 12, from rest to rest.
//! let body = Body::from_inertia([52.0, 4.0, 52.0], 12.0)?;
//! let end_rotation = so3::exp(&Vector3::new(0.3, -0.2, 1.1));
//! let boundary = BoundaryConditions {
//!     start: Endpoint::at_rest(so3::exp(&Vector3::zeros()), Vector3::zeros()),
//!     end: Endpoint::at_rest(end_rotation, Vector3::new(1.0, 2.0, 3.0)),
//! };
//! let motion = solve(&Problem::geodesic(body, boundary)?.with_samples(11)?)?;
//! assert_eq!(motion.method, Method::ClosedForm); // two equal moments: a precession
//! // Column-major 4×4 poses, 16 numbers per sample; the last one is the end pose.
//! let last = &motion.poses[16 * 10..];
//! assert!((last[12] - 1.0).abs() < 1e-12 && (last[14] - 3.0).abs() < 1e-12);
//! assert!((last[0] - end_rotation[(0, 0)]).abs() < 1e-12);
//! # Ok::<(), se3_motion::Error>(())
//! ```

#![warn(missing_docs)]

pub mod body;
pub mod boundary;
pub mod closed_form;
pub mod error;
pub mod exponential_coordinates;
pub mod functionals;
mod golden_section;
pub mod motion;
pub mod paper;
pub mod problem;
pub mod projection;
pub mod relaxation;
pub mod so3;
mod solve;
#[cfg(test)]
mod test_random;
pub(crate) mod trig;
pub mod value;

#[cfg(target_arch = "wasm32")]
#[doc(hidden)]
pub mod wasm;

pub use body::Body;
pub use boundary::{BoundaryConditions, Endpoint};
pub use error::{Error, Result};
pub use motion::{Branch, Kind, Method, Motion, MotionSummary, State, Trajectory};
pub use problem::{MethodChoice, Problem};
pub use relaxation::{Kinematics, RelaxationOptions};
pub use solve::{solve, solve_poses_into};
pub use value::Value;
