#![cfg(not(target_arch = "wasm32"))]
//! `solve` and `solve_poses_into` end to end: the method `auto` picks, the
//! boundary conditions at the first and last samples, independence of the
//! output sampling, the poses-only path, and errors the solvers report.

use nalgebra::{Matrix3, Vector3};
use se3_motion::closed_form::ClosedFormGeodesic;
use se3_motion::{
    so3, solve, solve_poses_into, Error, Kind, Method, MethodChoice, Motion, MotionSummary, Problem,
};

fn paper(kind: &str, inertia: &str, method: &str, samples: usize) -> Problem {
    let json = format!(
        r#"{{ "kind": "{kind}", "method": "{method}",
  "body": {{ "inertia": {inertia}, "mass": 12 }},
  "start": {{ "rotation": [0, 0, 0], "position": [0, 0, 0],
             "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] }},
  "end": {{ "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966],
           "position": [8, 10, 12], "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] }},
  "samples": {samples} }}"#
    );
    Problem::from_json(&json).unwrap_or_else(|e| panic!("valid problem: {e}"))
}

const CUBE: &str = "[4, 4, 4]";
const SLAB: &str = "[52, 4, 52]";

fn solved(p: &Problem) -> Motion {
    solve(p).unwrap_or_else(|e| panic!("solves: {e}"))
}

fn rotation(m: &Motion, k: usize) -> Matrix3<f64> {
    let p = &m.poses[16 * k..16 * k + 16];
    Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

fn vec3(v: &[f64], k: usize) -> Vector3<f64> {
    Vector3::from_column_slice(&v[3 * k..3 * k + 3])
}

#[test]
fn auto_picks_the_documented_method() {
    let cases = [
        ("geodesic", CUBE, Method::ClosedForm),
        ("geodesic", SLAB, Method::ClosedForm),
        ("geodesic", "[3, 4, 5]", Method::Relaxation),
        ("minimum-acceleration", CUBE, Method::Relaxation),
        ("minimum-acceleration", SLAB, Method::Relaxation),
    ];
    for (kind, inertia, method) in cases {
        let m = solved(&paper(kind, inertia, "auto", 11));
        assert_eq!(m.method, method, "{kind} {inertia}");
        assert_eq!(m.mesh.is_some(), method == Method::Relaxation);
        assert_eq!(m.singularity_margin.is_some(), method == Method::Projection);
        assert_eq!(m.branch.is_some(), method != Method::Projection);
        assert!(
            m.energy.is_finite() && m.energy > 0.0,
            "energy {}",
            m.energy
        );
    }
    // The paper's truncated series (25) is the relaxation's: auto keeps it for the slab.
    let truncated = Problem::from_json(&paper("geodesic", SLAB, "auto", 11).to_json().replace(
        "\"kinematics\":\"exact\"",
        "\"kinematics\":\"truncated-series\"",
    ))
    .expect("valid");
    assert_eq!(truncated.resolved_method(), Method::Relaxation);
}

#[test]
fn every_method_meets_the_boundary_conditions() {
    let cases = [
        ("geodesic", CUBE, "closed-form"),
        ("geodesic", CUBE, "relaxation"),
        ("geodesic", SLAB, "relaxation"),
        ("geodesic", SLAB, "projection"),
        ("minimum-acceleration", CUBE, "relaxation"),
        ("minimum-acceleration", CUBE, "projection"),
        ("minimum-acceleration", SLAB, "projection"),
    ];
    for (kind, inertia, method) in cases {
        let p = paper(kind, inertia, method, 21);
        let m = solved(&p);
        let (a, b) = (&p.boundary().start, &p.boundary().end);
        let last = 20;
        assert!(
            so3::angle_between(&rotation(&m, 0), &a.rotation) < 1e-9,
            "{method}"
        );
        assert!(
            so3::angle_between(&rotation(&m, last), &b.rotation) < 1e-9,
            "{method}"
        );
        assert!((vec3(&m.positions, 0) - a.position).norm() < 1e-9);
        assert!((vec3(&m.positions, last) - b.position).norm() < 1e-9);
        if p.kind() == Kind::MinimumAcceleration {
            let w0 = vec3(&m.angular_velocities, 0);
            let w1 = vec3(&m.angular_velocities, last);
            assert!(
                (w0 - a.angular_velocity).norm() < 1e-6,
                "{method} ω(0) = {w0}"
            );
            assert!(
                (w1 - b.angular_velocity).norm() < 1e-6,
                "{method} ω(1) = {w1}"
            );
            assert!((vec3(&m.velocities, 0) - a.velocity).norm() < 1e-9);
            assert!((vec3(&m.velocities, last) - b.velocity).norm() < 1e-9);
        }
    }
}

#[test]
fn the_motion_does_not_depend_on_the_number_of_samples() {
    // t = k/10 and t = 10k/100 are the same double, so the coarse samples are
    // exactly a subset of the fine ones.
    for (kind, inertia) in [
        ("geodesic", SLAB),
        ("minimum-acceleration", CUBE),
        ("minimum-acceleration", SLAB),
    ] {
        let coarse = solved(&paper(kind, inertia, "auto", 11));
        let fine = solved(&paper(kind, inertia, "auto", 101));
        for k in 0..11 {
            assert_eq!(coarse.times[k], fine.times[10 * k]);
            let d = so3::angle_between(&rotation(&coarse, k), &rotation(&fine, 10 * k));
            assert!(
                d < 1e-12,
                "{kind} {inertia}: {d} rad at t = {}",
                coarse.times[k]
            );
        }
        assert!((coarse.energy - fine.energy).abs() <= 1e-12 * fine.energy);
    }
}

#[test]
fn poses_only_path_matches_solve() {
    for (kind, inertia, method) in [
        ("geodesic", CUBE, "closed-form"),
        ("geodesic", SLAB, "relaxation"),
        ("minimum-acceleration", SLAB, "projection"),
    ] {
        let p = paper(kind, inertia, method, 33);
        let m = solved(&p);
        let mut out = vec![f64::NAN; 16 * 33];
        let summary = solve_poses_into(&p, &mut out).expect("solves");
        assert_eq!(out, m.poses, "{method}");
        assert_eq!(summary, m.summary(), "{method}");
    }
    let p = paper("geodesic", SLAB, "relaxation", 33);
    let e = solve_poses_into(&p, &mut [0.0; 16]).expect_err("short buffer");
    assert_eq!(e.field(), "out");
}

/// The projection's poses-only path writes its matrices straight from the
/// paired sweep (and its ω only feeds the predictor): the same poses as the
/// full sampling, to rounding, at every sample count the sweeps treat apart.
#[test]
fn projection_poses_only_path_matches_solve() {
    for kind in ["geodesic", "minimum-acceleration"] {
        for inertia in [CUBE, SLAB] {
            for samples in [2, 3, 4, 7, 8, 101, 1001] {
                let p = paper(kind, inertia, "projection", samples);
                let m = solved(&p);
                let mut out = vec![f64::NAN; 16 * samples];
                let summary = solve_poses_into(&p, &mut out).expect("solves");
                let full = m.summary();
                let (a, b) = (summary.singularity_margin, full.singularity_margin);
                let (a, b) = (a.expect("projection"), b.expect("projection"));
                assert!((a - b).abs() <= 1e-14 * b, "σ_min {a} vs {b}");
                assert_eq!(
                    MotionSummary {
                        singularity_margin: None,
                        ..summary
                    },
                    MotionSummary {
                        singularity_margin: None,
                        ..full
                    },
                    "{kind} {inertia} {samples}"
                );
                for k in 0..samples {
                    let (a, b) = (&out[16 * k..16 * k + 16], &m.poses[16 * k..16 * k + 16]);
                    let worst = a
                        .iter()
                        .zip(b)
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max);
                    assert!(
                        worst <= 1e-13,
                        "{kind} {inertia} {samples}: {worst} at sample {k}"
                    );
                    assert_eq!([a[3], a[7], a[11], a[15]], [0.0, 0.0, 0.0, 1.0]);
                }
            }
        }
    }
}

#[test]
fn relaxation_of_an_isotropic_geodesic_is_the_closed_form() {
    let exact = solved(&paper("geodesic", CUBE, "closed-form", 51));
    let relaxed = solved(&paper("geodesic", CUBE, "relaxation", 51));
    for k in 0..51 {
        let d = so3::angle_between(&rotation(&exact, k), &rotation(&relaxed, k));
        assert!(d < 1e-9, "{d} rad at sample {k}");
    }
    assert!((exact.energy - relaxed.energy).abs() < 1e-9 * exact.energy);
}

#[test]
fn slab_energies_are_ordered() {
    // energy(relaxation) < energy(projection) < energy(bi-invariant closed form)
    let relaxed = solved(&paper("geodesic", SLAB, "relaxation", 11));
    let projected = solved(&paper("geodesic", SLAB, "projection", 11));
    let p = paper("geodesic", SLAB, "relaxation", 11);
    let bi_invariant = ClosedFormGeodesic::bi_invariant(p.body(), p.boundary())
        .expect("off the half-turn")
        .energy();
    assert!(
        relaxed.energy < projected.energy && projected.energy < bi_invariant,
        "{} < {} < {}",
        relaxed.energy,
        projected.energy,
        bi_invariant
    );
}

#[test]
fn a_relaxation_that_cannot_converge_is_an_error_not_a_motion() {
    let json = r#"{ "kind": "minimum-acceleration", "method": "relaxation",
      "body": { "inertia": [4, 4, 4], "mass": 12 },
      "start": { "rotation": [0, 0, 0], "position": [0, 0, 0],
                 "angularVelocity": [300, -200, 250], "velocity": [1, 1, 1] },
      "end": { "rotation": [0.5, 1, 1.5], "position": [8, 10, 12],
               "angularVelocity": [-250, 300, 200], "velocity": [1, 5, 3] },
      "maxIterations": 1 }"#;
    let p = Problem::from_json(json).expect("valid problem");
    match solve(&p) {
        Err(e @ Error::NotConverged { .. }) => {
            assert_eq!(e.code(), "not-converged");
            assert!(e.to_string().contains("iterations"), "{e}");
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

/// Minimum acceleration of a cube spinning at 10–19 rad/s at the ends: the
/// relaxation's curve turns further than the exponential chart of (7) reaches
/// in one class (the first) or in both (the second). (Both were replaced in
/// session 17, when the turns about the mean spin solved more classes of the old ones.)
const FAST_SPINS: [&str; 2] = [
    r#"{ "kind": "minimum-acceleration", "method": "METHOD",
  "body": { "inertia": [0.843998860727318, 0.843998860727318, 0.843998860727318],
            "mass": 9.432532280558727 },
  "start": { "rotation": [-1.3220733409990224, -1.7010185262065067, -1.04170790323065],
             "position": [0, 0, 0],
             "angularVelocity": [-0.5375887774792881, 10.142576804654615, 10.048017472064458],
             "velocity": [-0.9630702990576783, -11.630088487589237, -4.086086905670575] },
  "end": { "rotation": [-0.3442445021409579, -1.336063082928884, 0.3525716638563341],
           "position": [-0.09401821230123097, -2.627985399343686, 3.739641666882102],
           "angularVelocity": [6.8859140104283725, 3.265221698360345, 13.205235782097315],
           "velocity": [-10.860277283681125, -11.13260041813439, -3.782646326183773] },
  "samples": 41 BRANCH }"#,
    r#"{ "kind": "minimum-acceleration", "method": "METHOD",
  "body": { "inertia": [0.1341112588698778, 0.1341112588698778, 0.1341112588698778],
            "mass": 7.696001463642881 },
  "start": { "rotation": [1.1464972399355213, 0.170926981222856, 0.27742599959589453],
             "position": [0, 0, 0],
             "angularVelocity": [-6.685457988029347, -13.77754904195946, 9.49117157173801],
             "velocity": [-9.757860974349748, 3.9502262628500446, -5.186000458277953] },
  "end": { "rotation": [-0.029862549587357456, -1.4005826895218219, 0.14070356256503658],
           "position": [5.121333265921219, -6.693546231548757, -4.892304587767441],
           "angularVelocity": [-10.403983437766675, 1.4167560765969012, -8.3513109846651],
           "velocity": [-11.532208156762344, -1.5897536397870127, 2.40120023904435] },
  "samples": 41 BRANCH }"#,
];

fn fast_spins(case: usize, method: &str, branch: &str) -> Problem {
    let json = FAST_SPINS[case]
        .replace("METHOD", method)
        .replace("BRANCH", branch);
    Problem::from_json(&json).unwrap_or_else(|e| panic!("valid problem: {e}"))
}

/// `auto` returns the cheapest motion it found where the relaxation of the
/// cheaper class fails: the other class's, or the projection's.
#[test]
fn auto_falls_back_to_the_cheapest_motion_found_where_the_relaxation_cannot_converge() {
    let mut methods = Vec::new();
    for case in 0..FAST_SPINS.len() {
        match solve(&fast_spins(case, "relaxation", "")) {
            Err(e @ Error::NotConverged { .. }) => {
                assert!(e.to_string().contains("exponential chart"), "{e}")
            }
            other => panic!("case {case}: expected NotConverged, got {other:?}"),
        }
        // Every feasible motion there is: each class's relaxation, and the projection.
        let mut found: Vec<Motion> = ["short", "long"]
            .iter()
            .filter_map(|b| {
                solve(&fast_spins(
                    case,
                    "relaxation",
                    &format!(r#", "branch": "{b}""#),
                ))
                .ok()
            })
            .collect();
        found.push(solved(&fast_spins(case, "projection", "")));
        let cheapest = found
            .iter()
            .min_by(|a, b| a.energy.total_cmp(&b.energy))
            .expect("the projection at least");
        let p = fast_spins(case, "auto", "");
        assert_eq!(p.resolved_method(), Method::Relaxation);
        let m = solved(&p);
        assert_eq!(
            (m.method, m.branch),
            (cheapest.method, cheapest.branch),
            "case {case}"
        );
        assert_eq!(m.energy, cheapest.energy, "case {case}");
        assert_eq!(m.poses, cheapest.poses, "case {case}");
        methods.push(m.method);
        let (a, b) = (&p.boundary().start, &p.boundary().end);
        let last = p.samples() - 1;
        assert!(so3::angle_between(&rotation(&m, 0), &a.rotation) < 1e-9);
        assert!(so3::angle_between(&rotation(&m, last), &b.rotation) < 1e-9);
        assert!((vec3(&m.positions, last) - b.position).norm() < 1e-9);
        assert!((vec3(&m.angular_velocities, 0) - a.angular_velocity).norm() < 1e-6);
        assert!((vec3(&m.angular_velocities, last) - b.angular_velocity).norm() < 1e-6);
        assert!((vec3(&m.velocities, last) - b.velocity).norm() < 1e-9);
        // The poses-only path takes the same way.
        let mut poses = vec![0.0; 16 * p.samples()];
        let summary = solve_poses_into(&p, &mut poses).expect("solves");
        assert_eq!(summary.method, m.method);
        assert_eq!(poses, m.poses);
        // A way round asked for is the relaxation's alone: no fallback then.
        for branch in ["short", "long"] {
            let asked = solve(&fast_spins(
                case,
                "auto",
                &format!(r#", "branch": "{branch}""#),
            ));
            let relaxed = solve(&fast_spins(
                case,
                "relaxation",
                &format!(r#", "branch": "{branch}""#),
            ));
            match (asked, relaxed) {
                (Ok(x), Ok(y)) => assert_eq!(x.poses, y.poses),
                (Err(x), Err(y)) => assert_eq!(x.to_string(), y.to_string()),
                (x, y) => panic!("case {case} {branch}: auto {x:?}, relaxation {y:?}"),
            }
        }
    }
    // Both kinds of fallback are exercised.
    assert_eq!(methods, [Method::Relaxation, Method::Projection]);
}

/// Regression (session 18): where the centred search failed one class, and the
/// moving frame found that class but failed the other, the moving frame's motion
/// was dropped, so `auto` fell back to the projection (here 14,495) although the
/// relaxation had found a cheaper motion (10,487).
#[test]
fn regression_auto_keeps_a_class_only_the_moving_frame_found() {
    let json = r#"{ "kind": "minimum-acceleration", "method": "METHOD",
  "body": { "inertia": [0.36694652026610075, 0.36694652026610075, 0.36694652026610075],
            "mass": 4.47411601117781 },
  "start": { "rotation": [-0.013100631576569497, -0.8863682500196157, 0.7171099292628632],
             "position": [0, 0, 0],
             "angularVelocity": [-17.884494460759228, -14.873334072720903, 24.38792399253979],
             "velocity": [5.045010754919226, -9.863898400023157, 4.6099213482195065] },
  "end": { "rotation": [-0.06285727714179994, -0.060712962742849964, 0.0005839008329972292],
           "position": [5.109377646812042, 1.7420572165045465, 5.904193146966135],
           "angularVelocity": [-13.640309784984433, 3.697827904646335, -3.1916344793079476],
           "velocity": [-11.562469174492579, 3.2102004741798345, -0.06260594607913404] },
  "samples": 41 BRANCH }"#;
    let problem = |method: &str, branch: &str| {
        let json = json.replace("METHOD", method).replace("BRANCH", branch);
        Problem::from_json(&json).unwrap_or_else(|e| panic!("valid problem: {e}"))
    };
    let classes: Vec<Motion> = ["short", "long"]
        .iter()
        .filter_map(|b| solve(&problem("relaxation", &format!(r#", "branch": "{b}""#))).ok())
        .collect();
    assert_eq!(classes.len(), 1, "one class converges");
    let found = &classes[0];
    let projection = solved(&problem("projection", ""));
    assert!(
        found.energy < projection.energy,
        "{} vs {}",
        found.energy,
        projection.energy
    );
    // The other class fails, and `auto` returns the motion of the one found.
    assert!(matches!(
        solve(&problem("relaxation", "")),
        Err(Error::NotConverged { .. })
    ));
    let auto = solved(&problem("auto", ""));
    assert_eq!(
        (auto.method, auto.branch),
        (Method::Relaxation, found.branch)
    );
    assert_eq!(auto.poses, found.poses);
}

/// Regression: a geodesic that did not converge was told to "reduce the
/// boundary velocities", which geodesics do not use; and one iteration read
/// "after 1 iterations".
#[test]
fn geodesic_failure_hints_do_not_mention_velocities() {
    for max_iterations in [1, 2] {
        let json = format!(
            r#"{{ "kind": "geodesic", "method": "relaxation",
              "body": {{ "inertia": [52, 4, 52], "mass": 12 }},
              "start": {{ "rotation": [0, 0, 0], "position": [0, 0, 0] }},
              "end": {{ "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966],
                       "position": [8, 10, 12] }},
              "mesh": 40, "tolerance": 1e-14, "maxIterations": {max_iterations} }}"#
        );
        let p = Problem::from_json(&json).expect("valid problem");
        match solve(&p) {
            Err(e @ Error::NotConverged { .. }) => {
                let text = e.to_string();
                assert_eq!(e.field(), "maxIterations", "{text}");
                assert!(!text.contains("velocit"), "{text}");
                assert!(text.contains("raise maxIterations"), "{text}");
                assert!(!text.contains(" 1 iterations"), "{text}");
            }
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }
    // A minimum-acceleration failure still suggests smaller velocities.
    let json = r#"{ "kind": "minimum-acceleration", "method": "relaxation",
      "body": { "inertia": [4, 4, 4], "mass": 12 },
      "start": { "rotation": [0, 0, 0], "position": [0, 0, 0],
                 "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] },
      "end": { "rotation": [0.5, 1, 1.5], "position": [8, 10, 12],
               "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] },
      "mesh": 40, "tolerance": 1e-14, "maxIterations": 1 }"#;
    match solve(&Problem::from_json(json).expect("valid problem")) {
        Err(e @ Error::NotConverged { .. }) => {
            assert!(
                e.to_string().contains("reduce the boundary velocities"),
                "{e}"
            );
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

/// Regression: with `"maxIterations": 1` the message read "did not converge
/// after 6 iterations", which looked like the limit had been ignored: the
/// count is over every Newton solve (the automatic mesh's levels, both ways
/// round), the limit is per solve. The message now says so, and the count is
/// more than the limit here, so the wording is what tells them apart.
#[test]
fn regression_not_converged_iterations_read_as_a_total_over_all_solves() {
    let json = r#"{ "kind": "geodesic", "method": "relaxation",
      "body": { "inertia": [50, 4, 52], "mass": 12 },
      "start": { "rotation": [0, 0, 0], "position": [0, 0, 0] },
      "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966],
               "position": [8, 10, 12] },
      "tolerance": 1e-14, "maxIterations": 1 }"#;
    match solve(&Problem::from_json(json).expect("valid problem")) {
        Err(e @ Error::NotConverged { iterations, .. }) => {
            let text = e.to_string();
            assert!(iterations > 1, "{text}");
            let count = format!("({iterations} Newton iterations in all its solves, residual ");
            assert!(text.contains(&count), "{text}");
            assert!(text.contains("(the limit of each Newton solve)"), "{text}");
            assert!(!text.contains("after"), "{text}");
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn problem_validation_reports_the_solvers_own_errors() {
    // Problem rejects requests a method cannot serve with the message the
    // method itself would give, so the CLI and JS users see one wording.
    let g = paper("geodesic", "[3, 4, 5]", "relaxation", 11);
    let e = g
        .clone()
        .with_method(MethodChoice::ClosedForm)
        .expect_err("anisotropic closed form");
    let direct = ClosedFormGeodesic::new(g.body(), g.boundary()).expect_err("refuses");
    assert_eq!(e, direct);
}
