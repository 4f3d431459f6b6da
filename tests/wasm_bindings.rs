//! The JS bindings, headless under Node (`cargo test --target wasm32-unknown-unknown`):
//! the `solveTape` / `solveIntoTape` exports that npm/api.js calls, fed the
//! encoding of npm/encode.js (built here by `value::encode`): every core error
//! message, non-finite numbers, the buffer layouts, `solveIntoTape`'s checks of
//! a hostile pose buffer, and that the module survives any number of bad
//! calls. (What only a JS value can be, getters, Proxies, BigInts, cycles, is
//! npm/encode.js's to reject; tests/node/encode.test.mjs checks it.)
#![cfg(target_arch = "wasm32")]

mod wasm_support;

use se3_motion::{Error, Problem, Value};
use wasm_bindgen_test::wasm_bindgen_test;
use wasm_support::{
    solve_into_value, solve_json, solve_value, thrown, unpack, value, with, CUBE, SLAB,
};

/// The core's error for a value tree (parse, then solve).
fn core_error(value: &Value) -> Error {
    Problem::from_value(value)
        .and_then(|p| se3_motion::solve(&p).map(|_| p))
        .expect_err("an invalid problem")
}

/// Through the bindings, exactly the error the core gives for the same tree.
fn assert_same_error(json: &str) {
    assert_same_error_of(&value(json), json);
}

fn assert_same_error_of(value: &Value, label: &str) {
    let expected = core_error(value);
    let (message, field, code) = thrown(solve_value(value));
    assert_eq!(message, expected.to_string(), "{label}");
    assert_eq!(field, expected.field(), "{label}");
    assert_eq!(code, expected.code(), "{label}");
}

/// `value` with the entry at `path` (object keys, then an optional array index) set to `x`.
fn set(mut value: Value, path: &[&str], index: Option<usize>, x: f64) -> Value {
    let mut node = &mut value;
    for key in path {
        let Value::Object(entries) = node else {
            panic!("{key}: not an object");
        };
        node = &mut entries.iter_mut().find(|(k, _)| k == key).expect("key").1;
    }
    if let Some(i) = index {
        let Value::Array(items) = node else {
            panic!("not an array");
        };
        node = &mut items[i];
    }
    *node = Value::Number(x);
    value
}

#[wasm_bindgen_test]
fn every_core_error_comes_through_unchanged() {
    let cases = [
        with(
            SLAB,
            r#""rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966]"#,
            r#""rotation": [1, 2]"#,
        ),
        with(SLAB, r#""samples": 21"#, r#""samples": 1"#),
        with(SLAB, r#""samples": 21"#, r#""samples": 3.5"#),
        with(SLAB, r#""samples": 21"#, r#""samples": 1e300"#),
        with(SLAB, r#""samples": 21"#, r#""samples": 100000000"#),
        with(SLAB, r#""kind": "geodesic""#, r#""kind": "fastest""#),
        with(SLAB, r#""kind": "geodesic", "#, ""),
        // Three different moments: no closed form.
        with(
            &with(
                SLAB,
                r#""method": "projection""#,
                r#""method": "closed-form""#,
            ),
            r#""inertia": [52, 4, 52]"#,
            r#""inertia": [50, 4, 52]"#,
        ),
        with(SLAB, r#""method": "projection""#, r#""method": 3"#),
        with(
            SLAB,
            r#""samples": 21"#,
            r#""samples": 21, "colour": "red""#,
        ),
        with(SLAB, r#""mass": 12"#, r#""mass": -12"#),
        with(SLAB, r#""mass": 12"#, r#""mass": 12, "box": [1, 2, 3]"#),
        with(SLAB, r#""inertia": [52, 4, 52]"#, r#""inertia": [1, 1, 3]"#),
        with(SLAB, r#""inertia": [52, 4, 52]"#, r#""inertia": [0, 4, 4]"#),
        with(
            SLAB,
            r#""body": { "inertia": [52, 4, 52], "mass": 12 }"#,
            r#""body": [52, 4, 52]"#,
        ),
        with(
            SLAB,
            r#""rotation": [0, 0, 0]"#,
            r#""quaternion": [0, 0, 0, 0]"#,
        ),
        with(
            SLAB,
            r#""rotation": [0, 0, 0]"#,
            r#""quaternion": [0, 0, 0, 2]"#,
        ),
        with(
            SLAB,
            r#""rotation": [0, 0, 0]"#,
            r#""rotation": [0, 0, 0], "quaternion": [0, 0, 0, 1]"#,
        ),
        with(
            SLAB,
            r#""position": [8, 10, 12]"#,
            r#""position": [8, 10, 1e300]"#,
        ),
        with(
            SLAB,
            r#""position": [8, 10, 12]"#,
            r#""position": [8, 10, "12"]"#,
        ),
        with(
            &with(
                &with(SLAB, r#""inertia": [52, 4, 52]"#, r#""inertia": [4, 4, 4]"#),
                r#""method": "projection""#,
                r#""method": "closed-form""#,
            ),
            r#""rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966]"#,
            r#""rotation": [0, 3.141592653589793, 0]"#,
        ),
        with(CUBE, r#""velocity": [1, 1, 1]"#, r#""velocity": [1, 1]"#),
        with(CUBE, r#""angularVelocity": [2, 1, 1], "#, ""),
        with(SLAB, r#""samples": 21"#, r#""samples": 21, "mesh": 2"#),
        with(SLAB, r#""samples": 21"#, r#""samples": 21, "tolerance": 0"#),
        with(
            SLAB,
            r#""samples": 21"#,
            r#""samples": 21, "maxIterations": 0"#,
        ),
        "null".to_string(),
        "42".to_string(),
        r#""a string""#.to_string(),
        "[1, 2, 3]".to_string(),
        "{}".to_string(),
    ];
    for json in &cases {
        assert_same_error(json);
    }
}

#[wasm_bindgen_test]
fn non_finite_and_negative_zero_numbers_reach_the_core_as_themselves() {
    let slab = value(SLAB);
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0] {
        for (path, index, field) in [
            (&["samples"][..], None, "samples"),
            (&["body", "inertia"][..], Some(2), "body.inertia[2]"),
            (&["body", "mass"][..], None, "body.mass"),
            (&["end", "position"][..], Some(1), "end.position[1]"),
        ] {
            let problem = set(slab.clone(), path, index, x);
            let label = format!("{field} = {x}");
            if x == 0.0 && field == "end.position[1]" {
                // A valid −0 (the tape's tests check that it arrives with its sign).
                let u = unpack(&solve_value(&problem).expect("solves"), true);
                assert_eq!(u.array("positions")[3 * 20 + 1], 0.0);
                continue;
            }
            assert_same_error_of(&problem, &label);
            let (message, got, _) = thrown(solve_value(&problem));
            assert_eq!(got, field, "{label}");
            // JSON.stringify would have made NaN and ±Infinity null, and -0 plain 0.
            let spelled = match x {
                x if x.is_nan() => "NaN",
                f64::INFINITY => "Infinity",
                f64::NEG_INFINITY => "-Infinity",
                _ => "-0",
            };
            assert!(message.contains(spelled), "{label}: {message}");
            assert!(!message.contains("null"), "{label}: {message}");
        }
    }
}

#[wasm_bindgen_test]
fn the_result_is_the_core_motion_bit_for_bit() {
    for json in [SLAB, CUBE] {
        let motion = se3_motion::solve(&Problem::from_json(json).expect("valid")).expect("solves");
        let header = solve_json(json).expect("solves");
        wasm_support::assert_is_motion(&unpack(&header, true), &motion, json);
        assert_eq!(unpack(&header, true).samples, 21);
    }
}

#[wasm_bindgen_test]
fn buffer_layouts() {
    let u = unpack(&solve_json(CUBE).expect("solves"), true);
    let (poses, positions, quaternions) = (
        u.array("poses"),
        u.array("positions"),
        u.array("quaternions"),
    );
    let (sigma, omega, velocity, times) = (
        u.array("rotationVectors"),
        u.array("angularVelocities"),
        u.array("velocities"),
        u.array("times"),
    );
    let n = 21;
    assert_eq!(
        (poses.len(), positions.len(), quaternions.len()),
        (16 * n, 3 * n, 4 * n)
    );
    assert_eq!(
        (sigma.len(), omega.len(), velocity.len(), times.len()),
        (3 * n, 3 * n, 3 * n, n)
    );
    for k in 0..n {
        assert_eq!(times[k], k as f64 / (n - 1) as f64);
        let p = &poses[16 * k..16 * k + 16];
        // Column-major 4×4: element (i, j) at 4j + i; translation in the last column.
        assert_eq!([p[3], p[7], p[11], p[15]], [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(&p[12..15], &positions[3 * k..3 * k + 3]);
        let q = &quaternions[4 * k..4 * k + 4];
        let rotation = se3_motion::so3::from_quaternion(&[q[0], q[1], q[2], q[3]]);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (p[4 * j + i] - rotation[(i, j)]).abs() < 1e-12,
                    "sample {k} ({i}, {j})"
                );
            }
        }
        let s = nalgebra::Vector3::new(sigma[3 * k], sigma[3 * k + 1], sigma[3 * k + 2]);
        assert!(
            (se3_motion::so3::exp(&s) - rotation).abs().max() < 1e-9,
            "sample {k}: exp(σ) ≠ R"
        );
    }
    // The boundary conditions, in each buffer's own layout.
    assert_eq!(&omega[..3], &[1.0, 2.0, 3.0]);
    assert!((omega[3 * (n - 1)] - 2.0).abs() < 1e-9 && (omega[3 * n - 1] - 1.0).abs() < 1e-9);
    assert!((velocity[3 * (n - 1) + 1] - 5.0).abs() < 1e-12);
    assert_eq!(&positions[3 * (n - 1)..], &[8.0, 10.0, 12.0]);
}

#[wasm_bindgen_test]
fn solve_into_writes_the_poses_and_returns_the_scalars() {
    let cube = value(CUBE);
    let full = unpack(&solve_value(&cube).expect("solves"), true);
    let summary = unpack(
        &solve_into_value(&cube, (16 * 21) as f64).expect("solves"),
        false,
    );
    assert_eq!(summary.array("poses"), full.array("poses"));
    assert_eq!(
        (
            summary.kind.as_str(),
            summary.method.as_str(),
            summary.samples
        ),
        (full.kind.as_str(), full.method.as_str(), full.samples)
    );
    assert_eq!(summary.energy.to_bits(), full.energy.to_bits());
    assert_eq!(summary.iterations, full.iterations);
    assert_eq!(summary.residual.to_bits(), full.residual.to_bits());
    assert_eq!(summary.singularity_margin, full.singularity_margin);
    assert_eq!(summary.arrays.len(), 1);

    // A buffer of another length (or none, -1) is not solved for: the header
    // then holds the samples only, and npm/api.js describes the buffer
    // (tests/node/solve-into.test.mjs).
    for length in [-1.0, 0.0, 335.0, 337.0, f64::NAN] {
        let rejected = unpack(&solve_into_value(&cube, length).expect("a header"), false);
        assert_eq!(rejected.samples, 21);
        assert!(rejected.arrays.is_empty(), "length {length}");
    }
    // A bad problem is reported before the buffer is looked at.
    let bad_problem = value(&with(CUBE, r#""samples": 21"#, r#""samples": 3.5"#));
    let (_, field, _) = thrown(solve_into_value(&bad_problem, -1.0));
    assert_eq!(field, "samples");
}

#[wasm_bindgen_test]
fn the_module_keeps_working_after_many_bad_calls() {
    let before = unpack(&solve_json(SLAB).expect("solves"), true);
    let bad = [
        value("null"),
        value(&with(SLAB, r#""samples": 21"#, r#""samples": 3.5"#)),
        value(&with(
            SLAB,
            r#""inertia": [52, 4, 52]"#,
            r#""inertia": [1, 1, 3]"#,
        )),
        set(value(SLAB), &["samples"], None, f64::NAN),
    ];
    for round in 0..2000 {
        let _ = thrown(solve_value(&bad[round % bad.len()]));
        let _ = thrown(se3_motion::wasm::solve_tape(&[5.0, 1.0, 6.0, 5.0, 3.0]));
    }
    let after = unpack(&solve_json(SLAB).expect("solves"), true);
    for key in ["poses", "quaternions", "angularVelocities"] {
        assert_eq!(before.array(key), after.array(key), "{key}");
    }
}
