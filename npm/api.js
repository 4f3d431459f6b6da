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
const H_SINGULARITY_MARGIN = 8;
const H_HAS_SINGULARITY_MARGIN = 9;
const H_ARRAYS = 10;

let names; // [kinds, methods, branches], the core's names of the header's indices
let vocabulary; // the tape's: { words: Map word → index (src/value/tape.rs), fields: [problem, body, end] Sets }

function readNames() {
  const [kinds, methods, branches, top, body, end, values] = wasm
    .resultNames()
    .split(';')
    .map((group) => group.split(','));
  names = [kinds, methods, branches];
  const words = new Map([...top, ...body, ...end, ...values].map((word, index) => [word, index]));
  vocabulary = { words, fields: [new Set(top), new Set(body), new Set(end)] };
}

function encodeProblem(problem) {
  if (vocabulary === undefined) readNames();
  return encode(problem, vocabulary);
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
  if (h[H_HAS_SINGULARITY_MARGIN] !== 0) out.singularityMargin = h[H_SINGULARITY_MARGIN];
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

/** The motion's arrays in header order (H_ARRAYS + i), with their numbers per sample. */
const ARRAYS = [
  ['times', 1],
  ['poses', 16],
  ['positions', 3],
  ['quaternions', 4],
  ['rotationVectors', 3],
  ['angularVelocities', 3],
  ['velocities', 3],
];
const ARRAY_NAMES = ARRAYS.map(([name]) => name);

/** The whole motion from a solveTape header: scalars, then the seven arrays, each copied once. */
function motion(h) {
  const out = scalars(h);
  const n = h[H_SAMPLES];
  ARRAYS.forEach(([name, stride], i) => {
    out[name] = copyOut(h.buffer, h[H_ARRAYS + i], stride * n);
  });
  return out;
}

// The caller's buffers of solveInto(problem, { … }) are checked and written through
// the intrinsics, so that no user code (a shadowing `length` or `set`) runs between
// the solve and the copies, while the header and the arrays are views of wasm memory.
const TypedArrayPrototype = Object.getPrototypeOf(Float64Array.prototype);
const typedArrayName = Object.getOwnPropertyDescriptor(TypedArrayPrototype, Symbol.toStringTag).get;
const typedArrayLength = Object.getOwnPropertyDescriptor(TypedArrayPrototype, 'length').get;
const typedArraySet = TypedArrayPrototype.set;

function bufferError(field, reason) {
  return new Se3MotionError(`${field}: ${reason}`, { field, code: 'invalid-input' });
}

/** An object literal (any realm's `Object.prototype`, or none): the buffers form of solveInto. */
function isPlainObject(value) {
  if (typeof value !== 'object' || value === null) return false;
  try {
    const prototype = Object.getPrototypeOf(value); // throws on a revoked Proxy
    return prototype === null || Object.getPrototypeOf(prototype) === null;
  } catch {
    return false; // the poses form then describes it
  }
}

/**
 * The buffers given in `target`, as [header index, stride, name, array] (null and
 * undefined mean absent), or the error of the first unreadable or unknown one.
 * Read before the problem is encoded: a getter here is user code, and may even
 * call solve() itself.
 */
function readBuffers(target) {
  let keys;
  try {
    keys = Object.keys(target);
  } catch {
    return { failure: bufferError('buffers', 'cannot be read (a Proxy trap threw)') };
  }
  const buffers = [];
  for (const key of keys) {
    const index = ARRAY_NAMES.indexOf(key);
    if (index < 0) return { failure: bufferError(key, `unknown buffer; expected one of ${ARRAY_NAMES.join(', ')}`) };
    let array;
    try {
      array = target[key];
    } catch {
      return { failure: bufferError(key, 'cannot be read (its getter threw)') };
    }
    if (array !== undefined && array !== null) buffers.push([index, ARRAYS[index][1], key, array]);
  }
  return { buffers };
}

/** What a value that is not a Float64Array is, for the message. */
function describe(value, stride) {
  if (value === undefined || value === null) return String(value);
  let array = false;
  try {
    array = Array.isArray(value); // throws on a revoked Proxy
  } catch {
    // described as an object
  }
  if (array) return `an Array (use new Float64Array(${stride} * samples))`;
  if (ArrayBuffer.isView(value)) return `a ${typedArrayName.call(value) ?? 'DataView'}`;
  if (typeof value === 'object') return 'an object';
  if (typeof value === 'function') return 'a function';
  return `a ${typeof value === 'bigint' ? 'BigInt' : typeof value}`;
}

/**
 * The length of a genuine Float64Array of any realm (read through the intrinsics:
 * no getter of the caller's runs), or -1 for anything else.
 */
function float64Length(array) {
  return typedArrayName.call(array) === 'Float64Array' ? typedArrayLength.call(array) : -1;
}

/** The error for a buffer that is not a Float64Array of length stride · n, or undefined. */
function bufferMismatch(name, stride, n, array) {
  const length = float64Length(array);
  if (length === stride * n) return undefined;
  const expected = `expected a Float64Array of length ${stride} × samples = ${stride * n}`;
  if (length < 0) return bufferError(name, `${expected}, got ${describe(array, stride)}`);
  const detached = length === 0 ? ' (is its buffer detached, e.g. transferred to a worker?)' : '';
  return bufferError(name, `${expected}, got a Float64Array of length ${length}${detached}`);
}

/** Checks every buffer against the solved motion's samples, then copies each field into its buffer. */
function writeBuffers(h, buffers) {
  const n = h[H_SAMPLES];
  for (const [, stride, name, array] of buffers) {
    const mismatch = bufferMismatch(name, stride, n, array);
    if (mismatch !== undefined) throw mismatch;
  }
  for (const [index, stride, , array] of buffers) {
    typedArraySet.call(array, new Float64Array(h.buffer, h[H_ARRAYS + index], stride * n));
  }
}

/**
 * `error` with its stack starting at the caller of `entry` (V8's Error.captureStackTrace),
 * so that a stack trace points at the user's call rather than into this file.
 */
function fromCaller(error, entry) {
  if (error instanceof Se3MotionError && typeof Error.captureStackTrace === 'function') {
    Error.captureStackTrace(error, entry);
  }
  return error;
}

/** Solves a problem; returns the motion with Float64Array buffers (see index.d.ts). */
export function solve(problem) {
  try {
    return solveMotion(problem);
  } catch (error) {
    throw fromCaller(error, solve);
  }
}

function solveMotion(problem) {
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
 * Solves a problem without allocating result arrays; returns the scalar fields.
 * `target` is either the poses buffer (a Float64Array of length 16·samples) or
 * an object of caller buffers for any of the motion's arrays, each a
 * Float64Array of length stride·samples (see index.d.ts). Every buffer is
 * checked before any is written.
 */
export function solveInto(problem, target) {
  try {
    return solveIntoTarget(problem, target);
  } catch (error) {
    throw fromCaller(error, solveInto);
  }
}

function solveIntoTarget(problem, target) {
  if (!ready) throw notReady();
  const read = isPlainObject(target) ? readBuffers(target) : undefined;
  const { tape, emptyViews } = encodeProblem(problem);
  const buffers = read?.buffers;
  // The poses alone need no other array: the solver then writes them only, and
  // checks the buffer's length (after the problem, before solving).
  const posesOnly = read === undefined || (buffers?.length === 1 && buffers[0][2] === 'poses');
  const poses = read === undefined ? target : buffers?.[0]?.[3];
  let header;
  try {
    header = posesOnly ? wasm.solveIntoTape(tape, float64Length(poses)) : wasm.solveTape(tape);
  } catch (error) {
    return rethrow(error, emptyViews); // the problem's errors come first
  }
  if (read?.failure !== undefined) throw read.failure;
  if (!posesOnly) {
    writeBuffers(header, buffers);
  } else {
    const n = header[H_SAMPLES];
    const offset = header[H_ARRAYS + 1]; // 0: the buffer did not fit, nothing was solved
    if (offset === 0) throw bufferMismatch('poses', 16, n, poses);
    typedArraySet.call(poses, new Float64Array(header.buffer, offset, 16 * n));
  }
  return scalars(header);
}
