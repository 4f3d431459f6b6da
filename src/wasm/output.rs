//! [`Motion`] → a plain JS object of `Float64Array`s and numbers.
//!
//! Every array is copied out of wasm memory (`Float64Array.from`-style), so
//! nothing the user receives points into the module's memory or needs `free()`.

use crate::motion::{Branch, Kind, Method, Motion};
use js_sys::{Float64Array, Object, Reflect};
use wasm_bindgen::JsValue;

/// The problem format's name of a kind.
pub fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Geodesic => "geodesic",
        Kind::MinimumAcceleration => "minimum-acceleration",
    }
}

/// The problem format's name of a method.
pub fn method_name(method: Method) -> &'static str {
    match method {
        Method::ClosedForm => "closed-form",
        Method::Projection => "projection",
        Method::Relaxation => "relaxation",
    }
}

/// The name of a branch of the logarithm.
pub fn branch_name(branch: Branch) -> &'static str {
    match branch {
        Branch::Short => "short",
        Branch::Long => "long",
    }
}

/// Sets a data property on an object this module created; that cannot fail.
pub(crate) fn set(object: &Object, key: &str, value: &JsValue) {
    let _ = Reflect::set(object, &JsValue::from_str(key), value);
}

fn array(values: &[f64]) -> JsValue {
    Float64Array::from(values).into()
}

/// The scalar fields of a result, shared by `solve` and `solveInto`.
pub(crate) struct Scalars {
    pub kind: Kind,
    pub method: Method,
    pub samples: usize,
    pub energy: f64,
    pub iterations: usize,
    pub residual: f64,
    pub mesh: Option<usize>,
    pub branch: Option<Branch>,
    pub min_singular_value: Option<f64>,
}

impl Scalars {
    pub(crate) fn of(motion: &Motion) -> Self {
        Scalars {
            kind: motion.kind,
            method: motion.method,
            samples: motion.times.len(),
            energy: motion.energy,
            iterations: motion.iterations,
            residual: motion.residual,
            mesh: motion.mesh,
            branch: motion.branch,
            min_singular_value: motion.min_singular_value,
        }
    }

    /// A new object with the scalar fields; the optional ones only when present.
    pub(crate) fn to_object(&self) -> Object {
        let object = Object::new();
        set(&object, "kind", &kind_name(self.kind).into());
        set(&object, "method", &method_name(self.method).into());
        set(&object, "samples", &(self.samples as f64).into());
        set(&object, "energy", &self.energy.into());
        set(&object, "iterations", &(self.iterations as f64).into());
        set(&object, "residual", &self.residual.into());
        if let Some(mesh) = self.mesh {
            set(&object, "mesh", &(mesh as f64).into());
        }
        if let Some(branch) = self.branch {
            set(&object, "branch", &branch_name(branch).into());
        }
        if let Some(sigma) = self.min_singular_value {
            set(&object, "minSingularValue", &sigma.into());
        }
        object
    }
}

/// The whole result as a JS object (field names of the problem format).
pub fn motion_to_js(motion: &Motion) -> JsValue {
    let object = Scalars::of(motion).to_object();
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
