#![cfg(not(target_arch = "wasm32"))]
//! Every bad input of the problem format gets its specific error: the field path
//! and the gist of the reason. Valid edge cases are accepted.

use nalgebra::{Matrix3, Vector3};
use se3_motion::problem::{MAX_SAMPLES, QUATERNION_NORM_TOLERANCE};
use se3_motion::{
    so3, Body, BoundaryConditions, Endpoint, Error, Kind, Method, MethodChoice, Problem,
    RelaxationOptions, Value,
};

/// The paper's section-5 boundary conditions, on the slab, as a minimum-acceleration problem.
const PAPER: &str = r#"{
  "kind": "minimum-acceleration",
  "body": { "inertia": [4, 4, 4], "mass": 12 },
  "start": { "rotation": [0, 0, 0], "position": [0, 0, 0],
             "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] },
  "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966],
           "position": [8, 10, 12], "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] },
  "samples": 101
}"#;

fn base() -> Value {
    serde_json::from_str(PAPER).expect("valid JSON")
}

/// The value at a path of object keys and array indices.
fn slot<'a>(v: &'a mut Value, path: &str) -> &'a mut Value {
    let mut v = v;
    for key in path.split('.') {
        v = match v {
            Value::Object(entries) => {
                if !entries.iter().any(|(k, _)| k == key) {
                    entries.push((key.to_owned(), Value::Null));
                }
                entries
                    .iter_mut()
                    .find(|(k, _)| k == key)
                    .map(|(_, v)| v)
                    .expect("just inserted")
            }
            Value::Array(items) => &mut items[key.parse::<usize>().expect("an index")],
            other => panic!("cannot descend into {other:?} at {key}"),
        };
    }
    v
}

fn with(mut v: Value, path: &str, new: Value) -> Value {
    *slot(&mut v, path) = new;
    v
}

fn json(text: &str) -> Value {
    serde_json::from_str(text).expect("valid JSON")
}

fn without(mut v: Value, path: &str) -> Value {
    let (parent, key) = match path.rsplit_once('.') {
        Some((p, k)) => (Some(p), k),
        None => (None, path),
    };
    let target = match parent {
        Some(p) => slot(&mut v, p),
        None => &mut v,
    };
    if let Value::Object(entries) = target {
        entries.retain(|(k, _)| k != key);
    }
    v
}

fn geodesic(v: Value) -> Value {
    with(v, "kind", "geodesic".into())
}

#[track_caller]
fn error(v: &Value) -> Error {
    match Problem::from_value(v) {
        Ok(p) => panic!("accepted a bad problem: {p:?}"),
        Err(e) => e,
    }
}

/// Asserts the error's field and that its reason contains every gist.
#[track_caller]
fn assert_error(v: &Value, field: &str, gists: &[&str]) {
    let e = error(v);
    assert_eq!(e.field(), field, "wrong field in `{e}`");
    let text = e.to_string();
    for gist in gists {
        assert!(text.contains(gist), "`{text}` does not mention `{gist}`");
    }
    assert!(!text.contains('\n'), "multi-line message `{text}`");
}

#[track_caller]
fn accepted(v: &Value) -> Problem {
    Problem::from_value(v).unwrap_or_else(|e| panic!("rejected a valid problem: {e}"))
}

#[test]
fn the_paper_problem_is_valid() {
    let p = accepted(&base());
    assert_eq!(p.kind(), Kind::MinimumAcceleration);
    assert_eq!(p.method(), MethodChoice::Auto);
    assert_eq!(p.resolved_method(), Method::Relaxation);
    assert_eq!(p.samples(), 101);
    assert_eq!(p.boundary().end.velocity, Vector3::new(1.0, 5.0, 3.0));
    let sigma = Vector3::new(
        std::f64::consts::FRAC_PI_6,
        std::f64::consts::FRAC_PI_3,
        std::f64::consts::FRAC_PI_2,
    );
    assert!((p.boundary().end.rotation - so3::exp(&sigma)).abs().max() < 1e-15);
    assert_eq!(p.relaxation_options(), &RelaxationOptions::default());
    // from_json and FromStr agree with from_value.
    assert_eq!(Problem::from_json(PAPER).expect("valid"), p);
    assert_eq!(PAPER.parse::<Problem>().expect("valid"), p);
}

#[test]
fn numbers_parse_correctly_rounded() {
    // The same f64 as JSON.parse in JS, so the CLI and the wasm API agree bit for bit.
    let digits = ["0.1", "2.2250738585072014e-308", "1.000000000000000222"];
    let text = PAPER.replace(
        "\"position\": [8, 10, 12]",
        &format!(
            "\"position\": [{}, {}, {}]",
            digits[0], digits[1], digits[2]
        ),
    );
    let p = Problem::from_json(&text).expect("valid");
    let parsed: Vec<f64> = digits
        .iter()
        .map(|d| d.parse().expect("a number"))
        .collect();
    assert_eq!(p.boundary().end.position.as_slice(), &parsed[..3]);
}

#[test]
fn the_example_message_of_the_issue() {
    let e = error(&with(base(), "end.rotation", json("[0, 0]")));
    assert_eq!(
        e.to_string(),
        "end.rotation: expected 3 finite numbers, got an array of 2"
    );
    assert_eq!(e.code(), "invalid-input");
}

#[test]
fn non_finite_numbers_name_the_element() {
    for (path, field) in [
        ("start.rotation.1", "start.rotation[1]"),
        ("end.position.2", "end.position[2]"),
        ("start.angularVelocity.0", "start.angularVelocity[0]"),
        ("end.velocity.1", "end.velocity[1]"),
        ("body.inertia.0", "body.inertia[0]"),
    ] {
        assert_error(
            &with(base(), path, f64::NAN.into()),
            field,
            &["finite", "NaN"],
        );
        assert_error(
            &with(base(), path, f64::INFINITY.into()),
            field,
            &["finite", "Infinity"],
        );
    }
    assert_error(
        &with(base(), "body.mass", f64::NEG_INFINITY.into()),
        "body.mass",
        &["finite", "-Infinity"],
    );
    assert_error(
        &with(base(), "tolerance", f64::NAN.into()),
        "tolerance",
        &["finite", "NaN"],
    );
    let q = with(
        without(base(), "end.rotation"),
        "end.quaternion",
        Value::from(vec![0.0, f64::NAN, 0.0, 1.0]),
    );
    assert_error(&q, "end.quaternion[1]", &["finite", "NaN"]);
}

#[test]
fn absurd_magnitudes_are_rejected() {
    assert_error(
        &with(base(), "end.position.0", 1e300.into()),
        "end.position[0]",
        &["at most 1e15", "1e300"],
    );
    assert_error(
        &with(base(), "body.mass", 1e16.into()),
        "body.mass",
        &["at most"],
    );
    assert_error(
        &with(
            base(),
            "body",
            json(r#"{"box": [1e10, 1e10, 1e10], "mass": 1e10}"#),
        ),
        "body.box",
        &["exceed"],
    );
}

#[test]
fn wrong_array_lengths() {
    assert_error(
        &with(base(), "start.position", json("[1, 2, 3, 4]")),
        "start.position",
        &["expected 3 finite numbers, got an array of 4"],
    );
    assert_error(
        &with(base(), "body.inertia", json("[]")),
        "body.inertia",
        &["expected 3 finite numbers, got an empty array"],
    );
    let q = with(
        without(base(), "start.rotation"),
        "start.quaternion",
        json("[0, 0, 1]"),
    );
    assert_error(
        &q,
        "start.quaternion",
        &["expected 4 finite numbers, got an array of 3"],
    );
}

#[test]
fn missing_fields() {
    assert_error(&without(base(), "kind"), "kind", &["missing", "geodesic"]);
    assert_error(&without(base(), "body"), "body", &["missing", "inertia"]);
    assert_error(&without(base(), "start"), "start", &["missing"]);
    assert_error(&without(base(), "end"), "end", &["missing"]);
    assert_error(&without(base(), "body.mass"), "body.mass", &["missing"]);
    assert_error(
        &without(base(), "body.inertia"),
        "body.inertia",
        &["missing", "box"],
    );
    assert_error(
        &without(base(), "end.position"),
        "end.position",
        &["missing"],
    );
    assert_error(
        &without(base(), "start.rotation"),
        "start.rotation",
        &["missing", "quaternion"],
    );
}

#[test]
fn boundary_velocities_required_for_minimum_acceleration_only() {
    assert_error(
        &without(base(), "end.angularVelocity"),
        "end.angularVelocity",
        &["missing", "minimum-acceleration"],
    );
    assert_error(
        &without(base(), "start.velocity"),
        "start.velocity",
        &["missing", "minimum-acceleration"],
    );
    assert_error(
        &with(base(), "start.velocity", Value::Null),
        "start.velocity",
        &["got null"],
    );
    // A geodesic ignores them: absent, null or given, they do not matter...
    let mut g = geodesic(base());
    for path in [
        "start.angularVelocity",
        "start.velocity",
        "end.angularVelocity",
        "end.velocity",
    ] {
        g = without(g, path);
    }
    let bare = accepted(&g);
    assert_eq!(bare.boundary().start.velocity, Vector3::zeros());
    accepted(&with(g.clone(), "end.velocity", Value::Null));
    accepted(&geodesic(base()));
    // ...but when present they must still be well formed.
    assert_error(
        &with(g, "end.velocity", json("[1, 2]")),
        "end.velocity",
        &["expected 3 finite numbers, got an array of 2"],
    );
}

#[test]
fn unknown_fields_at_every_level() {
    let e = error(&with(base(), "start.angularVelocty", json("[1, 2, 3]")));
    assert_eq!(e.field(), "start.angularVelocty");
    let text = e.to_string();
    assert!(text.contains("unknown field"), "{text}");
    assert!(text.contains("did you mean \"angularVelocity\"?"), "{text}");
    assert!(text.contains("\"quaternion\""), "{text}");
    assert_error(
        &with(base(), "sample", 10.0.into()),
        "sample",
        &["unknown field", "did you mean \"samples\"?"],
    );
    assert_error(
        &with(base(), "body.density", 1.0.into()),
        "body.density",
        &["unknown field", "\"inertia\", \"box\", \"mass\""],
    );
    assert_error(
        &with(base(), "end.colour", "red".into()),
        "end.colour",
        &["unknown field"],
    );
    // Keys that are not plain names are quoted, so the path stays readable and one line.
    assert_error(&with(base(), "", 1.0.into()), "\"\"", &["unknown field"]);
    let odd = with(
        base(),
        "body",
        json(r#"{"inertia": [4, 4, 4], "mass": 12, "a\nb": 1}"#),
    );
    assert_error(&odd, "body.\"a\\nb\"", &["unknown field"]);
}

#[test]
fn duplicate_fields() {
    let text = PAPER.replace("\"samples\": 101", "\"samples\": 101, \"samples\": 11");
    let e = Problem::from_json(&text).expect_err("duplicate samples");
    assert_eq!(e.field(), "samples");
    assert!(e.to_string().contains("duplicate"), "{e}");
}

#[test]
fn samples_range_and_type() {
    for (n, gist) in [
        (1.0, "at least 2, got 1"),
        (0.0, "at least 2"),
        (-3.0, "at least 2, got -3"),
        (1e300, "at most 100000, got 1e300"),
        ((MAX_SAMPLES + 1) as f64, "at most"),
    ] {
        assert_error(&with(base(), "samples", n.into()), "samples", &[gist]);
    }
    assert_error(
        &with(base(), "samples", 3.5.into()),
        "samples",
        &["expected an integer, got 3.5"],
    );
    assert_error(
        &with(base(), "samples", "101".into()),
        "samples",
        &["expected an integer, got the string \"101\""],
    );
    assert_error(
        &with(base(), "samples", f64::NAN.into()),
        "samples",
        &["expected an integer, got NaN"],
    );
    assert_eq!(accepted(&with(base(), "samples", 2.0.into())).samples(), 2);
    let most = accepted(&with(base(), "samples", (MAX_SAMPLES as f64).into()));
    assert_eq!(most.samples(), MAX_SAMPLES);
    assert_eq!(
        accepted(&with(base(), "samples", Value::Null)).samples(),
        101
    );
}

#[test]
fn relaxation_options_ranges() {
    assert_error(&with(base(), "mesh", 2.0.into()), "mesh", &["at least 3"]);
    assert_error(&with(base(), "mesh", 1e9.into()), "mesh", &["at most"]);
    assert_error(&with(base(), "mesh", 10.5.into()), "mesh", &["integer"]);
    assert_error(
        &with(base(), "tolerance", 0.0.into()),
        "tolerance",
        &["at least 1e-14"],
    );
    assert_error(
        &with(base(), "tolerance", (-1.0).into()),
        "tolerance",
        &["at least"],
    );
    assert_error(
        &with(base(), "tolerance", 1e-20.into()),
        "tolerance",
        &["at least"],
    );
    assert_error(
        &with(base(), "tolerance", 1.0.into()),
        "tolerance",
        &["at most 1e-3"],
    );
    assert_error(
        &with(base(), "maxIterations", 0.0.into()),
        "maxIterations",
        &["at least 1"],
    );
    assert_error(
        &with(base(), "maxIterations", 1e9.into()),
        "maxIterations",
        &["at most"],
    );
    assert_error(
        &with(base(), "kinematics", "series".into()),
        "kinematics",
        &[
            "\"exact\", \"truncated-series\"",
            "got the string \"series\"",
        ],
    );
    let p = accepted(&with(
        with(
            with(base(), "mesh", 40.0.into()),
            "kinematics",
            "truncated-series".into(),
        ),
        "tolerance",
        1e-8.into(),
    ));
    assert_eq!(p.relaxation_options().mesh, Some(40));
    assert_eq!(p.relaxation_options().tolerance, 1e-8);
    assert_eq!(
        p.relaxation_options().kinematics,
        se3_motion::Kinematics::TruncatedSeries
    );
}

#[test]
fn quaternions() {
    let q = |v: Vec<f64>| with(without(base(), "end.rotation"), "end.quaternion", v.into());
    assert_error(&q(vec![0.0; 4]), "end.quaternion", &["zero quaternion"]);
    assert_error(
        &q(vec![0.0, 0.0, 1.2, 0.9]),
        "end.quaternion",
        &["unit quaternion", "norm 1.5"],
    );
    assert_error(
        &q(vec![0.0, 0.0, 0.0, 1e300]),
        "end.quaternion[3]",
        &["at most"],
    );
    // Nearly unit: normalised, and the rotation matches the exact unit quaternion.
    let half = 0.5_f64.sqrt();
    let scale = 1.0 + 0.5 * QUATERNION_NORM_TOLERANCE;
    let p = accepted(&q(vec![0.0, 0.0, half * scale, half * scale]));
    let expected = so3::exp(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
    assert!((p.boundary().end.rotation - expected).abs().max() < 1e-15);
    // Both forms at once.
    let both = with(base(), "end.quaternion", json("[0, 0, 0, 1]"));
    assert_error(
        &both,
        "end",
        &["either \"rotation\" or \"quaternion\"", "both"],
    );
    // [x, y, z, w] order: [1, 0, 0, 0] is the half-turn about x.
    let x = accepted(&q(vec![1.0, 0.0, 0.0, 0.0]));
    assert!(
        (x.boundary().end.rotation - Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0)))
            .abs()
            .max()
            < 1e-15
    );
}

#[test]
fn bodies() {
    assert_error(
        &with(base(), "body.inertia", json("[1, 1, 3]")),
        "body.inertia",
        &["triangle"],
    );
    assert_error(
        &with(base(), "body.inertia", json("[-1, 1, 1]")),
        "body.inertia[0]",
        &["positive"],
    );
    assert_error(
        &with(base(), "body.mass", 0.0.into()),
        "body.mass",
        &["positive"],
    );
    assert_error(
        &with(base(), "body.box", json("[1, 1, 1]")),
        "body",
        &["either \"inertia\" or \"box\"", "both"],
    );
    assert_error(
        &with(
            without(base(), "body.inertia"),
            "body.box",
            json("[1, 0, 1]"),
        ),
        "body.box[1]",
        &["positive"],
    );
    let boxed = accepted(&with(
        without(base(), "body.inertia"),
        "body.box",
        json("[2, 10, 2]"),
    ));
    // Physical moments m/12 (b² + c²): twice the paper's m/24 values [52, 4, 52].
    assert_eq!(boxed.body().inertia(), Vector3::new(104.0, 8.0, 104.0));
}

#[test]
fn wrong_types_say_expected_and_got() {
    assert_error(
        &json("[1, 2, 3]"),
        "problem",
        &["expected an object, got an array of 3"],
    );
    assert_error(&Value::Null, "problem", &["expected an object, got null"]);
    assert_error(
        &with(base(), "body", Value::Null),
        "body",
        &["expected an object, got null"],
    );
    assert_error(
        &with(base(), "start", 5.0.into()),
        "start",
        &["expected an object, got 5"],
    );
    assert_error(
        &with(base(), "end", json("[]")),
        "end",
        &["expected an object, got an empty array"],
    );
    assert_error(
        &with(base(), "body.inertia", json(r#"{"x": 1}"#)),
        "body.inertia",
        &["expected 3 finite numbers, got an object"],
    );
    // Regression: a lone number read "expected 3 finite numbers, got 3", like a count.
    assert_error(
        &with(base(), "end.position", json("3")),
        "end.position",
        &["expected 3 finite numbers, got the number 3"],
    );
    assert_error(
        &with(base(), "start.position", "origin".into()),
        "start.position",
        &["got the string \"origin\""],
    );
    assert_error(
        &with(base(), "start.position.0", true.into()),
        "start.position[0]",
        &["expected a finite number, got true"],
    );
    assert_error(
        &with(base(), "kind", 3.0.into()),
        "kind",
        &["\"geodesic\", \"minimum-acceleration\"", "got 3"],
    );
    assert_error(
        &with(base(), "method", "closed_form".into()),
        "method",
        &["did you mean \"closed-form\"?"],
    );
    assert_error(
        &with(base(), "body.mass", "1".into()),
        "body.mass",
        &["finite number"],
    );
}

#[test]
fn invalid_json_names_line_and_column() {
    let e = Problem::from_json("{\n  \"kind\": \"geodesic\",\n  oops\n}").expect_err("bad JSON");
    assert_eq!(e.field(), "problem");
    let text = e.to_string();
    assert!(text.contains("invalid JSON"), "{text}");
    assert!(text.contains("line 3"), "{text}");
    assert!(!text.contains('\n'), "{text}");
    assert_eq!(
        Problem::from_json("").expect_err("empty").field(),
        "problem"
    );
}

#[test]
fn method_applicability() {
    // Closed form with three different moments (two equal ones have one).
    let brick = with(geodesic(base()), "body.inertia", json("[3, 4, 5]"));
    let e = error(&with(brick.clone(), "method", "closed-form".into()));
    assert!(matches!(e, Error::Unsupported { .. }), "{e:?}");
    assert_eq!(e.field(), "method");
    assert!(e.to_string().contains("isotropic"), "{e}");
    // Closed form for a minimum-acceleration motion.
    let e = error(&with(base(), "method", "closed-form".into()));
    assert!(matches!(e, Error::Unsupported { .. }), "{e:?}");
    assert!(e.to_string().contains("geodesics only"), "{e}");
    // What does apply: the relaxation takes minimum acceleration for any G.
    let anisotropic = with(base(), "body.inertia", json("[52, 4, 52]"));
    accepted(&with(anisotropic.clone(), "method", "relaxation".into()));
    assert_eq!(accepted(&anisotropic).resolved_method(), Method::Relaxation);
    assert_eq!(accepted(&brick).resolved_method(), Method::Relaxation);
    let slab = with(geodesic(base()), "body.inertia", json("[52, 4, 52]"));
    assert_eq!(accepted(&slab).resolved_method(), Method::ClosedForm);
    assert_eq!(
        accepted(&geodesic(base())).resolved_method(),
        Method::ClosedForm
    );
    let cube_relaxed = accepted(&with(geodesic(base()), "method", "relaxation".into()));
    assert_eq!(cube_relaxed.resolved_method(), Method::Relaxation);
}

/// A geodesic problem from the identity to the rotation of angle `angle` about a fixed axis.
fn turn(angle: f64, inertia: &str, method: &str) -> Value {
    let axis = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let sigma = axis * angle;
    let v = with(geodesic(base()), "body.inertia", json(inertia));
    let v = with(v, "method", method.into());
    with(v, "end.rotation", vec![sigma.x, sigma.y, sigma.z].into())
}

#[test]
fn half_turns() {
    use std::f64::consts::PI;
    for method in ["auto", "closed-form", "relaxation", "projection"] {
        for angle in [PI, PI - 1e-7, PI + 1e-7] {
            assert_error(
                &turn(angle, "[4, 4, 4]", method),
                "end.rotation",
                &["half-turn", "not unique"],
            );
        }
    }
    // An anisotropic body's geodesic is unique; only the projection cannot reach it.
    assert_error(
        &turn(PI, "[52, 4, 52]", "projection"),
        "end.rotation",
        &["half-turn", "M(t) is singular", "use \"relaxation\""],
    );
    let slab_min_acc = with(
        with(
            turn(PI, "[52, 4, 52]", "projection"),
            "kind",
            "minimum-acceleration".into(),
        ),
        "start.angularVelocity",
        json("[0, 0, 0]"),
    );
    let slab_min_acc = with(slab_min_acc, "start.velocity", json("[0, 0, 0]"));
    let slab_min_acc = with(slab_min_acc, "end.angularVelocity", json("[0, 0, 0]"));
    let slab_min_acc = with(slab_min_acc, "end.velocity", json("[0, 0, 0]"));
    assert_error(
        &slab_min_acc,
        "end.rotation",
        &["half-turn", "M(t) is singular"],
    );
    // The relaxation of an anisotropic body compares the branches.
    accepted(&turn(PI, "[52, 4, 52]", "relaxation"));
    accepted(&turn(PI, "[52, 4, 52]", "auto"));
    // Off the half-turn, or for minimum acceleration, it is fine.
    accepted(&turn(PI - 1e-5, "[4, 4, 4]", "closed-form"));
    accepted(&with(
        turn(PI, "[4, 4, 4]", "auto"),
        "kind",
        "minimum-acceleration".into(),
    ));
    // A half-turn with a non-trivial start: R(0)ᵀR(1) matters, not R(1).
    let start = Vector3::new(0.3, 0.2, -0.1);
    let end = so3::log(&(so3::exp(&start) * so3::exp(&(Vector3::z() * PI))));
    let v = with(
        geodesic(base()),
        "start.rotation",
        vec![start.x, start.y, start.z].into(),
    );
    let v = with(v, "end.rotation", vec![end.x, end.y, end.z].into());
    assert_error(&v, "end.rotation", &["half-turn"]);
}

fn slab_boundary() -> BoundaryConditions {
    BoundaryConditions {
        start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
        end: Endpoint::at_rest(
            so3::exp(&Vector3::new(0.3, 0.2, 0.1)),
            Vector3::new(1.0, 2.0, 3.0),
        ),
    }
}

#[test]
fn builder_checks_the_same_rules() {
    let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0).expect("valid body");
    let brick = Body::from_inertia([3.0, 4.0, 5.0], 12.0).expect("valid body");
    let cube = Body::from_inertia([4.0, 4.0, 4.0], 12.0).expect("valid body");
    let p = Problem::geodesic(brick, slab_boundary()).expect("valid");
    assert_eq!(p.method(), MethodChoice::Auto);
    let e = p
        .clone()
        .with_method(MethodChoice::ClosedForm)
        .expect_err("anisotropic closed form");
    assert_eq!(e.field(), "method");
    assert_eq!(
        p.clone().with_samples(1).expect_err("1 sample").field(),
        "samples"
    );
    assert_eq!(
        p.clone()
            .with_samples(MAX_SAMPLES + 1)
            .expect_err("too many")
            .field(),
        "samples"
    );
    let bad_mesh = RelaxationOptions {
        mesh: Some(2),
        ..RelaxationOptions::default()
    };
    assert_eq!(
        p.clone()
            .with_relaxation_options(bad_mesh)
            .expect_err("mesh 2")
            .field(),
        "mesh"
    );
    let bad_tolerance = RelaxationOptions {
        tolerance: f64::NAN,
        ..RelaxationOptions::default()
    };
    assert_eq!(
        p.clone()
            .with_relaxation_options(bad_tolerance)
            .expect_err("NaN tolerance")
            .field(),
        "tolerance"
    );
    let p = p
        .with_method(MethodChoice::Relaxation)
        .and_then(|p| p.with_samples(7))
        .expect("valid");
    assert_eq!((p.resolved_method(), p.samples()), (Method::Relaxation, 7));

    // Rotation matrices must be rotations.
    let mut b = slab_boundary();
    b.end.rotation[(0, 0)] = 1.1;
    let e = Problem::geodesic(slab, b).expect_err("not orthonormal");
    assert_eq!(e.field(), "end.rotation");
    assert!(e.to_string().contains("not a rotation"), "{e}");
    let mut b = slab_boundary();
    b.start.rotation = -Matrix3::identity();
    assert_eq!(
        Problem::geodesic(slab, b).expect_err("det -1").field(),
        "start.rotation"
    );
    let mut b = slab_boundary();
    b.start.rotation[(1, 2)] = f64::NAN;
    assert_eq!(
        Problem::geodesic(slab, b).expect_err("NaN").to_string(),
        "start.rotation: expected a finite rotation matrix, entry (1, 2) is NaN"
    );
    let mut b = slab_boundary();
    b.end.velocity.y = f64::INFINITY;
    assert_eq!(
        Problem::minimum_acceleration(cube, b)
            .expect_err("inf")
            .field(),
        "end.velocity[1]"
    );
    // A slightly perturbed rotation is accepted and replaced by the nearest rotation.
    let mut b = slab_boundary();
    b.end.rotation[(0, 1)] += 1e-8;
    let p = Problem::geodesic(slab, b).expect("near rotation");
    let r = p.boundary().end.rotation;
    assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-15);
    // Half-turns, through the builder.
    let mut b = slab_boundary();
    b.end.rotation = so3::exp(&(Vector3::y() * std::f64::consts::PI));
    assert_eq!(
        Problem::geodesic(cube, b).expect_err("half-turn").field(),
        "end.rotation"
    );
}

mod hostile {
    use super::*;
    use proptest::prelude::*;

    /// Arbitrary value trees, numbers included NaN, ±∞, huge and fractional.
    fn value() -> impl Strategy<Value = Value> {
        let number = prop_oneof![
            any::<f64>(),
            Just(f64::NAN),
            Just(f64::INFINITY),
            -5.0..5.0f64,
            (0u32..20).prop_map(f64::from),
        ];
        let key = prop_oneof![
            Just("kind".to_owned()),
            Just("method".to_owned()),
            Just("body".to_owned()),
            Just("start".to_owned()),
            Just("end".to_owned()),
            Just("rotation".to_owned()),
            Just("quaternion".to_owned()),
            Just("position".to_owned()),
            Just("inertia".to_owned()),
            Just("mass".to_owned()),
            Just("samples".to_owned()),
            "[a-zA-Z]{0,8}",
        ];
        let leaf = prop_oneof![
            Just(Value::Null),
            any::<bool>().prop_map(Value::Bool),
            number.prop_map(Value::Number),
            prop_oneof![
                Just("geodesic".to_owned()),
                Just("minimum-acceleration".to_owned()),
                Just("relaxation".to_owned()),
                "\\PC{0,12}",
            ]
            .prop_map(Value::String),
        ];
        leaf.prop_recursive(4, 48, 6, move |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
                prop::collection::vec((key.clone(), inner), 0..8).prop_map(Value::Object),
            ]
        })
    }

    /// The paper problem with one field replaced by an arbitrary value.
    fn mutated() -> impl Strategy<Value = Value> {
        let paths = prop::sample::select(vec![
            "kind",
            "method",
            "body",
            "body.inertia",
            "body.inertia.1",
            "body.mass",
            "start",
            "start.rotation",
            "start.rotation.2",
            "end.position",
            "end.angularVelocity",
            "end.velocity.0",
            "samples",
            "mesh",
            "tolerance",
            "maxIterations",
            "kinematics",
        ]);
        (paths, value()).prop_map(|(path, v)| with(base(), path, v))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Whatever the tree, validation returns, and an error is one line
        /// `field: reason` with a non-empty field.
        #[test]
        fn any_value_tree_is_accepted_or_rejected_without_panic(v in value()) {
            if let Err(e) = Problem::from_value(&v) {
                prop_assert!(!e.field().is_empty());
                prop_assert!(!e.to_string().contains('\n'));
            }
        }

        #[test]
        fn any_single_field_mutation_is_accepted_or_named(v in mutated()) {
            match Problem::from_value(&v) {
                Ok(p) => {
                    // Whatever got through is usable: finite and within the limits.
                    prop_assert!((2..=MAX_SAMPLES).contains(&p.samples()));
                    let b = p.boundary();
                    for end in [&b.start, &b.end] {
                        prop_assert!(end.rotation.iter().all(|x| x.is_finite()));
                        prop_assert!(end.position.iter().all(|x| x.is_finite()));
                    }
                }
                Err(e) => {
                    prop_assert!(!e.field().is_empty());
                    prop_assert!(!e.to_string().contains('\n'));
                }
            }
        }

        #[test]
        fn any_text_is_accepted_or_rejected_without_panic(text in "\\PC{0,64}") {
            if let Err(e) = Problem::from_json(&text) {
                prop_assert!(!e.to_string().contains('\n'));
            }
        }
    }
}
