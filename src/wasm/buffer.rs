//! The caller's pose buffer of `solveInto`: checked, then written in one copy.
//!
//! The buffer is user data: its `length` may be a throwing getter and its `set`
//! a throwing own method. Every access goes through an import that catches, so
//! nothing can unwind through wasm: an import that did not catch would unwind
//! the JS exception through the wasm frames, skipping their destructors and
//! leaving the shadow stack pointer moved.

use crate::error::{Error, Result};
use js_sys::{ArrayBuffer, Float64Array};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen]
extern "C" {
    /// The caller's `Float64Array`, seen through a catching `set`.
    type Target;

    /// `Array.isArray`, which throws on a revoked Proxy.
    #[wasm_bindgen(catch, js_namespace = Array, js_name = isArray)]
    fn is_array(value: &JsValue) -> core::result::Result<bool, JsValue>;

    /// `target.length`, catching whatever a shadowing getter throws (a
    /// property read, not `Reflect.get` with a key string made per call).
    #[wasm_bindgen(method, catch, getter = length)]
    fn length_catching(this: &Target) -> core::result::Result<JsValue, JsValue>;

    /// `target.set(source, offset)`, catching whatever a shadowing `set` throws.
    #[wasm_bindgen(method, catch, js_name = set)]
    fn set_catching(
        this: &Target,
        source: &Float64Array,
        offset: u32,
    ) -> core::result::Result<(), JsValue>;
}

thread_local! {
    /// Reused between calls, so that an animation loop calling `solveInto`
    /// every frame does not allocate in wasm.
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// What a wrong argument was, for the error message.
fn describe(value: &JsValue) -> String {
    if value.is_undefined() {
        return "undefined".into();
    }
    if value.is_null() {
        return "null".into();
    }
    if value.as_f64().is_some() {
        return "a number".into();
    }
    if value.is_string() {
        return "a string".into();
    }
    if value.is_function() {
        return "a function".into();
    }
    if !value.is_object() {
        return "not an object".into();
    }
    if is_array(value).unwrap_or(false) {
        return "an Array (use new Float64Array(16 * samples))".into();
    }
    if ArrayBuffer::is_view(value) {
        return "another kind of typed array or view".into();
    }
    "an object".into()
}

/// A checked `Float64Array` of exactly `length` numbers.
pub struct PoseBuffer<'a>(&'a Float64Array);

impl<'a> PoseBuffer<'a> {
    /// Accepts a genuine `Float64Array` (`ArrayBuffer.isView` checks the internal
    /// slot, which a prototype trick cannot fake) of length `length`.
    pub fn check(value: &'a JsValue, length: usize) -> Result<Self> {
        let expected = || format!("expected a Float64Array of length 16 × samples = {length}");
        let array = match value.dyn_ref::<Float64Array>() {
            Some(array) if ArrayBuffer::is_view(value) => array,
            _ => {
                return Err(Error::invalid(
                    "poses",
                    format!("{}, got {}", expected(), describe(value)),
                ))
            }
        };
        let actual = array
            .unchecked_ref::<Target>()
            .length_catching()
            .ok()
            .and_then(|n| n.as_f64())
            .ok_or_else(|| {
                Error::invalid(
                    "poses",
                    format!("{}, but its length cannot be read", expected()),
                )
            })?;
        if actual != length as f64 {
            return Err(Error::invalid(
                "poses",
                format!(
                    "{}, got a Float64Array of length {}{}",
                    expected(),
                    crate::value::Plain(actual),
                    // A transferred (detached) buffer reads as length 0.
                    if actual == 0.0 {
                        " (is its buffer detached, e.g. transferred to a worker?)"
                    } else {
                        ""
                    }
                ),
            ));
        }
        Ok(PoseBuffer(array))
    }

    /// Runs `fill` on a wasm-side scratch slice of the buffer's length, then
    /// copies the slice into the buffer.
    pub fn write_with<T>(
        &self,
        length: usize,
        fill: impl FnOnce(&mut [f64]) -> Result<T>,
    ) -> Result<T> {
        SCRATCH.with(|scratch| {
            let mut own;
            let mut borrowed = scratch.try_borrow_mut();
            let buffer: &mut Vec<f64> = match borrowed.as_mut() {
                Ok(buffer) => buffer,
                Err(_) => {
                    own = Vec::new();
                    &mut own
                }
            };
            // Do not keep a huge buffer alive after one huge call.
            if buffer.capacity() > 4 * length.max(1 << 14) {
                *buffer = Vec::new();
            }
            // The solver writes every number (or fails, and nothing is copied
            // out), so a buffer of the right length is reused as it is.
            if buffer.len() != length {
                buffer.clear();
                buffer.resize(length, 0.0);
            }
            let out = fill(buffer)?;
            // SAFETY: the view is used at once, before anything can allocate in
            // wasm (and so grow and detach the memory it points into).
            let view = unsafe { Float64Array::view(buffer) };
            self.0
                .unchecked_ref::<Target>()
                .set_catching(&view, 0)
                .map_err(|_| {
                    Error::invalid(
                        "poses",
                        "the buffer could not be written (its set method threw)",
                    )
                })?;
            Ok(out)
        })
    }
}
