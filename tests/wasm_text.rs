//! The npm package's encoding, headless under Node: `solveText` /
//! `solveIntoText` fed JSON-like text whose numbers are `#` placeholders, the
//! numbers beside it (npm/encode.js's format, built here by `value::encode`),
//! against the core solving the same value tree natively; exact numbers;
//! strings with escapes and lone surrogates; the packed result header; and
//! malformed text.
#![cfg(target_arch = "wasm32")]

mod wasm_support;

use js_sys::Float64Array;
use se3_motion::value::encode;
use se3_motion::wasm::{self, packed};
use se3_motion::{Problem, Value};
use wasm_bindgen_test::wasm_bindgen_test;
use wasm_support::{assert_is_motion, error_of, solve_value, thrown, unpack, value, with};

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

/// Text and numbers solve exactly as the core solves the tree they encode,
/// through `solveText` and `solveIntoText`; or fail with the core's error.
fn assert_as_core(text: &str, numbers: &[f64], tree: &Value) {
    let core = Problem::from_value(tree).and_then(|p| se3_motion::solve(&p).map(|m| (p, m)));
    match (wasm::solve_text(text, numbers), &core) {
        (Ok(header), Ok((_, motion))) => assert_is_motion(&unpack(&header, true), motion, text),
        (Err(error), Err(expected)) => {
            let (message, field, code) = error_of(&error);
            assert_eq!(message, expected.to_string(), "{text}");
            assert_eq!(
                (field.as_str(), code.as_str()),
                (expected.field(), expected.code())
            );
        }
        (a, b) => panic!("{text}: bindings ok {}, core ok {}", a.is_ok(), b.is_ok()),
    }
    let samples = core.as_ref().map_or(21, |(p, _)| p.samples());
    let poses = Float64Array::new_with_length(16 * samples as u32);
    match (
        wasm::solve_into_text(text, numbers, poses.clone().into()),
        &core,
    ) {
        (Ok(header), Ok((_, motion))) => {
            assert_is_motion(&unpack(&header, false), motion, text);
            assert_eq!(poses.to_vec(), motion.poses, "{text}: poses");
        }
        (Err(error), Err(expected)) => assert_eq!(error_of(&error).0, expected.to_string()),
        (a, b) => panic!(
            "{text} (into): bindings ok {}, core ok {}",
            a.is_ok(),
            b.is_ok()
        ),
    }
}

fn assert_tree_as_core(tree: &Value) {
    let (text, numbers) = encode(tree);
    assert_as_core(&text, &numbers, tree);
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
fn valid_problems_are_the_core_motion_bit_for_bit() {
    for json in [
        SLAB,
        CUBE,
        &with(
            CUBE,
            r#""method": "relaxation""#,
            r#""method": "projection""#,
        ),
    ] {
        assert_tree_as_core(&value(json));
        // And the tree is the one the native JSON reader makes.
        let motion = se3_motion::solve(&Problem::from_json(json).expect("valid")).expect("solves");
        let header = solve_value(&value(json)).expect("solves");
        assert_is_motion(&unpack(&header, true), &motion, json);
    }
}

#[wasm_bindgen_test]
fn numbers_cross_bit_for_bit() {
    // Where a number ends up in the result unchanged (the final position is
    // d(1) exactly), it must come out with the bits it went in with.
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..40 {
        let scale = 10f64.powi((next() % 30) as i32 - 15);
        let x = (next() as f64 / u64::MAX as f64 - 0.5) * scale;
        let position = [x, -x / 3.0, 7.0 * x];
        let mut tree = value(SLAB);
        if let Some(Value::Object(end)) = tree.get("end").cloned() {
            let end: Vec<(String, Value)> = end
                .into_iter()
                .map(|(k, v)| match k.as_str() {
                    "position" => (k, Value::from(position.to_vec())),
                    _ => (k, v),
                })
                .collect();
            if let Value::Object(entries) = &mut tree {
                for (k, v) in entries.iter_mut() {
                    if k == "end" {
                        *v = Value::Object(end.clone());
                    }
                }
            }
        }
        let json = format!("{position:?}");
        assert_tree_as_core(&tree);
        let u = unpack(&solve_value(&tree).expect("solves"), true);
        let end: Vec<u64> = u.array("positions")[60..]
            .iter()
            .map(|v| v.to_bits())
            .collect();
        let given: Vec<u64> = position.iter().map(|v| v.to_bits()).collect();
        assert_eq!(end, given, "{json}");
    }
    // Extremes as the core sees them: errors, with the numbers spelled as JS would.
    for samples in [-0.0, 1e21, 5e-324, f64::MAX, 9007199254740994.0, 3.5] {
        let (text, mut numbers) = encode(&value(SLAB));
        let last = numbers.len() - 1; // "samples" is the last number of SLAB
        numbers[last] = samples;
        let tree = se3_motion::value::parse(&text, &numbers).expect("parses");
        assert_as_core(&text, &numbers, &tree);
        assert_eq!(thrown(wasm::solve_text(&text, &numbers)).1, "samples");
    }
}

#[wasm_bindgen_test]
fn strings_keys_and_surrogates_read_as_javascript_strings_do() {
    // The string literals JSON.stringify writes for JS strings, lone surrogates
    // escaped. Expected: the JS string JSON.parse makes of the literal, carried
    // into Rust by wasm-bindgen (TextEncoder: a lone surrogate becomes U+FFFD).
    let literals = [
        r#""geo\ud800desic""#,
        r#""\udfff""#,
        r#""\ud83d\ude00""#,
        r#""\ud800\ud800x""#,
        r#""é\n\"\\""#,
        r#""__proto__""#,
        r#""""#,
        r##""#""##,
    ];
    let slab = value(SLAB);
    let (slab_text, slab_numbers) = encode(&slab);
    for literal in literals {
        let expected = js_sys::JSON::parse(literal)
            .expect("JSON")
            .as_string()
            .expect("a string");
        // As the value of `kind`.
        let text = with(
            &slab_text,
            r#""kind":"geodesic""#,
            &format!(r#""kind":{literal}"#),
        );
        let mut tree = slab.clone();
        if let Value::Object(entries) = &mut tree {
            entries[0].1 = Value::String(expected.clone());
        }
        assert_as_core(&text, &slab_numbers, &tree);
        // As an extra key, with a number.
        let text = format!("{},{literal}:#}}", slab_text.trim_end_matches('}'));
        let mut numbers = slab_numbers.clone();
        numbers.push(1.0);
        let mut tree = slab.clone();
        if let Value::Object(entries) = &mut tree {
            entries.push((expected, Value::Number(1.0)));
        }
        assert_as_core(&text, &numbers, &tree);
    }
}

#[wasm_bindgen_test]
fn malformed_text_is_a_clean_error_and_the_module_keeps_working() {
    let (slab_text, slab_numbers) = encode(&value(SLAB));
    let before = wasm::solve_text(&slab_text, &slab_numbers)
        .expect("solves")
        .to_vec();
    let deep = "[".repeat(100_000);
    let bad: [(&str, &[f64]); 14] = [
        ("", &[]),
        ("{", &[]),
        ("[#,]", &[1.0]),
        ("[#, #]", &[1.0]),
        ("[#]", &[1.0, 2.0]),
        ("1", &[]),
        ("NaN", &[]),
        ("-#", &[1.0]),
        ("{\"a\" #}", &[1.0]),
        ("\"\\x\"", &[]),
        ("\"\u{1}\"", &[]),
        ("nan", &[]),
        ("[#] x", &[1.0]),
        (&deep, &[]),
    ];
    for (text, numbers) in bad {
        let (message, field, code) = thrown(wasm::solve_text(text, numbers));
        assert_eq!(
            (field.as_str(), code.as_str()),
            ("problem", "invalid-input")
        );
        assert!(
            message.starts_with("problem: invalid encoding: "),
            "{message}"
        );
        let into = wasm::solve_into_text(text, numbers, Float64Array::new_with_length(16).into());
        assert_eq!(error_of(&into.expect_err(text)).1, "problem");
    }
    // The header of a later call is the same motion again.
    let after = wasm::solve_text(&slab_text, &slab_numbers)
        .expect("solves")
        .to_vec();
    assert_eq!(before[..packed::H_ARRAYS], after[..packed::H_ARRAYS]);
}
