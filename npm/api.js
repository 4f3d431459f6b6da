// The public API over the wasm-bindgen glue, shared by the Node and browser entries.
import * as wasm from './dist/se3_motion.js';
import { Se3MotionError } from './error.js';
import { encode } from './encode.js';

export { Se3MotionError };

let ready = false;

/** Called by an entry point once the wasm module is instantiated. */
export function markReady() {
  ready = true;
}

function notReady() {
  return new Se3MotionError(
    'init: the WebAssembly module is not loaded yet; call `await init()` once before solve() or solveInto()',
    { field: 'init', code: 'not-initialized' },
  );
}

// The bindings throw plain Errors named Se3MotionError with field/code properties;
// rethrow them as the exported class so that `instanceof Se3MotionError` works.
function rethrow(error) {
  if (error instanceof Error && error.name === 'Se3MotionError' && !(error instanceof Se3MotionError)) {
    throw new Se3MotionError(error.message, error);
  }
  throw error;
}

/** Solves a problem; returns the motion with Float64Array buffers (see index.d.ts). */
export function solve(problem) {
  if (!ready) throw notReady();
  const text = encode(problem); // one string: a single crossing into wasm
  try {
    return wasm.solveText(text);
  } catch (error) {
    return rethrow(error);
  }
}

/**
 * Solves a problem and writes only the poses (16 numbers per sample, column-major)
 * into `poses`, a Float64Array of length 16·samples; returns the scalar fields.
 */
export function solveInto(problem, poses) {
  if (!ready) throw notReady();
  const text = encode(problem);
  try {
    return wasm.solveIntoText(text, poses);
  } catch (error) {
    return rethrow(error);
  }
}
