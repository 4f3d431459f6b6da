//! WebAssembly bindings (wasm32 only): thin wrappers over the core.
//!
//! JS value → [`crate::value::Value`] → [`crate::problem::Problem`] →
//! [`crate::solve`] → plain JS object of `Float64Array`s ([`output`]). Errors
//! become a thrown JS `Error` ([`error`]). Nothing here unwraps what JS
//! controls, and every import that can run user code catches, so bad input
//! never traps or poisons the module.
//!
//! The value reaches wasm one of two ways, with the same `Value` and so the
//! same messages:
//! - `solveText` / `solveIntoText`, what the npm entry points call: the problem
//!   encoded in JS as one JSON string (npm/encode.js; non-finite numbers as
//!   bare `NaN` / `Infinity` tokens), parsed by [`crate::value::parse`]. One
//!   boundary crossing per call instead of one per value read.
//! - `solve` / `solveInto`: any JS value, read through catching imports
//!   ([`input`]); slower, but safe for whatever a direct caller passes.

pub mod buffer;
pub mod error;
pub mod input;
pub mod output;
pub mod packed;

use js_sys::Float64Array;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(message: &str);
}

/// Runs at instantiation. A panic is a bug (user input never reaches one) and,
/// with `panic = "abort"`, a trap; this at least says where it came from.
#[wasm_bindgen(start)]
fn start() {
    std::panic::set_hook(Box::new(|info| {
        console_error(&format!(
            "se3-motion: internal error, please report it: {info}"
        ));
    }));
}

fn thrown(error: crate::Error) -> JsValue {
    error::to_js(&error)
}

/// `solve(problem)`: the whole motion, as `{ kind, method, samples, times, poses,
/// positions, quaternions, rotationVectors, angularVelocities, velocities, energy,
/// iterations, residual, mesh?, branch?, minSingularValue? }`. Safe for any JS
/// value (the npm entry points call [`solve_text`] instead).
#[wasm_bindgen]
pub fn solve(problem: JsValue) -> Result<JsValue, JsValue> {
    let problem = input::problem(&problem).map_err(thrown)?;
    let motion = crate::solve(&problem).map_err(thrown)?;
    Ok(output::motion_to_js(&motion))
}

/// `solveText(text)`: [`solve`] for a problem already encoded by
/// npm/encode.js (JSON with bare `NaN`, `Infinity`, `-Infinity`), returning
/// the result as a [`packed`] header that npm/api.js turns into the same
/// object as [`solve`]'s. Internal to the npm package; any string is safe (a
/// malformed one is an error on field `problem`).
#[doc(hidden)]
#[wasm_bindgen(js_name = solveText)]
pub fn solve_text(text: &str) -> Result<Float64Array, JsValue> {
    packed::release();
    let problem = input::problem_from_text(text).map_err(thrown)?;
    let motion = crate::solve(&problem).map_err(thrown)?;
    Ok(packed::motion(motion))
}

/// `solveIntoText(text, poses)`: [`solve_into`] for an encoded problem (see
/// [`solve_text`]), returning the scalars as a [`packed`] header. Internal to
/// the npm package.
#[doc(hidden)]
#[wasm_bindgen(js_name = solveIntoText)]
pub fn solve_into_text(text: &str, poses: JsValue) -> Result<Float64Array, JsValue> {
    packed::release();
    let problem = input::problem_from_text(text).map_err(thrown)?;
    let (summary, samples) = into(&problem, &poses)?;
    Ok(packed::summary(&summary, samples))
}

/// `resultNames()`: the names of the [`packed`] header's kind, method and
/// branch indices (see [`packed::NAMES`]). Internal to the npm package.
#[doc(hidden)]
#[wasm_bindgen(js_name = resultNames)]
pub fn result_names() -> JsValue {
    JsValue::from_str(packed::NAMES)
}

fn into(
    problem: &crate::Problem,
    poses: &JsValue,
) -> Result<(crate::MotionSummary, usize), JsValue> {
    let length = 16 * problem.samples();
    let target = buffer::PoseBuffer::check(poses, length).map_err(thrown)?;
    let summary = target
        .write_with(length, |out| crate::solve_poses_into(problem, out))
        .map_err(thrown)?;
    Ok((summary, problem.samples()))
}

/// `solveInto(problem, poses)`: writes the poses (16 per sample, column-major)
/// into `poses`, a `Float64Array` of length 16·samples, and returns the scalar
/// fields. The problem is checked first, then the buffer (in full: it is never
/// copied on the JS side), before any solving. Safe for any JS values.
#[wasm_bindgen(js_name = solveInto)]
pub fn solve_into(problem: JsValue, poses: JsValue) -> Result<JsValue, JsValue> {
    let problem = input::problem(&problem).map_err(thrown)?;
    let (summary, samples) = into(&problem, &poses)?;
    Ok(output::summary_to_js(&summary, samples).into())
}
