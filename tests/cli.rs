#![cfg(not(target_arch = "wasm32"))]
//! The native CLI, run as a process: example files and stdin succeed with the
//! result format on stdout; bad input exits with status 2 and exactly one line
//! on stderr naming the field.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_se3-motion");

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn run(args: &[&str], stdin: Option<&[u8]>) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    {
        let mut pipe = child.stdin.take().expect("piped stdin");
        if let Some(bytes) = stdin {
            pipe.write_all(bytes).expect("writes stdin");
        }
    } // dropped: EOF
    child.wait_with_output().expect("the binary finishes")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("UTF-8 stderr")
}

/// Status 2, nothing on stdout, and one line on stderr that starts with `field: `.
#[track_caller]
fn assert_bad_input(o: &Output, field: &str, gist: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "status of {err:?}");
    assert!(o.stdout.is_empty(), "stdout not empty");
    assert_eq!(err.lines().count(), 1, "not one line: {err:?}");
    assert!(err.ends_with('\n'));
    assert!(
        err.starts_with(&format!("{field}: ")),
        "{err:?} does not name {field}"
    );
    assert!(err.contains(gist), "{err:?} does not say {gist:?}");
}

/// Parses a successful run's stdout and checks the array lengths.
#[track_caller]
fn result(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "failed: {}", stderr(o));
    assert!(o.stderr.is_empty(), "stderr: {}", stderr(o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    let n = v["times"].as_array().expect("times").len();
    for (key, stride) in [
        ("poses", 16),
        ("positions", 3),
        ("quaternions", 4),
        ("rotationVectors", 3),
        ("angularVelocities", 3),
        ("velocities", 3),
    ] {
        assert_eq!(v[key].as_array().expect(key).len(), stride * n, "{key}");
    }
    for key in ["energy", "iterations", "residual"] {
        assert!(v[key].is_number(), "{key} missing");
    }
    v
}

#[test]
fn help_and_version() {
    let o = run(&["--help"], None);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).expect("UTF-8");
    assert!(text.contains("Usage"));
    assert!(text.contains("Exit status"));
    let o = run(&["-V"], None);
    assert!(o.status.success());
    assert!(String::from_utf8(o.stdout)
        .expect("UTF-8")
        .starts_with("se3-motion "));
}

#[test]
fn paper_fig2_cube_minimum_acceleration() {
    let path = example("paper-fig2-cube.json");
    let v = result(&run(&[path.to_str().expect("UTF-8 path")], None));
    assert_eq!(v["kind"], "minimum-acceleration");
    assert_eq!(v["method"], "relaxation");
    assert_eq!(v["times"].as_array().map(Vec::len), Some(101));
    assert!(v["mesh"].is_number() && v["branch"].is_string());
    // The boundary conditions of the paper, at the first and last sample.
    let w = |i: usize| v["angularVelocities"][i].as_f64().expect("a number");
    for (i, expected) in [1.0, 2.0, 3.0].iter().enumerate() {
        assert!((w(i) - expected).abs() < 1e-6, "ω(0)");
    }
    for (i, expected) in [2.0, 1.0, 1.0].iter().enumerate() {
        assert!((w(300 + i) - expected).abs() < 1e-6, "ω(1)");
    }
}

#[test]
fn paper_fig3_slab_geodesic() {
    let path = example("paper-fig3-slab.json");
    let v = result(&run(&[path.to_str().expect("UTF-8 path")], None));
    assert_eq!(v["kind"], "geodesic");
    assert_eq!(v["method"], "relaxation");
    // The last pose is A(1): translation (8, 10, 12) in the last column.
    let last = &v["poses"].as_array().expect("poses")[16 * 100..];
    for (i, d) in [8.0, 10.0, 12.0, 1.0].iter().enumerate() {
        assert!((last[12 + i].as_f64().expect("a number") - d).abs() < 1e-9);
    }
}

#[test]
fn quaternion_example_uses_the_projection() {
    let path = example("box-quaternion-projection.json");
    let v = result(&run(&[path.to_str().expect("UTF-8 path")], None));
    assert_eq!(v["method"], "projection");
    assert!(v["singularityMargin"].as_f64().expect("a number") > 0.0);
    // R(1) is the end quaternion [½, ½, ½, ½] (up to sign).
    let q = &v["quaternions"].as_array().expect("quaternions")[4 * 50..];
    let dot: f64 = q.iter().map(|x| 0.5 * x.as_f64().expect("a number")).sum();
    assert!((dot.abs() - 1.0).abs() < 1e-9, "q(1) = {q:?}");
}

#[test]
fn stdin_and_dash_give_the_same_output_as_a_file() {
    let path = example("paper-fig3-slab.json");
    let text = std::fs::read(&path).expect("example exists");
    let from_file = run(&[path.to_str().expect("UTF-8 path")], None);
    let from_stdin = run(&[], Some(&text));
    let from_dash = run(&["-"], Some(&text));
    result(&from_stdin);
    assert_eq!(from_file.stdout, from_stdin.stdout);
    assert_eq!(from_file.stdout, from_dash.stdout);
    let pretty = run(&["--pretty"], Some(&text));
    let a: serde_json::Value = serde_json::from_slice(&pretty.stdout).expect("JSON");
    let b: serde_json::Value = serde_json::from_slice(&from_file.stdout).expect("JSON");
    assert_eq!(a, b);
    assert!(pretty.stdout.len() > from_file.stdout.len());
}

const GOOD: &str = r#"{"kind": "geodesic", "body": {"inertia": [4, 4, 4], "mass": 12},
  "start": {"rotation": [0, 0, 0], "position": [0, 0, 0]},
  "end": {"rotation": [0.1, 0.2, 0.3], "position": [1, 2, 3]}, "samples": 5}"#;

#[test]
fn a_closed_form_problem_on_stdin() {
    let v = result(&run(&[], Some(GOOD.as_bytes())));
    assert_eq!(v["method"], "closed-form");
    assert_eq!(v["times"], serde_json::json!([0.0, 0.25, 0.5, 0.75, 1.0]));
    // σ(1) is the end rotation vector; d(½) is halfway.
    let s = &v["rotationVectors"].as_array().expect("σ")[12..15];
    for (x, e) in s.iter().zip([0.1, 0.2, 0.3]) {
        assert!((x.as_f64().expect("a number") - e).abs() < 1e-12);
    }
    assert_eq!(v["positions"][6], 0.5);
}

#[test]
fn bad_input_is_status_2_and_one_line_naming_the_field() {
    let cases = [
        (
            GOOD.replace("[0.1, 0.2, 0.3]", "[0.1, 0.2]"),
            "end.rotation",
            "expected 3 finite numbers, got an array of 2",
        ),
        (
            GOOD.replace("\"samples\": 5", "\"samples\": 1"),
            "samples",
            "at least 2",
        ),
        (
            GOOD.replace("\"samples\": 5", "\"samples\": 1e300"),
            "samples",
            "at most",
        ),
        (
            GOOD.replace("\"rotation\": [0, 0, 0]", "\"quaternion\": [0, 0, 0, 0]"),
            "start.quaternion",
            "zero quaternion",
        ),
        (
            GOOD.replace("[4, 4, 4]", "[1, 1, 3]"),
            "body.inertia",
            "triangle",
        ),
        (
            GOOD.replace("[4, 4, 4]", "[3, 4, 5]")
                .replace("\"geodesic\"", "\"geodesic\", \"method\": \"closed-form\""),
            "method",
            "isotropic",
        ),
        (
            GOOD.replace("[0.1, 0.2, 0.3]", "[0, 0, 3.141592653589793]"),
            "end.rotation",
            "half-turn",
        ),
        (
            GOOD.replace(
                "\"position\": [0, 0, 0]",
                "\"position\": [0, 0, 0], \"spin\": 1",
            ),
            "start.spin",
            "unknown field",
        ),
        (
            "{\"kind\": \"geodesic\",\n\n oops}".to_owned(),
            "problem",
            "invalid JSON",
        ),
        (String::new(), "problem", "invalid JSON"),
        ("[]".to_owned(), "problem", "expected an object"),
    ];
    for (text, field, gist) in cases {
        assert_bad_input(&run(&[], Some(text.as_bytes())), field, gist);
    }
}

#[test]
fn unreadable_input_names_the_file() {
    let missing = example("does-not-exist.json");
    let o = run(&[missing.to_str().expect("UTF-8 path")], None);
    assert_bad_input(&o, missing.to_str().expect("UTF-8 path"), "cannot read");
    let o = run(&[], Some(&[0xff, 0xfe, b'{']));
    assert_bad_input(&o, "stdin", "cannot read");
}

#[test]
fn usage_errors() {
    assert_bad_input(&run(&["--frobnicate"], None), "arguments", "unknown option");
    let a = example("paper-fig3-slab.json");
    let a = a.to_str().expect("UTF-8 path");
    assert_bad_input(&run(&[a, a], None), "arguments", "at most one");
}

#[test]
fn boundary_velocities_too_large_to_converge() {
    // ‖ω‖ ≈ 1,700 rad per unit time: no relaxation converges; the CLI says so
    // on one line and prints no motion. (`auto` would return the projection.)
    let text = r#"{"kind": "minimum-acceleration", "method": "relaxation",
      "body": {"inertia": [4, 4, 4], "mass": 12},
      "start": {"rotation": [0, 0, 0], "position": [0, 0, 0],
                "angularVelocity": [1000, -1000, 1000], "velocity": [1, 1, 1]},
      "end": {"rotation": [0.5, 1, 1.5], "position": [8, 10, 12],
              "angularVelocity": [-1000, 1000, 1000], "velocity": [1, 5, 3]}}"#;
    let o = run(&[], Some(text.as_bytes()));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(o.stdout.is_empty());
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(err.contains("did not converge"), "{err}");
    let field = err.split(": ").next().unwrap_or_default();
    assert!(
        [
            "start.angularVelocity",
            "end.angularVelocity",
            "maxIterations",
            "mesh"
        ]
        .contains(&field),
        "{err}"
    );
}

/// The README's "Errors" examples are what the CLI prints for those inputs
/// (regression: the closed-form example had drifted from the real message).
#[test]
fn readme_error_examples_are_the_real_messages() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    let section = readme
        .split("\n## Errors\n")
        .nth(1)
        .and_then(|s| s.split("```").nth(1))
        .expect("a code block under ## Errors");
    let slab = std::fs::read_to_string(example("paper-fig3-slab.json")).expect("example");
    let cases = [
        slab.replace(
            "[0.5235987755982988, 1.0471975511965976, 1.5707963267948966]",
            "[1, 2]",
        ),
        slab.replace("[52, 4, 52]", "[1, 1, 3]"),
        slab.replace("\"relaxation\"", "\"closed-form\"")
            .replace("[52, 4, 52]", "[50, 4, 52]"),
    ];
    let documented: Vec<&str> = section.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(documented.len(), cases.len(), "{section}");
    for (case, line) in cases.iter().zip(documented) {
        assert_ne!(case, &slab, "the case edits the example");
        let o = run(&["-"], Some(case.as_bytes()));
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(stderr(&o).trim_end(), line);
    }
}
