#![cfg(not(target_arch = "wasm32"))]
//! The energy (11), the acceleration functional (19) and their quadratures,
//! against closed forms and the properties of the Levi-Civita connection.

use nalgebra::Vector3;
use se3_motion::closed_form::ClosedFormGeodesic;
use se3_motion::functionals::{
    acceleration_density, acceleration_of_samples, covariant_acceleration, energy_density,
    energy_of_samples, integrate, integrate_adaptive,
};
use se3_motion::paper::{boundary as paper_boundary, slab};
use se3_motion::projection::Projection;
use se3_motion::{Body, Trajectory};
use std::f64::consts::PI;

#[test]
fn gauss_legendre_integrates_polynomials_and_smooth_functions() {
    // Exact for degree ≤ 15 on each panel; ∫₀¹ t^k = 1/(k + 1).
    for k in [0, 1, 5, 15, 17, 30] {
        let value = integrate(|t| t.powi(k));
        assert!(
            (value - 1.0 / (k as f64 + 1.0)).abs() < 1e-15,
            "k {k}: {value}"
        );
    }
    let e = integrate(|t| (4.0 * t).exp());
    assert!((e - ((4f64).exp() - 1.0) / 4.0).abs() < 1e-13 * e);
    let s = integrate(|t| (20.0 * t).sin());
    assert!((s - (1.0 - (20f64).cos()) / 20.0).abs() < 1e-14);
    let a = integrate_adaptive(|t| (20.0 * t).sin(), 1e-13);
    assert!((a - (1.0 - (20f64).cos()) / 20.0).abs() < 1e-14);
}

#[test]
fn densities_are_the_metric_8() {
    let body = Body::from_inertia([3.0, 4.0, 5.0], 2.0).unwrap();
    let w = Vector3::new(1.0, -2.0, 0.5);
    let v = Vector3::new(0.3, 0.0, -1.0);
    let expected = 3.0 * 1.0 + 4.0 * 4.0 + 5.0 * 0.25 + 2.0 * (0.09 + 1.0);
    assert!((energy_density(&body, &w, &v) - expected).abs() < 1e-14);
    // With G = αI, a = ω̇.
    let iso = Body::from_inertia([2.0, 2.0, 2.0], 1.0).unwrap();
    let w_dot = Vector3::new(0.1, 0.2, -0.7);
    assert!((covariant_acceleration(&iso, &w, &w_dot) - w_dot).norm() < 1e-15);
    // a = 0 exactly on the Euler equations (12).
    let g = body.inertia_matrix();
    let euler = -(g.try_inverse().unwrap() * w.cross(&(g * w)));
    assert!(covariant_acceleration(&body, &w, &euler).norm() < 1e-14);
    let d_ddot = Vector3::new(1.0, 2.0, 2.0);
    assert!((acceleration_density(&body, &w, &euler, &d_ddot) - 2.0 * 9.0).abs() < 1e-12);
}

#[test]
fn covariant_acceleration_is_metric_compatible() {
    // ∇ is the Levi-Civita connection of (8): d/dt ½ωᵀGω = ⟨∇_V V, V⟩ = ωᵀG a,
    // for any curve. Checked on ω(t) = (sin 3t, t², cos 2t) by central differences.
    let body = Body::from_inertia([52.0, 4.0, 52.0], 12.0).unwrap();
    let g = body.inertia_matrix();
    let w = |t: f64| Vector3::new((3.0 * t).sin(), t * t, (2.0 * t).cos());
    let w_dot = |t: f64| Vector3::new(3.0 * (3.0 * t).cos(), 2.0 * t, -2.0 * (2.0 * t).sin());
    let kinetic = |t: f64| 0.5 * w(t).dot(&(g * w(t)));
    let h = 1e-5;
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        let fd = (kinetic(t + h) - kinetic(t - h)) / (2.0 * h);
        let a = covariant_acceleration(&body, &w(t), &w_dot(t));
        let pairing = w(t).dot(&(g * a));
        assert!(
            (fd - pairing).abs() < 1e-6 * (1.0 + fd.abs()),
            "t {t}: {fd} vs {pairing}"
        );
    }
}

#[test]
fn sampled_energy_of_the_closed_form_is_exact() {
    // Constant density: every rule is exact, on any grid.
    let body = Body::from_inertia([4.0, 4.0, 4.0], 12.0).unwrap();
    let bc = paper_boundary();
    let mut g = ClosedFormGeodesic::new(&body, &bc).unwrap();
    for times in [
        vec![0.0, 1.0],
        (0..101).map(|k| k as f64 / 100.0).collect::<Vec<_>>(),
        vec![0.0, 0.1, 0.15, 0.6, 1.0],
    ] {
        let (mut w, mut v) = (Vec::new(), Vec::new());
        for &t in &times {
            let s = g.state(t);
            w.extend_from_slice(s.angular_velocity.as_slice());
            v.extend_from_slice(s.velocity.as_slice());
        }
        let e = energy_of_samples(&body, &times, &w, &v).unwrap();
        assert!((e - g.energy()).abs() < 1e-12 * g.energy(), "{e}");
    }
}

#[test]
fn sampled_energy_of_the_projection_converges_to_its_quadrature() {
    let body = slab();
    let p = Projection::geodesic(&body, &paper_boundary()).unwrap();
    let exact = p.energy();
    // Non-uniform times: t = s², s uniform.
    let mut q = p.clone();
    let times: Vec<f64> = (0..=400).map(|k| (k as f64 / 400.0).powi(2)).collect();
    let (mut w, mut v) = (Vec::new(), Vec::new());
    for &t in &times {
        let s = q.state(t);
        w.extend_from_slice(s.angular_velocity.as_slice());
        v.extend_from_slice(s.velocity.as_slice());
    }
    let e = energy_of_samples(&body, &times, &w, &v).unwrap();
    assert!((e - exact).abs() < 1e-7 * exact, "{e} vs {exact}");
}

#[test]
fn sampled_acceleration_matches_an_analytic_curve() {
    // ω(t) = (sin 3t, t², cos 2t), ḋ(t) = (t³, e^t, 1): L_a by Gauss–Legendre
    // on the analytic derivatives, against finite differences of samples.
    let body = slab();
    let w = |t: f64| Vector3::new((3.0 * t).sin(), t * t, (2.0 * t).cos());
    let w_dot = |t: f64| Vector3::new(3.0 * (3.0 * t).cos(), 2.0 * t, -2.0 * (2.0 * t).sin());
    let v = |t: f64| Vector3::new(t * t * t, t.exp(), 1.0);
    let v_dot = |t: f64| Vector3::new(3.0 * t * t, t.exp(), 0.0);
    let exact = integrate(|t| acceleration_density(&body, &w(t), &w_dot(t), &v_dot(t)));
    for times in [
        (0..=200).map(|k| k as f64 / 200.0).collect::<Vec<_>>(),
        (0..=300)
            .map(|k| {
                let s = k as f64 / 300.0;
                s + 0.1 * (2.0 * PI * s).sin() / (2.0 * PI)
            })
            .collect::<Vec<_>>(),
    ] {
        let ws: Vec<f64> = times
            .iter()
            .flat_map(|&t| w(t).as_slice().to_vec())
            .collect();
        let vs: Vec<f64> = times
            .iter()
            .flat_map(|&t| v(t).as_slice().to_vec())
            .collect();
        let sampled = acceleration_of_samples(&body, &times, &ws, &vs).unwrap();
        assert!(
            (sampled - exact).abs() < 1e-7 * exact,
            "{sampled} vs {exact}"
        );
    }
    // Three samples: still defined (second order), and rough.
    let times = [0.0, 0.5, 1.0];
    let ws: Vec<f64> = times
        .iter()
        .flat_map(|&t| w(t).as_slice().to_vec())
        .collect();
    let vs: Vec<f64> = times
        .iter()
        .flat_map(|&t| v(t).as_slice().to_vec())
        .collect();
    let rough = acceleration_of_samples(&body, &times, &ws, &vs).unwrap();
    assert!(rough.is_finite() && (rough - exact).abs() < exact);
}

#[test]
fn sampled_functionals_reject_bad_samples_by_field() {
    let body = slab();
    let times = [0.0, 0.5, 1.0];
    let good = [0.0; 9];
    let field = |r: se3_motion::Result<f64>| r.unwrap_err().field().to_string();
    assert_eq!(
        field(energy_of_samples(&body, &[0.0], &good[..3], &good[..3])),
        "times"
    );
    assert_eq!(
        field(acceleration_of_samples(
            &body,
            &times[..2],
            &good[..6],
            &good[..6]
        )),
        "times"
    );
    assert_eq!(
        field(energy_of_samples(&body, &times, &good[..8], &good)),
        "angularVelocities"
    );
    assert_eq!(
        field(acceleration_of_samples(&body, &times, &good, &good[..6])),
        "velocities"
    );
    assert_eq!(
        field(energy_of_samples(&body, &[0.0, 0.5, 0.5], &good, &good)),
        "times[2]"
    );
    assert_eq!(
        field(energy_of_samples(
            &body,
            &[0.0, f64::NAN, 1.0],
            &good,
            &good
        )),
        "times[1]"
    );
    let mut bad = good;
    bad[4] = f64::INFINITY;
    assert_eq!(
        field(energy_of_samples(&body, &times, &good, &bad)),
        "velocities[4]"
    );
    assert_eq!(energy_of_samples(&body, &times, &good, &good), Ok(0.0));
}
