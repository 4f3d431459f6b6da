//! A solved motion A(t) ∈ SE(3), delivered at `samples` output times.
//!
//! Solvers produce a [`Trajectory`]; [`Motion::sample`] evaluates it at
//! t_k = k/(samples − 1) and lays the results out as flat arrays with fixed
//! strides (the layout the JS API hands out as `Float64Array`s).

use nalgebra::{Matrix3, Vector3};

mod json;
mod sampling;

pub(crate) use sampling::check_samples;
pub use sampling::sample_poses_into;
pub(crate) use sampling::{write_poses_into, PoseWriter};

/// Which functional the motion minimizes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Minimum kinetic energy, eq. (11); satisfies (12) and (13).
    Geodesic,
    /// Minimum covariant acceleration, eq. (19); satisfies (20) and (21) when G = αI.
    MinimumAcceleration,
}

impl Kind {
    /// The name in the problem format: `geodesic` or `minimum-acceleration`.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Geodesic => "geodesic",
            Kind::MinimumAcceleration => "minimum-acceleration",
        }
    }
}

/// The method that produced a motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Eqs. (15)–(18), geodesics with G = αI only.
    ClosedForm,
    /// Section 4.2: optimal curve in GA(3) projected onto SE(3).
    Projection,
    /// Section 4.1: the Euler–Lagrange boundary-value problem solved by collocation and Newton.
    Relaxation,
}

impl Method {
    /// The name in the problem format: `closed-form`, `projection` or `relaxation`.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::ClosedForm => "closed-form",
            Method::Projection => "projection",
            Method::Relaxation => "relaxation",
        }
    }
}

/// Which branch of the rotation logarithm the motion follows from R(0) to R(1),
/// i.e. which of the two homotopy classes of paths in SO(3) it lies in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// The rotation turns through θ = ‖log(R(0)ᵀR(1))‖ ≤ π about its axis
    /// (the class of paths homotopic to that turn).
    Short,
    /// The rotation turns the other way round, through 2π − θ (the other
    /// class; for minimum acceleration the relaxation also considers turning on
    /// through θ + 2π, which is in this class too).
    Long,
}

impl Branch {
    /// The name in the result format: `short` or `long`.
    pub fn as_str(self) -> &'static str {
        match self {
            Branch::Short => "short",
            Branch::Long => "long",
        }
    }
}

macro_rules! display_as_str {
    ($($t:ty),*) => {$(
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    )*};
}
display_as_str!(Kind, Method, Branch);

/// The state of the body at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// R(t), orthonormal with det +1.
    pub rotation: Matrix3<f64>,
    /// ω(t) in the body frame, ω̂ = RᵀṘ.
    pub angular_velocity: Vector3<f64>,
    /// d(t) in the fixed frame.
    pub position: Vector3<f64>,
    /// ḋ(t) in the fixed frame.
    pub velocity: Vector3<f64>,
}

/// A continuous motion on t ∈ [0, 1] that can be evaluated at any time.
pub trait Trajectory {
    /// The state at time `t` ∈ [0, 1].
    ///
    /// The sampler calls this with non-decreasing `t`, so an implementation may
    /// keep a warm start from the previous call (the projection does).
    fn state(&mut self, t: f64) -> State;

    /// Calls `visit(k, t_k, state)` once for each t_k = k/(samples − 1),
    /// k = 0..samples, in an order of the implementation's choosing; nothing
    /// if `samples` < 2. The default visits in increasing k through
    /// [`Trajectory::state`]; the projection runs two sweeps, from each end.
    ///
    /// The visitor is a trait object so that each implementation is compiled
    /// once, not once per caller (it keeps the .wasm small; the call is cheap
    /// next to a pose).
    fn sample_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        if samples < 2 {
            return;
        }
        let last = samples - 1;
        for k in 0..samples {
            let t = uniform_time(k, last);
            visit(k, t, &self.state(t));
        }
    }

    /// As [`Trajectory::sample_uniform`], for callers that use only each
    /// state's rotation and position: ω and ḋ may then be approximations,
    /// or zero.
    fn sample_poses_uniform(&mut self, samples: usize, visit: &mut dyn FnMut(usize, f64, &State)) {
        self.sample_uniform(samples, visit);
    }
}

/// t_k = k/last: exactly 0 at k = 0 and exactly 1 at k = last (x/x rounds to
/// 1 in IEEE arithmetic), and increasing in k.
#[inline]
pub(crate) fn uniform_time(k: usize, last: usize) -> f64 {
    k as f64 / last as f64
}

/// A solved motion, sampled at `times`.
///
/// Every per-sample array is flat, sample-major, with the stride given in its
/// doc: sample k of `poses` is `poses[16 * k..16 * k + 16]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// The functional minimized.
    pub kind: Kind,
    /// The method actually used (never `auto`).
    pub method: Method,
    /// t_k = k/(samples − 1); stride 1.
    pub times: Vec<f64>,
    /// Homogeneous 4×4 pose A(t_k), column-major; stride 16
    /// (three.js `Matrix4.fromArray(poses, 16 * k)`).
    pub poses: Vec<f64>,
    /// d(t_k); stride 3.
    pub positions: Vec<f64>,
    /// R(t_k) as a unit quaternion [x, y, z, w] with w ≥ 0 at k = 0 and sign
    /// continuity along the motion; stride 4.
    pub quaternions: Vec<f64>,
    /// Exponential coordinates σ(t_k) of R(t_k), continuous along the motion; stride 3.
    pub rotation_vectors: Vec<f64>,
    /// ω(t_k), body frame; stride 3.
    pub angular_velocities: Vec<f64>,
    /// ḋ(t_k), fixed frame; stride 3.
    pub velocities: Vec<f64>,
    /// The minimized functional of the motion: E (11) for geodesics,
    /// L_a (19) for minimum-acceleration motions.
    pub energy: f64,
    /// Newton iterations in total, over every Newton solve of the relaxation
    /// (continuation steps, meshes, branches); 0 for the other methods.
    pub iterations: usize,
    /// Final max-norm collocation residual (relaxation); 0 for the other methods.
    pub residual: f64,
    /// Mesh points used (relaxation only).
    pub mesh: Option<usize>,
    /// The branch of the logarithm followed (closed form and relaxation).
    pub branch: Option<Branch>,
    /// Projection only: how far the projection stayed from a pose where its
    /// rotation is not unique, the least λ_min(tr(P)I − P), P = RᵀM(t)W, over the
    /// samples (and between two where the pose jumped); see
    /// [`crate::projection::Projection::singularity_margin`]. At the ends it is
    /// the sum of W's two smaller entries; 0 means R(t) jumps.
    pub singularity_margin: Option<f64>,
}

/// The scalar fields of a [`Motion`]: everything but the sampled arrays.
///
/// Returned by [`crate::solve_poses_into`], which writes the poses only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSummary {
    /// The functional minimized.
    pub kind: Kind,
    /// The method actually used.
    pub method: Method,
    /// See [`Motion::energy`].
    pub energy: f64,
    /// See [`Motion::iterations`].
    pub iterations: usize,
    /// See [`Motion::residual`].
    pub residual: f64,
    /// See [`Motion::mesh`].
    pub mesh: Option<usize>,
    /// See [`Motion::branch`].
    pub branch: Option<Branch>,
    /// See [`Motion::singularity_margin`].
    pub singularity_margin: Option<f64>,
}

impl MotionSummary {
    /// A summary with no solver figures: zero energy, iterations and residual,
    /// no mesh, branch or singularity margin. The solvers fill in what they have.
    pub fn new(kind: Kind, method: Method) -> Self {
        MotionSummary {
            kind,
            method,
            energy: 0.0,
            iterations: 0,
            residual: 0.0,
            mesh: None,
            branch: None,
            singularity_margin: None,
        }
    }
}
