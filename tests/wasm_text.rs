//! The npm package's one-string path, headless under Node: `solveText` /
//! `solveIntoText` (JSON with bare `NaN` / `Infinity` tokens, parsed by
//! `value::parse`) against the raw `solve` / `solveInto` exports (the same
//! value read from JS through catching imports), the packed result header
//! against the core's motion, and malformed text.
#![cfg(target_arch = "wasm32")]

use js_sys::{Float64Array, Function, Reflect};
use se3_motion::value::{parse, NonFinite};
use se3_motion::wasm::{self, packed};
use se3_motion::{Problem, Value};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

const SLAB: &str = r#"{"kind": "geodesic", "method": "projection",
  "body": {"inertia": [52, 4, 52], "mass": 12},
  "start": {"rotation": [0, 0, 0], "position": [0, 0, 0]},
  "end": {"rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12]},
  "samples": 21}"#;

const CUBE: &str = r#"{"kind": "minimum-acceleration", "method": "relaxation",
  "body": {"inertia": [4, 4, 4], "mass": 12},
  "start": {"rotation": [0, 0, 0], "position": [0, 0, 0], "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1]},
  "end": {"rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12],
          "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3]},
  "samples": 21}"#;

/// A JS value built by JS code.
fn js(body: &str) -> JsValue {
    Function::new_no_args(&format!("return ({body});"))
        .call0(&JsValue::NULL)
        .expect("test JS")
}

fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &key.into()).expect("property")
}

/// `(message, field, code)` of a thrown error.
fn error_of(error: &JsValue) -> (String, String, String) {
    let js_error = error.dyn_ref::<js_sys::Error>().expect("an Error instance");
    assert_eq!(String::from(js_error.name()), "Se3MotionError");
    let field = get(error, "field").as_string().expect("field");
    let code = get(error, "code").as_string().expect("code");
    (String::from(js_error.message()), field, code)
}

fn with(json: &str, replace: &str, by: &str) -> String {
    assert!(json.contains(replace), "{replace}");
    json.replacen(replace, by, 1)
}

/// The header's scalars and arrays, as `solve` names them.
struct Unpacked {
    scalars: Vec<(&'static str, Option<JsValue>)>,
    arrays: Vec<(&'static str, Vec<f64>)>,
}

fn unpack(header: &Float64Array, with_arrays: bool) -> Unpacked {
    let h = header.to_vec();
    assert_eq!(h.len(), packed::HEADER_LEN);
    let names: Vec<Vec<&str>> = packed::NAMES
        .split(';')
        .map(|g| g.split(',').collect())
        .collect();
    let name =
        |group: usize, index: f64| -> JsValue { JsValue::from_str(names[group][index as usize]) };
    let n = h[packed::H_SAMPLES] as usize;
    let scalars = vec![
        ("kind", Some(name(0, h[packed::H_KIND]))),
        ("method", Some(name(1, h[packed::H_METHOD]))),
        ("samples", Some(JsValue::from(n as f64))),
        ("energy", Some(JsValue::from(h[packed::H_ENERGY]))),
        ("iterations", Some(JsValue::from(h[packed::H_ITERATIONS]))),
        ("residual", Some(JsValue::from(h[packed::H_RESIDUAL]))),
        (
            "mesh",
            (h[packed::H_MESH] >= 0.0).then(|| JsValue::from(h[packed::H_MESH])),
        ),
        (
            "branch",
            (h[packed::H_BRANCH] >= 0.0).then(|| name(2, h[packed::H_BRANCH])),
        ),
        (
            "minSingularValue",
            (h[packed::H_HAS_MIN_SINGULAR_VALUE] == 1.0)
                .then(|| JsValue::from(h[packed::H_MIN_SINGULAR_VALUE])),
        ),
    ];
    let mut arrays = Vec::new();
    if with_arrays {
        let memory = header.buffer();
        let fields = [
            ("times", 1),
            ("poses", 16),
            ("positions", 3),
            ("quaternions", 4),
            ("rotationVectors", 3),
            ("angularVelocities", 3),
            ("velocities", 3),
        ];
        for (i, (key, stride)) in fields.into_iter().enumerate() {
            let offset = h[packed::H_ARRAYS + i] as u32;
            assert!(offset > 0 && offset % 8 == 0, "{key} at {offset}");
            let view =
                Float64Array::new_with_byte_offset_and_length(&memory, offset, (stride * n) as u32);
            arrays.push((key, view.to_vec()));
        }
    } else {
        assert!(h[packed::H_ARRAYS..].iter().all(|&x| x == 0.0));
    }
    Unpacked { scalars, arrays }
}

/// The header of `solveText(text)` says exactly what `solve(value)` returns.
fn assert_header_is_object(header: &Float64Array, object: &JsValue, with_arrays: bool) {
    let unpacked = unpack(header, with_arrays);
    for (key, value) in &unpacked.scalars {
        let expected = get(object, key);
        match value {
            // NaN never occurs in a result; a bit-exact comparison of numbers.
            Some(v) => assert!(
                js_sys::Object::is(v, &expected),
                "{key}: {v:?} vs {expected:?}"
            ),
            None => assert!(expected.is_undefined(), "{key} should be absent"),
        }
    }
    for (key, values) in &unpacked.arrays {
        let expected = get(object, key)
            .dyn_into::<Float64Array>()
            .expect("a Float64Array")
            .to_vec();
        assert_eq!(values.len(), expected.len(), "{key}");
        for (a, b) in values.iter().zip(&expected) {
            assert_eq!(a.to_bits(), b.to_bits(), "{key}");
        }
    }
}

/// Text and the JS value it encodes: the same result or the same error, for
/// `solve` and for `solveInto`.
fn assert_same(text: &str, value: &JsValue) {
    match (wasm::solve_text(text), wasm::solve(value.clone())) {
        (Ok(header), Ok(object)) => assert_header_is_object(&header, &object, true),
        (Err(a), Err(b)) => assert_eq!(error_of(&a), error_of(&b), "{text}"),
        (a, b) => panic!("{text}: text {:?}, reader {:?}", a.is_ok(), b.is_ok()),
    }
    let samples = Problem::from_value(&parse(text, NonFinite::Accept).unwrap_or_default())
        .map(|p| p.samples())
        .unwrap_or(21);
    let (a, b) = (
        Float64Array::new_with_length(16 * samples as u32),
        Float64Array::new_with_length(16 * samples as u32),
    );
    match (
        wasm::solve_into_text(text, a.clone().into()),
        wasm::solve_into(value.clone(), b.clone().into()),
    ) {
        (Ok(header), Ok(object)) => assert_header_is_object(&header, &object, false),
        (Err(x), Err(y)) => assert_eq!(error_of(&x), error_of(&y), "{text} (into)"),
        (x, y) => panic!(
            "{text} (into): text {:?}, reader {:?}",
            x.is_ok(),
            y.is_ok()
        ),
    }
    assert_eq!(a.to_vec(), b.to_vec(), "{text}: poses");
}

#[wasm_bindgen_test]
fn names_are_the_cores() {
    let groups: Vec<Vec<&str>> = packed::NAMES
        .split(';')
        .map(|g| g.split(',').collect())
        .collect();
    let kinds: Vec<&str> = packed::KINDS.iter().map(|k| k.as_str()).collect();
    let methods: Vec<&str> = packed::METHODS.iter().map(|m| m.as_str()).collect();
    let branches: Vec<&str> = packed::BRANCHES.iter().map(|b| b.as_str()).collect();
    assert_eq!(groups, vec![kinds, methods, branches]);
    assert_eq!(
        wasm::result_names().as_string().as_deref(),
        Some(packed::NAMES)
    );
}

#[wasm_bindgen_test]
fn valid_problems_agree_with_the_reader_and_the_core() {
    for text in [
        SLAB,
        CUBE,
        &with(
            CUBE,
            r#""method": "relaxation""#,
            r#""method": "projection""#,
        ),
    ] {
        assert_same(text, &js(text));
        // And with the native-format parse: the motion is the core's, bit for bit.
        let motion = se3_motion::solve(&Problem::from_json(text).expect("valid")).expect("solves");
        let header = wasm::solve_text(text).expect("solves");
        let unpacked = unpack(&header, true);
        assert_eq!(unpacked.arrays[0].1, motion.times);
        assert_eq!(unpacked.arrays[1].1, motion.poses);
        assert_eq!(unpacked.arrays[6].1, motion.velocities);
        let h = header.to_vec();
        assert_eq!(h[packed::H_ENERGY].to_bits(), motion.energy.to_bits());
        assert_eq!(h[packed::H_MESH], motion.mesh.map_or(-1.0, |m| m as f64));
    }
}

#[wasm_bindgen_test]
fn javascript_numbers_spelled_as_tokens() {
    let cases = [
        (r#""samples": NaN"#, "samples: NaN"),
        (r#""samples": Infinity"#, "samples: Infinity"),
        (r#""samples": -Infinity"#, "samples: -Infinity"),
        (r#""samples": -0"#, "samples: -0"),
        (r#""samples": 1e+21"#, "samples: 1e21"),
        (r#""samples": 5e-324"#, "samples: 5e-324"),
        (
            r#""samples": 1.7976931348623157e+308"#,
            "samples: 1.7976931348623157e308",
        ),
        (
            r#""samples": 21, "tolerance": NaN"#,
            "samples: 21, tolerance: NaN",
        ),
        (
            r#""samples": 21, "mesh": -Infinity"#,
            "samples: 21, mesh: -Infinity",
        ),
    ];
    for (text_field, js_field) in cases {
        let text = with(SLAB, r#""samples": 21"#, text_field);
        let value = js(&format!("Object.assign({SLAB}, {{ {js_field} }})"));
        assert_same(&text, &value);
        // Strict JSON (the CLI, Problem::from_json) does not take the tokens.
        if text_field.contains("NaN") || text_field.contains("Infinity") {
            let strict = Problem::from_json(&text).expect_err("strict JSON");
            assert_eq!(strict.field(), "problem", "{text_field}");
            assert!(parse(&text, NonFinite::Reject).is_err());
        }
    }
    // Non-finite numbers stay numbers in the tree.
    let v = parse(r#"[NaN, -Infinity]"#, NonFinite::Accept).expect("parses");
    assert!(
        matches!(&v, Value::Array(items) if matches!(items[0], Value::Number(x) if x.is_nan()))
    );
}

#[wasm_bindgen_test]
fn strings_keys_and_surrogates() {
    // JSON.stringify escapes a lone surrogate; the reader's strings pass through
    // TextEncoder. Both give U+FFFD.
    let cases = [
        r#""kind": "geo\ud800desic""#,
        r#""kind": "\udfff""#,
        r#""kind": "\ud83d\ude00""#,
        r#""kind": "\ud800\ud800x""#,
        r#""kind": "é\n\"\\""#,
        r#""kind": "geodesic", "\ud800": 1"#,
        r#""kind": "geodesic", "\udc00\ud800": 1"#,
        r#""kind": "geodesic", "__proto__": 1"#,
        r#""kind": "geodesic", "__proto__": {"kind": 1}"#,
        r#""kind": "geodesic", "": null"#,
    ];
    for field in cases {
        let text = with(SLAB, r#""kind": "geodesic""#, field);
        // JSON.parse makes the JS value a user could have: lone surrogates in
        // its strings, an own "__proto__" property.
        let value = js_sys::JSON::parse(&text).expect("JSON");
        assert_same(&text, &value);
    }
}

#[wasm_bindgen_test]
fn malformed_text_is_a_clean_error_and_the_module_keeps_working() {
    let before = wasm::solve_text(SLAB).expect("solves").to_vec();
    let deep = "[".repeat(100_000);
    let bad = [
        "",
        "{",
        "[1,]",
        "NaNa",
        "{\"a\" 1}",
        "\"\\x\"",
        "\"\u{1}\"",
        "1e400",
        "nan",
        "01",
        "[1] x",
        &deep,
    ];
    for text in bad {
        let (message, field, code) = error_of(&wasm::solve_text(text).expect_err(text));
        assert_eq!(
            (field.as_str(), code.as_str()),
            ("problem", "invalid-input")
        );
        assert!(message.starts_with("problem: invalid JSON: "), "{message}");
        let into = wasm::solve_into_text(text, Float64Array::new_with_length(16).into());
        assert_eq!(error_of(&into.expect_err(text)).1, "problem");
    }
    // The header of a later call is the same motion again.
    let after = wasm::solve_text(SLAB).expect("solves").to_vec();
    assert_eq!(before[..packed::H_ARRAYS], after[..packed::H_ARRAYS]);
}
