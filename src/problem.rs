//! The problem format: parsing and validation with field paths.
//!
//! A [`Problem`] is a validated request: which functional to minimize
//! ([`Kind`]), by which method ([`MethodChoice`]), for which [`Body`], between
//! which [`BoundaryConditions`], sampled at how many times, with which
//! [`RelaxationOptions`]. It is built either from the JSON problem format
//! ([`Problem::from_json`], [`Problem::from_value`]) or with the builder
//! ([`Problem::geodesic`], [`Problem::minimum_acceleration`], `with_*`).
//! Both paths run the same checks, so a `Problem` that exists can be solved
//! without computing anything from garbage. [`Problem::to_json`] writes a
//! problem back in the same format.
//!
//! # The problem format (JSON, camelCase)
//!
//! ```json
//! { "kind": "geodesic", "method": "relaxation",
//!   "body": { "inertia": [52, 4, 52], "mass": 12 },
//!   "start": { "rotation": [0, 0, 0], "position": [0, 0, 0] },
//!   "end":   { "quaternion": [0, 0, 0.7071067811865476, 0.7071067811865476],
//!              "position": [8, 10, 12] },
//!   "samples": 101 }
//! ```
//!
//! | field | required | meaning |
//! |---|---|---|
//! | `kind` | yes | `"geodesic"` (energy, eq. 11) or `"minimum-acceleration"` (eq. 19) |
//! | `method` | no, `"auto"` | `"auto"`, `"closed-form"`, `"projection"` or `"relaxation"` |
//! | `body` | yes | `{ "inertia": [Gxx, Gyy, Gzz], "mass": m }` or `{ "box": [a, b, c], "mass": m }` |
//! | `start`, `end` | yes | `rotation` (rotation vector σ, R = exp(σ̂)) **or** `quaternion` `[x, y, z, w]`; `position`; `angularVelocity` (body frame ω) and `velocity` (fixed frame ḋ) |
//! | `samples` | no, 101 | output times t_k = k/(samples − 1), an integer in 2..=[`MAX_SAMPLES`] |
//! | `mesh` | no, solver's choice | relaxation mesh points, an integer in 3..=[`MAX_MESH`] |
//! | `tolerance` | no, 1e-10 | relaxation Newton tolerance in [[`MIN_TOLERANCE`], [`MAX_TOLERANCE`]] |
//! | `maxIterations` | no, 50 | relaxation Newton iterations, an integer in 1..=[`MAX_ITERATIONS`] |
//! | `kinematics` | no, `"exact"` | `"exact"` eq. (7), or `"truncated-series"` eq. (25) to reproduce the paper |
//! | `branch` | no, the cheaper | `"short"` or `"long"`: the way round from R(0) to R(1), instead of the cheaper of the two (relaxation) or the short one (closed form, projection); see [`Problem::with_branch`] |
//!
//! Rules:
//! - Unknown fields are rejected at every level, and so are duplicate fields.
//! - An optional field given as `null` counts as absent (from JS, so does an `undefined` one);
//!   a required field given as `null` is a type error.
//! - Every number must be finite and at most [`MAX_MAGNITUDE`] in magnitude, which keeps
//!   every energy and every product in the solvers finite.
//! - A quaternion within [`QUATERNION_NORM_TOLERANCE`] of unit norm is normalised;
//!   any other norm, and the zero quaternion, is an error.
//! - `angularVelocity` and `velocity` are required for minimum-acceleration motions.
//!   Geodesics ignore them, but when present they are still validated: a malformed
//!   field signals a malformed request.
//! - `mesh`, `tolerance`, `maxIterations` and `kinematics` are used only when the
//!   relaxation runs (explicitly, or chosen by `auto`); they are validated always.
//! - A geodesic whose relative rotation R(0)ᵀR(1) is a half-turn (within
//!   [`HALF_TURN_TOLERANCE`] of π) has no unique solution when the body is isotropic
//!   (both turning directions cost the same), and the closed form and the projection
//!   (where M(½) is singular) cannot choose either: that is an error on `end.rotation`.
//!   The relaxation of an anisotropic body compares the candidates and takes the cheaper.
//! - `closed-form` applies to geodesics of isotropic bodies (G = αI) and of bodies with
//!   two equal principal moments; other requests for it are `Unsupported` on `method`,
//!   naming the method that applies. The relaxation and the projection apply to every
//!   body and kind.
//!
//! Every error is `field: reason`, the field a dotted path such as
//! `end.rotation` or `body.inertia[1]`:
//!
//! ```
//! use se3_motion::Problem;
//! let err = Problem::from_json(r#"{"kind": "geodesic",
//!     "body": {"inertia": [1, 1, 1], "mass": 1},
//!     "start": {"rotation": [0, 0, 0], "position": [0, 0, 0]},
//!     "end": {"rotation": [0, 0], "position": [1, 0, 0]}}"#).unwrap_err();
//! assert_eq!(err.to_string(), "end.rotation: expected 3 finite numbers, got an array of 2");
//! ```

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::closed_form::ClosedFormGeodesic;
use crate::error::{Error, Result};
use crate::motion::check_samples;
use crate::motion::{Branch, Kind, Method};
use crate::relaxation::{Kinematics, RelaxationOptions};
use crate::value::Value;
use std::str::FromStr;

mod fields;
mod serialize;
mod validation;

use fields::{choice, integer, missing, number, one_of, parse_body, parse_endpoint, Fields};
use validation::{
    check_body, check_not_half_turn, check_relaxation_options, check_tolerance, checked_endpoint,
};

/// Default number of output samples.
pub const DEFAULT_SAMPLES: usize = 101;
/// Largest accepted `samples`: 100,000 samples are 28.8 MB of output arrays
/// (36 numbers per sample), far more than any display or controller needs.
pub const MAX_SAMPLES: usize = 100_000;
/// Largest relaxation mesh accepted (the relaxation's own limit: memory grows as M·N²).
pub use crate::relaxation::MAX_MESH;
/// Largest accepted `maxIterations`.
pub const MAX_ITERATIONS: usize = 1_000;
/// Smallest accepted `tolerance`: below it the collocation residual is rounding noise.
pub const MIN_TOLERANCE: f64 = 1e-14;
/// Largest accepted `tolerance`: looser, Newton would stop on motions that are not solutions.
pub const MAX_TOLERANCE: f64 = 1e-3;
/// Largest accepted magnitude of any input number (rotation vectors, positions,
/// velocities, inertia, mass, box edges).
pub const MAX_MAGNITUDE: f64 = 1e15;
/// A quaternion whose norm is within this of 1 is normalised; otherwise rejected.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;
/// A relative rotation within this many radians of π counts as a half-turn
/// (the closed form's constant: both report the same error).
pub use crate::closed_form::HALF_TURN_TOLERANCE;
/// Largest accepted max |RᵀR − I| of a rotation matrix given to the builder; the
/// matrix is then replaced by the nearest rotation (polar decomposition).
pub const ORTHONORMALITY_TOLERANCE: f64 = 1e-6;

/// The method requested: a [`Method`], or `auto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MethodChoice {
    /// The closed form for geodesics with G = αI or two equal principal moments
    /// (with the exact kinematics; the truncated series (25) is the
    /// relaxation's), otherwise the relaxation (any body, both kinds). Where the
    /// relaxation does not converge (the motion leaves the exponential chart
    /// of (7)) and no branch is asked for, the cheapest feasible motion found:
    /// the other class's relaxation if it converged, or the projection
    /// ([`crate::Motion::method`] and `branch` say which).
    #[default]
    Auto,
    /// [`Method::ClosedForm`].
    ClosedForm,
    /// [`Method::Projection`].
    Projection,
    /// [`Method::Relaxation`].
    Relaxation,
}

impl MethodChoice {
    /// The name in the problem format: `auto`, `closed-form`, `projection`, `relaxation`.
    pub fn as_str(self) -> &'static str {
        match self {
            MethodChoice::Auto => "auto",
            MethodChoice::ClosedForm => "closed-form",
            MethodChoice::Projection => "projection",
            MethodChoice::Relaxation => "relaxation",
        }
    }
}

impl From<Method> for MethodChoice {
    fn from(method: Method) -> Self {
        match method {
            Method::ClosedForm => MethodChoice::ClosedForm,
            Method::Projection => MethodChoice::Projection,
            Method::Relaxation => MethodChoice::Relaxation,
        }
    }
}

impl std::fmt::Display for MethodChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Every key and enumerated value of the format, in the groups below; also the
/// npm crossing's vocabulary ([`crate::value::VOCABULARY`]).
pub(crate) const NAMES: [&str; 29] = [
    // The problem's fields.
    "kind",
    "method",
    "body",
    "start",
    "end",
    "samples",
    "mesh",
    "tolerance",
    "maxIterations",
    "kinematics",
    "branch",
    // The body's.
    "inertia",
    "box",
    "mass",
    // An end's.
    "rotation",
    "quaternion",
    "position",
    "angularVelocity",
    "velocity",
    // The values of kind, method and kinematics.
    "geodesic",
    "minimum-acceleration",
    "auto",
    "closed-form",
    "projection",
    "relaxation",
    "exact",
    "truncated-series",
    // The values of branch.
    "short",
    "long",
];

/// `NAMES[from..to]`, in a constant.
const fn names(from: usize, to: usize) -> &'static [&'static str] {
    NAMES.split_at(to).0.split_at(from).1
}

const TOP_FIELDS: &[&str] = names(0, 11);
const BODY_FIELDS: &[&str] = names(11, 14);
const END_FIELDS: &[&str] = names(14, 19);
/// [`NAMES`] in consecutive groups: the fields of the problem, of its body and
/// of an end, then the enumerated values (npm/encode.js reads a field's value
/// only inside the object it belongs to; tests/wasm_tape.rs checks the groups).
#[cfg(target_arch = "wasm32")]
pub(crate) const NAME_GROUPS: [&[&str]; 4] =
    [TOP_FIELDS, BODY_FIELDS, END_FIELDS, names(19, NAMES.len())];
const KINDS: &[&str] = names(19, 21);
const METHODS: &[&str] = names(21, 25);
const KINEMATICS: &[&str] = names(25, 27);
const BRANCHES: &[&str] = names(27, 29);

/// A validated problem: everything a solver needs, checked.
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// use se3_motion::{Body, BoundaryConditions, Endpoint, MethodChoice, Problem};
/// let boundary = BoundaryConditions {
///     start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
///     end: Endpoint::at_rest(se3_motion::so3::exp(&Vector3::new(0.0, 0.0, 1.0)), Vector3::x()),
/// };
/// let problem = Problem::geodesic(Body::from_inertia([52.0, 4.0, 52.0], 12.0)?, boundary)?
///     .with_method(MethodChoice::Projection)?
///     .with_samples(11)?;
/// assert_eq!(problem.samples(), 11);
/// # Ok::<(), se3_motion::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    kind: Kind,
    method: MethodChoice,
    body: Body,
    boundary: BoundaryConditions,
    samples: usize,
    relaxation: RelaxationOptions,
    branch: Option<Branch>,
}

impl Problem {
    /// A problem of `kind` with method `auto`, [`DEFAULT_SAMPLES`] samples and
    /// default relaxation options.
    ///
    /// Errors if a boundary number is not finite or exceeds [`MAX_MAGNITUDE`], if a
    /// rotation is not orthonormal with det +1 to [`ORTHONORMALITY_TOLERANCE`] (it is
    /// otherwise replaced by the nearest rotation), or if the geodesic is not unique.
    pub fn new(kind: Kind, body: Body, boundary: BoundaryConditions) -> Result<Problem> {
        check_body(&body)?;
        let boundary = BoundaryConditions {
            start: checked_endpoint("start", &boundary.start)?,
            end: checked_endpoint("end", &boundary.end)?,
        };
        let problem = Problem {
            kind,
            method: MethodChoice::Auto,
            body,
            boundary,
            samples: DEFAULT_SAMPLES,
            relaxation: RelaxationOptions::default(),
            branch: None,
        };
        problem.check_method()?;
        Ok(problem)
    }

    /// The minimum-energy motion (11), [`Problem::new`] with [`Kind::Geodesic`].
    pub fn geodesic(body: Body, boundary: BoundaryConditions) -> Result<Problem> {
        Problem::new(Kind::Geodesic, body, boundary)
    }

    /// The minimum-acceleration motion (19), [`Problem::new`] with
    /// [`Kind::MinimumAcceleration`]; the boundary velocities are used.
    pub fn minimum_acceleration(body: Body, boundary: BoundaryConditions) -> Result<Problem> {
        Problem::new(Kind::MinimumAcceleration, body, boundary)
    }

    /// The same problem solved by `method`. Errors (`Unsupported`, field `method`)
    /// when the method does not apply, or (field `end.rotation`) at a half-turn.
    pub fn with_method(self, method: MethodChoice) -> Result<Problem> {
        let problem = Problem { method, ..self };
        problem.check_method()?;
        Ok(problem)
    }

    /// The same problem sampled at `samples` times; 2 ≤ samples ≤ [`MAX_SAMPLES`].
    pub fn with_samples(self, samples: usize) -> Result<Problem> {
        check_samples(samples)?;
        Ok(Problem { samples, ..self })
    }

    /// The same problem with the way round fixed: `Some(branch)` solves that
    /// homotopy class only (π₁(SO(3)) = ℤ₂: short, or long, the other way
    /// round), `None` (the default) takes the cheaper class (relaxation, and the
    /// closed forms: for G = αI the short way is never dearer) or the short one
    /// (projection). The relaxation and the closed form turn the long way:
    /// `Unsupported` on field `branch` for the projection. When solved, also
    /// `InvalidInput` on `branch` where there is no long way to solve:
    /// coinciding end rotations (within 1e-6 rad) with nothing spinning at the
    /// ends (the cheapest full turns are then many), and the truncated series
    /// (25).
    pub fn with_branch(self, branch: Option<Branch>) -> Result<Problem> {
        let problem = Problem { branch, ..self };
        problem.check_method()?;
        Ok(problem)
    }

    /// The same problem with these relaxation options (see the module docs for the ranges).
    pub fn with_relaxation_options(self, options: RelaxationOptions) -> Result<Problem> {
        check_relaxation_options(&options)?;
        Ok(Problem {
            relaxation: options,
            ..self
        })
    }

    /// Parses and validates the JSON problem format. A syntax error is
    /// reported on field `problem` with its line and column.
    pub fn from_json(json: &str) -> Result<Problem> {
        let value: Value = serde_json::from_str(json)
            .map_err(|e| Error::invalid("problem", format!("invalid JSON: {e}")))?;
        Problem::from_value(&value)
    }

    /// Validates a problem given as a [`Value`] tree (from JSON or from a JS object).
    pub fn from_value(value: &Value) -> Result<Problem> {
        let top = Fields::new("", "problem", value, TOP_FIELDS)?;

        let kind = match top.required("kind") {
            None => return Err(missing("kind", &one_of(KINDS))),
            Some(v) => match choice("kind", v, KINDS)? {
                0 => Kind::Geodesic,
                _ => Kind::MinimumAcceleration,
            },
        };
        let method = match top.get("method") {
            None => MethodChoice::Auto,
            Some(v) => match choice("method", v, METHODS)? {
                0 => MethodChoice::Auto,
                1 => MethodChoice::ClosedForm,
                2 => MethodChoice::Projection,
                _ => MethodChoice::Relaxation,
            },
        };
        let body = match top.required("body") {
            None => {
                return Err(missing(
                    "body",
                    "an object {\"inertia\": [Gxx, Gyy, Gzz], \"mass\": m} or {\"box\": [a, b, c], \"mass\": m}",
                ))
            }
            Some(v) => parse_body(v)?,
        };
        let start = parse_endpoint("start", top.required("start"), kind)?;
        let end = parse_endpoint("end", top.required("end"), kind)?;
        let samples = match top.get("samples") {
            None => DEFAULT_SAMPLES,
            Some(v) => integer("samples", v, 2, MAX_SAMPLES)?,
        };
        let defaults = RelaxationOptions::default();
        let relaxation = RelaxationOptions {
            mesh: match top.get("mesh") {
                None => None,
                Some(v) => Some(integer("mesh", v, 3, MAX_MESH)?),
            },
            tolerance: match top.get("tolerance") {
                None => defaults.tolerance,
                Some(v) => {
                    let tolerance = number("tolerance", v)?;
                    check_tolerance(tolerance)?;
                    tolerance
                }
            },
            max_iterations: match top.get("maxIterations") {
                None => defaults.max_iterations,
                Some(v) => integer("maxIterations", v, 1, MAX_ITERATIONS)?,
            },
            kinematics: match top.get("kinematics") {
                None => defaults.kinematics,
                Some(v) => match choice("kinematics", v, KINEMATICS)? {
                    0 => Kinematics::Exact,
                    _ => Kinematics::TruncatedSeries,
                },
            },
        };

        let branch = match top.get("branch") {
            None => None,
            Some(v) => Some(match choice("branch", v, BRANCHES)? {
                0 => Branch::Short,
                _ => Branch::Long,
            }),
        };

        let problem = Problem {
            kind,
            method,
            body,
            boundary: BoundaryConditions { start, end },
            samples,
            relaxation,
            branch,
        };
        problem.check_method()?;
        Ok(problem)
    }

    /// The functional to minimize.
    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// The method requested (possibly `auto`); see [`Problem::resolved_method`].
    pub fn method(&self) -> MethodChoice {
        self.method
    }

    /// The method that will run: `auto` resolved as documented on [`MethodChoice::Auto`].
    pub fn resolved_method(&self) -> Method {
        match self.method {
            MethodChoice::ClosedForm => Method::ClosedForm,
            MethodChoice::Projection => Method::Projection,
            MethodChoice::Relaxation => Method::Relaxation,
            MethodChoice::Auto => match (self.kind, self.body.is_isotropic()) {
                (Kind::Geodesic, true) => Method::ClosedForm,
                // The paper's truncated series asks for its relaxation, as before the
                // closed form of two equal moments existed.
                (Kind::Geodesic, false)
                    if self.body.symmetry_axis().is_some()
                        && self.relaxation.kinematics == Kinematics::Exact =>
                {
                    Method::ClosedForm
                }
                (Kind::Geodesic, false) | (Kind::MinimumAcceleration, _) => Method::Relaxation,
            },
        }
    }

    /// The body (inertia and mass).
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// Both ends. Rotations are orthonormal; quaternions have been normalised.
    pub fn boundary(&self) -> &BoundaryConditions {
        &self.boundary
    }

    /// The number of output samples.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Options of the relaxation (used only when the relaxation runs).
    pub fn relaxation_options(&self) -> &RelaxationOptions {
        &self.relaxation
    }

    /// The way round asked for, if any (see [`Problem::with_branch`]).
    pub fn branch(&self) -> Option<Branch> {
        self.branch
    }

    /// The checks that involve several fields: method applicability and half-turns.
    fn check_method(&self) -> Result<()> {
        let method = self.resolved_method();
        let isotropic = self.body.is_isotropic();
        match (method, self.kind) {
            (Method::ClosedForm, Kind::MinimumAcceleration) => {
                return Err(Error::unsupported(
                    "method",
                    "the closed form (15)-(18) exists for geodesics only; \
                     use \"relaxation\" or \"projection\"",
                ))
            }
            (Method::ClosedForm, Kind::Geodesic) if self.body.symmetry_axis().is_none() => {
                // The closed form's own checks (G = αI, half-turn): one logarithm,
                // and the same messages as when it runs.
                ClosedFormGeodesic::new(&self.body, &self.boundary)?;
            }
            _ => {}
        }
        if self.kind == Kind::Geodesic && isotropic {
            check_not_half_turn(&self.boundary)?;
        }
        if method == Method::Projection {
            self.boundary.check_projectable(self.kind)?;
        }
        // Where there is no long way at all (coinciding end rotations, the
        // truncated series) the relaxation says so, on `branch`, when it runs.
        if self.branch == Some(Branch::Long) && method == Method::Projection {
            return Err(Error::unsupported(
                "branch",
                "only the relaxation and the closed form turn the long way round",
            ));
        }
        Ok(())
    }
}

impl FromStr for Problem {
    type Err = Error;

    /// [`Problem::from_json`].
    fn from_str(json: &str) -> Result<Problem> {
        Problem::from_json(json)
    }
}

#[cfg(test)]
mod tests {
    use super::fields::{edit_distance, suggestion};
    use super::validation::nearest_rotation;
    use super::*;
    use crate::boundary::Endpoint;
    use crate::so3;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn edit_distance_and_suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("MaxIterations", "maxiterations"), 0);
        assert_eq!(edit_distance("maß", "mass"), 2);
        assert_eq!(
            suggestion("angularVelocty", END_FIELDS),
            Some("angularVelocity")
        );
        assert_eq!(
            suggestion("max_iterations", TOP_FIELDS),
            Some("maxIterations")
        );
        assert_eq!(
            suggestion("maxiterations", TOP_FIELDS),
            Some("maxIterations")
        );
        assert_eq!(suggestion("zzz", TOP_FIELDS), None);
    }

    #[test]
    fn nearest_rotation_polishes_a_perturbed_matrix() {
        let r = so3::exp(&Vector3::new(0.3, -0.4, 1.1));
        let perturbed = r + Matrix3::from_fn(|i, j| 1e-7 * ((i * 3 + j) as f64 - 4.0));
        let polished = nearest_rotation(&perturbed);
        let deviation = (polished.transpose() * polished - Matrix3::identity())
            .abs()
            .max();
        assert!(deviation < 1e-15, "deviation {deviation}");
        assert!((polished - r).abs().max() < 1e-6);
    }

    #[test]
    fn to_json_reads_back_as_the_same_problem() {
        let json = r#"{"kind": "minimum-acceleration", "method": "projection",
            "body": {"box": [0.4, 0.2, 0.1], "mass": 2},
            "start": {"quaternion": [0, 0, 0.6, 0.8], "position": [1, 2, 3],
                      "angularVelocity": [0.1, 0.2, 0.3], "velocity": [1, 0, 0]},
            "end": {"rotation": [3.0, -0.5, 0.25], "position": [0, 0, 1],
                    "angularVelocity": [0, 0, 1], "velocity": [0, 1, 0]},
            "samples": 7, "mesh": 30, "tolerance": 1e-9, "maxIterations": 20,
            "kinematics": "truncated-series"}"#;
        let p = Problem::from_json(json).expect("valid");
        let q = Problem::from_json(&p.to_json()).expect("reads back");
        assert_eq!(
            (q.kind, q.method, q.body, q.samples, q.relaxation),
            (p.kind, p.method, p.body, p.samples, p.relaxation)
        );
        for (a, b) in [
            (&p.boundary.start, &q.boundary.start),
            (&p.boundary.end, &q.boundary.end),
        ] {
            assert!((a.rotation - b.rotation).abs().max() < 1e-15);
            assert_eq!(
                (a.position, a.angular_velocity, a.velocity),
                (b.position, b.angular_velocity, b.velocity)
            );
        }
    }

    #[test]
    fn auto_resolution() {
        let boundary = BoundaryConditions {
            start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
            end: Endpoint::at_rest(so3::exp(&Vector3::new(0.0, 1.0, 0.0)), Vector3::x()),
        };
        let cube = Body::from_inertia([4.0, 4.0, 4.0], 12.0).expect("valid body");
        let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0).expect("valid body");
        let brick = Body::from_inertia([3.0, 4.0, 5.0], 12.0).expect("valid body");
        let resolved = |kind, body| {
            Problem::new(kind, body, boundary)
                .expect("valid problem")
                .resolved_method()
        };
        assert_eq!(resolved(Kind::Geodesic, cube), Method::ClosedForm);
        // Two equal moments: the regular precession, a closed form too.
        assert_eq!(resolved(Kind::Geodesic, slab), Method::ClosedForm);
        assert_eq!(resolved(Kind::Geodesic, brick), Method::Relaxation);
        assert_eq!(
            resolved(Kind::MinimumAcceleration, cube),
            Method::Relaxation
        );
        // Any G: the relaxation (the projection where it costs less, when solved).
        assert_eq!(
            resolved(Kind::MinimumAcceleration, slab),
            Method::Relaxation
        );
    }
}
