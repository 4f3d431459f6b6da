// The public API over the wasm-bindgen glue, shared by the Node and browser entries.
import * as wasm from './dist/se3_motion.js';
import { Se3MotionError } from './error.js';
import { encode } from './encode.js';

export { Se3MotionError };

let ready = false;
let unavailable; // Node: why the import could not load the module (a Se3MotionError)

/** Called by an entry point once the wasm module is instantiated. */
export function markReady() {
  ready = true;
  unavailable = undefined;
}

/** Called by the Node entry when its import could not load the module. */
export function markUnavailable(failure) {
  unavailable = failure;
}

/** The error of a call before the module is loaded (a fresh one each time). */
export function notReady() {
  if (unavailable !== undefined) {
    return new Se3MotionError(unavailable.message, { field: 'init', code: 'not-initialized', cause: unavailable.cause });
  }
  return new Se3MotionError(
    'init: the WebAssembly module is not loaded yet; call `await init()` once before solve() or solveInto()',
    { field: 'init', code: 'not-initialized' },
  );
}

// The bindings throw plain Errors named Se3MotionError with field/code properties;
// rethrow them as the exported class so that `instanceof Se3MotionError` works.
// `emptyViews`: fields that were empty typed arrays over empty buffers (encode.js).
function rethrow(error, emptyViews) {
  if (error instanceof Error && error.name === 'Se3MotionError' && !(error instanceof Se3MotionError)) {
    const detached = emptyViews !== undefined && emptyViews.includes(error.field);
    const message = detached ? `${error.message} (is its buffer detached, e.g. transferred to a worker?)` : error.message;
    throw new Se3MotionError(message, error);
  }
  throw error;
}

// The header that solveTape / solveIntoTape return (src/wasm/packed.rs): a
// Float64Array view of wasm memory, valid until the next call into wasm, so it
// is read at once. Indices as the H_* constants there.
const H_SAMPLES = 0;
const H_KIND = 1;
const H_METHOD = 2;
const H_ENERGY = 3;
const H_ITERATIONS = 4;
const H_RESIDUAL = 5;
const H_MESH = 6;
const H_BRANCH = 7;
const H_MIN_SINGULAR_VALUE = 8;
const H_HAS_MIN_SINGULAR_VALUE = 9;
const H_ARRAYS = 10;

let names; // [kinds, methods, branches], the core's names of the header's indices
let words; // the tape's vocabulary: Map word → index (src/value/tape.rs)

function readNames() {
  const [kinds, methods, branches, vocabulary] = wasm.resultNames().split(';').map((group) => group.split(','));
  names = [kinds, methods, branches];
  words = new Map(vocabulary.map((word, index) => [word, index]));
}

function encodeProblem(problem) {
  if (words === undefined) readNames();
  return encode(problem, words);
}

/** The scalar fields, in the order and with the presence rules of the raw bindings. */
function scalars(h) {
  const out = {
    kind: names[0][h[H_KIND]],
    method: names[1][h[H_METHOD]],
    samples: h[H_SAMPLES],
    energy: h[H_ENERGY],
    iterations: h[H_ITERATIONS],
    residual: h[H_RESIDUAL],
  };
  if (h[H_MESH] >= 0) out.mesh = h[H_MESH];
  if (h[H_BRANCH] >= 0) out.branch = names[2][h[H_BRANCH]];
  if (h[H_HAS_MIN_SINGULAR_VALUE] !== 0) out.minSingularValue = h[H_MIN_SINGULAR_VALUE];
  return out;
}

/**
 * A copy of `length` numbers at byte `offset` of wasm memory, in its own
 * ArrayBuffer: every field of a motion is independent (transferring
 * `motion.poses.buffer` to a worker detaches nothing else). Seven buffers cost
 * about 3 µs more than one shared by seven subarrays at 101 samples (Node 20).
 */
function copyOut(memory, offset, length) {
  return new Float64Array(new Float64Array(memory, offset, length)); // the copy constructor: fastest in V8
}

/** The whole motion from a solveTape header: scalars, then the seven arrays, each copied once. */
function motion(h) {
  const out = scalars(h);
  const n = h[H_SAMPLES];
  const memory = h.buffer;
  out.times = copyOut(memory, h[H_ARRAYS], n);
  out.poses = copyOut(memory, h[H_ARRAYS + 1], 16 * n);
  out.positions = copyOut(memory, h[H_ARRAYS + 2], 3 * n);
  out.quaternions = copyOut(memory, h[H_ARRAYS + 3], 4 * n);
  out.rotationVectors = copyOut(memory, h[H_ARRAYS + 4], 3 * n);
  out.angularVelocities = copyOut(memory, h[H_ARRAYS + 5], 3 * n);
  out.velocities = copyOut(memory, h[H_ARRAYS + 6], 3 * n);
  return out;
}

/** Solves a problem; returns the motion with Float64Array buffers (see index.d.ts). */
export function solve(problem) {
  if (!ready) throw notReady();
  const { tape, emptyViews } = encodeProblem(problem); // a single crossing into wasm
  let header;
  try {
    header = wasm.solveTape(tape);
  } catch (error) {
    return rethrow(error, emptyViews);
  }
  return motion(header);
}

/**
 * Solves a problem and writes only the poses (16 numbers per sample, column-major)
 * into `poses`, a Float64Array of length 16·samples; returns the scalar fields.
 */
export function solveInto(problem, poses) {
  if (!ready) throw notReady();
  const { tape, emptyViews } = encodeProblem(problem);
  let header;
  try {
    header = wasm.solveIntoTape(tape, poses);
  } catch (error) {
    return rethrow(error, emptyViews);
  }
  return scalars(header);
}
