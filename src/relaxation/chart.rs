//! The chart of the relaxation and the initial guesses.
//!
//! For a branch with relative vector s (R(1) = R(0)exp(ŝ)) the rotation is
//! written R(t) = R_c exp(τ̂(t)) with the centre R_c = R(0)exp(ŝ/2), so that
//! τ(0) = −s/2, τ(1) = +s/2 and ‖τ‖ ≤ π at both ends, far from the singularity
//! of (7) at ‖τ‖ = 2π, whatever R(0) is. Left translation by R_c leaves the
//! body angular velocity unchanged, so the ODEs (12), (20) are the same.
//!
//! Fast boundary spins can also be solved in a moving frame, R(t) =
//! R_c exp((t − ½)ŝ) exp(τ̂(t)): τ is then the deviation from the
//! one-parameter subgroup R(0)exp(tŝ), which reaches R(1) at t = 1, so
//! τ(0) = τ(1) = 0 and the kinematics gain the frame's spin,
//! τ̇ = B(τ)(ω − exp(−τ̂)s). Newton from that chart's guess can reach another
//! extremal of the boundary-value problem (20) than from the centred one's.
//!
//! The paper's truncated series (25) is used with the paper's chart instead
//! (centre R(0), σ(0) = 0, σ(1) = s), since reproducing the paper is its only purpose.

use super::options::Kinematics;
use crate::boundary::BoundaryConditions;
use crate::exponential_coordinates::b_matrix;
use crate::motion::Branch;
use crate::so3;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// One branch of the problem in its chart.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChartedProblem {
    pub(crate) branch: Branch,
    /// k in s = (θ + 2πk)n.
    #[allow(dead_code)]
    pub(crate) winding: i32,
    pub(crate) centre: Matrix3<f64>,
    pub(crate) tau0: Vector3<f64>,
    pub(crate) tau1: Vector3<f64>,
    pub(crate) omega0: Vector3<f64>,
    pub(crate) omega1: Vector3<f64>,
    pub(crate) kinematics: Kinematics,
    /// The spin s of the moving frame R(t) = R_c exp((t − ½)ŝ) exp(τ̂(t)); zero
    /// for the fixed chart R(t) = R_c exp(τ̂(t)).
    pub(crate) frame: Vector3<f64>,
}

/// The relative rotation vector s = (θ + 2πk)n of winding k, for the principal
/// logarithm `short` = θn: k = 0 is the short branch, k = −1 the long branch
/// −(2π − θ)n, k = +1 the long class turning on through θ + 2π.
pub(crate) fn branch_vector(short: &Vector3<f64>, winding: i32) -> Vector3<f64> {
    let theta = short.norm();
    if winding == 0 {
        return *short;
    }
    if theta == 0.0 {
        // No axis is defined; callers do not ask for windings at θ = 0.
        return Vector3::new(2.0 * PI * f64::from(winding), 0.0, 0.0);
    }
    short * ((theta + 2.0 * PI * f64::from(winding)) / theta)
}

/// The homotopy class of a winding: even k is the short class, odd k the long one.
pub(crate) fn branch_of(winding: i32) -> Branch {
    if winding % 2 == 0 {
        Branch::Short
    } else {
        Branch::Long
    }
}

impl ChartedProblem {
    /// Winding k in the centred chart, or with `moving` (exact kinematics) in
    /// the moving frame of spin s: the same centre R_c = R(0)exp(ŝ/2), so that
    /// the frame is R(0) at t = 0 and R(0)exp(ŝ) = R(1) at t = 1 (to rounding, a
    /// few ε·‖s‖), and τ(0) = τ(1) = 0: τ is then the deviation from the
    /// one-parameter subgroup, not the whole turn.
    pub(crate) fn new(
        boundary: &BoundaryConditions,
        short: &Vector3<f64>,
        winding: i32,
        kinematics: Kinematics,
        moving: bool,
    ) -> Self {
        let s = branch_vector(short, winding);
        let r0 = boundary.start.rotation;
        let (centre, tau0, tau1) = match kinematics {
            Kinematics::Exact => (r0 * so3::exp(&(s * 0.5)), -s * 0.5, s * 0.5),
            Kinematics::TruncatedSeries => (r0, Vector3::zeros(), s),
        };
        let mut p = Self::in_chart(boundary, winding, centre, [tau0, tau1], kinematics);
        // Only with the exact kinematics (the caller's check,
        // `searches_moving_frame`): the truncated series keeps the paper's
        // chart, whose centre is R(0).
        if moving {
            p.tau0 = Vector3::zeros();
            p.tau1 = Vector3::zeros();
            p.frame = s;
        }
        p
    }

    /// Winding k ≠ 0 as k full turns about the unit `axis`, for ends whose
    /// rotations nearly coincide (the relative rotation defines no axis, or one
    /// that has nothing to do with the motion):
    /// s = 2πk·axis, centre R(0)exp(ŝ/2), τ(0) = −s/2, and τ(1) the equivalent
    /// of log(R_cᵀR(1)) nearest s/2, so that R(1) is met exactly.
    pub(crate) fn full_turn(
        boundary: &BoundaryConditions,
        axis: &Vector3<f64>,
        winding: i32,
        kinematics: Kinematics,
    ) -> Self {
        let s = axis * (2.0 * PI * f64::from(winding));
        let centre = boundary.start.rotation * so3::exp(&(s * 0.5));
        let tau1 = so3::nearest_equivalent(
            &so3::log(&(centre.transpose() * boundary.end.rotation)),
            &(s * 0.5),
        );
        Self::in_chart(boundary, winding, centre, [-s * 0.5, tau1], kinematics)
    }

    /// k ≥ 1 full turns about a spin in the moving frame, for fast boundary
    /// spins: with F = R(0)exp(ŝhort/2), the midpoint of the short geodesic,
    /// R(t) = F exp(−ŝ/2) exp((t − ½)ŝ) exp(τ̂(t)) = F exp(tŝ) exp(τ̂(t)),
    /// s = 2πk·a and a the unit `spatial_axis` seen from F, so that the frame
    /// is F at both ends and τ runs from −short/2 to short/2. Reversing time
    /// (ends swapped, spins negated) gives −s and the same F: the mirrored
    /// problem in the mirrored chart. The frame's k turns are a loop of class
    /// k mod 2 and τ stays in a simply connected ball, so the curve's class is
    /// `branch_of(k)`.
    pub(crate) fn turns_in_moving_frame(
        boundary: &BoundaryConditions,
        spatial_axis: &Vector3<f64>,
        short: &Vector3<f64>,
        winding: i32,
    ) -> Self {
        let middle = boundary.start.rotation * so3::exp(&(short * 0.5));
        let s = middle.transpose() * spatial_axis * (2.0 * PI * f64::from(winding));
        let centre = middle * so3::exp(&(-s * 0.5));
        let mut p = Self::in_chart(
            boundary,
            winding,
            centre,
            [-short * 0.5, short * 0.5],
            Kinematics::Exact,
        );
        p.frame = s;
        p
    }

    /// Winding k in the chart centred at `centre`, with τ(0), τ(1) = `tau`.
    fn in_chart(
        boundary: &BoundaryConditions,
        winding: i32,
        centre: Matrix3<f64>,
        [tau0, tau1]: [Vector3<f64>; 2],
        kinematics: Kinematics,
    ) -> Self {
        ChartedProblem {
            branch: branch_of(winding),
            winding,
            centre,
            tau0,
            tau1,
            omega0: boundary.start.angular_velocity,
            omega1: boundary.end.angular_velocity,
            kinematics,
            frame: Vector3::zeros(),
        }
    }

    /// exp(−τ̂)s: the frame's spin seen from the body at τ.
    fn frame_spin_at(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        so3::rotate_back_and_right_jacobian(tau, &self.frame).0
    }

    /// ω = B(τ)⁻¹τ̇ + exp(−τ̂)s, or `fallback` where B is (numerically) singular.
    fn omega_of(
        &self,
        tau: &Vector3<f64>,
        tau_dot: &Vector3<f64>,
        fallback: Vector3<f64>,
    ) -> Vector3<f64> {
        b_matrix(self.kinematics, tau)
            .lu()
            .solve(tau_dot)
            .filter(|w| w.iter().all(|v| v.is_finite()))
            .map_or(fallback, |w| w + self.frame_spin_at(tau))
    }

    /// Geodesic guess on nodes `t`: τ linear from τ(0) to τ(1), ω = B(τ)⁻¹(τ(1) − τ(0)).
    /// For G = αI in the centred chart this is the exact solution (16).
    pub(crate) fn geodesic_guess(&self, t: &[f64]) -> Vec<f64> {
        let d = self.tau1 - self.tau0;
        let mut y = Vec::with_capacity(6 * t.len());
        for &tk in t {
            let tau = self.tau0 + d * tk;
            let w = self.omega_of(&tau, &d, d + self.frame);
            y.extend_from_slice(tau.as_slice());
            y.extend_from_slice(w.as_slice());
        }
        y
    }

    /// Minimum-acceleration guess: τ the cubic Hermite matching τ and
    /// τ̇ = B(τ)(ω − exp(−τ̂)s) at both ends (s = 0 in the fixed chart),
    /// ω = B(τ)⁻¹τ̇ + exp(−τ̂)s, and ω̇, ω̈ from central differences of that ω(t).
    pub(crate) fn minimum_acceleration_guess(&self, t: &[f64]) -> Vec<f64> {
        let v0 =
            b_matrix(self.kinematics, &self.tau0) * (self.omega0 - self.frame_spin_at(&self.tau0));
        let v1 =
            b_matrix(self.kinematics, &self.tau1) * (self.omega1 - self.frame_spin_at(&self.tau1));
        let omega = |t: f64| {
            let (t2, t3) = (t * t, t * t * t);
            let tau = self.tau0 * (2.0 * t3 - 3.0 * t2 + 1.0)
                + v0 * (t3 - 2.0 * t2 + t)
                + self.tau1 * (-2.0 * t3 + 3.0 * t2)
                + v1 * (t3 - t2);
            let tau_dot = self.tau0 * (6.0 * t2 - 6.0 * t)
                + v0 * (3.0 * t2 - 4.0 * t + 1.0)
                + self.tau1 * (-6.0 * t2 + 6.0 * t)
                + v1 * (3.0 * t2 - 2.0 * t);
            let fallback = self.omega0 * (1.0 - t) + self.omega1 * t;
            (tau, self.omega_of(&tau, &tau_dot, fallback))
        };
        let delta = 1e-3;
        let mut y = Vec::with_capacity(12 * t.len());
        for &tk in t {
            let (tau, w) = omega(tk);
            let (_, wp) = omega(tk + delta);
            let (_, wm) = omega(tk - delta);
            let wd = (wp - wm) / (2.0 * delta);
            let wdd = (wp - w * 2.0 + wm) / (delta * delta);
            y.extend_from_slice(tau.as_slice());
            y.extend_from_slice(w.as_slice());
            y.extend_from_slice(wd.as_slice());
            y.extend_from_slice(wdd.as_slice());
        }
        y
    }

    /// Writes the boundary values (the fixed components) into `y` (M × N).
    pub(crate) fn impose_boundary(&self, y: &mut [f64], n: usize) {
        let m = y.len() / n;
        if m == 0 {
            return;
        }
        y[..3].copy_from_slice(self.tau0.as_slice());
        y[(m - 1) * n..(m - 1) * n + 3].copy_from_slice(self.tau1.as_slice());
        if n == 12 {
            y[3..6].copy_from_slice(self.omega0.as_slice());
            y[(m - 1) * n + 3..(m - 1) * n + 6].copy_from_slice(self.omega1.as_slice());
        }
    }
}
