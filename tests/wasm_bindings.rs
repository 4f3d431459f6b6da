//! The JS bindings, headless under Node (`cargo test --target wasm32-unknown-unknown`):
//! parsing through the JS boundary, every error message, hostile values, the
//! buffer layouts, `solveInto`, and that the module survives any number of bad calls.
#![cfg(target_arch = "wasm32")]

use js_sys::{Float64Array, Function, Reflect, JSON};
use se3_motion::wasm;
use se3_motion::{Error, Problem};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

const SLAB: &str = r#"{ "kind": "geodesic", "method": "projection",
  "body": { "inertia": [52, 4, 52], "mass": 12 },
  "start": { "rotation": [0, 0, 0], "position": [0, 0, 0] },
  "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12] },
  "samples": 21 }"#;

const CUBE: &str = r#"{ "kind": "minimum-acceleration", "method": "projection",
  "body": { "inertia": [4, 4, 4], "mass": 12 },
  "start": { "rotation": [0, 0, 0], "position": [0, 0, 0], "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] },
  "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12],
           "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] },
  "samples": 21 }"#;

fn parse(json: &str) -> JsValue {
    JSON::parse(json).expect("test JSON")
}

/// A JS value built by JS code (for NaN, BigInt, getters, proxies, …).
fn js(body: &str) -> JsValue {
    Function::new_no_args(&format!("return ({body});"))
        .call0(&JsValue::NULL)
        .expect("test JS")
}

fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &key.into()).expect("property")
}

fn array(object: &JsValue, key: &str) -> Vec<f64> {
    get(object, key)
        .dyn_into::<Float64Array>()
        .unwrap_or_else(|_| panic!("{key} is not a Float64Array"))
        .to_vec()
}

/// The thrown value of a failed call: a JS Error named Se3MotionError.
fn thrown(result: Result<JsValue, JsValue>) -> (String, String, String) {
    let Err(error) = result else {
        panic!("expected an error, got a result");
    };
    let js_error = error.dyn_ref::<js_sys::Error>().expect("an Error instance");
    assert_eq!(String::from(js_error.name()), "Se3MotionError");
    let message = String::from(js_error.message());
    let field = get(&error, "field").as_string().expect("field");
    let code = get(&error, "code").as_string().expect("code");
    assert!(message.starts_with(&format!("{field}: ")), "{message}");
    (message, field, code)
}

/// Parsing the same problem through JS gives exactly the error the core gives from JSON.
fn assert_same_error(json: &str) {
    let expected: Error = Problem::from_json(json)
        .and_then(|p| se3_motion::solve(&p).map(|_| p))
        .expect_err(json);
    let (message, field, code) = thrown(wasm::solve(parse(json)));
    assert_eq!(message, expected.to_string());
    assert_eq!(field, expected.field());
    assert_eq!(code, expected.code());
}

fn with(json: &str, replace: &str, by: &str) -> String {
    assert!(json.contains(replace), "{replace}");
    json.replacen(replace, by, 1)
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
        with(
            SLAB,
            r#""method": "projection""#,
            r#""method": "closed-form""#,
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
fn javascript_only_values_are_clean_errors() {
    let slab = format!("Object.assign({SLAB}, ");
    let cases: [(String, &str, &str); 16] = [
        (format!("{slab}{{ samples: NaN }})"), "samples", "NaN"),
        (format!("{slab}{{ samples: Infinity }})"), "samples", "Infinity"),
        (format!("{slab}{{ body: {{ inertia: [52, 4, NaN], mass: 12 }} }})"), "body.inertia[2]", "NaN"),
        (format!("{slab}{{ samples: 21n }})"), "samples", "BigInt"),
        (format!("{slab}{{ mesh: Symbol('m') }})"), "mesh", "symbol"),
        (format!("{slab}{{ body: () => 1 }})"), "body", "function"),
        ("() => 1".to_string(), "problem", "function"),
        ("Symbol('p')".to_string(), "problem", "symbol"),
        ("10n".to_string(), "problem", "BigInt"),
        (format!("Object.defineProperty({SLAB}, 'end', {{ get() {{ throw new RangeError('nope'); }}, enumerable: true }})"), "end", "nope"),
        (format!("Object.defineProperty({SLAB}, 'end', {{ get() {{ throw 17; }}, enumerable: true }})"), "end", "threw"),
        ("new Proxy({}, { ownKeys() { throw new Error('trap'); } })".to_string(), "problem", "trap"),
        ("(() => { const r = Proxy.revocable({}, {}); r.revoke(); return { start: r.proxy }; })()".to_string(), "start", "revoked"),
        ("(() => { const o = {}; o.start = o; return o; })()".to_string(), "start.start.start", "nested"),
        (format!("{slab}{{ start: [0, 0, 0] }})"), "start", "array"),
        (format!("{slab}{{ start: {{ rotation: {{ x: 0 }}, position: [0, 0, 0] }} }})"), "start.rotation", "object"),
    ];
    for (code, field, gist) in &cases {
        let (message, got_field, error_code) = thrown(wasm::solve(js(code)));
        assert!(
            got_field.starts_with(field),
            "{code}: field {got_field}, wanted {field}"
        );
        assert!(message.contains(gist), "{code}: `{message}` lacks `{gist}`");
        assert_eq!(error_code, "invalid-input", "{code}");
    }
}

#[wasm_bindgen_test]
fn undefined_is_absent_and_typed_arrays_are_arrays() {
    let plain = wasm::solve(parse(SLAB)).expect("valid");
    let variant = js(&format!(
        "Object.assign({SLAB}, {{ mesh: undefined, body: {{ inertia: new Float64Array([52, 4, 52]), mass: 12 }} }})"
    ));
    let other = wasm::solve(variant).expect("valid");
    for key in ["poses", "quaternions", "rotationVectors"] {
        assert_eq!(array(&plain, key), array(&other, key), "{key}");
    }
}

#[wasm_bindgen_test]
fn the_result_is_the_core_motion_bit_for_bit() {
    for json in [SLAB, CUBE] {
        let motion = se3_motion::solve(&Problem::from_json(json).expect("valid")).expect("solves");
        let js = wasm::solve(parse(json)).expect("solves");
        assert_eq!(array(&js, "times"), motion.times);
        assert_eq!(array(&js, "poses"), motion.poses);
        assert_eq!(array(&js, "positions"), motion.positions);
        assert_eq!(array(&js, "quaternions"), motion.quaternions);
        assert_eq!(array(&js, "rotationVectors"), motion.rotation_vectors);
        assert_eq!(array(&js, "angularVelocities"), motion.angular_velocities);
        assert_eq!(array(&js, "velocities"), motion.velocities);
        assert_eq!(get(&js, "energy").as_f64(), Some(motion.energy));
        assert_eq!(
            get(&js, "iterations").as_f64(),
            Some(motion.iterations as f64)
        );
        assert_eq!(get(&js, "residual").as_f64(), Some(motion.residual));
        assert_eq!(get(&js, "samples").as_f64(), Some(21.0));
        assert_eq!(
            get(&js, "kind").as_string().as_deref(),
            Some(motion.kind.as_str())
        );
        assert_eq!(
            get(&js, "method").as_string().as_deref(),
            Some(motion.method.as_str())
        );
        assert_eq!(
            get(&js, "minSingularValue").as_f64(),
            motion.min_singular_value
        );
        assert_eq!(get(&js, "mesh").as_f64(), motion.mesh.map(|m| m as f64));
        assert_eq!(
            get(&js, "branch").as_string().as_deref(),
            motion.branch.map(|b| b.as_str())
        );
    }
}

#[wasm_bindgen_test]
fn buffer_layouts() {
    let js = wasm::solve(parse(CUBE)).expect("solves");
    let (poses, positions, quaternions) = (
        array(&js, "poses"),
        array(&js, "positions"),
        array(&js, "quaternions"),
    );
    let (sigma, omega, velocity, times) = (
        array(&js, "rotationVectors"),
        array(&js, "angularVelocities"),
        array(&js, "velocities"),
        array(&js, "times"),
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
    let full = wasm::solve(parse(CUBE)).expect("solves");
    let poses = Float64Array::new_with_length(16 * 21);
    poses.fill(f64::NAN, 0, 16 * 21);
    let summary = wasm::solve_into(parse(CUBE), poses.clone().into()).expect("solves");
    assert_eq!(poses.to_vec(), array(&full, "poses"));
    for key in [
        "kind",
        "method",
        "samples",
        "energy",
        "iterations",
        "residual",
        "minSingularValue",
    ] {
        assert!(get(&summary, key).loose_eq(&get(&full, key)), "{key}");
    }
    assert!(get(&summary, "poses").is_undefined());

    for (bad, gist) in [
        (JsValue::UNDEFINED, "undefined"),
        (js("new Array(336).fill(0)"), "Array"),
        (js("new Float32Array(336)"), "typed array"),
        (js("new Float64Array(335)"), "length 335"),
        (js("Object.create(Float64Array.prototype)"), "object"),
        (js("new Proxy(new Float64Array(336), {})"), "object"),
        (
            js("(() => { const r = Proxy.revocable({}, {}); r.revoke(); return r.proxy; })()"),
            "object",
        ),
        (
            js("Object.defineProperty(new Float64Array(336), 'length', { get() { throw 1; } })"),
            "length",
        ),
        (
            js("Object.assign(new Float64Array(336), { set() { throw new Error('no'); } })"),
            "could not be written",
        ),
    ] {
        let (message, field, code) = thrown(wasm::solve_into(parse(CUBE), bad));
        assert_eq!((field.as_str(), code.as_str()), ("poses", "invalid-input"));
        assert!(message.contains(gist), "`{message}` lacks `{gist}`");
        if gist != "could not be written" {
            assert!(message.contains("16 × samples = 336"), "{message}");
        }
    }
}

#[wasm_bindgen_test]
fn the_module_keeps_working_after_many_bad_calls() {
    let before = wasm::solve(parse(SLAB)).expect("solves");
    let bad = [
        js("null"),
        js("Object.defineProperty({}, 'kind', { get() { throw new Error('x'); }, enumerable: true })"),
        js("(() => { const o = {}; o.a = o; return o; })()"),
        parse(&with(SLAB, r#""samples": 21"#, r#""samples": 3.5"#)),
        parse(&with(SLAB, r#""inertia": [52, 4, 52]"#, r#""inertia": [1, 1, 3]"#)),
    ];
    for round in 0..2000 {
        let _ = thrown(wasm::solve(bad[round % bad.len()].clone()));
    }
    let after = wasm::solve(parse(SLAB)).expect("solves");
    for key in ["poses", "quaternions", "angularVelocities"] {
        assert_eq!(array(&before, key), array(&after, key), "{key}");
    }
}
