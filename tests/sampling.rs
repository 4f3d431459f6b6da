#![cfg(not(target_arch = "wasm32"))]
//! Output sampling on trajectories written here: times, layouts and strides,
//! column-major poses, quaternion sign continuity, continuous exponential
//! coordinates, the poses-only fast path and the JSON result format.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use proptest::prelude::*;
use se3_motion::motion::sample_poses_into;
use se3_motion::{so3, Branch, Kind, Method, Motion, MotionSummary, State, Trajectory};
use std::f64::consts::PI;

/// Rodrigues' formula, written out here rather than taken from the crate.
fn rodrigues(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = Matrix3::new(
        0.0, -axis.z, axis.y, //
        axis.z, 0.0, -axis.x, //
        -axis.y, axis.x, 0.0,
    );
    Matrix3::identity() + k * angle.sin() + k * k * (1.0 - angle.cos())
}

/// A screw-like motion: R(t) = R₀ exp(t θ n̂) (constant body angular velocity θn),
/// d(t) = d₀ + t Δ + t²(1 − t) c. Records the times it is evaluated at.
struct Screw {
    r0: Matrix3<f64>,
    axis: Vector3<f64>,
    rate: f64,
    d0: Vector3<f64>,
    delta: Vector3<f64>,
    c: Vector3<f64>,
    calls: Vec<f64>,
}

impl Screw {
    fn new(r0: Matrix3<f64>, axis: Vector3<f64>, rate: f64) -> Self {
        Screw {
            r0,
            axis: axis.normalize(),
            rate,
            d0: Vector3::new(1.0, -2.0, 0.5),
            delta: Vector3::new(8.0, 10.0, 12.0),
            c: Vector3::new(-3.0, 1.0, 2.0),
            calls: Vec::new(),
        }
    }

    fn rotation(&self, t: f64) -> Matrix3<f64> {
        self.r0 * rodrigues(&self.axis, t * self.rate)
    }

    fn position(&self, t: f64) -> Vector3<f64> {
        self.d0 + self.delta * t + self.c * (t * t * (1.0 - t))
    }

    fn velocity(&self, t: f64) -> Vector3<f64> {
        self.delta + self.c * (2.0 * t - 3.0 * t * t)
    }
}

impl Trajectory for Screw {
    fn state(&mut self, t: f64) -> State {
        self.calls.push(t);
        State {
            rotation: self.rotation(t),
            angular_velocity: self.axis * self.rate,
            position: self.position(t),
            velocity: self.velocity(t),
        }
    }
}

fn vec3(v: &[f64], k: usize) -> Vector3<f64> {
    Vector3::from_column_slice(&v[3 * k..3 * k + 3])
}

fn summary() -> MotionSummary {
    MotionSummary {
        energy: 12.5,
        iterations: 3,
        residual: 1e-12,
        mesh: Some(40),
        branch: Some(Branch::Long),
        ..MotionSummary::new(Kind::Geodesic, Method::Relaxation)
    }
}

fn screw() -> Screw {
    // 3.5π about a tilted axis: passes angle π, 2π and 3π.
    Screw::new(Matrix3::identity(), Vector3::new(1.0, 2.0, -2.0), 3.5 * PI)
}

#[test]
fn array_lengths_and_strides() {
    for n in [2, 3, 101, 1000] {
        let m = Motion::sample(&mut screw(), n, summary()).expect("valid samples");
        assert_eq!(m.samples(), n);
        assert_eq!(m.times.len(), n);
        assert_eq!(m.poses.len(), 16 * n);
        assert_eq!(m.positions.len(), 3 * n);
        assert_eq!(m.quaternions.len(), 4 * n);
        assert_eq!(m.rotation_vectors.len(), 3 * n);
        assert_eq!(m.angular_velocities.len(), 3 * n);
        assert_eq!(m.velocities.len(), 3 * n);
        assert_eq!(m.summary(), summary());
        assert_eq!((m.kind, m.method), (Kind::Geodesic, Method::Relaxation));
    }
}

#[test]
fn times_are_k_over_samples_minus_one() {
    for n in [2, 7, 1001, 10_001] {
        let mut s = screw();
        let m = Motion::sample(&mut s, n, summary()).expect("valid samples");
        assert_eq!(m.times[0], 0.0);
        assert_eq!(m.times[n - 1], 1.0);
        for (k, &t) in m.times.iter().enumerate() {
            let exact = k as f64 / (n - 1) as f64;
            assert!((t - exact).abs() <= f64::EPSILON * exact, "t_{k} = {t}");
        }
        assert!(m.times.windows(2).all(|w| w[0] < w[1]), "not increasing");
        // The trajectory was asked exactly once per sample, in order.
        assert_eq!(s.calls, m.times);
    }
}

#[test]
fn poses_are_column_major_homogeneous_matrices() {
    let mut s = Screw::new(
        so3::exp(&Vector3::new(0.4, -1.1, 2.0)),
        Vector3::new(0.3, 1.0, 0.2),
        2.0,
    );
    let m = Motion::sample(&mut s, 11, summary()).expect("valid samples");
    for (k, &t) in m.times.iter().enumerate() {
        let pose = &m.poses[16 * k..16 * k + 16];
        let r = s.rotation(t);
        let d = s.position(t);
        // Column-major: element (i, j) at 4j + i; the translation is the last column.
        for i in 0..3 {
            for j in 0..3 {
                assert!((pose[4 * j + i] - r[(i, j)]).abs() < 1e-15);
            }
            assert_eq!(pose[4 * i + 3], 0.0, "bottom row");
            assert!((pose[12 + i] - d[i]).abs() < 1e-15);
        }
        assert_eq!(pose[15], 1.0);
        // Read the way three.js does (Matrix4.fromArray) and apply to a point.
        let a = Matrix4::from_column_slice(pose);
        let p = Vector3::new(0.5, -0.25, 2.0);
        let moved = a * Vector4::new(p.x, p.y, p.z, 1.0);
        assert!((moved.xyz() - (r * p + d)).norm() < 1e-13);
        assert_eq!(&m.positions[3 * k..3 * k + 3], d.as_slice());
        assert_eq!(&m.velocities[3 * k..3 * k + 3], s.velocity(t).as_slice());
        assert_eq!(
            &m.angular_velocities[3 * k..3 * k + 3],
            (s.axis * s.rate).as_slice()
        );
    }
}

#[test]
fn quaternions_are_unit_continuous_and_xyzw() {
    let s0 = screw();
    let (axis, rate) = (s0.axis, s0.rate);
    let m = Motion::sample(&mut screw(), 201, summary()).expect("valid samples");
    for (k, &t) in m.times.iter().enumerate() {
        let q = &m.quaternions[4 * k..4 * k + 4];
        // The continuous quaternion of exp(tθn̂) is [n sin(tθ/2), cos(tθ/2)]: it starts
        // at w = 1 and its w changes sign at tθ = π and 3π, where to_quaternion's
        // w ≥ 0 convention would flip; sign continuity must follow it instead.
        let half = 0.5 * t * rate;
        let expected = [
            axis.x * half.sin(),
            axis.y * half.sin(),
            axis.z * half.sin(),
            half.cos(),
        ];
        for i in 0..4 {
            assert!(
                (q[i] - expected[i]).abs() < 1e-12,
                "q_{k} = {q:?}, expected {expected:?}"
            );
        }
    }
    assert!(m.quaternions[3] >= 0.0);
    assert!(
        m.quaternions.chunks(4).any(|q| q[3] < -0.5),
        "w never went negative"
    );
}

#[test]
fn first_quaternion_has_non_negative_w() {
    // Start beyond π, where the continuous quaternion of R₀ could have either sign.
    let r0 = rodrigues(&Vector3::new(0.0, 0.6, 0.8), 2.5);
    let m = Motion::sample(
        &mut Screw::new(r0, Vector3::new(1.0, 0.0, 0.0), 1.0),
        5,
        summary(),
    )
    .expect("valid samples");
    assert!(m.quaternions[3] >= 0.0);
    for q in m.quaternions.chunks(4).zip(m.quaternions.chunks(4).skip(1)) {
        let dot: f64 = q.0.iter().zip(q.1).map(|(a, b)| a * b).sum();
        assert!(dot >= 0.0);
    }
}

#[test]
fn rotation_vectors_unwrap_beyond_pi_and_two_pi() {
    // From the identity about a fixed axis, the continuous exponential coordinates
    // are exactly t θ n, also past π, 2π and 3π where the principal log jumps.
    let s0 = screw();
    let m = Motion::sample(&mut screw(), 351, summary()).expect("valid samples");
    for (k, &t) in m.times.iter().enumerate() {
        let sigma = Vector3::from_column_slice(&m.rotation_vectors[3 * k..3 * k + 3]);
        let expected = s0.axis * (t * s0.rate);
        assert!(
            (sigma - expected).norm() < 1e-9,
            "σ({t}) = {sigma:?}, expected {expected:?}"
        );
    }
}

#[test]
fn first_rotation_vector_is_the_principal_log() {
    // Starting at exactly a half-turn: the documented branch of so3::log.
    let r0 = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0)); // π about y
    let m = Motion::sample(
        &mut Screw::new(r0, Vector3::new(0.0, 0.0, 1.0), 0.5),
        3,
        summary(),
    )
    .expect("valid samples");
    let sigma0 = Vector3::from_column_slice(&m.rotation_vectors[0..3]);
    assert_eq!(sigma0, so3::log(&r0));
    // And continuous from that branch on, whichever sign the quaternion took.
    let m = Motion::sample(
        &mut Screw::new(r0, Vector3::new(0.3, 0.4, 1.0), 0.5),
        101,
        summary(),
    )
    .expect("valid samples");
    for k in 1..101 {
        let step = (vec3(&m.rotation_vectors, k) - vec3(&m.rotation_vectors, k - 1)).norm();
        assert!(step < 0.02, "step {step} at sample {k}");
    }
    assert!((sigma0.norm() - PI).abs() < 1e-15);
    assert!(m.quaternions[3].abs() < 1e-15 && m.quaternions[3] >= 0.0);
}

/// A trajectory that stays at one rotation.
struct Still(Matrix3<f64>);

impl Trajectory for Still {
    fn state(&mut self, _t: f64) -> State {
        State {
            rotation: self.0,
            angular_velocity: Vector3::zeros(),
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
        }
    }
}

#[test]
fn later_samples_match_log_and_to_quaternion_near_zero_and_pi() {
    // Samples after the first take σ and q from a shared quaternion, not from
    // so3::log and so3::to_quaternion (which the first uses): they must agree
    // to rounding, relative to ‖σ‖ near 0, also within 1e-9 of π and at π.
    for axis in [
        Vector3::x(),
        Vector3::new(1.0, 2.0, -2.0).normalize(),
        Vector3::new(-0.3, 0.1, 0.95).normalize(),
    ] {
        for angle in [1e-12, 1e-9, 1e-4, 1.0, 3.0, PI - 1e-5, PI - 1e-9, PI] {
            let r = so3::exp(&(axis * angle));
            let m = Motion::sample(&mut Still(r), 3, summary()).expect("valid samples");
            let (sigma, q) = (so3::log(&r), so3::to_quaternion(&r));
            for k in 1..3 {
                let error = (vec3(&m.rotation_vectors, k) - sigma).norm();
                assert!(
                    error <= 4e-16 * angle.max(1.0),
                    "{angle}: σ off by {error:e}"
                );
                let qk = &m.quaternions[4 * k..4 * k + 4];
                let sign = if qk.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
                    -1.0
                } else {
                    1.0
                };
                for i in 0..4 {
                    assert!(
                        (qk[i] - sign * q[i]).abs() <= 4e-16,
                        "{angle}: q = {qk:?}, {q:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn invalid_sample_counts() {
    for n in [0, 1, se3_motion::problem::MAX_SAMPLES + 1] {
        let e = Motion::sample(&mut screw(), n, summary()).expect_err("bad count");
        assert_eq!(e.field(), "samples");
        let mut out = vec![0.0; 16 * n];
        let e = sample_poses_into(&mut screw(), n, &mut out).expect_err("bad count");
        assert_eq!(e.field(), "samples");
    }
}

/// Turns into NaN after t = ½, like a solver that broke down.
struct Breaks;

impl Trajectory for Breaks {
    fn state(&mut self, t: f64) -> State {
        let x = if t > 0.5 { f64::NAN } else { t };
        State {
            rotation: Matrix3::identity(),
            angular_velocity: Vector3::zeros(),
            position: Vector3::new(x, 0.0, 0.0),
            velocity: Vector3::zeros(),
        }
    }
}

#[test]
fn non_finite_states_are_errors_not_numbers() {
    let e = Motion::sample(&mut Breaks, 5, summary()).expect_err("NaN state");
    assert_eq!(e.field(), "method");
    assert!(e.to_string().contains("t = 0.75"), "{e}");
    let mut out = vec![0.0; 16 * 5];
    let e = sample_poses_into(&mut Breaks, 5, &mut out).expect_err("NaN pose");
    assert_eq!(e.field(), "method");
}

#[test]
fn poses_only_path_matches_the_full_sampler() {
    for n in [2, 64, 1001] {
        let m = Motion::sample(&mut screw(), n, summary()).expect("valid samples");
        let mut out = vec![f64::NAN; 16 * n];
        sample_poses_into(&mut screw(), n, &mut out).expect("valid buffer");
        assert_eq!(out, m.poses);
    }
    let mut short = vec![0.0; 16 * 10 - 1];
    let e = sample_poses_into(&mut screw(), 10, &mut short).expect_err("short buffer");
    assert_eq!(e.field(), "out");
    assert!(e.to_string().contains("160"), "{e}");
}

#[test]
fn json_has_the_issue_field_names_and_round_trips() {
    let m = Motion::sample(&mut screw(), 5, summary()).expect("valid samples");
    let v: serde_json::Value = serde_json::from_str(&m.to_json()).expect("valid JSON");
    let obj = v.as_object().expect("an object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut expected = vec![
        "kind",
        "method",
        "samples",
        "times",
        "poses",
        "positions",
        "quaternions",
        "rotationVectors",
        "angularVelocities",
        "velocities",
        "energy",
        "iterations",
        "residual",
        "mesh",
        "branch",
    ];
    expected.sort_unstable();
    assert_eq!(keys, expected);
    assert_eq!(v["kind"], "geodesic");
    assert_eq!(v["method"], "relaxation");
    assert_eq!(v["branch"], "long");
    assert_eq!(v["mesh"], 40);
    assert_eq!(v["samples"], 5);
    assert_eq!(v["iterations"], 3);
    let numbers = |key: &str| -> Vec<f64> {
        v[key]
            .as_array()
            .expect("an array")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect()
    };
    // Shortest round-trip formatting: every number comes back bit for bit.
    assert_eq!(numbers("poses"), m.poses);
    assert_eq!(numbers("rotationVectors"), m.rotation_vectors);
    assert_eq!(numbers("quaternions"), m.quaternions);
    assert_eq!(numbers("times"), m.times);

    // The projection's figure appears, the relaxation's do not.
    let projection = MotionSummary {
        singularity_margin: Some(0.25),
        ..MotionSummary::new(Kind::MinimumAcceleration, Method::Projection)
    };
    let m = Motion::sample(&mut screw(), 2, projection).expect("valid samples");
    let v: serde_json::Value = serde_json::from_str(&m.to_json()).expect("valid JSON");
    assert_eq!(v["kind"], "minimum-acceleration");
    assert_eq!(v["method"], "projection");
    assert_eq!(v["singularityMargin"], 0.25);
    assert!(v.get("mesh").is_none() && v.get("branch").is_none());
    let mut pretty = Vec::new();
    m.write_json(&mut pretty, true).expect("writes");
    let again: serde_json::Value = serde_json::from_slice(&pretty).expect("valid JSON");
    assert_eq!(again, v);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// For any start rotation (angle ≤ 3) and body rate (≤ 3 rad per unit time),
    /// ‖σ(t)‖ ≤ 6 < 2π along the lift, so the sampled σ must represent R(t_k)
    /// and move by small steps, never by a branch jump of about 2π.
    #[test]
    fn rotation_vectors_represent_the_rotation_and_are_continuous(
        s0 in prop::array::uniform3(-1.7f64..1.7),
        w in prop::array::uniform3(-1.7f64..1.7),
    ) {
        let s0 = Vector3::from(s0);
        let w = Vector3::from(w);
        prop_assume!(s0.norm() <= 3.0 && w.norm() <= 3.0 && w.norm() > 1e-3);
        let mut s = Screw::new(so3::exp(&s0), w, w.norm());
        let m = Motion::sample(&mut s, 1001, summary()).expect("valid samples");
        let mut previous: Option<Vector3<f64>> = None;
        for (k, &t) in m.times.iter().enumerate() {
            let sigma = Vector3::from_column_slice(&m.rotation_vectors[3 * k..3 * k + 3]);
            let r = s.rotation(t);
            prop_assert!((rodrigues(&sigma.normalize(), sigma.norm()) - r).abs().max() < 1e-9
                || sigma.norm() < 1e-9);
            if let Some(p) = previous {
                prop_assert!((sigma - p).norm() < 0.2, "jump at t = {}: {:?} -> {:?}", t, p, sigma);
            }
            previous = Some(sigma);
            let q = &m.quaternions[4 * k..4 * k + 4];
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            prop_assert!((norm - 1.0).abs() < 1e-14);
            prop_assert!((so3::from_quaternion(&[q[0], q[1], q[2], q[3]]) - r).abs().max() < 1e-12);
        }
        prop_assert!((Vector3::from_column_slice(&m.rotation_vectors[0..3]) - s0).norm() < 1e-12);
    }
}
