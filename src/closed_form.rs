//! Closed-form geodesic for G = αI, eqs. (15)–(18).
//!
//! With a bi-invariant rotational metric the geodesics of SO(3) are the
//! one-parameter subgroups, so R(t) = R(0) exp(t ω̂₀) with ω̂₀ = log(R(0)ᵀR(1))
//! (16), (18), and d(t) is linear (17). The body angular velocity ω₀ is constant.
//!
//! ```
//! use nalgebra::Vector3;
//! use se3_motion::closed_form::ClosedFormGeodesic;
//! use se3_motion::motion::Trajectory;
//! use se3_motion::{so3, Body, BoundaryConditions, Endpoint};
//!
//! let body = Body::from_inertia([4.0, 4.0, 4.0], 12.0)?; // the paper's cube, G = 4I
//! let (r0, r1) = (so3::exp(&Vector3::new(0.1, 0.2, 0.3)), so3::exp(&Vector3::new(1.0, -0.5, 0.8)));
//! let boundary = BoundaryConditions {
//!     start: Endpoint::at_rest(r0, Vector3::zeros()),
//!     end: Endpoint::at_rest(r1, Vector3::new(8.0, 10.0, 12.0)),
//! };
//! let mut geodesic = ClosedFormGeodesic::new(&body, &boundary)?;
//! // It reaches R(1) with constant ω, so E (11) is ωᵀGω + m‖d(1) − d(0)‖².
//! assert!(so3::angle_between(&geodesic.state(1.0).rotation, &r1) < 1e-14);
//! let w = geodesic.angular_velocity();
//! assert!((geodesic.state(0.4).angular_velocity - w).norm() < 1e-14);
//! let expected = 4.0 * w.norm_squared() + 12.0 * (8.0f64 * 8.0 + 10.0 * 10.0 + 12.0 * 12.0);
//! assert!((geodesic.energy() - expected).abs() < 1e-12 * expected);
//! # Ok::<(), se3_motion::Error>(())
//! ```

use crate::body::Body;
use crate::boundary::BoundaryConditions;
pub use crate::boundary::HALF_TURN_TOLERANCE;
use crate::error::{Error, Result};
use crate::motion::{uniform_time, Branch, State, Trajectory};
use crate::so3;
use crate::value::Plain;
use nalgebra::{Matrix3, Vector3};

mod axisymmetric;
pub use axisymmetric::AxisymmetricGeodesic;

/// End rotations closer than this (rad) coincide for the long way round: its
/// cheapest full turns are then many (about every axis for G = αI, about a
/// circle of axes or both ways about the symmetry axis for two equal moments),
/// and a closed form cannot choose one. The relaxation's threshold too.
pub(crate) const COINCIDING_ENDS: f64 = 1e-6;

/// `InvalidInput` on `branch`: the long way round between coinciding end rotations.
pub(crate) fn coinciding_ends() -> Error {
    Error::invalid(
        "branch",
        "no long way round: the end rotations coincide (within 1e-6 rad), and the cheapest \
         full turns are many, with none to choose",
    )
}

/// The geodesic R(t) = R(0) exp(t ω̂₀), d(t) = d(0) + t (d(1) − d(0)), eqs. (15)–(18).
#[derive(Debug, Clone)]
pub struct ClosedFormGeodesic {
    start_rotation: Matrix3<f64>,
    start_position: Vector3<f64>,
    /// ω₀ of (18): the principal logarithm, ‖ω₀‖ < π, or on the long way round
    /// the other one-parameter subgroup's, (θ − 2π)n.
    omega: Vector3<f64>,
    branch: Branch,
    /// d(1) − d(0), the constant ḋ.
    displacement: Vector3<f64>,
    inertia: Vector3<f64>,
    mass: f64,
}

impl ClosedFormGeodesic {
    /// The geodesic of an isotropic body (G = αI).
    ///
    /// Errors: `Unsupported` (field `method`) when G ≠ αI (for two equal
    /// moments see [`AxisymmetricGeodesic`]); `InvalidInput`
    /// (field `end.rotation`) when R(0)ᵀR(1) is a half-turn, where the
    /// geodesic is not unique.
    pub fn new(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        if !body.is_isotropic() {
            let g = body.inertia();
            return Err(Error::unsupported(
                "method",
                format!(
                    "the closed form needs an isotropic inertia G = αI (15)-(18) or two equal \
                     principal moments, got [{}, {}, {}]; use the relaxation (exact) or the \
                     projection (approximate)",
                    Plain(g.x),
                    Plain(g.y),
                    Plain(g.z)
                ),
            ));
        }
        Self::bi_invariant(body, boundary)
    }

    /// The geodesic of an isotropic body on the given way round: the long one
    /// is the other one-parameter subgroup, R(t) = R(0) exp(t(θ − 2π)n̂) for
    /// R(0)ᵀR(1) = exp(θn̂), with the energy (2π − θ)²α + m‖Δd‖².
    ///
    /// Errors: those of [`ClosedFormGeodesic::new`], and `InvalidInput` on
    /// `branch` for the long way between end rotations that coincide (within
    /// 1e-6 rad): every full turn is then one, and none is the cheapest.
    pub fn on_branch(body: &Body, boundary: &BoundaryConditions, branch: Branch) -> Result<Self> {
        let mut geodesic = Self::new(body, boundary)?;
        if branch == Branch::Long {
            let theta = geodesic.omega.norm();
            if theta < COINCIDING_ENDS {
                return Err(coinciding_ends());
            }
            geodesic.omega *= (theta - 2.0 * std::f64::consts::PI) / theta;
            geodesic.branch = Branch::Long;
        }
        Ok(geodesic)
    }

    /// The same bi-invariant interpolant for any body. For G ≠ αI it is not a
    /// geodesic of metric (8); its energy is still evaluated under the body's metric.
    pub fn bi_invariant(body: &Body, boundary: &BoundaryConditions) -> Result<Self> {
        boundary.validate(true)?;
        let relative = boundary.relative_rotation_off_half_turn()?;
        Ok(ClosedFormGeodesic {
            start_rotation: boundary.start.rotation,
            start_position: boundary.start.position,
            omega: so3::log(&relative),
            branch: Branch::Short,
            displacement: boundary.end.position - boundary.start.position,
            inertia: body.inertia(),
            mass: body.mass(),
        })
    }

    /// ω₀ of eq. (18), constant along the motion.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.omega
    }

    /// ḋ = d(1) − d(0), constant along the motion.
    pub fn velocity(&self) -> Vector3<f64> {
        self.displacement
    }

    /// The way round: short (‖ω₀‖ < π) unless made by [`ClosedFormGeodesic::on_branch`].
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// E, eq. (11), exactly: ω₀ᵀGω₀ + m‖d(1) − d(0)‖².
    pub fn energy(&self) -> f64 {
        self.omega.component_mul(&self.inertia).dot(&self.omega)
            + self.mass * self.displacement.norm_squared()
    }
}

/// Samples from one exact R(0)exp(t ω̂₀) to the next in
/// [`ClosedFormGeodesic::sample_uniform`]; in between, each rotation is the
/// previous one times exp(h ω̂₀), whose rounding adds at most a few ε per step.
const EXACT_EVERY: usize = 16;

impl ClosedFormGeodesic {
    /// R(t) = R(0) exp(t ω̂₀), eq. (16), evaluated exactly.
    fn rotation_at(&self, t: f64) -> Matrix3<f64> {
        self.start_rotation * so3::exp(&(self.omega * t))
    }

    fn state_with(&self, t: f64, rotation: Matrix3<f64>) -> State {
        State {
            rotation,
            angular_velocity: self.omega,
            position: self.start_position + self.displacement * t,
            velocity: self.displacement,
        }
    }
}

impl Trajectory for ClosedFormGeodesic {
    fn state(&mut self, t: f64) -> State {
        self.state_with(t, self.rotation_at(t))
    }

    /// R(t_(k+1)) = R(t_k) exp(h ω̂₀), h = 1/(samples − 1): a one-parameter
    /// subgroup, so one matrix product per sample instead of sin, cos and a
    /// product, and exactly [`Trajectory::state`] at every `EXACT_EVERY`-th sample
    /// and the last.
    fn sample_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        if samples < 2 {
            return;
        }
        let last = samples - 1;
        let step = so3::exp(&(self.omega / last as f64));
        let mut rotation = self.start_rotation;
        for k in 0..samples {
            let t = uniform_time(k, last);
            rotation = if k % EXACT_EVERY == 0 || k == last {
                self.rotation_at(t)
            } else {
                rotation * step
            };
            visit(k, t, &self.state_with(t, rotation));
        }
    }
}
