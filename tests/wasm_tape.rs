//! The npm package's encoding, headless under Node: `solveTape` /
//! `solveIntoTape` fed the tape of npm/encode.js (built here by
//! `value::encode`) against the core solving the same value tree natively;
//! numbers bit for bit; JS strings (lone surrogates included) against
//! wasm-bindgen's own conversion; the vocabulary; the packed result header;
//! and malformed tapes.
#![cfg(target_arch = "wasm32")]

mod wasm_support;

use se3_motion::value::{encode, VOCABULARY};
use se3_motion::wasm::{self, packed};
use se3_motion::{Problem, Value};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::wasm_bindgen_test;
use wasm_support::{
    assert_is_motion, error_of, solve_value, thrown, unpack, value, with, Unpacked, CUBE, SLAB,
};

/// [`CUBE`] by the relaxation.
fn cube_by_relaxation() -> String {
    with(
        CUBE,
        r#""method": "projection""#,
        r#""method": "relaxation""#,
    )
}

/// A tape solves exactly as the core solves the tree it encodes, through
/// `solveTape` and `solveIntoTape`; or fails with the core's error.
fn assert_tree_as_core(tree: &Value) {
    let tape = encode(tree);
    let label = format!("{tree:?}");
    let core = Problem::from_value(tree).and_then(|p| se3_motion::solve(&p).map(|m| (p, m)));
    match (wasm::solve_tape(&tape), &core) {
        (Ok(header), Ok((_, motion))) => assert_is_motion(&unpack(&header, true), motion, &label),
        (Err(error), Err(expected)) => {
            let (message, field, code) = error_of(&error);
            assert_eq!(message, expected.to_string(), "{label}");
            assert_eq!(
                (field.as_str(), code.as_str()),
                (expected.field(), expected.code())
            );
        }
        (a, b) => panic!("{label}: bindings ok {}, core ok {}", a.is_ok(), b.is_ok()),
    }
    let samples = core.as_ref().map_or(21, |(p, _)| p.samples());
    match (wasm::solve_into_tape(&tape, (16 * samples) as f64), &core) {
        (Ok(header), Ok((_, motion))) => {
            let into = unpack(&header, false);
            assert_eq!(into.array("poses"), &motion.poses[..], "{label}: poses");
            assert_is_motion(
                &Unpacked {
                    arrays: vec![],
                    ..into
                },
                motion,
                &label,
            );
        }
        (Err(error), Err(expected)) => assert_eq!(error_of(&error).0, expected.to_string()),
        (a, b) => panic!(
            "{label} (into): bindings ok {}, core ok {}",
            a.is_ok(),
            b.is_ok()
        ),
    }
}

/// `tree` with its top-level `key` set to `v` (appended when absent).
fn set(mut tree: Value, key: &str, v: Value) -> Value {
    if let Value::Object(entries) = &mut tree {
        match entries.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = v,
            None => entries.push((key.to_owned(), v)),
        }
    }
    tree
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
    let names = wasm::result_names().as_string().expect("a string");
    let groups: Vec<&str> = names.splitn(4, ';').collect();
    assert_eq!(groups[..3].join(";"), packed::NAMES);
    // The vocabulary in four groups (problem, body and end fields, then values), in tape order.
    let vocabulary: Vec<&str> = groups[3].split(';').collect();
    assert_eq!(vocabulary.len(), 4);
    assert_eq!(
        vocabulary.join(",").split(',').collect::<Vec<_>>(),
        VOCABULARY
    );
    assert!(vocabulary[1].split(',').eq(["inertia", "box", "mass"]));
    assert!(vocabulary[2].split(',').eq([
        "rotation",
        "quaternion",
        "position",
        "angularVelocity",
        "velocity"
    ]));
}

/// Every key and enumerated value of the problem format is a word of the
/// vocabulary (so it crosses as an index, not spelled out): every string of
/// problems with every field set, as the core writes them, and every method.
#[wasm_bindgen_test]
fn the_vocabulary_covers_the_problem_format() {
    let everything = [
        &cube_by_relaxation(),
        &with(
            &cube_by_relaxation(),
            r#""samples": 21"#,
            r#""samples": 21, "mesh": 40, "tolerance": 1e-9, "maxIterations": 30, "kinematics": "truncated-series""#,
        ),
        &with(
            &cube_by_relaxation(),
            r#""samples": 21"#,
            r#""samples": 21, "branch": "long""#,
        ),
        &with(
            &cube_by_relaxation(),
            r#""samples": 21"#,
            r#""samples": 21, "branch": "short""#,
        ),
        &with(
            SLAB,
            r#""inertia": [52, 4, 52], "mass": 12"#,
            r#""box": [1, 2, 3], "mass": 12"#,
        ),
        &with(
            SLAB,
            r#""rotation": [0, 0, 0]"#,
            r#""quaternion": [0, 0, 0, 1]"#,
        ),
    ];
    let mut words = std::collections::BTreeSet::new();
    for json in everything {
        let problem = Problem::from_json(json).expect("valid");
        let tree: Value = serde_json::from_str(&problem.to_json()).expect("JSON");
        fn walk(v: &Value, words: &mut std::collections::BTreeSet<String>) {
            match v {
                Value::String(s) => {
                    words.insert(s.clone());
                }
                Value::Array(items) => items.iter().for_each(|i| walk(i, words)),
                Value::Object(entries) => entries.iter().for_each(|(k, i)| {
                    words.insert(k.clone());
                    walk(i, words);
                }),
                _ => {}
            }
        }
        walk(&tree, &mut words);
        assert_tree_as_core(&tree);
    }
    for method in ["auto", "closed-form", "projection", "relaxation"] {
        words.insert(method.to_owned());
    }
    for word in &words {
        assert!(
            VOCABULARY.contains(&word.as_str()),
            "{word} is not in the vocabulary"
        );
    }
}

#[wasm_bindgen_test]
fn valid_problems_are_the_core_motion_bit_for_bit() {
    for json in [SLAB, CUBE, &cube_by_relaxation()] {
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
    for samples in [
        -0.0,
        1e21,
        5e-324,
        f64::MAX,
        9007199254740994.0,
        3.5,
        f64::NAN,
    ] {
        let tree = set(value(SLAB), "samples", Value::Number(samples));
        assert_tree_as_core(&tree);
        assert_eq!(thrown(solve_value(&tree)).1, "samples");
    }
}

#[wasm_bindgen_test]
fn strings_keys_and_surrogates_read_as_javascript_strings_do() {
    // JS strings (as JSON.parse makes them from these literals), spelled out on
    // the tape as their UTF-16 code units. Expected: the same string carried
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
    for literal in literals {
        let js = js_sys::JsString::from(js_sys::JSON::parse(literal).expect("JSON"));
        let expected = js.as_string().expect("a string");
        let units: Vec<f64> = js.iter().map(f64::from).collect();
        let spelled = |mut tape: Vec<f64>| {
            tape.extend([7.0, units.len() as f64]);
            tape.extend(&units);
            tape
        };
        // As the value of `kind` (the first entry: object token, count, then
        // the word `kind`).
        let tape = encode(&slab);
        let kind_value = 4; // after [5, n, 6, index of "kind"]
        assert_eq!(&tape[..kind_value], &[5.0, 6.0, 6.0, 0.0]);
        let mut with_kind = spelled(tape[..kind_value].to_vec());
        with_kind.extend(&tape[kind_value + 2..]); // after the word `geodesic`
        let tree = set(slab.clone(), "kind", Value::String(expected.clone()));
        assert_eq!(
            error_of(&wasm::solve_tape(&with_kind).expect_err("kind")).0,
            error_of(&solve_value(&tree).expect_err("kind")).0
        );
        assert_tree_as_core(&tree);
        // As an extra key, with a number.
        let mut tape = encode(&slab);
        tape[1] += 1.0;
        let mut extra = spelled(tape);
        extra.extend([3.0, 1.0]);
        let mut tree = slab.clone();
        if let Value::Object(entries) = &mut tree {
            entries.push((expected, Value::Number(1.0)));
        }
        assert_eq!(
            error_of(&wasm::solve_tape(&extra).expect_err("extra key")).0,
            error_of(&solve_value(&tree).expect_err("extra key")).0
        );
        assert_tree_as_core(&tree);
    }
}

#[wasm_bindgen_test]
fn malformed_tapes_are_a_clean_error_and_the_module_keeps_working() {
    let slab = encode(&value(SLAB));
    let before = wasm::solve_tape(&slab).expect("solves").to_vec();
    let deep: Vec<f64> = [4.0, 1.0].repeat(100_000);
    let bad: [&[f64]; 12] = [
        &[],
        &[5.0],
        &[5.0, 1.0],
        &[4.0, 2.0, 3.0, 1.0],
        &[0.0, 0.0],
        &[8.0],
        &[f64::NAN],
        &[-1.0],
        &[4.0, 1e300],
        &[6.0, 1e9],
        &[7.0, 1.0, 1e6],
        &deep,
    ];
    for tape in bad {
        let (message, field, code) = thrown(wasm::solve_tape(tape));
        assert_eq!(
            (field.as_str(), code.as_str()),
            ("problem", "invalid-input")
        );
        assert!(
            message.starts_with("problem: invalid encoding: "),
            "{message}"
        );
        let into = wasm::solve_into_tape(tape, 16.0);
        assert_eq!(error_of(&into.expect_err("malformed")).1, "problem");
    }
    // Truncations of a valid tape: every one an error, none a trap.
    for n in 0..slab.len() {
        assert_eq!(thrown(wasm::solve_tape(&slab[..n])).1, "problem");
    }
    // The header of a later call is the same motion again.
    let after = wasm::solve_tape(&slab).expect("solves").to_vec();
    assert_eq!(before[..packed::H_ARRAYS], after[..packed::H_ARRAYS]);
}

/// Regression (review of the tape, session 7): each array of a nested chain
/// reserved its declared length, bounded only by the rest of the tape, so 128
/// levels of a 4M-entry tape asked for more than wasm's 4 GiB and trapped.
#[wasm_bindgen_test]
fn nested_lengths_do_not_reserve_the_tape_once_per_level() {
    let entries = 1 << 22;
    let mut tape = vec![0.0; entries];
    for depth in 0..128 {
        tape[2 * depth] = 4.0;
        tape[2 * depth + 1] = (entries - 2 * (depth + 1)) as f64;
    }
    let memory = || {
        wasm_bindgen::memory()
            .unchecked_into::<js_sys::WebAssembly::Memory>()
            .buffer()
            .unchecked_into::<js_sys::ArrayBuffer>()
            .byte_length() as f64
    };
    let before = memory();
    let (message, field, _) = thrown(wasm::solve_tape(&tape));
    assert_eq!(field, "problem");
    assert!(message.contains("invalid encoding"), "{message}");
    // The innermost array's four million nulls are decoded before the outer
    // lengths run out (16 bytes a Value, doubled while growing): a few times the
    // tape's 32 MiB, not gigabytes.
    let grown = memory() - before;
    assert!(
        grown <= 256.0 * 1024.0 * 1024.0,
        "wasm memory grew by {grown} bytes"
    );
    assert!(wasm::solve_tape(&encode(&value(SLAB))).is_ok());
}
