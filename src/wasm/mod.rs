//! WebAssembly bindings (wasm32 only): thin wrappers over the core, for the
//! npm entry points (npm/api.js), which are the public JS API.
//!
//! npm/encode.js walks the user's JS value (running any getters and Proxy
//! traps there, in JS, with the field paths and limits of the messages) into
//! one `Float64Array` tape ([`crate::value::decode`] has the format). Here:
//! tape → [`crate::value::Value`] →
//! [`crate::problem::Problem`] → [`crate::solve`] → a [`packed`] header that
//! api.js turns into the result object. One boundary crossing per call
//! instead of one per value read, and no decimal conversion of numbers.
//! Errors become a thrown JS `Error` ([`error`]). Nothing here unwraps what JS
//! controls, and no user code runs here (api.js reads and writes the caller's
//! buffers itself), so bad input never traps or poisons the module.

mod allocator;
pub mod buffer;
pub mod error;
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

// Out of line, as problem_from_tape: inlined, each export's shim carried its own copy.
#[inline(never)]
fn thrown(error: crate::Error) -> JsValue {
    error::to_js(&error)
}

/// Reads a problem encoded by npm/encode.js (see [`crate::value::decode`])
/// and validates it with the core's messages.
#[inline(never)]
pub fn problem_from_tape(tape: &[f64]) -> crate::Result<crate::Problem> {
    crate::Problem::from_value(&crate::value::decode(tape)?)
}

/// `solveTape(tape)`: solves a problem encoded by npm/encode.js
/// (see [`problem_from_tape`]), returning the motion as a [`packed`] header
/// that npm/api.js turns into `{ kind, method, samples, times, poses,
/// positions, quaternions, rotationVectors, angularVelocities, velocities,
/// energy, iterations, residual, mesh?, branch?, singularityMargin? }`.
/// Internal to the npm package; any tape is safe (a malformed one is an
/// error on field `problem`).
#[doc(hidden)]
#[wasm_bindgen(js_name = solveTape)]
pub fn solve_tape(tape: &[f64]) -> Result<Float64Array, JsValue> {
    packed::release();
    let problem = problem_from_tape(tape).map_err(thrown)?;
    let motion = crate::solve(&problem).map_err(thrown)?;
    Ok(packed::motion(motion))
}

/// `solveIntoTape(tape, length)`: the poses (16 per sample, column-major)
/// of an encoded problem (see [`solve_tape`]) for the caller's `Float64Array`
/// of `length` numbers (−1 when it is not a `Float64Array`). The problem is
/// checked first; then, when `length` is 16·samples, the poses are solved into
/// wasm memory ([`buffer`]) and the header ([`packed::poses`]) gives their
/// offset; otherwise nothing is solved and that offset is 0, and npm/api.js
/// reports the buffer (it alone sees it). Internal to the npm package.
#[doc(hidden)]
#[wasm_bindgen(js_name = solveIntoTape)]
pub fn solve_into_tape(tape: &[f64], length: f64) -> Result<Float64Array, JsValue> {
    packed::release();
    let problem = problem_from_tape(tape).map_err(thrown)?;
    let samples = problem.samples();
    if length != (16 * samples) as f64 {
        return Ok(packed::poses(None, samples));
    }
    let solved = buffer::solve_poses(&problem).map_err(thrown)?;
    Ok(packed::poses(Some(solved), samples))
}

/// `resultNames()`: the names of the [`packed`] header's kind, method and
/// branch indices (see [`packed::NAMES`]), then after another `;` the tape's
/// [`crate::value::VOCABULARY`] in four `;`-separated groups (the fields of the
/// problem, of its body and of an end, then the enumerated values), names
/// `,`-separated. Internal to the npm package.
#[doc(hidden)]
#[wasm_bindgen(js_name = resultNames)]
pub fn result_names() -> JsValue {
    let mut names = String::from(packed::NAMES);
    for group in crate::problem::NAME_GROUPS {
        for (i, word) in group.iter().enumerate() {
            names.push(if i == 0 { ';' } else { ',' });
            names.push_str(word);
        }
    }
    JsValue::from_str(&names)
}
