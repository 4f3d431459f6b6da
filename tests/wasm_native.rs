//! The paper's section-5 cases solved in wasm agree to 1e-12 with the native
//! CLI (`target/release/se3-motion`, run from the test through Node's
//! child_process), field by field and sample by sample.
//!
//! Needs `cargo build --release --bin se3-motion` first (scripts/test-js.mjs
//! does it, and passes the binary's path in SE3_MOTION_CLI).
#![cfg(target_arch = "wasm32")]

mod wasm_support;

use js_sys::{Float64Array, Function, Reflect};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

const BOUNDARY: &str = r#""start": { "rotation": [0, 0, 0], "position": [0, 0, 0], "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] },
  "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12],
           "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] }"#;

fn problems() -> Vec<String> {
    let cube = r#""body": { "inertia": [4, 4, 4], "mass": 12 }"#;
    let slab = r#""body": { "inertia": [52, 4, 52], "mass": 12 }"#;
    [
        ("minimum-acceleration", "relaxation", cube),
        ("minimum-acceleration", "projection", cube),
        ("geodesic", "closed-form", cube),
        ("geodesic", "relaxation", slab),
        ("geodesic", "projection", slab),
        ("minimum-acceleration", "projection", slab),
    ]
    .iter()
    .map(|(kind, method, body)| {
        format!(
            r#"{{ "kind": "{kind}", "method": "{method}", {body}, {BOUNDARY}, "samples": 101 }}"#
        )
    })
    .collect()
}

/// The native CLI's result for `problem` (JSON on stdin), parsed by JS.
fn native(problem: &str) -> JsValue {
    let run = Function::new_with_args(
        "input, fallback",
        "const { execFileSync } = process.getBuiltinModule('node:child_process');
         const cli = process.env.SE3_MOTION_CLI || fallback;
         try {
           return JSON.parse(execFileSync(cli, { input, maxBuffer: 1 << 28, encoding: 'utf8' }));
         } catch (error) {
           throw new Error(`${cli}: ${error.message} (build it with cargo build --release --bin se3-motion)`);
         }",
    );
    let fallback = concat!(env!("CARGO_MANIFEST_DIR"), "/target/release/se3-motion");
    run.call2(&JsValue::NULL, &problem.into(), &fallback.into())
        .unwrap_or_else(|e| panic!("native CLI: {e:?}"))
}

fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &key.into()).expect("property")
}

/// The numbers of a JS array or Float64Array.
fn numbers(value: &JsValue) -> Vec<f64> {
    if let Some(typed) = value.dyn_ref::<Float64Array>() {
        return typed.to_vec();
    }
    Float64Array::new(value).to_vec()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[wasm_bindgen_test]
fn wasm_agrees_with_native_to_1e_12_on_the_paper_cases() {
    for problem in problems() {
        let expected = native(&problem);
        let header =
            wasm_support::solve_json(&problem).unwrap_or_else(|e| panic!("{problem}: {e:?}"));
        let wasm = wasm_support::to_object(&wasm_support::unpack(&header, true));
        for key in ["kind", "method", "branch", "mesh", "iterations"] {
            assert!(
                get(&wasm, key).loose_eq(&get(&expected, key)),
                "{problem}: {key} differs"
            );
        }
        for key in ["energy", "residual", "singularityMargin"] {
            let (a, b) = (get(&wasm, key), get(&expected, key));
            match (a.as_f64(), b.as_f64()) {
                (Some(a), Some(b)) => assert!(close(a, b), "{problem}: {key} {a} vs {b}"),
                (None, None) => {}
                _ => panic!("{problem}: {key} present in one result only"),
            }
        }
        for key in [
            "times",
            "poses",
            "positions",
            "quaternions",
            "rotationVectors",
            "angularVelocities",
            "velocities",
        ] {
            let (a, b) = (numbers(&get(&wasm, key)), numbers(&get(&expected, key)));
            assert_eq!(a.len(), b.len(), "{problem}: {key} length");
            assert!(!a.is_empty(), "{key}");
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!(
                    close(*x, *y),
                    "{problem}: {key}[{i}] wasm {x} vs native {y}"
                );
            }
        }
    }
}
