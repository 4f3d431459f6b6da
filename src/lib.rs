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
//! - [`closed_form`]: the geodesic when G = αI, eqs. (15)–(18);
//! - [`relaxation`]: the Euler–Lagrange boundary-value problem (12)/(20) with the
//!   exact kinematics (7), solved by fourth-order collocation and Newton (section 4.1);
//! - [`projection`]: the optimal curve in GA(3) projected onto SE(3) (section 4.2).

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
