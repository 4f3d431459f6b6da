//! Shared by the wasm test suites: the npm package's encoding built in Rust
//! (`value::encode`, the tape of npm/encode.js), calls of the `solveTape` /
//! `solveIntoTape` exports, and the packed result header read back into the
//! fields npm/api.js builds from it.
#![allow(dead_code)] // each suite uses a part

use js_sys::{Float64Array, Function, Reflect};
use se3_motion::wasm::{self, packed};
use se3_motion::Value;
use wasm_bindgen::{JsCast, JsValue};

/// The paper's slab geodesic (section 5) at 21 samples, by the projection.
pub const SLAB: &str = r#"{ "kind": "geodesic", "method": "projection",
  "body": { "inertia": [52, 4, 52], "mass": 12 },
  "start": { "rotation": [0, 0, 0], "position": [0, 0, 0] },
  "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12] },
  "samples": 21 }"#;

/// The paper's cube minimum-acceleration problem at 21 samples, by the projection.
pub const CUBE: &str = r#"{ "kind": "minimum-acceleration", "method": "projection",
  "body": { "inertia": [4, 4, 4], "mass": 12 },
  "start": { "rotation": [0, 0, 0], "position": [0, 0, 0], "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] },
  "end": { "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966], "position": [8, 10, 12],
           "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] },
  "samples": 21 }"#;

/// A JSON text as the value tree npm/encode.js would read from the same JS value.
pub fn value(json: &str) -> Value {
    serde_json::from_str(json).unwrap_or_else(|e| panic!("test JSON: {e}: {json}"))
}

/// `solveTape` of a value tree, encoded as npm/encode.js encodes it.
pub fn solve_value(value: &Value) -> Result<Float64Array, JsValue> {
    wasm::solve_tape(&se3_motion::value::encode(value))
}

/// `solveTape` of a JSON problem.
pub fn solve_json(json: &str) -> Result<Float64Array, JsValue> {
    solve_value(&value(json))
}

/// `solveIntoTape` of a value tree, for a caller's `Float64Array` of `length`
/// numbers (−1: not a `Float64Array`).
pub fn solve_into_value(value: &Value, length: f64) -> Result<Float64Array, JsValue> {
    wasm::solve_into_tape(&se3_motion::value::encode(value), length)
}

/// A JS value built by JS code.
pub fn js(body: &str) -> JsValue {
    Function::new_no_args(&format!("return ({body});"))
        .call0(&JsValue::NULL)
        .expect("test JS")
}

pub fn get(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &key.into()).expect("property")
}

/// `(message, field, code)` of a thrown error: a JS Error named
/// Se3MotionError whose message starts with its field.
pub fn error_of(error: &JsValue) -> (String, String, String) {
    let js_error = error.dyn_ref::<js_sys::Error>().expect("an Error instance");
    assert_eq!(String::from(js_error.name()), "Se3MotionError");
    let field = get(error, "field").as_string().expect("field");
    let code = get(error, "code").as_string().expect("code");
    let message = String::from(js_error.message());
    assert!(message.starts_with(&format!("{field}: ")), "{message}");
    (message, field, code)
}

/// The error of a call that must fail.
pub fn thrown(result: Result<Float64Array, JsValue>) -> (String, String, String) {
    match result {
        Ok(_) => panic!("expected an error, got a result"),
        Err(error) => error_of(&error),
    }
}

pub fn with(json: &str, replace: &str, by: &str) -> String {
    assert!(json.contains(replace), "{replace}");
    json.replacen(replace, by, 1)
}

/// A result header read back: the scalar fields as `solve()` names them
/// (absent ones `None`), and the seven arrays (for `solveIntoTape`, the poses
/// when the buffer fitted, else none).
pub struct Unpacked {
    pub kind: String,
    pub method: String,
    pub samples: usize,
    pub energy: f64,
    pub iterations: f64,
    pub residual: f64,
    pub mesh: Option<f64>,
    pub branch: Option<String>,
    pub singularity_margin: Option<f64>,
    pub arrays: Vec<(&'static str, Vec<f64>)>,
}

impl Unpacked {
    /// The array named `key` (`poses`, `rotationVectors`, …).
    pub fn array(&self, key: &str) -> &[f64] {
        self.arrays
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.as_slice())
            .unwrap_or_else(|| panic!("no array {key}"))
    }
}

/// Reads a header as npm/api.js does; `with_arrays` for `solveTape`'s.
pub fn unpack(header: &Float64Array, with_arrays: bool) -> Unpacked {
    let h = header.to_vec();
    assert_eq!(h.len(), packed::HEADER_LEN);
    let names: Vec<Vec<&str>> = packed::NAMES
        .split(';')
        .map(|g| g.split(',').collect())
        .collect();
    let name = |group: usize, index: f64| names[group][index as usize].to_string();
    let samples = h[packed::H_SAMPLES] as usize;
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
            let view = Float64Array::new_with_byte_offset_and_length(
                &memory,
                offset,
                (stride * samples) as u32,
            );
            arrays.push((key, view.to_vec()));
        }
    } else {
        // solveIntoTape: the poses only, and only when the caller's buffer fitted.
        let poses = h[packed::H_ARRAYS + 1];
        for (i, &offset) in h[packed::H_ARRAYS..].iter().enumerate() {
            assert!(i == 1 || offset == 0.0, "array {i} at {offset}");
        }
        if poses != 0.0 {
            assert!(poses > 0.0 && poses % 8.0 == 0.0, "poses at {poses}");
            let view = Float64Array::new_with_byte_offset_and_length(
                &header.buffer(),
                poses as u32,
                (16 * samples) as u32,
            );
            arrays.push(("poses", view.to_vec()));
        }
    }
    Unpacked {
        kind: name(0, h[packed::H_KIND]),
        method: name(1, h[packed::H_METHOD]),
        samples,
        energy: h[packed::H_ENERGY],
        iterations: h[packed::H_ITERATIONS],
        residual: h[packed::H_RESIDUAL],
        mesh: (h[packed::H_MESH] >= 0.0).then_some(h[packed::H_MESH]),
        branch: (h[packed::H_BRANCH] >= 0.0).then(|| name(2, h[packed::H_BRANCH])),
        singularity_margin: (h[packed::H_HAS_SINGULARITY_MARGIN] == 1.0)
            .then_some(h[packed::H_SINGULARITY_MARGIN]),
        arrays,
    }
}

/// The header says exactly what the core's motion is, bit for bit.
pub fn assert_is_motion(u: &Unpacked, motion: &se3_motion::Motion, label: &str) {
    assert_eq!(u.kind, motion.kind.as_str(), "{label}");
    assert_eq!(u.method, motion.method.as_str(), "{label}");
    assert_eq!(u.samples, motion.times.len(), "{label}");
    assert_eq!(u.energy.to_bits(), motion.energy.to_bits(), "{label}");
    assert_eq!(u.iterations, motion.iterations as f64, "{label}");
    assert_eq!(u.residual.to_bits(), motion.residual.to_bits(), "{label}");
    assert_eq!(u.mesh, motion.mesh.map(|m| m as f64), "{label}");
    assert_eq!(
        u.branch.as_deref(),
        motion.branch.map(|b| b.as_str()),
        "{label}"
    );
    assert_eq!(
        u.singularity_margin.map(f64::to_bits),
        motion.singularity_margin.map(f64::to_bits),
        "{label}"
    );
    if u.arrays.is_empty() {
        return;
    }
    let expected: [(&str, &[f64]); 7] = [
        ("times", &motion.times),
        ("poses", &motion.poses),
        ("positions", &motion.positions),
        ("quaternions", &motion.quaternions),
        ("rotationVectors", &motion.rotation_vectors),
        ("angularVelocities", &motion.angular_velocities),
        ("velocities", &motion.velocities),
    ];
    for (key, values) in expected {
        let got = u.array(key);
        assert_eq!(got.len(), values.len(), "{label}: {key}");
        for (a, b) in got.iter().zip(values) {
            assert_eq!(a.to_bits(), b.to_bits(), "{label}: {key}");
        }
    }
}

/// The object npm/api.js builds from a `solveTape` header (same keys, absent
/// optional fields left out).
pub fn to_object(u: &Unpacked) -> JsValue {
    let object = js_sys::Object::new();
    let set = |key: &str, value: JsValue| {
        Reflect::set(&object, &key.into(), &value).expect("set");
    };
    set("kind", u.kind.as_str().into());
    set("method", u.method.as_str().into());
    set("samples", (u.samples as f64).into());
    set("energy", u.energy.into());
    set("iterations", u.iterations.into());
    set("residual", u.residual.into());
    if let Some(mesh) = u.mesh {
        set("mesh", mesh.into());
    }
    if let Some(branch) = &u.branch {
        set("branch", branch.as_str().into());
    }
    if let Some(sigma) = u.singularity_margin {
        set("singularityMargin", sigma.into());
    }
    for (key, values) in &u.arrays {
        set(key, Float64Array::from(values.as_slice()).into());
    }
    object.into()
}
