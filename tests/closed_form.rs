#![cfg(not(target_arch = "wasm32"))]
//! The closed-form geodesic (15)–(18): boundary conditions, the geodesic
//! equation (12), left invariance, the energy (11), and its errors.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use se3_motion::closed_form::ClosedFormGeodesic;
use se3_motion::paper::{boundary as paper_boundary, cube, slab};
use se3_motion::{so3, BoundaryConditions, Endpoint, Error, Trajectory};
use std::f64::consts::PI;

fn rotation_error(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    so3::angle_between(a, b)
}

#[test]
fn meets_the_boundary_conditions_and_stays_on_so3() {
    let bc = paper_boundary();
    let mut g = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
    let s0 = g.state(0.0);
    let s1 = g.state(1.0);
    assert!(rotation_error(&s0.rotation, &bc.start.rotation) < 1e-14);
    assert!(rotation_error(&s1.rotation, &bc.end.rotation) < 1e-13);
    assert!((s0.position - bc.start.position).norm() < 1e-14);
    assert!((s1.position - bc.end.position).norm() < 1e-13);
    for k in 0..=50 {
        let r = g.state(k as f64 / 50.0).rotation;
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
        assert!((r.determinant() - 1.0).abs() < 1e-14);
    }
}

#[test]
fn satisfies_the_geodesic_equations_12_and_13() {
    // For G = αI, (12) reads ω̇ = −G⁻¹(ω × Gω) = 0: ω(t) = RᵀṘ must be constant.
    // Check it by central differences of R(t), independent of the returned ω.
    let bc = paper_boundary();
    let mut g = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
    let h = 1e-5;
    let w0 = g.angular_velocity();
    for k in 1..10 {
        let t = k as f64 / 10.0;
        let rm = g.state(t - h).rotation;
        let s = g.state(t);
        let rp = g.state(t + h).rotation;
        let rdot = (rp - rm) / (2.0 * h);
        let w = so3::vee(&(s.rotation.transpose() * rdot));
        assert!((w - w0).norm() < 1e-8, "t = {t}: {w:?} vs {w0:?}");
        assert!((s.angular_velocity - w0).norm() == 0.0);
        // (13): d̈ = 0, d linear.
        let dm = g.state(t - h).position;
        let dp = g.state(t + h).position;
        let dd = (dp - 2.0 * s.position + dm) / (h * h);
        assert!(dd.norm() < 1e-4);
        assert!((s.velocity - (bc.end.position - bc.start.position)).norm() < 1e-14);
    }
}

#[test]
fn energy_is_the_integral_of_the_metric() {
    let bc = paper_boundary();
    for body in [cube(), slab()] {
        let mut g = ClosedFormGeodesic::bi_invariant(&body, &bc).unwrap();
        let w = g.angular_velocity();
        let quadrature = se3_motion::functionals::integrate(|t| {
            let s = g.state(t);
            se3_motion::functionals::energy_density(&body, &s.angular_velocity, &s.velocity)
        });
        let v = bc.end.position - bc.start.position;
        let gw = body.inertia_matrix() * w;
        let expected = w.dot(&gw) + body.mass() * v.dot(&v);
        assert!((g.energy() - expected).abs() < 1e-12 * expected);
        assert!((quadrature - expected).abs() < 1e-12 * expected);
        // ‖ω₀‖ is the rotation angle, π√14/6 for the paper's case.
        assert!((w.norm() - PI * 14f64.sqrt() / 6.0).abs() < 1e-12);
    }
}

#[test]
fn rotations_near_zero_and_near_pi() {
    let axis = Vector3::new(0.3, -0.4, 0.866).normalize();
    let base = so3::exp(&Vector3::new(-2.0, 0.4, 1.1));
    for angle in [0.0, 1e-12, 1e-7, 1e-3, PI - 1e-3, PI - 1e-5] {
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(base, Vector3::zeros()),
            end: Endpoint::at_rest(base * so3::exp(&(axis * angle)), Vector3::x()),
        };
        let mut g = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
        assert!((g.angular_velocity() - axis * angle).norm() < 1e-9);
        assert!(rotation_error(&g.state(1.0).rotation, &bc.end.rotation) < 1e-12);
        let mid = g.state(0.5).rotation;
        assert!(
            (rotation_error(&mid, &bc.start.rotation) - 0.5 * angle).abs() < 1e-9,
            "angle {angle}"
        );
    }
}

/// `sample_uniform` steps R(t_k) by products with exp(hω̂₀): at every sample it
/// must agree with R(0)exp(t_k ω̂₀) by an independent exponential (nalgebra's
/// Rodrigues), stay on SO(3), and end exactly on R(1), near 0 and near π too.
#[test]
fn uniform_sampling_by_products_matches_the_exponential() {
    let axis = Vector3::new(0.3, -0.4, 0.866).normalize();
    let base = so3::exp(&Vector3::new(-2.0, 0.4, 1.1));
    for angle in [0.0, 1e-9, 0.7, 2.5, PI - 1e-3] {
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(base, Vector3::zeros()),
            end: Endpoint::at_rest(
                base * so3::exp(&(axis * angle)),
                Vector3::new(1.0, 2.0, 3.0),
            ),
        };
        let mut g = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
        let w = g.angular_velocity();
        for samples in [2, 3, 16, 17, 18, 101, 1001, 10001] {
            let mut visited = vec![false; samples];
            g.sample_uniform(samples, &mut |k, t, s| {
                assert_eq!(t, k as f64 / (samples - 1) as f64);
                visited[k] = true;
                let reference = base * *nalgebra::Rotation3::from_scaled_axis(w * t).matrix();
                let e = (s.rotation - reference).abs().max();
                assert!(e < 2e-14, "angle {angle}, samples {samples}, k {k}: {e:e}");
                assert!((s.rotation.transpose() * s.rotation - Matrix3::identity()).norm() < 1e-14);
                assert!((s.position - bc.end.position * t).norm() < 1e-13);
                assert_eq!(s.angular_velocity, w);
            });
            assert!(visited.iter().all(|&v| v), "samples {samples}");
        }
        let mut last = Matrix3::zeros();
        g.sample_uniform(101, &mut |k, _, s| {
            if k == 100 {
                last = s.rotation;
            }
        });
        assert_eq!(last, g.state(1.0).rotation, "angle {angle}");
    }
}

#[test]
fn half_turn_is_rejected_on_end_rotation() {
    let axis = Vector3::new(1.0, 2.0, -2.0).normalize();
    for angle in [PI, PI - 1e-7, PI - 5e-7] {
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
            end: Endpoint::at_rest(so3::exp(&(axis * angle)), Vector3::zeros()),
        };
        for result in [
            ClosedFormGeodesic::new(&cube(), &bc),
            ClosedFormGeodesic::bi_invariant(&slab(), &bc),
        ] {
            match result {
                Err(e @ Error::InvalidInput { .. }) => {
                    assert_eq!(e.field(), "end.rotation");
                    assert!(e.to_string().contains("half-turn"), "{e}");
                }
                other => panic!("expected end.rotation error, got {other:?}"),
            }
        }
    }
}

#[test]
fn anisotropic_body_is_unsupported_but_bi_invariant_works() {
    let bc = paper_boundary();
    match ClosedFormGeodesic::new(&slab(), &bc) {
        Err(e @ Error::Unsupported { .. }) => {
            assert_eq!(e.field(), "method");
            let text = e.to_string();
            assert!(text.contains("relaxation") && text.contains("projection"));
        }
        other => panic!("expected Unsupported, got {other:?}"),
    }
    let mut iso = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
    let mut any = ClosedFormGeodesic::bi_invariant(&slab(), &bc).unwrap();
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        assert!(rotation_error(&iso.state(t).rotation, &any.state(t).rotation) < 1e-15);
    }
}

#[test]
fn bad_boundary_data_is_rejected_with_its_field() {
    let mut bc = paper_boundary();
    bc.end.position.y = f64::NAN;
    assert_eq!(
        ClosedFormGeodesic::new(&cube(), &bc).unwrap_err().field(),
        "end.position"
    );
    let mut bc = paper_boundary();
    bc.start.rotation[(0, 1)] = f64::INFINITY;
    assert_eq!(
        ClosedFormGeodesic::new(&cube(), &bc).unwrap_err().field(),
        "start.rotation"
    );
    let mut bc = paper_boundary();
    bc.start.rotation *= 2.0;
    assert_eq!(
        ClosedFormGeodesic::new(&cube(), &bc).unwrap_err().field(),
        "start.rotation"
    );
    let mut bc = paper_boundary();
    bc.end.rotation = -bc.end.rotation; // det −1
    assert_eq!(
        ClosedFormGeodesic::new(&cube(), &bc).unwrap_err().field(),
        "end.rotation"
    );
}

fn rotation_strategy() -> impl Strategy<Value = Matrix3<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64)
        .prop_map(|(x, y, z)| so3::exp(&Vector3::new(x, y, z)))
}

fn vector_strategy() -> impl Strategy<Value = Vector3<f64>> {
    (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Premultiplying both ends by A₀ = (R₀, d₀) premultiplies the motion.
    #[test]
    fn left_invariance(
        r0 in rotation_strategy(), r1 in rotation_strategy(), ra in rotation_strategy(),
        d0 in vector_strategy(), d1 in vector_strategy(), da in vector_strategy(),
    ) {
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(r0, d0),
            end: Endpoint::at_rest(r1, d1),
        };
        prop_assume!(so3::angle_between(&r0, &r1) < PI - 1e-3);
        let moved = BoundaryConditions {
            start: Endpoint::at_rest(ra * r0, ra * d0 + da),
            end: Endpoint::at_rest(ra * r1, ra * d1 + da),
        };
        let mut g = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
        let mut h = ClosedFormGeodesic::new(&cube(), &moved).unwrap();
        for k in 0..=8 {
            let t = k as f64 / 8.0;
            let a = g.state(t);
            let b = h.state(t);
            prop_assert!(rotation_error(&(ra * a.rotation), &b.rotation) < 1e-11);
            prop_assert!((ra * a.position + da - b.position).norm() < 1e-11);
            prop_assert!((a.angular_velocity - b.angular_velocity).norm() < 1e-10);
        }
        prop_assert!((g.energy() - h.energy()).abs() < 1e-10 * (1.0 + g.energy()));
    }
}
