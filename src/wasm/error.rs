//! [`crate::Error`] → a thrown JS `Error`.

use crate::error::Error;
use js_sys::Reflect;
use wasm_bindgen::JsValue;

/// The `name` of every error the bindings throw; the JS entry points rethrow
/// them as instances of their exported `Se3MotionError` class.
pub const ERROR_NAME: &str = "Se3MotionError";

/// A JS `Error` whose message is the core error's `field: reason`, with the
/// properties `field` and `code` (`invalid-input`, `unsupported`,
/// `not-converged`), and for `not-converged` also `iterations` and `residual`.
pub fn to_js(error: &Error) -> JsValue {
    let js = js_sys::Error::new(&error.to_string());
    js.set_name(ERROR_NAME);
    // Reflect.set on a fresh Error with data properties cannot fail; its result is not needed.
    let _ = Reflect::set(&js, &"field".into(), &error.field().into());
    let _ = Reflect::set(&js, &"code".into(), &error.code().into());
    if let Error::NotConverged {
        iterations,
        residual,
        ..
    } = error
    {
        let _ = Reflect::set(&js, &"iterations".into(), &(*iterations as f64).into());
        let _ = Reflect::set(&js, &"residual".into(), &(*residual).into());
    }
    js.into()
}
