// The JS twin of src/wasm/input.rs: copies a problem into plain data before it
// enters wasm, so that no user code (getters, Proxy traps) can run while wasm
// frames are on the stack. Doing it here, JIT-compiled, instead of through
// hundreds of wasm→JS calls makes parsing several times faster. Same limits,
// same field paths and same messages as the Rust copier.

import { Se3MotionError } from './error.js';

const MAX_DEPTH = 8;
const MAX_NODES = 1 << 16;

class Failure {
  constructor(field, reason) {
    this.field = field;
    this.reason = reason;
  }
}

const fieldOf = (path) => (path === '' ? 'problem' : path);

function describe(exception) {
  if (typeof exception === 'string') return exception;
  try {
    if (exception instanceof Error) {
      const message = Object.getOwnPropertyDescriptor(exception, 'message');
      return message && typeof message.value === 'string' ? message.value : 'an Error';
    }
  } catch {
    // A Proxy whose getPrototypeOf or getOwnPropertyDescriptor trap throws.
  }
  return 'a non-Error value';
}

function read(path, get) {
  try {
    return get();
  } catch (exception) {
    throw new Failure(fieldOf(path), `cannot be read (it threw: ${describe(exception)})`);
  }
}

function copy(value, path, depth, state) {
  if (++state.nodes > MAX_NODES) throw new Failure('problem', `too large: more than ${MAX_NODES} values`);
  if (value === undefined || value === null) return null;
  switch (typeof value) {
    case 'number':
    case 'boolean':
    case 'string':
      return value;
    case 'bigint':
      throw new Failure(fieldOf(path), 'expected a number, got a BigInt');
    case 'symbol':
      throw new Failure(fieldOf(path), 'expected plain data, got a symbol');
    case 'function':
      throw new Failure(fieldOf(path), 'expected plain data, got a function');
    case 'object':
      break;
    default:
      throw new Failure(fieldOf(path), 'expected plain data (object, array, number, string, boolean or null)');
  }
  if (depth >= MAX_DEPTH) throw new Failure(fieldOf(path), `nested more than ${MAX_DEPTH} levels deep (a cycle?)`);
  const array = read(path, () => Array.isArray(value));
  if (array || (ArrayBuffer.isView(value) && !(value instanceof DataView))) {
    const length = read(path, () => value.length);
    if (typeof length !== 'number' || !Number.isInteger(length) || length < 0) {
      throw new Failure(fieldOf(path), 'array has no valid length');
    }
    if (length > MAX_NODES) throw new Failure(fieldOf(path), `too long: ${length} elements`);
    const out = new Array(length);
    for (let i = 0; i < length; i++) {
      const at = `${path}[${i}]`;
      out[i] = copy(read(at, () => value[i]), at, depth + 1, state);
    }
    return out;
  }
  const out = {};
  for (const key of read(path, () => Object.keys(value))) {
    if (typeof key !== 'string') continue;
    const at = path === '' ? key : `${path}.${key}`;
    const element = read(at, () => value[key]);
    if (element === undefined) continue;
    const plain = copy(element, at, depth + 1, state);
    if (key === '__proto__') {
      Object.defineProperty(out, key, { value: plain, enumerable: true, writable: true, configurable: true });
    } else {
      out[key] = plain;
    }
  }
  return out;
}

/**
 * A copy of `value` made of plain objects, arrays, numbers, strings, booleans and
 * null; `undefined` properties are left out, typed arrays become arrays. Throws
 * the bindings' error (field path, reason) for anything else.
 */
export function snapshot(value) {
  try {
    return copy(value, '', 0, { nodes: 0 });
  } catch (failure) {
    if (failure instanceof Failure) {
      throw new Se3MotionError(`${failure.field}: ${failure.reason}`, { field: failure.field, code: 'invalid-input' });
    }
    throw failure;
  }
}
