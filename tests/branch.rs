//! The problem's `branch` option: the way round from R(0) to R(1), checked
//! against computations that do not use the solvers (the long one-parameter
//! subgroup written here with Rodrigues' formula, RK4 shooting from the
//! relaxation's own ω(0) in tests/relaxation_support, and multi-start RK4
//! shooting of (20) written here for a minimum-acceleration long way).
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
    // no seed applies, and the long way leaves the chart. (Since session 17 the
    // turns about the mean spin solve both ways of the case this test had.)
    let json = r#"{"kind": "minimum-acceleration", "method": "relaxation",
        "body": {"inertia": [1, 1, 1], "mass": 1},
        "start": {"rotation": [1.4867, 0.9524, 1.5044], "position": [0, 0, 0],
                  "angularVelocity": [1.324, 14.919, 10.58], "velocity": [0, 0, 0]},
        "end": {"rotation": [-0.9287, 1.9989, -1.0542], "position": [1, 0, 0],
                "angularVelocity": [-11.765, 7.56, -11.849], "velocity": [0, 0, 0]},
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
    const ONLY: &str = "only the relaxation and the closed form turn the long way round";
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
            r#", "method": "projection", "branch": "long""#,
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

/// The F1 problem of the session-14 numerics review: an isotropic body (G = I,
/// m = 1) at rest in space, turning 0.3 rad between its ends with boundary
/// spins of 2.0 and 0.5 rad/s.
const F1: &str = r#"{"kind": "minimum-acceleration", "method": "relaxation", "branch": "long",
    "body": {"inertia": [1, 1, 1], "mass": 1},
    "start": {"rotation": [0.23506964262627733, 0.014167379457030609, 0.24144937118088752],
              "position": [0, 0, 0], "velocity": [0, 0, 0],
              "angularVelocity": [1.7917844067971895, 0.3216139625464879, 0.8282952967713815]},
    "end": {"rotation": [0.4306461350256691, 0.10274114954542683, 0.029877322741321294],
            "position": [0, 0, 0], "velocity": [0, 0, 0],
            "angularVelocity": [-0.27798462182946065, 0.33059548539883016, 0.2518554646225561]},
    "samples": 1001}"#;

/// A unit quaternion [w, x, y, z].
type Quaternion = [f64; 4];

fn quaternion_product(a: &Quaternion, b: &Quaternion) -> Quaternion {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// One of the two unit quaternions of a rotation matrix (Shepperd's method).
fn quaternion_of(r: &Matrix3<f64>) -> Quaternion {
    let t = r.trace();
    if t > r[(0, 0)].max(r[(1, 1)]).max(r[(2, 2)]) {
        let s = 2.0 * (1.0 + t).sqrt();
        [
            0.25 * s,
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        ]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = 2.0 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt();
        [
            (r[(2, 1)] - r[(1, 2)]) / s,
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
        ]
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = 2.0 * (1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]).sqrt();
        [
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]).sqrt();
        [
            (r[(1, 0)] - r[(0, 1)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
        ]
    }
}

/// The state of a shot: the lift p ∈ SU(2) of R(0)ᵀR(t) (p(0) = 1), ω, ω̇, ω̈,
/// and the running cost ∫‖ω̇‖² dt.
#[derive(Clone, Copy)]
struct Shot {
    p: Quaternion,
    w: [Vector3<f64>; 3],
    cost: f64,
}

/// The Euler–Lagrange equations (20) for G = I, ω⃛ = −ω × ω̈, with the
/// kinematics of the lift ṗ = ½ p ⊗ (0, ω) and the cost's integrand.
fn shot_rate(s: &Shot) -> Shot {
    let [w, wd, wdd] = s.w;
    let dp = quaternion_product(&s.p, &[0.0, w.x, w.y, w.z]);
    Shot {
        p: dp.map(|c| 0.5 * c),
        w: [wd, wdd, -w.cross(&wdd)],
        cost: wd.norm_squared(),
    }
}

fn shot_step(s: &Shot, k: &Shot, h: f64) -> Shot {
    Shot {
        p: [0, 1, 2, 3].map(|i| s.p[i] + k.p[i] * h),
        w: [0, 1, 2].map(|i| s.w[i] + k.w[i] * h),
        cost: s.cost + k.cost * h,
    }
}

/// Classical RK4 over [0, 1] from ω(0) = `w0`, (ω̇(0), ω̈(0)) = `x`, p(0) = 1.
fn shoot(w0: &Vector3<f64>, x: &[f64; 6], steps: usize) -> Shot {
    let h = 1.0 / steps as f64;
    let mut s = Shot {
        p: [1.0, 0.0, 0.0, 0.0],
        w: [
            *w0,
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        ],
        cost: 0.0,
    };
    for _ in 0..steps {
        let k1 = shot_rate(&s);
        let k2 = shot_rate(&shot_step(&s, &k1, 0.5 * h));
        let k3 = shot_rate(&shot_step(&s, &k2, 0.5 * h));
        let k4 = shot_rate(&shot_step(&s, &k3, h));
        s = Shot {
            p: [0, 1, 2, 3]
                .map(|i| s.p[i] + (k1.p[i] + 2.0 * k2.p[i] + 2.0 * k3.p[i] + k4.p[i]) * (h / 6.0)),
            w: [0, 1, 2]
                .map(|i| s.w[i] + (k1.w[i] + k2.w[i] * 2.0 + k3.w[i] * 2.0 + k4.w[i]) * (h / 6.0)),
            cost: s.cost + (k1.cost + 2.0 * k2.cost + 2.0 * k3.cost + k4.cost) * (h / 6.0),
        };
    }
    s
}

/// The miss of a shot at t = 1: the rotation error (the vector part of
/// q_rel⁻¹ p(1), either sign of p(1) accepted) and ω(1) − ω₁; and whether p(1)
/// is −q_rel, the long way round (see the test).
fn miss(shot: &Shot, q_rel: &Quaternion, w1: &Vector3<f64>) -> ([f64; 6], bool) {
    let conj = [q_rel[0], -q_rel[1], -q_rel[2], -q_rel[3]];
    let e = quaternion_product(&conj, &shot.p);
    let long = e[0] < 0.0;
    let sign = if long { -2.0 } else { 2.0 };
    let dw = shot.w[0] - w1;
    (
        [e[1] * sign, e[2] * sign, e[3] * sign, dw.x, dw.y, dw.z],
        long,
    )
}

/// Damped Newton on (ω̇(0), ω̈(0)) with a central-difference Jacobian, so that the
/// shot meets R(1) and ω(1); the converged initial data, if any.
fn newton_shooting(
    w0: &Vector3<f64>,
    w1: &Vector3<f64>,
    q_rel: &Quaternion,
    mut x: [f64; 6],
    steps: usize,
) -> Option<[f64; 6]> {
    let residual = |x: &[f64; 6]| miss(&shoot(w0, x, steps), q_rel, w1).0;
    let norm = |f: &[f64; 6]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut f = residual(&x);
    for _ in 0..60 {
        let size = norm(&f);
        if !size.is_finite() {
            return None;
        }
        if size < 1e-11 {
            return Some(x);
        }
        let mut jacobian = nalgebra::SMatrix::<f64, 6, 6>::zeros();
        for c in 0..6 {
            let step = 1e-6 * (1.0 + x[c].abs());
            let (mut plus, mut minus) = (x, x);
            plus[c] += step;
            minus[c] -= step;
            let (fp, fm) = (residual(&plus), residual(&minus));
            for r in 0..6 {
                jacobian[(r, c)] = (fp[r] - fm[r]) / (2.0 * step);
            }
        }
        let dx = jacobian
            .lu()
            .solve(&nalgebra::SVector::<f64, 6>::from_column_slice(&f))?;
        let mut lambda = 1.0;
        loop {
            let trial: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|i| x[i] - lambda * dx[i]);
            let ft = residual(&trial);
            if norm(&ft) < size * (1.0 - 1e-4 * lambda) {
                (x, f) = (trial, ft);
                break;
            }
            lambda *= 0.5;
            if lambda < 1e-6 {
                return None;
            }
        }
    }
    None
}

/// The least ∫‖ω̇‖² of the extremals of (20) for G = I that multi-start
/// shooting finds, [short class, long class] (∞ where it finds none): 128
/// random (ω̇(0), ω̈(0)) from `seed`, each solved by [`newton_shooting`] with 400
/// RK4 steps and polished with 4000. The class is where the lift ends: at
/// q_rel (short) or −q_rel (long), `q_rel` with a positive scalar part.
fn cheapest_shots(w0: &Vector3<f64>, w1: &Vector3<f64>, q_rel: &Quaternion, seed: u64) -> [f64; 2] {
    let mut rng = Rng(seed);
    let scale = 3.0 + w0.norm() + w1.norm();
    let mut cheapest = [f64::INFINITY; 2];
    for _ in 0..128 {
        let a = rng.unit() * (8.0 * scale * rng.next_f64());
        let b = rng.unit() * (4.0 * scale * scale * rng.next_f64());
        let Some(x) = newton_shooting(w0, w1, q_rel, [a.x, a.y, a.z, b.x, b.y, b.z], 400) else {
            continue;
        };
        let Some(x) = newton_shooting(w0, w1, q_rel, x, 4000) else {
            continue;
        };
        let shot = shoot(w0, &x, 4000);
        let (_, long) = miss(&shot, q_rel, w1);
        let class = usize::from(long);
        cheapest[class] = cheapest[class].min(shot.cost);
    }
    cheapest
}

/// The quaternion of R(0)ᵀR(1) with a positive scalar part.
///
/// The class of a path from R(0) to R(1) (π₁(SO(3)) = ℤ₂) is where its lift
/// p(t) to SU(2) from p(0) = 1 ends: at +q_rel (the short way, turning through
/// θ < π), or at −q_rel (the long way). The library's windings k are the same
/// classes: its chart curve τ runs from −s/2 to s/2 with s = (θ + 2πk)n, whose
/// lift ends at (cos(|s|/2), sin(|s|/2)s/|s|) = (−1)^k q_rel.
fn relative_quaternion(r0: &Matrix3<f64>, r1: &Matrix3<f64>) -> Quaternion {
    let q_rel = quaternion_of(&(r0.transpose() * r1));
    if q_rel[0] < 0.0 {
        q_rel.map(|c| -c)
    } else {
        q_rel
    }
}

/// The largest miss of the motion's end rotations and spins.
fn ends_missed_by(
    motion: &Motion,
    [r0, r1]: [&Matrix3<f64>; 2],
    [w0, w1]: [&Vector3<f64>; 2],
) -> f64 {
    let n = motion.samples();
    let omega = |k: usize| vector_at(&motion.angular_velocities, k);
    angle_between(&rotation_at(motion, 0), r0)
        .max(angle_between(&rotation_at(motion, n - 1), r1))
        .max((omega(0) - w0).norm())
        .max((omega(n - 1) - w1).norm())
}

/// p(1)·q_rel for the lift of the motion's samples R(0)ᵀR(t_k), each sample's
/// quaternion taking the sign nearer the previous one: 1 for the short class,
/// −1 for the long one.
fn lift_end(motion: &Motion, r0: &Matrix3<f64>, q_rel: &Quaternion) -> f64 {
    let mut lift = [1.0, 0.0, 0.0, 0.0];
    for k in 1..motion.samples() {
        let q = quaternion_of(&(r0.transpose() * rotation_at(motion, k)));
        let dot: f64 = (0..4).map(|i| q[i] * lift[i]).sum();
        lift = if dot < 0.0 { q.map(|c| -c) } else { q };
    }
    (0..4).map(|i| lift[i] * q_rel[i]).sum()
}

/// An isotropic minimum-acceleration problem (G = αI, m = 1, no translation)
/// from α and the rotation vectors and body-frame spins R(0), ω(0), R(1), ω(1).
fn isotropic_minimum_acceleration(alpha: f64, [r0, w0, r1, w1]: [[f64; 3]; 4]) -> String {
    format!(
        r#"{{"kind": "minimum-acceleration", "method": "relaxation",
            "body": {{"inertia": [{alpha}, {alpha}, {alpha}], "mass": 1}},
            "start": {{"rotation": {r0:?}, "position": [0, 0, 0], "velocity": [0, 0, 0], "angularVelocity": {w0:?}}},
            "end": {{"rotation": {r1:?}, "position": [0, 0, 0], "velocity": [0, 0, 0], "angularVelocity": {w1:?}}},
            "samples": 101}}"#
    )
}

#[test]
fn regression_branch_long_minimum_acceleration_returns_the_cheapest_long_extremal() {
    // Review 14, F1: `"branch": "long"` returned a long-class extremal of (20)
    // with L_a = 645.31, where multi-start shooting found one with 343.20. The
    // relaxation's single guess for each winding either left the chart (k = −1)
    // or converged to the dearer extremal (k = +1). Checked here against
    // multi-start RK4 shooting of (20) written in this file, and (20) and the
    // boundary conditions on the returned samples.
    let motion = solved(F1);
    assert_eq!(motion.branch, Some(Branch::Long));
    let r0 = rodrigues(&Vector3::new(
        0.23506964262627733,
        0.014167379457030609,
        0.24144937118088752,
    ));
    let r1 = rodrigues(&Vector3::new(
        0.4306461350256691,
        0.10274114954542683,
        0.029877322741321294,
    ));
    let w0 = Vector3::new(1.7917844067971895, 0.3216139625464879, 0.8282952967713815);
    let w1 = Vector3::new(
        -0.27798462182946065,
        0.33059548539883016,
        0.2518554646225561,
    );
    let q_rel = relative_quaternion(&r0, &r1);
    let [_, cheapest_long] = cheapest_shots(&w0, &w1, &q_rel, 14_001);
    // The returned motion meets the ends, R and ω, and is of the long class by
    // its own samples: their rotations' lift ends at −q_rel.
    let n = motion.samples();
    let omega = |k: usize| vector_at(&motion.angular_velocities, k);
    let ends = ends_missed_by(&motion, [&r0, &r1], [&w0, &w1]);
    assert!(ends < 1e-9, "the ends are missed by {ends:e}");
    let end = lift_end(&motion, &r0, &q_rel);
    assert!(
        end < -0.999_999,
        "the samples' lift ends at {end} q_rel, not −q_rel"
    );
    // (20) on the samples, through its first integral ω̈ + ω × ω̇ = c (section
    // 3.2): five-point differences over every fifth sample (h = 0.005).
    let h = 5.0 / (n - 1) as f64;
    let mut first_integrals = Vec::new();
    for k in (10..n - 10).step_by(5) {
        let [m2, m1, w, p1, p2] = [k - 10, k - 5, k, k + 5, k + 10].map(omega);
        let wd = (m2 - m1 * 8.0 + p1 * 8.0 - p2) / (12.0 * h);
        let wdd = (-m2 + m1 * 16.0 - w * 30.0 + p1 * 16.0 - p2) / (12.0 * h * h);
        first_integrals.push(wdd + w.cross(&wd));
    }
    let c = first_integrals[first_integrals.len() / 2];
    let drift = first_integrals
        .iter()
        .map(|v| (v - c).norm())
        .fold(0.0, f64::max);
    assert!(
        drift < 1e-5 * c.norm(),
        "ω̈ + ω × ω̇ drifts by {drift:e} from {c:?}"
    );
    // The reported L_a is the samples' own ∫‖ω̇‖² (Simpson, ω̇ by five-point
    // differences, one-sided at the ends), so comparing it means comparing the curve.
    let h = 1.0 / (n - 1) as f64;
    let rate = |k: usize| {
        let j = k.clamp(2, n - 3);
        let [a, b, c, d, e] = [j - 2, j - 1, j, j + 1, j + 2].map(omega);
        // The quartic through samples j − 2 … j + 2, differentiated at sample k.
        const WEIGHTS: [[f64; 5]; 5] = [
            [-25.0 / 12.0, 4.0, -3.0, 4.0 / 3.0, -0.25],
            [-0.25, -5.0 / 6.0, 1.5, -0.5, 1.0 / 12.0],
            [1.0 / 12.0, -2.0 / 3.0, 0.0, 2.0 / 3.0, -1.0 / 12.0],
            [-1.0 / 12.0, 0.5, -1.5, 5.0 / 6.0, 0.25],
            [0.25, -4.0 / 3.0, 3.0, -4.0, 25.0 / 12.0],
        ];
        let weights = WEIGHTS[k + 2 - j];
        (a * weights[0] + b * weights[1] + c * weights[2] + d * weights[3] + e * weights[4]) / h
    };
    let samples_cost = (0..n)
        .map(|k| {
            let weight = if k == 0 || k == n - 1 {
                1.0
            } else {
                2.0 + 2.0 * (k % 2) as f64
            };
            weight * rate(k).norm_squared()
        })
        .sum::<f64>()
        * h
        / 3.0;
    assert!(
        (samples_cost - motion.energy).abs() < 1e-6 * motion.energy,
        "L_a of the samples {samples_cost}, reported {}",
        motion.energy
    );
    assert!(cheapest_long.is_finite(), "shooting found no long extremal");
    assert!(
        motion.energy <= cheapest_long * (1.0 + 1e-6),
        "branch long: L_a = {} against {cheapest_long} of a long extremal by shooting",
        motion.energy
    );
}

/// Isotropic minimum-acceleration problems with boundary spins below
/// `FAST_SPIN` (2π rad/s) whose answer without `branch` is the long class:
/// α (G = αI, m = 1, no translation), then R(0), ω(0), R(1), ω(1) (rotation
/// vectors, body-frame spins). Drawn from a random sample (α in [0.5, 4.5],
/// R(0) and the relative turn uniform in angle up to π, spins uniform in
/// magnitude below 2π).
const SLOW_SPIN_LONG_WINNERS: [(f64, [[f64; 3]; 4]); 3] = [
    (
        1.4878915522778993,
        [
            [-1.8505806207566093, 1.339483788945447, -0.7934902964509793],
            [3.099331317872304, 1.3665924598023274, 2.1704719038509603],
            [1.259356647456594, -0.07718120629715162, 0.23418807626814936],
            [
                -0.2062292515869429,
                0.08001724330145159,
                0.16338661129657153,
            ],
        ],
    ),
    (
        1.0731802930126246,
        [
            [1.1292570047129145, -0.6643243957274518, 0.16027574381875845],
            [-2.3204160748150016, -1.3125900929411785, 2.5868126248438146],
            [
                1.7300144718313524,
                -1.1560666565738413,
                -0.42016197392848925,
            ],
            [-3.172794149461808, 0.9993896988045272, 4.968389657987198],
        ],
    ),
    (
        3.2427360026996546,
        [
            [
                -0.2661300279561834,
                -0.2070757400177944,
                0.017866540538714167,
            ],
            [0.8513285692787083, 4.576579725418008, -0.544976283064142],
            [-0.3521896104786272, -1.6107582886655023, 1.913336457674826],
            [
                -0.012540944409225653,
                1.8099306282067025,
                -1.6275922069086648,
            ],
        ],
    ),
];

#[test]
fn a_slow_spin_default_long_answer_is_no_dearer_than_shooting_finds() {
    // Without `branch`, slow spins are searched in the centred chart only (the
    // moving frame's search runs for fast spins and for "branch": "long"), and
    // that chart's Newton iteration can end on a dearer long extremal (F1
    // above). Where the default's answer is long it must still be no dearer
    // than any extremal of either class that multi-start shooting finds. (In
    // 9,000 random slow-spin problems, 2,685 with a long answer, the moving
    // frame's search of both classes never found a cheaper motion for those.)
    for (i, (alpha, [r0, w0, r1, w1])) in SLOW_SPIN_LONG_WINNERS.into_iter().enumerate() {
        let motion = solved(&isotropic_minimum_acceleration(alpha, [r0, w0, r1, w1]));
        assert_eq!(motion.branch, Some(Branch::Long), "case {i}");
        let [w0, w1] = [w0, w1].map(Vector3::from);
        assert!(w0.norm().max(w1.norm()) < 2.0 * PI, "case {i}: not slow");
        let q_rel = relative_quaternion(
            &rodrigues(&Vector3::from(r0)),
            &rodrigues(&Vector3::from(r1)),
        );
        // L_a = α∫‖ω̇‖² (no translation). From these seeds shooting reaches the
        // default's own extremal (to 1e-8), so a dearer default answer fails.
        let [short, long] = cheapest_shots(&w0, &w1, &q_rel, 15_050 + i as u64).map(|c| alpha * c);
        assert!(
            long.is_finite(),
            "case {i}: shooting found no long extremal"
        );
        assert!(
            motion.energy <= short.min(long) * (1.0 + 1e-6),
            "case {i}: L_a = {} against {short} (short) and {long} (long) by shooting",
            motion.energy
        );
    }
}

/// Isotropic minimum-acceleration problems with slow boundary spins whose
/// answer without `branch` was the short class although the long class has a
/// cheaper extremal (review 16), in the format of [`SLOW_SPIN_LONG_WINNERS`],
/// each with a seed from which [`cheapest_shots`] reaches that extremal (from
/// others it finds only dearer ones of both classes).
/// Found by a random search (α in [0.5, 4.5], R(0) uniform in angle up to π,
/// the relative turn θ in [0.15, 0.25] or [0.1, 0.35], spins uniform in
/// magnitude in [3.5, 2π)): 3 of 15,000 such problems, and 1 of 45,000 with
/// θ and the spins as in [`SLOW_SPIN_LONG_WINNERS`], by 0.01%.
const SHORT_ANSWERS_WITH_A_CHEAPER_LONG_CLASS: [(f64, [[f64; 3]; 4], u64); 2] = [
    (
        3.2215659832191994,
        [
            [0.6661920886623903, -0.066227836747611, 1.3777915470669162],
            [2.4193643803767877, -5.587659091042424, 0.02286989069514039],
            [0.7141614057608504, -0.07380540149298516, 1.1945004618834232],
            [5.323381966224878, 2.974949070310769, -1.3670077002022025],
        ],
        16_004,
    ),
    (
        2.563177681494095,
        [
            [-0.4752321506578873, -0.967529204540551, 2.6609557829492516],
            [4.4680757301346095, -0.7428254512281747, 4.244976768490041],
            [-0.7121157898170714, -0.6638824062898514, 2.469753012419156],
            [4.191957307644707, -0.4047638418239474, -4.28479773512136],
        ],
        16_102,
    ),
];

#[test]
fn regression_default_minimum_acceleration_searches_the_long_class_when_short_wins() {
    // Review 16: without `branch`, slow spins were searched in the centred
    // chart only, where one long winding left the chart and the other reached
    // a far dearer extremal of (20); the default returned the short class,
    // L_a = 912.97 and 659.31, where long extremals of 631.93 and 576.94
    // exist (and `"branch": "long"`, which also searches the moving frame,
    // found them). Checked against multi-start RK4 shooting of (20), and the
    // boundary conditions and the class on the returned samples.
    for (i, (alpha, [r0, w0, r1, w1], seed)) in SHORT_ANSWERS_WITH_A_CHEAPER_LONG_CLASS
        .into_iter()
        .enumerate()
    {
        let motion = solved(&isotropic_minimum_acceleration(alpha, [r0, w0, r1, w1]));
        let [r0, r1] = [r0, r1].map(|r| rodrigues(&Vector3::from(r)));
        let [w0, w1] = [w0, w1].map(Vector3::from);
        assert!(w0.norm().max(w1.norm()) < 2.0 * PI, "case {i}: not slow");
        let ends = ends_missed_by(&motion, [&r0, &r1], [&w0, &w1]);
        assert!(ends < 1e-9, "case {i}: the ends are missed by {ends:e}");
        let q_rel = relative_quaternion(&r0, &r1);
        // L_a = α∫‖ω̇‖² (no translation). The old answers, short, cost 44%
        // and 14% more than the long extremal shooting reaches.
        let [short, long] = cheapest_shots(&w0, &w1, &q_rel, seed).map(|c| alpha * c);
        assert!(
            motion.energy <= short.min(long) * (1.0 + 1e-6),
            "case {i}: L_a = {} ({:?}) against {long} (long) and {short} (short) by shooting",
            motion.energy,
            motion.branch
        );
        // The answer is that extremal of (20), not merely as cheap.
        assert!(
            (motion.energy - long).abs() < 1e-6 * long,
            "case {i}: L_a = {} against {long} of the long extremal by shooting",
            motion.energy
        );
        assert_eq!(motion.branch, Some(Branch::Long), "case {i}");
        let end = lift_end(&motion, &r0, &q_rel);
        assert!(
            end < -0.999_999,
            "case {i}: the samples' lift ends at {end} q_rel, not −q_rel"
        );
    }
}
