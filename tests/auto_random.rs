#![cfg(not(target_arch = "wasm32"))]
//! `auto` on random valid problems: every body shape (G = αI, two equal
//! moments, three different ones, moments ratios up to 1e4), end rotations
//! anywhere in the ball of radius π, and for minimum acceleration boundary
//! spins up to 20 rad/s. Each must solve, and meet its boundary conditions.

use nalgebra::{Matrix3, Vector3};
use se3_motion::{so3, solve, Kind, Method, Problem};

/// xorshift64, deterministic.
struct Stream(u64);

impl Stream {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in the ball of radius `r`.
    fn ball(&mut self, r: f64) -> [f64; 3] {
        loop {
            let v = [0, 1, 2].map(|_| 2.0 * self.unit() - 1.0);
            if v.iter().map(|x| x * x).sum::<f64>() <= 1.0 {
                return v.map(|x| x * r);
            }
        }
    }
}

fn rotation(poses: &[f64], k: usize) -> Matrix3<f64> {
    let p = &poses[16 * k..16 * k + 16];
    Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

fn vec3(v: &[f64], k: usize) -> Vector3<f64> {
    Vector3::from_column_slice(&v[3 * k..3 * k + 3])
}

#[test]
fn auto_solves_random_problems_and_meets_their_boundary_conditions() {
    let mut rng = Stream(0x5E3_0A07_0F0E_2026);
    let mut methods = [0usize; 3];
    for case in 0..1200 {
        let kind = if case % 2 == 0 {
            "geodesic"
        } else {
            "minimum-acceleration"
        };
        // Principal moments of a box-like body: G = (y + z, x + z, x + y) meets the
        // triangle inequality; x, y, z log-uniform over four decades.
        let mut size = || 10f64.powf(4.0 * rng.unit() - 2.0);
        let (x, y, z) = (size(), size(), size());
        let (x, y, z) = match case % 5 {
            0 => (x, x, x),
            1 | 2 => [(x, y, y), (y, x, y), (y, y, x)][case % 3],
            _ => (x, y, z),
        };
        let g = [y + z, x + z, x + y];
        let mass = 0.1 + 10.0 * rng.unit();
        let (s0, s1, d1) = (rng.ball(3.1), rng.ball(3.1), rng.ball(10.0));
        let (w0, w1, v0, v1) = (
            rng.ball(20.0),
            rng.ball(20.0),
            rng.ball(20.0),
            rng.ball(20.0),
        );
        let velocities = |w: [f64; 3], v: [f64; 3]| {
            if kind == "geodesic" {
                String::new()
            } else {
                format!(r#", "angularVelocity": {w:?}, "velocity": {v:?}"#)
            }
        };
        let json = format!(
            r#"{{ "kind": "{kind}", "body": {{ "inertia": {g:?}, "mass": {mass} }},
                 "start": {{ "rotation": {s0:?}, "position": [0, 0, 0]{} }},
                 "end": {{ "rotation": {s1:?}, "position": {d1:?}{} }}, "samples": 11 }}"#,
            velocities(w0, v0),
            velocities(w1, v1)
        );
        let p = Problem::from_json(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
        let m = solve(&p).unwrap_or_else(|e| panic!("case {case}: {e}\n{json}"));
        methods[m.method as usize] += 1;
        let (a, b) = (&p.boundary().start, &p.boundary().end);
        assert!(m.energy.is_finite() && m.energy >= 0.0, "case {case}");
        for (k, end) in [(0, a), (10, b)] {
            let angle = so3::angle_between(&rotation(&m.poses, k), &end.rotation);
            assert!(
                angle < 1e-9,
                "case {case}, sample {k}: {angle:e} rad\n{json}"
            );
            assert!(
                (vec3(&m.positions, k) - end.position).norm() < 1e-9 * (1.0 + end.position.norm())
            );
            if p.kind() == Kind::MinimumAcceleration {
                let w = vec3(&m.angular_velocities, k);
                let scale = 1.0 + end.angular_velocity.norm();
                assert!(
                    (w - end.angular_velocity).norm() < 1e-6 * scale,
                    "case {case}, sample {k}: ω {w} against {}\n{json}",
                    end.angular_velocity
                );
                assert!(
                    (vec3(&m.velocities, k) - end.velocity).norm()
                        < 1e-9 * (1.0 + end.velocity.norm())
                );
            }
        }
    }
    eprintln!(
        "auto: closed form {}, projection {}, relaxation {}",
        methods[Method::ClosedForm as usize],
        methods[Method::Projection as usize],
        methods[Method::Relaxation as usize]
    );
    // Every method is exercised (the projection least since session 17, when the
    // relaxation's turns about the mean spin solved most of its fast-spin fallbacks).
    assert!(methods.iter().all(|&n| n >= 10), "{methods:?}");
}
