//! Minimum acceleration of an anisotropic body (G ≠ αI), which the paper leaves
//! without equations (section 3.2) and the relaxation now solves.
//!
//! The reference uses none of the crate's equations of motion: only the
//! functional (19) itself, ∫ AᵀGA + m‖d̈‖² with A = ω̇ + G⁻¹(ω × Gω). A minimizer
//! is stationary, so its first variation along every admissible variation
//! R_ε = R exp(εφv̂) (φ and φ̇ zero at both ends, which keeps R and ω there) is
//! zero:
//!
//!   δL = 2∫ AᵀG δA,  δω = φ̇v − φ v × ω,  δω̇ = φ̈v − φ̇ v × ω − φ v × ω̇,
//!   δA = δω̇ + G⁻¹(δω × Gω + ω × Gδω).
//!
//! ω̇ comes from fourth-order central differences of the motion's ω. The same
//! check on the projection and on the isotropic body's motion (feasible curves,
//! not extremals for this G) shows what a non-stationary curve gives.
#![cfg(not(target_arch = "wasm32"))]

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::*;
use se3_motion::projection::Projection;
use se3_motion::{solve, Body, BoundaryConditions, Method, Problem, Trajectory};
use std::f64::consts::PI;

/// Gauss–Legendre nodes on [0, 1] (8 points, 40 panels), away from the ends so
/// that the differences of ω below stay inside [0, 1].
fn quadrature() -> Vec<(f64, f64)> {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    const PANELS: usize = 40;
    let h = 1.0 / PANELS as f64;
    let mut nodes = Vec::new();
    for p in 0..PANELS {
        let centre = (p as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            for sign in [-1.0, 1.0] {
                nodes.push((centre + sign * x * 0.5 * h, w * 0.5 * h));
            }
        }
    }
    nodes
}

/// ω and ω̇ at t (ω̇ by the five-point central difference, step 1e-4).
fn rates(motion: &mut dyn Trajectory, t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let h = 1e-4;
    let w = |motion: &mut dyn Trajectory, s: f64| motion.state(s).angular_velocity;
    let d = (w(motion, t - 2.0 * h) - w(motion, t + 2.0 * h)
        + (w(motion, t + h) - w(motion, t - h)) * 8.0)
        / (12.0 * h);
    (w(motion, t), d)
}

/// A = ω̇ + G⁻¹(ω × Gω), the covariant acceleration of (19).
fn covariant(g: &Vector3<f64>, w: &Vector3<f64>, w_dot: &Vector3<f64>) -> Vector3<f64> {
    w_dot + w.cross(&g.component_mul(w)).component_div(g)
}

/// φ(t) with φ̇ and φ̈.
type Bump = fn(f64) -> (f64, f64, f64);

/// The admissible bumps: zero with φ̇ at both ends.
fn bumps() -> Vec<Bump> {
    vec![
        |t| {
            let (a, b) = (t * t, (1.0 - t) * (1.0 - t));
            let (da, db) = (2.0 * t, -2.0 * (1.0 - t));
            (a * b, da * b + a * db, 2.0 * b + 2.0 * da * db + 2.0 * a)
        },
        |t| {
            // t³(1 − t)²
            let u = 1.0 - t;
            (
                t.powi(3) * u * u,
                3.0 * t * t * u * u - 2.0 * t.powi(3) * u,
                6.0 * t * u * u - 12.0 * t * t * u + 2.0 * t.powi(3),
            )
        },
        |t| {
            // t²(1 − t)² sin(3πt)
            let (b, db, ddb) = (
                t * t * (1.0 - t).powi(2),
                2.0 * t * (1.0 - t).powi(2) - 2.0 * t * t * (1.0 - t),
                2.0 * (1.0 - t).powi(2) - 8.0 * t * (1.0 - t) + 2.0 * t * t,
            );
            let k = 3.0 * PI;
            let (s, c) = (k * t).sin_cos();
            (
                b * s,
                db * s + b * k * c,
                ddb * s + 2.0 * db * k * c - b * k * k * s,
            )
        },
    ]
}

/// The largest |δL| / (2∫‖A‖_G‖δA‖_G) over the bumps and the three body axes.
fn stationarity(motion: &mut dyn Trajectory, g: &Vector3<f64>) -> f64 {
    let nodes = quadrature();
    let states: Vec<_> = nodes.iter().map(|&(t, _)| rates(motion, t)).collect();
    let mut worst = 0.0_f64;
    for bump in bumps() {
        for axis in 0..3 {
            let v = Vector3::ith(axis, 1.0);
            let (mut variation, mut scale) = (0.0, 0.0);
            for (&(t, weight), (w, w_dot)) in nodes.iter().zip(&states) {
                let (phi, phi_dot, phi_ddot) = bump(t);
                let a = covariant(g, w, w_dot);
                let dw = v * phi_dot - v.cross(w) * phi;
                let dw_dot = v * phi_ddot - v.cross(w) * phi_dot - v.cross(w_dot) * phi;
                let da = dw_dot
                    + (dw.cross(&g.component_mul(w)) + w.cross(&g.component_mul(&dw)))
                        .component_div(g);
                let ga = g.component_mul(&a);
                variation += weight * 2.0 * ga.dot(&da);
                scale += weight * 2.0 * ga.dot(&a).sqrt() * g.component_mul(&da).dot(&da).sqrt();
            }
            worst = worst.max(variation.abs() / scale);
        }
    }
    worst
}

/// ∫AᵀGA, the rotational part of (19), by the same quadrature.
fn rotational_functional(motion: &mut dyn Trajectory, g: &Vector3<f64>) -> f64 {
    quadrature()
        .iter()
        .map(|&(t, weight)| {
            let (w, w_dot) = rates(motion, t);
            let a = covariant(g, &w, &w_dot);
            weight * g.component_mul(&a).dot(&a)
        })
        .sum()
}

fn body(g: [f64; 3]) -> Body {
    Body::from_inertia(g, 12.0).unwrap()
}

/// The boundary problems of the checks: the paper's (section 5), from rest to
/// rest, and random ends with spins up to 3 rad per unit time.
fn boundaries() -> Vec<BoundaryConditions> {
    let mut cases = vec![paper_boundary(Matrix3::identity())];
    let mut rest = paper_boundary(Matrix3::identity());
    rest.start.angular_velocity = Vector3::zeros();
    rest.end.angular_velocity = Vector3::zeros();
    cases.push(rest);
    let mut rng = Rng(0xA215_0A11_2026);
    for _ in 0..3 {
        let mut b = paper_boundary(rng.rotation());
        b.end.rotation = b.start.rotation * rng.rotation();
        b.start.angular_velocity = rng.unit() * (3.0 * rng.next_f64());
        b.end.angular_velocity = rng.unit() * (3.0 * rng.next_f64());
        cases.push(b);
    }
    cases
}

#[test]
fn anisotropic_minimum_acceleration_is_stationary_under_every_variation() {
    let (mut worst, mut least_other) = (0.0_f64, f64::INFINITY);
    for g in [
        [52.0, 4.0, 52.0],
        [4.0, 5.0, 6.0],
        [1.0, 2.0, 2.9],
        [0.05, 1.0, 1.0],
    ] {
        let anisotropic = body(g);
        let g = anisotropic.inertia();
        let isotropic = body([g.sum() / 3.0; 3]);
        for (case, boundary) in boundaries().iter().enumerate() {
            let mut motion = relax_minimum_acceleration(&anisotropic, boundary);
            assert_boundary_met(&mut motion, boundary);
            let stationary = stationarity(&mut motion, &g);
            worst = worst.max(stationary);
            // Measured at most 2.5e-8 (the curves that are not extremals: 3.5e-2 and more).
            assert!(
                stationary < 1e-6,
                "G {g:?} case {case}: δL/scale {stationary:e}"
            );
            // The relaxation's energy is (19) of its own curve: this rotational part and
            // the cubic Hermite translation (21), d̈ = 2c₂ + 6c₃t.
            let functional = rotational_functional(&mut motion, &g);
            let (d0, d1) = (boundary.start.position, boundary.end.position);
            let (v0, v1) = (boundary.start.velocity, boundary.end.velocity);
            let c2 = (d1 - d0) * 3.0 - v0 * 2.0 - v1;
            let c3 = (d0 - d1) * 2.0 + v0 + v1;
            let translation = anisotropic.mass()
                * (4.0 * c2.norm_squared() + 12.0 * c2.dot(&c3) + 12.0 * c3.norm_squared());
            assert!(
                (motion.energy - (functional + translation)).abs() <= 1e-7 * motion.energy,
                "G {g:?} case {case}: L_a {} against (19) of its curve {}",
                motion.energy,
                functional + translation
            );
            // Feasible curves that are not its extremals: cost more, and are not stationary.
            let mut projection = Projection::minimum_acceleration(&anisotropic, boundary).unwrap();
            let mut round = relax_minimum_acceleration(&isotropic, boundary);
            for (name, other) in [
                ("projection", &mut projection as &mut dyn Trajectory),
                ("isotropic", &mut round),
            ] {
                assert_boundary_met(other, boundary);
                let cost = rotational_functional(other, &g);
                assert!(
                    cost >= functional * (1.0 - 1e-9),
                    "G {g:?} case {case}: the {name} costs {cost}, the relaxation {functional}"
                );
                least_other = least_other.min(stationarity(other, &g));
            }
        }
    }
    // The check can fail: on curves that are not extremals it sees δL.
    assert!(least_other > 1e3 * worst, "{least_other:e} vs {worst:e}");
    eprintln!("stationarity: relaxation {worst:e}, other curves at least {least_other:e}");
}

/// Regression: `auto` switched to the projection 1e-12 away from G = αI, whose
/// L_a was 550× that of the isotropic motion (review 16: G = (4, 4, 4.000000000008),
/// from rest to rest through 3 rad, L_a 238,387 against 432).
#[test]
fn regression_auto_minimum_acceleration_near_isotropic_stays_with_the_relaxation() {
    let problem = |gz: f64| {
        format!(
            r#"{{"kind": "minimum-acceleration", "body": {{"inertia": [4, 4, {gz:?}], "mass": 1}},
                "start": {{"rotation": [0.4, 0.1, -0.7], "position": [0, 0, 0],
                          "angularVelocity": [0, 0, 0], "velocity": [0, 0, 0]}},
                "end": {{"rotation": [0.4213375588162685, -1.9040132529055644, 1.5984477159370998],
                        "position": [0, 0, 0], "angularVelocity": [0, 0, 0], "velocity": [0, 0, 0]}},
                "samples": 51}}"#
        )
    };
    let isotropic = solve(&Problem::from_json(&problem(4.0)).unwrap()).unwrap();
    // From rest to rest the isotropic minimizer is R(0)exp((3t² − 2t³)θn̂): L_a = 12αθ².
    let theta = 3.0;
    assert!((isotropic.energy - 12.0 * 4.0 * theta * theta).abs() < 1e-6);
    for gz in [4.000000000008, 4.0 * (1.0 + 1e-9), 4.04] {
        let motion = solve(&Problem::from_json(&problem(gz)).unwrap()).unwrap();
        assert_eq!(motion.method, Method::Relaxation, "G_z = {gz}");
        // Continuous in G: the poses move by O(G_z − 4), and L_a is within the
        // isotropic motion's own cost under the new G (≤ 12αθ²(1 + O(ΔG))).
        let rotation = |m: &se3_motion::Motion, k: usize| {
            let p = &m.poses[16 * k..16 * k + 16];
            Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
        };
        let apart = (0..51)
            .map(|k| angle_between(&rotation(&motion, k), &rotation(&isotropic, k)))
            .fold(0.0, f64::max);
        let relative = (gz - 4.0) / 4.0;
        assert!(
            apart < 10.0 * relative + 1e-9,
            "G_z = {gz}: {apart:e} rad apart"
        );
        assert!(
            (motion.energy - isotropic.energy).abs() < 10.0 * relative * isotropic.energy + 1e-8,
            "G_z = {gz}: L_a {} against {}",
            motion.energy,
            isotropic.energy
        );
    }
}
