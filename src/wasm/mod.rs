//! WebAssembly bindings (wasm32 only): thin wrappers over the core.
//!
//! JS value → plain copy ([`input`]) → [`crate::value::Value`] (serde-wasm-bindgen)
//! → [`crate::problem::Problem`] → core solver → plain JS object of
//! `Float64Array`s ([`output`]). Errors become a thrown JS `Error` ([`error`]).
//! No function here can trap on user input: nothing unwraps what JS controls.

pub mod error;
pub mod input;
pub mod output;

use wasm_bindgen::prelude::*;

/// TEMPORARY loading probe, removed when the core lands.
#[wasm_bindgen(js_name = plainCopy)]
pub fn plain_copy(value: JsValue) -> Result<JsValue, JsValue> {
    input::plain_copy(&value).map_err(|e| error::to_js(&e))
}
