//! Output sampling: a [`Trajectory`] evaluated at t_k = k/(samples − 1) and laid
//! out as flat, sample-major arrays (issue item 6).

use super::{Motion, MotionSummary, State, Trajectory};
use crate::error::{Error, Result};
use crate::problem::MAX_SAMPLES;
use crate::so3;
use crate::value::Plain;
use nalgebra::{Matrix3, Vector3};

/// Numbers per sample in [`Motion::poses`].
pub const POSE_STRIDE: usize = 16;

/// Errors on `samples` outside 2..=[`MAX_SAMPLES`].
pub(crate) fn check_samples(samples: usize) -> Result<()> {
    if samples < 2 {
        return Err(Error::invalid(
            "samples",
            format!("must be at least 2, got {samples}"),
        ));
    }
    if samples > MAX_SAMPLES {
        return Err(Error::invalid(
            "samples",
            format!("must be at most {MAX_SAMPLES}, got {samples}"),
        ));
    }
    Ok(())
}

/// The homogeneous 4×4 matrix [R d; 0 1] in column-major order, the layout of
/// three.js `Matrix4.fromArray` and of WebGL uniforms.
#[inline]
fn pose_matrix(r: &Matrix3<f64>, d: &Vector3<f64>) -> [f64; POSE_STRIDE] {
    // nalgebra stores matrices column-major, so its slice is already R's columns.
    let c = r.as_slice();
    [
        c[0], c[1], c[2], 0.0, //
        c[3], c[4], c[5], 0.0, //
        c[6], c[7], c[8], 0.0, //
        d.x, d.y, d.z, 1.0,
    ]
}

#[inline]
fn write_pose(out: &mut [f64], r: &Matrix3<f64>, d: &Vector3<f64>) {
    out.copy_from_slice(&pose_matrix(r, d));
}

/// Poses written straight into a caller's buffer of 16·samples numbers, with
/// the bookkeeping of [`sample_poses_into`]: each sample once, and the
/// earliest non-finite one. A [`Trajectory`] that can produce the column-major
/// matrices itself (the projection's paired sweep) writes them here without
/// building a [`State`].
pub(crate) struct PoseWriter<'a> {
    out: &'a mut [f64],
    visits: Visits,
}

impl PoseWriter<'_> {
    /// The pose of sample `k` at `t`, column-major.
    #[inline]
    pub(crate) fn write(&mut self, k: usize, t: f64, pose: &[f64; POSE_STRIDE]) {
        let finite = pose.iter().sum::<f64>().is_finite();
        if self.visits.accept(k, t, finite) {
            if let Some(slot) = self.out.get_mut(POSE_STRIDE * k..POSE_STRIDE * (k + 1)) {
                slot.copy_from_slice(pose);
            }
        }
    }

    /// The pose of a state.
    #[inline]
    pub(crate) fn write_state(&mut self, k: usize, t: f64, s: &State) {
        self.write(k, t, &pose_matrix(&s.rotation, &s.position));
    }
}

/// Writes v into `out[3k..3k + 3]` (fixed-size stores; out of range: nothing).
#[inline]
fn put3(out: &mut [f64], k: usize, v: &Vector3<f64>) {
    if let Some(slot) = out.get_mut(3 * k..3 * k + 3) {
        slot.copy_from_slice(&[v.x, v.y, v.z]);
    }
}

/// Whether every number of the state is finite. Adding them is cheap, and a
/// NaN or an infinity anywhere makes the sum non-finite (∞ − ∞ is NaN). Added
/// as a tree, not one by one: a chain of 18 additions held up each sample.
#[inline]
fn is_finite(s: &State) -> bool {
    let r = s.rotation;
    let columns = r.column(0) + r.column(1) + r.column(2);
    let vectors = s.position + s.angular_velocity + s.velocity;
    (columns + vectors).sum().is_finite()
}

fn not_finite(summary: &MotionSummary, t: f64) -> Error {
    Error::unsupported(
        "method",
        format!(
            "the {} produced a non-finite state at t = {}; try another method",
            summary.method,
            Plain(t)
        ),
    )
}

/// Steps closer than this are accepted without searching the other equivalents:
/// distinct equivalents of one rotation are 2π apart (away from the 2π shell).
const CONTINUITY_STEP: f64 = 0.5 * std::f64::consts::PI;

/// The exponential coordinates of the sign-continuous quaternion q = p/‖p‖,
/// `norm` = ‖p‖, nearest to `previous`. Half-angle and axis need no unit p.
///
/// 2·atan2(‖v‖, w) with the sign of w kept is already continuous through angle π
/// (where the principal logarithm flips the axis), so along most motions it is
/// the answer and the search of [`so3::nearest_equivalent`] is skipped; that
/// search runs when the step is large (beyond 2π, or after a branch choice at
/// exactly π) or when ‖v‖ vanishes with w < 0 (angle 2π, axis undefined).
#[inline]
fn continuous_rotation_vector(p: &[f64; 4], norm: f64, previous: &Vector3<f64>) -> Vector3<f64> {
    let v = Vector3::new(p[0], p[1], p[2]);
    let s = v.norm();
    let w = p[3];
    // As so3::quaternion_to_rotation_vector (the principal value, ‖σ‖ ≤ π)
    // where w > 0 or ‖v‖ vanishes, with its one norm and its one atan2 shared.
    let (v, w) = if w < 0.0 && s < 1e-6 * norm {
        (-v, -w)
    } else {
        (v, w)
    };
    let candidate = if s < 1e-12 * norm {
        v * (2.0 / norm)
    } else {
        v * (2.0 * so3::half_angle(s, w) / s)
    };
    if (candidate - previous).norm_squared() < CONTINUITY_STEP * CONTINUITY_STEP {
        candidate
    } else {
        so3::nearest_equivalent(&candidate, previous)
    }
}

/// Which samples a [`Trajectory::sample_uniform`] sweep delivered: each index
/// once, in any order, and the earliest time with a non-finite state.
struct Visits {
    samples: usize,
    delivered: usize,
    /// (k, t) of the earliest non-finite state.
    first_bad: Option<(usize, f64)>,
}

impl Visits {
    fn new(samples: usize) -> Self {
        Visits {
            samples,
            delivered: 0,
            first_bad: None,
        }
    }

    /// Whether the state of sample `k` should be stored.
    #[inline]
    fn accept(&mut self, k: usize, t: f64, finite: bool) -> bool {
        if k >= self.samples {
            return false;
        }
        self.delivered += 1;
        if !finite && self.first_bad.is_none_or(|(j, _)| k < j) {
            self.first_bad = Some((k, t));
        }
        finite
    }

    /// Errors with `non_finite(t)` at the earliest non-finite state, or on
    /// `method` if some sample was not delivered.
    fn check(&self, non_finite: impl FnOnce(f64) -> Error) -> Result<()> {
        if let Some((_, t)) = self.first_bad {
            return Err(non_finite(t));
        }
        if self.delivered != self.samples {
            return Err(Error::unsupported(
                "method",
                format!(
                    "the trajectory delivered {} of {} samples",
                    self.delivered, self.samples
                ),
            ));
        }
        Ok(())
    }
}

/// One allocation site for the seven arrays (inlined, each had its own, in the wasm).
#[inline(never)]
fn zeros(n: usize) -> Vec<f64> {
    vec![0.0; n]
}

impl Motion {
    /// Evaluates `trajectory` at t_k = k/(samples − 1), k = 0..samples, in
    /// increasing order, and records, per sample:
    /// - the pose A(t_k) as a column-major 4×4 matrix;
    /// - d(t_k), ω(t_k) (body frame) and ḋ(t_k);
    /// - R(t_k) as a unit quaternion [x, y, z, w]: w ≥ 0 at k = 0, then the sign
    ///   that keeps q_k · q_{k−1} ≥ 0, so that the quaternions are continuous;
    /// - exponential coordinates σ(t_k): the principal logarithm at k = 0 (at
    ///   exactly π, the branch documented on [`so3::log`]), then the equivalent
    ///   σ + 2πj·σ/‖σ‖ nearest to σ(t_{k−1}), so that σ is continuous even when
    ///   the motion turns through π or beyond.
    ///
    /// The scalar fields are taken from `summary`. Errors on `samples` outside
    /// 2..=[`MAX_SAMPLES`], and on `method` if the trajectory yields a
    /// non-finite state (a solver breakdown is never passed on as numbers).
    pub fn sample(
        trajectory: &mut impl Trajectory,
        samples: usize,
        summary: MotionSummary,
    ) -> Result<Motion> {
        check_samples(samples)?;
        let n = samples;
        let mut motion = Motion {
            kind: summary.kind,
            method: summary.method,
            times: zeros(n),
            poses: zeros(POSE_STRIDE * n),
            positions: zeros(3 * n),
            quaternions: zeros(4 * n),
            rotation_vectors: zeros(3 * n),
            angular_velocities: zeros(3 * n),
            velocities: zeros(3 * n),
            energy: summary.energy,
            iterations: summary.iterations,
            residual: summary.residual,
            mesh: summary.mesh,
            branch: summary.branch,
            singularity_margin: summary.singularity_margin,
        };
        // The states may come in any order: store them by index first…
        let mut visits = Visits::new(n);
        trajectory.sample_uniform(n, &mut |k, t, s| {
            if !visits.accept(k, t, is_finite(s)) {
                return;
            }
            motion.times[k] = t;
            write_pose(
                &mut motion.poses[POSE_STRIDE * k..][..POSE_STRIDE],
                &s.rotation,
                &s.position,
            );
            put3(&mut motion.positions, k, &s.position);
            put3(&mut motion.angular_velocities, k, &s.angular_velocity);
            put3(&mut motion.velocities, k, &s.velocity);
        });
        visits.check(|t| not_finite(&summary, t))?;
        // …then make the quaternions and exponential coordinates continuous, in order.
        let mut previous_q = [0.0, 0.0, 0.0, 1.0];
        let mut previous_sigma = Vector3::zeros();
        let rows = motion
            .poses
            .chunks_exact(POSE_STRIDE)
            .zip(motion.quaternions.chunks_exact_mut(4))
            .zip(motion.rotation_vectors.chunks_exact_mut(3));
        for (k, ((pose, q_out), sigma_out)) in rows.enumerate() {
            let rotation = Matrix3::from_column_slice(&[
                pose[0], pose[1], pose[2], pose[4], pose[5], pose[6], pose[8], pose[9], pose[10],
            ]);
            let (q, sigma) = if k == 0 {
                (so3::to_quaternion(&rotation), so3::log(&rotation))
            } else {
                // A multiple of q: its norm and σ's half-angle run side by side.
                let mut p = so3::quaternion_multiple(&rotation);
                // The signs of to_quaternion (w ≥ 0), then of continuity.
                if p[3] < 0.0 {
                    p = p.map(|x| -x);
                }
                let dot: f64 = p.iter().zip(&previous_q).map(|(a, b)| a * b).sum();
                if dot < 0.0 {
                    p = p.map(|x| -x);
                }
                let norm = p.iter().map(|x| x * x).sum::<f64>().sqrt();
                let sigma = continuous_rotation_vector(&p, norm, &previous_sigma);
                let inverse = 1.0 / norm; // one division, not four
                (p.map(|x| x * inverse), sigma)
            };
            previous_q = q;
            previous_sigma = sigma;
            q_out.copy_from_slice(&q);
            sigma_out.copy_from_slice(&[sigma.x, sigma.y, sigma.z]);
        }
        Ok(motion)
    }

    /// The number of samples.
    pub fn samples(&self) -> usize {
        self.times.len()
    }

    /// The scalar fields.
    pub fn summary(&self) -> MotionSummary {
        MotionSummary {
            kind: self.kind,
            method: self.method,
            energy: self.energy,
            iterations: self.iterations,
            residual: self.residual,
            mesh: self.mesh,
            branch: self.branch,
            singularity_margin: self.singularity_margin,
        }
    }
}

/// The poses only: writes A(t_k), t_k = k/(samples − 1), column-major, into
/// `out[16k..16k + 16]`, with no allocation (the fast path of the JS `solveInto`).
///
/// Errors on `samples` outside 2..=[`MAX_SAMPLES`], on `out` unless
/// `out.len() == 16 · samples`, and on `method` if a state is not finite (then
/// `out` holds the poses before it and is otherwise unspecified).
pub fn sample_poses_into(
    trajectory: &mut impl Trajectory,
    samples: usize,
    out: &mut [f64],
) -> Result<()> {
    write_poses_into(samples, out, |writer| {
        trajectory.sample_poses_uniform(samples, &mut |k, t, s| writer.write_state(k, t, s));
    })
}

/// [`sample_poses_into`] with the poses written by `fill`.
pub(crate) fn write_poses_into(
    samples: usize,
    out: &mut [f64],
    fill: impl FnOnce(&mut PoseWriter<'_>),
) -> Result<()> {
    check_samples(samples)?;
    let expected = POSE_STRIDE * samples;
    if out.len() != expected {
        return Err(Error::invalid(
            "out",
            format!(
                "expected a buffer of 16 × {samples} = {expected} numbers, got {}",
                out.len()
            ),
        ));
    }
    let mut writer = PoseWriter {
        out,
        visits: Visits::new(samples),
    };
    fill(&mut writer);
    writer.visits.check(|t| {
        Error::unsupported(
            "method",
            format!(
                "the motion produced a non-finite pose at t = {}; try another method",
                Plain(t)
            ),
        )
    })?;
    Ok(())
}
