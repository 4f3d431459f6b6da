//! The problem's `branch` option: the way round from R(0) to R(1), checked
//! against computations that do not use the solvers (the long one-parameter
//! subgroup written here with Rodrigues' formula, RK4 shooting from the
//! relaxation's own ω(0) in tests/relaxation_support).
#![cfg(not(target_arch = "wasm32"))]

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::*;
use se3_motion::{solve, Branch, Error, Method, Motion, Problem};
use std::f64::consts::PI;

/// A problem in the JSON format with `extra` fields appended (`, "k": v` …).
fn problem(
    kind: &str,
    inertia: [f64; 3],
    r0: &Vector3<f64>,
    r1: &Vector3<f64>,
    extra: &str,
) -> String {
    format!(
        r#"{{"kind": "{kind}", "body": {{"inertia": [{}, {}, {}], "mass": 2}},
            "start": {{"rotation": [{}, {}, {}], "position": [0, 0, 0], "angularVelocity": [0.5, -1, 0.25], "velocity": [1, 0, 0]}},
            "end": {{"rotation": [{}, {}, {}], "position": [1, 2, 3], "angularVelocity": [0, 1, 1], "velocity": [0, 1, 0]}},
            "samples": 21{extra}}}"#,
        inertia[0], inertia[1], inertia[2], r0.x, r0.y, r0.z, r1.x, r1.y, r1.z
    )
}

/// `json` with `"branch": branch` added.
fn branched(json: &str, branch: &str) -> String {
    format!("{}, \"branch\": \"{branch}\"}}", json.trim_end_matches('}'))
}

fn solved(json: &str) -> Motion {
    solve(&Problem::from_json(json).expect("valid problem")).expect("solves")
}

fn rotation_at(motion: &Motion, k: usize) -> Matrix3<f64> {
    let p = &motion.poses[16 * k..16 * k + 16];
    Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

fn vector_at(values: &[f64], k: usize) -> Vector3<f64> {
    Vector3::new(values[3 * k], values[3 * k + 1], values[3 * k + 2])
}

/// Every sample's rotation against RK4 shooting (h = 1e-4) from the motion's R(0), ω(0).
fn assert_matches_shooting(motion: &Motion, inertia: &Vector3<f64>, tolerance: f64) {
    let samples = motion.samples();
    let shot = shoot_geodesic(
        inertia,
        &rotation_at(motion, 0),
        &vector_at(&motion.angular_velocities, 0),
        samples,
        10_000 / (samples - 1),
    );
    for (k, r) in shot.iter().enumerate() {
        let error = angle_between(r, &rotation_at(motion, k));
        assert!(error < tolerance, "sample {k}: {error:e} rad from shooting");
    }
}

#[test]
fn an_isotropic_bodys_long_way_round_is_the_other_one_parameter_subgroup() {
    let mut rng = Rng(20_261_217);
    for angle in [1e-3, 0.3, 1.9, 3.0, PI - 1e-3] {
        let r0 = rng.unit() * 1.3;
        let axis = rng.unit();
        let start = rodrigues(&r0);
        let r1 = log(&(start * rodrigues(&(axis * angle))));
        // `auto` takes the closed form, the relaxation its own way; both against the subgroup.
        let json = problem(
            "geodesic",
            [4.0, 4.0, 4.0],
            &r0,
            &r1,
            r#", "branch": "long""#,
        );
        let relaxed = solved(&json.replace(r#""branch""#, r#""method": "relaxation", "branch""#));
        let closed = solved(&json);
        assert_eq!(
            (closed.method, closed.branch),
            (Method::ClosedForm, Some(Branch::Long))
        );
        assert_eq!(
            (relaxed.method, relaxed.branch),
            (Method::Relaxation, Some(Branch::Long))
        );
        // For G = αI the geodesics are the one-parameter subgroups, one per logarithm:
        // R(t) = R(0) exp(t(θ − 2π)n̂) on the long way, written here.
        let omega = axis * (angle - 2.0 * PI);
        // E (11) = ω₀ᵀGω₀ + m‖Δd‖², G = 4I, m = 2, Δd = (1, 2, 3).
        let energy = 4.0 * (2.0 * PI - angle).powi(2) + 2.0 * 14.0;
        // The closed form is exact up to the ends' rounding, which the long way
        // amplifies by about 2π/θ near coinciding ends.
        let exact = 1e-15 * (1.0 + 2.0 * PI / angle);
        for (motion, tolerance) in [(&closed, exact), (&relaxed, 1e-6)] {
            for k in 0..motion.samples() {
                let t = k as f64 / (motion.samples() - 1) as f64;
                let expected = start * rodrigues(&(omega * t));
                let error = angle_between(&rotation_at(motion, k), &expected);
                assert!(error < tolerance, "θ {angle}, sample {k}: {error:e}");
                let w = vector_at(&motion.angular_velocities, k);
                assert!((w - omega).norm() < 10.0 * tolerance, "θ {angle}: ω {w}");
            }
            assert!(
                (motion.energy - energy).abs() < 1e-8 * energy,
                "θ {angle}: {} vs {energy}",
                motion.energy
            );
        }
        let motion = &closed;
        assert!(
            (closed.energy - energy).abs() <= 1e-14 * energy,
            "{}",
            closed.energy
        );
        // Unrestricted, the closed form's short way.
        let short = solved(&json.replace(r#", "branch": "long""#, ""));
        assert_eq!(
            (short.method, short.branch),
            (Method::ClosedForm, Some(Branch::Short))
        );
        assert!(short.energy < motion.energy);
    }
}

#[test]
fn the_relaxations_branch_option_solves_that_class_only() {
    // The paper's slab geodesic (section 5).
    let (r0, r1) = (Vector3::zeros(), Vector3::new(PI / 6.0, PI / 3.0, PI / 2.0));
    let slab = Vector3::new(52.0, 4.0, 52.0);
    let json = problem(
        "geodesic",
        slab.into(),
        &r0,
        &r1,
        r#", "method": "relaxation""#,
    );
    let free = solved(&json);
    let short = solved(&branched(&json, "short"));
    let long = solved(&branched(&json, "long"));
    assert_eq!(
        (free.branch, short.branch, long.branch),
        (Some(Branch::Short), Some(Branch::Short), Some(Branch::Long))
    );
    assert_eq!(free.energy, short.energy);
    assert!(
        long.energy > short.energy,
        "{} vs {}",
        long.energy,
        short.energy
    );
    for motion in [&short, &long] {
        assert_matches_shooting(motion, &slab, 1e-6);
    }
    // The two classes differ: the long way's ω(0) turns the other way round.
    let relative = log(&(rodrigues(&r0).transpose() * rodrigues(&r1)));
    assert!(vector_at(&long.angular_velocities, 0).dot(&relative) < 0.0);
    // Minimum acceleration (the cube, G = αI): the long class too.
    let cube = problem(
        "minimum-acceleration",
        [4.0, 4.0, 4.0],
        &r0,
        &r1,
        r#", "method": "relaxation", "branch": "long""#,
    );
    let motion = solved(&cube);
    assert_eq!(motion.branch, Some(Branch::Long));
    assert!(angle_between(&rotation_at(&motion, 20), &rodrigues(&r1)) < 1e-12);
    assert!(
        (vector_at(&motion.angular_velocities, 20) - Vector3::new(0.0, 1.0, 1.0)).norm() < 1e-9
    );
}

/// Regression (session 8): a thin rod (inertia ratio 5.5e-3) whose long-branch
/// candidates leave the relaxation's exponential chart failed the whole solve,
/// though its short branch converged, and the message offered only the
/// projection. It now also names `"branch": "short"`, which solves.
/// A thin rod whose long way round, from the relaxation's own candidates,
/// leaves the exponential chart of (7) (sessions 8 to 13: without a `branch`
/// the solve failed with the hint to ask for the short way).
fn thin_rod() -> (Vector3<f64>, String) {
    let rod = Vector3::new(0.8361186306136864, 0.004634872458184902, 0.8314837581555015);
    let r0 = Vector3::new(0.4087606631163182, -2.154069566533285, 0.29532531109571936);
    let r1 = Vector3::new(-0.5135673498246419, -0.792664395686078, -1.912012878332984);
    let json = problem(
        "geodesic",
        rod.into(),
        &r0,
        &r1,
        r#", "method": "relaxation""#,
    );
    (rod, json)
}

#[test]
fn thin_rod_each_way_round_asked_for_alone_is_a_geodesic_of_its_class() {
    let (rod, json) = thin_rod();
    let short = solved(&branched(&json, "short"));
    assert_eq!(short.branch, Some(Branch::Short));
    assert_matches_shooting(&short, &rod, 1e-6);
    // The long way is solved from the precession of the rod's axisymmetric
    // neighbour (session 13), which stays in the chart.
    let long = solved(&branched(&json, "long"));
    assert_eq!(long.branch, Some(Branch::Long));
    assert_matches_shooting(&long, &rod, 1e-6);
}

#[test]
fn regression_the_default_relaxation_seeds_a_failed_long_way_and_returns_the_cheaper() {
    let (rod, json) = thin_rod();
    let motion = solved(&json);
    let short = solved(&branched(&json, "short"));
    let long = solved(&branched(&json, "long"));
    let cheaper = if short.energy <= long.energy {
        &short
    } else {
        &long
    };
    assert_eq!(motion.branch, cheaper.branch);
    assert!(
        (motion.energy - cheaper.energy).abs() <= 1e-9 * cheaper.energy,
        "{} against {} (short) and {} (long)",
        motion.energy,
        short.energy,
        long.energy
    );
    assert_matches_shooting(&motion, &rod, 1e-6);
}

#[test]
fn a_failed_long_way_beside_a_converged_short_one_offers_branch_short() {
    // Minimum acceleration of a spinning isotropic body (spins of 10-19 rad/s):
    // no seed applies, and the long way leaves the chart.
    let json = r#"{"kind": "minimum-acceleration", "method": "relaxation",
        "body": {"inertia": [1, 1, 1], "mass": 1},
        "start": {"rotation": [0.2856, 0.7492, -0.9527], "position": [0, 0, 0],
                  "angularVelocity": [2.959, 7.5, 8.124], "velocity": [0, 0, 0]},
        "end": {"rotation": [-1.3526, -0.8009, 1.449], "position": [1, 0, 0],
                "angularVelocity": [11.903, -11.046, 8.101], "velocity": [0, 0, 0]},
        "samples": 21}"#;
    let error = solve(&Problem::from_json(json).unwrap()).expect_err("the long way fails");
    assert!(matches!(error, Error::NotConverged { .. }), "{error}");
    assert!(
        error
            .to_string()
            .contains(r#"; or "branch": "short" (the short way round converged)"#),
        "{error}"
    );
    let short = solved(&branched(json, "short"));
    assert_eq!(short.branch, Some(Branch::Short));
}

#[test]
fn a_branch_that_cannot_be_solved_is_an_error_on_field_branch() {
    let r0 = Vector3::new(0.1, 0.2, 0.3);
    let r1 = Vector3::new(0.5, -0.4, 1.0);
    let (slab, cube) = ([52.0, 4.0, 52.0], [4.0, 4.0, 4.0]);
    const ONLY: &str =
        "only the relaxation (for minimum acceleration, G = αI) and the closed form \
                         turn the long way round";
    const NONE: &str = "no long way round: the end rotations coincide";
    // (kind, inertia, end rotation, extra fields, code, part of the reason)
    let cases = [
        (
            "geodesic",
            slab,
            r1,
            r#", "method": "projection", "branch": "long""#,
            "unsupported",
            ONLY,
        ),
        (
            "minimum-acceleration",
            slab,
            r1,
            r#", "branch": "long""#,
            "unsupported",
            ONLY,
        ),
        // No axis to turn about: the isotropic closed form (auto), and the relaxation.
        (
            "geodesic",
            cube,
            r0,
            r#", "branch": "long""#,
            "invalid-input",
            NONE,
        ),
        (
            "geodesic",
            cube,
            r0,
            r#", "method": "relaxation", "branch": "long""#,
            "invalid-input",
            NONE,
        ),
        (
            "geodesic",
            slab,
            r0,
            r#", "method": "relaxation", "branch": "long""#,
            "invalid-input",
            NONE,
        ),
        // The paper's series is kept for its short-branch solves.
        (
            "geodesic",
            slab,
            r1,
            r#", "method": "relaxation", "kinematics": "truncated-series", "branch": "long""#,
            "invalid-input",
            "or the kinematics is the truncated series (25)",
        ),
        // Not a branch.
        (
            "geodesic",
            cube,
            r1,
            r#", "branch": "sideways""#,
            "invalid-input",
            r#"expected one of "short", "long", got the string "sideways""#,
        ),
        (
            "geodesic",
            cube,
            r1,
            r#", "branch": "Long""#,
            "invalid-input",
            r#"(did you mean "long"?)"#,
        ),
        (
            "geodesic",
            cube,
            r1,
            r#", "branch": 1"#,
            "invalid-input",
            "got 1",
        ),
    ];
    for (kind, inertia, end, extra, code, reason) in cases {
        let json = problem(kind, inertia, &r0, &end, extra);
        let error = Problem::from_json(&json)
            .and_then(|p| solve(&p).map(|_| ()))
            .expect_err(&json);
        assert_eq!((error.field(), error.code()), ("branch", code), "{error}");
        assert!(
            error.to_string().starts_with("branch: ") && error.to_string().contains(reason),
            "{error}"
        );
    }
    // The short way is always there; null means absent.
    for extra in [
        r#", "method": "projection", "branch": "short""#,
        r#", "branch": null"#,
    ] {
        solved(&problem("geodesic", [52.0, 4.0, 52.0], &r0, &r1, extra));
    }
}

#[test]
fn the_branch_option_survives_to_json() {
    let json = problem(
        "geodesic",
        [52.0, 4.0, 52.0],
        &Vector3::zeros(),
        &Vector3::new(0.0, 0.0, 1.0),
        r#", "branch": "long""#,
    );
    let p = Problem::from_json(&json).unwrap();
    assert_eq!(p.branch(), Some(Branch::Long));
    let back = Problem::from_json(&p.to_json()).unwrap();
    assert_eq!(back.branch(), Some(Branch::Long));
    let unset = Problem::from_json(&json.replace(r#", "branch": "long""#, "")).unwrap();
    assert_eq!(unset.branch(), None);
    assert!(!unset.to_json().contains("branch"));
    assert_eq!(
        unset.with_branch(Some(Branch::Long)).unwrap().branch(),
        Some(Branch::Long)
    );
}
