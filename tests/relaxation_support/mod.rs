//! Helpers shared by the relaxation tests: the paper's cases and an
//! independent shooting integrator (classical RK4 on R directly, Ṙ = Rω̂,
//! with tiny steps), written here without any code of the crate's solvers.
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use se3_motion::{
    relaxation, so3, Body, BoundaryConditions, Endpoint, Kind, RelaxationOptions, Trajectory,
};
use std::f64::consts::PI;

pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Rotation angle between two rotation matrices, from the quaternion-free
/// formula θ = atan2(‖vee(skew)‖, (tr − 1)/2), written out here.
pub fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let r = a.transpose() * b;
    let s = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    )
    .norm()
        * 0.5;
    s.atan2(0.5 * (r.trace() - 1.0))
}

/// Rodrigues' formula, written out here.
pub fn rodrigues(s: &Vector3<f64>) -> Matrix3<f64> {
    let th = s.norm();
    let k = hat(s);
    if th < 1e-8 {
        return Matrix3::identity() + k + k * k * 0.5;
    }
    Matrix3::identity() + k * (th.sin() / th) + k * k * ((1.0 - th.cos()) / (th * th))
}

pub fn paper_boundary(start_rotation: Matrix3<f64>) -> BoundaryConditions {
    let sigma1 = Vector3::new(PI / 6.0, PI / 3.0, PI / 2.0);
    BoundaryConditions {
        start: Endpoint {
            rotation: start_rotation,
            position: Vector3::zeros(),
            angular_velocity: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::new(1.0, 1.0, 1.0),
        },
        end: Endpoint {
            rotation: start_rotation * rodrigues(&sigma1),
            position: Vector3::new(8.0, 10.0, 12.0),
            angular_velocity: Vector3::new(2.0, 1.0, 1.0),
            velocity: Vector3::new(1.0, 5.0, 3.0),
        },
    }
}

/// The relaxation's minimum-acceleration motion with the default options.
pub fn relax_minimum_acceleration(
    body: &Body,
    boundary: &BoundaryConditions,
) -> relaxation::RelaxedMotion {
    relaxation::solve(
        Kind::MinimumAcceleration,
        body,
        boundary,
        &RelaxationOptions::default(),
    )
    .unwrap()
}

/// A minimum-acceleration motion meets all four boundary conditions (to 1e-12).
pub fn assert_boundary_met(motion: &mut dyn Trajectory, boundary: &BoundaryConditions) {
    let (s0, s1) = (motion.state(0.0), motion.state(1.0));
    assert!(angle_between(&s0.rotation, &boundary.start.rotation) < 1e-12);
    assert!(angle_between(&s1.rotation, &boundary.end.rotation) < 1e-12);
    assert!((s0.angular_velocity - boundary.start.angular_velocity).norm() < 1e-12);
    assert!((s1.angular_velocity - boundary.end.angular_velocity).norm() < 1e-12);
    assert!((s0.position - boundary.start.position).norm() < 1e-12);
    assert!((s1.position - boundary.end.position).norm() < 1e-12);
    assert!((s0.velocity - boundary.start.velocity).norm() < 1e-12);
    assert!((s1.velocity - boundary.end.velocity).norm() < 1e-12);
}

pub fn slab() -> Body {
    Body::from_inertia([52.0, 4.0, 52.0], 12.0).unwrap()
}

pub fn cube() -> Body {
    Body::from_inertia([4.0, 4.0, 4.0], 12.0).unwrap()
}

/// A deterministic pseudo-random generator (SplitMix64) for test cases.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn unit(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                2.0 * self.next_f64() - 1.0,
                2.0 * self.next_f64() - 1.0,
                2.0 * self.next_f64() - 1.0,
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
    pub fn rotation(&mut self) -> Matrix3<f64> {
        let axis = self.unit();
        rodrigues(&(axis * (PI * self.next_f64())))
    }
}

/// Re-orthonormalises R (polar factor by a few Newton steps), to remove the
/// integrator's drift from the orthogonality constraint.
fn orthonormalize(r: &Matrix3<f64>) -> Matrix3<f64> {
    let mut q = *r;
    for _ in 0..3 {
        let inv_t = q.try_inverse().unwrap().transpose();
        q = (q + inv_t) * 0.5;
    }
    q
}

/// Integrates the geodesic (12), Ṙ = Rω̂, ω̇ = −G⁻¹(ω × Gω), from (R0, ω0) with
/// `steps` RK4 steps over [0, 1], returning R at t = k/(samples − 1).
pub fn shoot_geodesic(
    g: &Vector3<f64>,
    r0: &Matrix3<f64>,
    w0: &Vector3<f64>,
    samples: usize,
    steps_per_sample: usize,
) -> Vec<Matrix3<f64>> {
    shoot_free_motion(g, r0, w0, samples, steps_per_sample)
        .into_iter()
        .map(|(r, _)| r)
        .collect()
}

/// The same, returning (R, ω): the torque-free motion of the body, whose
/// covariant acceleration ω̇ + G⁻¹(ω × Gω) vanishes, so (19) is 0 on it.
pub fn shoot_free_motion(
    g: &Vector3<f64>,
    r0: &Matrix3<f64>,
    w0: &Vector3<f64>,
    samples: usize,
    steps_per_sample: usize,
) -> Vec<(Matrix3<f64>, Vector3<f64>)> {
    let rhs = |r: &Matrix3<f64>, w: &Vector3<f64>| {
        let gw = w.component_mul(g);
        (r * hat(w), -w.cross(&gw).component_div(g))
    };
    let mut out = vec![(*r0, *w0)];
    let (mut r, mut w) = (*r0, *w0);
    let h = 1.0 / ((samples - 1) * steps_per_sample) as f64;
    for _ in 1..samples {
        for _ in 0..steps_per_sample {
            let (k1r, k1w) = rhs(&r, &w);
            let (k2r, k2w) = rhs(&(r + k1r * (h / 2.0)), &(w + k1w * (h / 2.0)));
            let (k3r, k3w) = rhs(&(r + k2r * (h / 2.0)), &(w + k2w * (h / 2.0)));
            let (k4r, k4w) = rhs(&(r + k3r * h), &(w + k3w * h));
            r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
            w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (h / 6.0);
        }
        r = orthonormalize(&r);
        out.push((r, w));
    }
    out
}

/// Integrates the minimum-acceleration equations (20), Ṙ = Rω̂, ω⃛ = −ω × ω̈,
/// from (R0, ω0, ω̇0, ω̈0); returns (R, ω) at t = k/(samples − 1).
pub fn shoot_minimum_acceleration(
    r0: &Matrix3<f64>,
    x0: [Vector3<f64>; 3],
    samples: usize,
    steps_per_sample: usize,
) -> Vec<(Matrix3<f64>, Vector3<f64>)> {
    type S = (Matrix3<f64>, [Vector3<f64>; 3]);
    let rhs = |s: &S| -> S {
        let [w, wd, wdd] = s.1;
        (s.0 * hat(&w), [wd, wdd, -w.cross(&wdd)])
    };
    let axpy = |s: &S, k: &S, a: f64| -> S {
        (
            s.0 + k.0 * a,
            [
                s.1[0] + k.1[0] * a,
                s.1[1] + k.1[1] * a,
                s.1[2] + k.1[2] * a,
            ],
        )
    };
    let mut s: S = (*r0, x0);
    let mut out = vec![(s.0, s.1[0])];
    let h = 1.0 / ((samples - 1) * steps_per_sample) as f64;
    for _ in 1..samples {
        for _ in 0..steps_per_sample {
            let k1 = rhs(&s);
            let k2 = rhs(&axpy(&s, &k1, h / 2.0));
            let k3 = rhs(&axpy(&s, &k2, h / 2.0));
            let k4 = rhs(&axpy(&s, &k3, h));
            s.0 += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (h / 6.0);
            for i in 0..3 {
                s.1[i] += (k1.1[i] + k2.1[i] * 2.0 + k3.1[i] * 2.0 + k4.1[i]) * (h / 6.0);
            }
        }
        s.0 = orthonormalize(&s.0);
        out.push((s.0, s.1[0]));
    }
    out
}

/// Keeps so3 in scope for callers that use it.
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    so3::log(r)
}
