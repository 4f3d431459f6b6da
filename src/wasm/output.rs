//! [`Motion`] → a plain JS object of `Float64Array`s and numbers.
//!
//! Every array is copied out of wasm memory (`Float64Array.from`-style), so
//! nothing the user receives points into the module's memory or needs `free()`.

use crate::motion::{Motion, MotionSummary};
use js_sys::{Float64Array, Object, Reflect};
use wasm_bindgen::JsValue;

/// The result's property names, as JS strings made once: converting a Rust
/// `&str` costs a UTF-8 decode per call, and a result has sixteen properties.
const KEYS: [&str; 16] = [
    "kind",
    "method",
    "samples",
    "energy",
    "iterations",
    "residual",
    "mesh",
    "branch",
    "minSingularValue",
    "times",
    "poses",
    "positions",
    "quaternions",
    "rotationVectors",
    "angularVelocities",
    "velocities",
];

thread_local! {
    static KEY_STRINGS: Vec<JsValue> = KEYS.iter().map(|k| JsValue::from_str(k)).collect();
}

/// Sets a data property on an object this module created; that cannot fail.
pub(crate) fn set(object: &Object, key: &str, value: &JsValue) {
    KEY_STRINGS.with(|keys| {
        let cached = KEYS
            .iter()
            .position(|k| *k == key)
            .and_then(|i| keys.get(i));
        let _ = match cached {
            Some(key) => Reflect::set(object, key, value),
            None => Reflect::set(object, &JsValue::from_str(key), value),
        };
    });
}

fn array(values: &[f64]) -> JsValue {
    Float64Array::from(values).into()
}

/// The scalar fields of a result as a new object (shared by `solve` and
/// `solveInto`); `mesh`, `branch` and `minSingularValue` only when the method
/// reports them, as in the CLI's JSON.
pub fn summary_to_js(summary: &MotionSummary, samples: usize) -> Object {
    let object = Object::new();
    set(&object, "kind", &summary.kind.as_str().into());
    set(&object, "method", &summary.method.as_str().into());
    set(&object, "samples", &(samples as f64).into());
    set(&object, "energy", &summary.energy.into());
    set(&object, "iterations", &(summary.iterations as f64).into());
    set(&object, "residual", &summary.residual.into());
    if let Some(mesh) = summary.mesh {
        set(&object, "mesh", &(mesh as f64).into());
    }
    if let Some(branch) = summary.branch {
        set(&object, "branch", &branch.as_str().into());
    }
    if let Some(sigma) = summary.min_singular_value {
        set(&object, "minSingularValue", &sigma.into());
    }
    object
}

/// The whole result as a JS object (field names of the problem format).
pub fn motion_to_js(motion: &Motion) -> JsValue {
    let summary = MotionSummary {
        kind: motion.kind,
        method: motion.method,
        energy: motion.energy,
        iterations: motion.iterations,
        residual: motion.residual,
        mesh: motion.mesh,
        branch: motion.branch,
        min_singular_value: motion.min_singular_value,
    };
    let object = summary_to_js(&summary, motion.times.len());
    set(&object, "times", &array(&motion.times));
    set(&object, "poses", &array(&motion.poses));
    set(&object, "positions", &array(&motion.positions));
    set(&object, "quaternions", &array(&motion.quaternions));
    set(&object, "rotationVectors", &array(&motion.rotation_vectors));
    set(
        &object,
        "angularVelocities",
        &array(&motion.angular_velocities),
    );
    set(&object, "velocities", &array(&motion.velocities));
    object.into()
}
