//! [`Motion`] → a plain JS object of `Float64Array`s and numbers.
//!
//! Every array is copied out of wasm memory (`Float64Array.from`-style), so
//! nothing the user receives points into the module's memory or needs `free()`.

use crate::motion::{Motion, MotionSummary};
use js_sys::{Float64Array, Object, Reflect};
use wasm_bindgen::JsValue;

/// Sets a data property on an object this module created; that cannot fail.
/// (The npm entry points build their result in JS from a [`super::packed`]
/// header instead; this path serves the raw `solve` / `solveInto` exports.)
pub(crate) fn set(object: &Object, key: &str, value: &JsValue) {
    let _ = Reflect::set(object, &JsValue::from_str(key), value);
}

fn array(values: &[f64]) -> JsValue {
    Float64Array::from(values).into()
}

/// The scalar fields of a result as a new object (shared by `solve` and
/// `solveInto`); `mesh`, `branch` and `minSingularValue` only when the method
/// reports them, as in the CLI's JSON.
pub fn summary_to_js(summary: &MotionSummary, samples: usize) -> Object {
    let object = Object::new();
    let fields: [(&str, Option<JsValue>); 9] = [
        ("kind", Some(summary.kind.as_str().into())),
        ("method", Some(summary.method.as_str().into())),
        ("samples", Some((samples as f64).into())),
        ("energy", Some(summary.energy.into())),
        ("iterations", Some((summary.iterations as f64).into())),
        ("residual", Some(summary.residual.into())),
        ("mesh", summary.mesh.map(|m| (m as f64).into())),
        ("branch", summary.branch.map(|b| b.as_str().into())),
        (
            "minSingularValue",
            summary.min_singular_value.map(JsValue::from),
        ),
    ];
    for (key, value) in fields {
        if let Some(value) = value {
            set(&object, key, &value);
        }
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
    let arrays: [(&str, &[f64]); 7] = [
        ("times", &motion.times),
        ("poses", &motion.poses),
        ("positions", &motion.positions),
        ("quaternions", &motion.quaternions),
        ("rotationVectors", &motion.rotation_vectors),
        ("angularVelocities", &motion.angular_velocities),
        ("velocities", &motion.velocities),
    ];
    for (key, values) in arrays {
        set(&object, key, &array(values));
    }
    object.into()
}
