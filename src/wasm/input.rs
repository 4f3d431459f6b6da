//! Reading a problem from an arbitrary, possibly hostile, JS value.
//!
//! The value is read straight into a [`crate::value::Value`] through imports
//! that catch every exception: a getter that throws, or a Proxy trap, fails
//! here as a [`crate::Error`] with the field path. An import that did not
//! catch would unwind the JS exception through the wasm frames, skipping their
//! destructors and leaving the shadow stack pointer moved.
//!
//! The npm entry points do not come here: they encode the problem in JS
//! (npm/encode.js, the same walk with the same limits and messages) into one
//! string for [`problem_from_text`]. This reader is what keeps the raw
//! `solve` / `solveInto` exports safe for any value all the same.

use crate::error::{Error, Result};
use crate::problem::Problem;
use crate::value::{NonFinite, Value};
use js_sys::{Array, ArrayBuffer, Object, Reflect};
use wasm_bindgen::prelude::*;

/// Deepest nesting accepted (the problem format nests three levels); also
/// stops cyclic structures.
const MAX_DEPTH: usize = 8;
/// Most values (numbers, strings, …) copied from one problem.
const MAX_NODES: usize = 1 << 16;

#[wasm_bindgen]
extern "C" {
    /// `Array.isArray`, which throws on a revoked Proxy.
    #[wasm_bindgen(catch, js_namespace = Array, js_name = isArray)]
    pub(crate) fn is_array(value: &JsValue) -> core::result::Result<bool, JsValue>;

    /// `Object.keys`: own enumerable string keys; runs Proxy traps.
    #[wasm_bindgen(catch, js_namespace = Object, js_name = keys)]
    fn object_keys(value: &JsValue) -> core::result::Result<Array, JsValue>;
}

/// Reads `input` (see [`read`]), then validates it into a [`Problem`] with
/// the core's messages.
pub fn problem(input: &JsValue) -> Result<Problem> {
    Problem::from_value(&read(input)?)
}

/// Parses a problem encoded by npm/encode.js (JSON with bare `NaN`,
/// `Infinity` and `-Infinity`), then validates it as [`problem`] does.
pub fn problem_from_text(text: &str) -> Result<Problem> {
    Problem::from_value(&crate::value::parse(text, NonFinite::Accept)?)
}

/// `input` as a [`Value`] (see the module docs).
///
/// As in `JSON.stringify`, object properties whose value is `undefined` are
/// left out, and `undefined` elsewhere becomes `null`. Typed arrays are read
/// as arrays of numbers, so `rotation: new Float64Array([…])` works.
pub fn read(input: &JsValue) -> Result<Value> {
    let mut copier = Copier { nodes: 0 };
    copier.copy(input, &mut Path::root(), 0)
}

/// The dotted field path of the value being copied, e.g. `end.rotation[1]`.
struct Path(String);

impl Path {
    fn root() -> Self {
        Path(String::new())
    }

    fn field(&self) -> String {
        if self.0.is_empty() {
            "problem".to_string()
        } else {
            self.0.clone()
        }
    }

    fn with_key<T>(&mut self, key: &str, f: impl FnOnce(&mut Self) -> T) -> T {
        let len = self.0.len();
        if !self.0.is_empty() {
            self.0.push('.');
        }
        self.0.push_str(key);
        let out = f(self);
        self.0.truncate(len);
        out
    }

    fn with_index<T>(&mut self, index: u32, f: impl FnOnce(&mut Self) -> T) -> T {
        let len = self.0.len();
        self.0.push_str(&format!("[{index}]"));
        let out = f(self);
        self.0.truncate(len);
        out
    }
}

struct Copier {
    nodes: usize,
}

/// The message of a caught JS exception, without running any user code:
/// only a real `Error`'s own `message` data property is read.
fn describe(exception: &JsValue) -> String {
    if let Some(error) = exception.dyn_ref::<js_sys::Error>() {
        let message = Reflect::get_own_property_descriptor(
            error.unchecked_ref::<Object>(),
            &"message".into(),
        )
        .and_then(|descriptor| Reflect::get(&descriptor, &"value".into()));
        return match message.ok().and_then(|m| m.as_string()) {
            Some(text) => text,
            None => "an Error".to_string(),
        };
    }
    match exception.as_string() {
        Some(text) => text,
        None => "a non-Error value".to_string(),
    }
}

fn unreadable(path: &Path, exception: &JsValue) -> Error {
    Error::invalid(
        path.field(),
        format!("cannot be read (it threw: {})", describe(exception)),
    )
}

impl Copier {
    fn copy(&mut self, value: &JsValue, path: &mut Path, depth: usize) -> Result<Value> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(Error::invalid(
                "problem",
                format!("too large: more than {MAX_NODES} values"),
            ));
        }
        // Primitives: immutable, no user code can run on them. Numbers first:
        // nearly every value of a problem is one, and each test is a JS call.
        if let Some(x) = value.as_f64() {
            return Ok(Value::Number(x));
        }
        if value.is_undefined() || value.is_null() {
            return Ok(Value::Null);
        }
        if let Some(b) = value.as_bool() {
            return Ok(Value::Bool(b));
        }
        if let Some(text) = value.as_string() {
            return Ok(Value::String(text));
        }
        if value.is_bigint() {
            return Err(Error::invalid(
                path.field(),
                "expected a number, got a BigInt",
            ));
        }
        if value.is_symbol() {
            return Err(Error::invalid(
                path.field(),
                "expected plain data, got a symbol",
            ));
        }
        if value.is_function() {
            return Err(Error::invalid(
                path.field(),
                "expected plain data, got a function",
            ));
        }
        if !value.is_object() {
            return Err(Error::invalid(
                path.field(),
                "expected plain data (object, array, number, string, boolean or null)",
            ));
        }
        if depth >= MAX_DEPTH {
            return Err(Error::invalid(
                path.field(),
                format!("nested more than {MAX_DEPTH} levels deep (a cycle?)"),
            ));
        }
        let array = is_array(value).map_err(|e| unreadable(path, &e))?;
        // A typed array (or any view but DataView, which has no length) reads as an array.
        if array || (ArrayBuffer::is_view(value) && !value.has_type::<js_sys::DataView>()) {
            self.copy_array(value, path, depth)
        } else {
            self.copy_object(value, path, depth)
        }
    }

    fn copy_array(&mut self, value: &JsValue, path: &mut Path, depth: usize) -> Result<Value> {
        let length = Reflect::get(value, &"length".into())
            .map_err(|e| unreadable(path, &e))?
            .as_f64()
            .filter(|n| n.fract() == 0.0 && *n >= 0.0)
            .ok_or_else(|| Error::invalid(path.field(), "array has no valid length"))?;
        if length > MAX_NODES as f64 {
            return Err(Error::invalid(
                path.field(),
                format!("too long: {} elements", crate::value::Plain(length)),
            ));
        }
        let length = length as u32;
        let mut items = Vec::with_capacity(length as usize);
        for index in 0..length {
            items.push(path.with_index(index, |path| {
                let element = Reflect::get_u32(value, index).map_err(|e| unreadable(path, &e))?;
                self.copy(&element, path, depth + 1)
            })?);
        }
        Ok(Value::Array(items))
    }

    fn copy_object(&mut self, value: &JsValue, path: &mut Path, depth: usize) -> Result<Value> {
        let keys = object_keys(value).map_err(|e| unreadable(path, &e))?;
        let mut entries = Vec::with_capacity(keys.length() as usize);
        for key in keys.iter() {
            let Some(name) = key.as_string() else {
                continue; // Object.keys gives strings only; a Proxy may lie.
            };
            path.with_key(&name, |path| -> Result<()> {
                let element = Reflect::get(value, &key).map_err(|e| unreadable(path, &e))?;
                if element.is_undefined() {
                    return Ok(());
                }
                let element = self.copy(&element, path, depth + 1)?;
                entries.push((name.clone(), element));
                Ok(())
            })?;
        }
        Ok(Value::Object(entries))
    }
}
