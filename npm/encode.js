// Encodes a user's problem for the wasm module (its `solveText`) as one string
// and one Float64Array: the string is JSON, except that every number is the
// placeholder `#`, and the numbers go, in order, into the array
// (src/value/parser.rs reads them back). No decimal conversion on either
// side, and NaN, ±Infinity and -0 cross as themselves (JSON.stringify would
// write null for the first three and 0 for -0, changing the error messages).
// Strings and keys go through JSON.stringify, which escapes a lone surrogate
// (the parser turns it into U+FFFD, as the TextEncoder that carries other JS
// strings into wasm does).
//
// This is the package's only reader of JS values (tests/node/encode.test.mjs):
// `undefined` properties are left out, `undefined` elsewhere is an error,
// typed arrays read as arrays, and getters that throw, Proxy traps, BigInts,
// symbols, functions, cycles and oversized values are errors naming the field
// (`field: reason`, as the core's messages). All user code (getters, Proxy
// traps) runs here, before wasm is entered, and the problem crosses the
// boundary in one call instead of one call per value read.

import { Se3MotionError } from './error.js';

const MAX_DEPTH = 8;
const MAX_NODES = 1 << 16;

// JSON.stringify of the keys and short strings seen so far: a problem repeats
// the same few dozen names call after call. Bounded, so hostile input cannot grow it.
const quoted = new Map();
const MAX_QUOTED = 256;

function quote(text) {
  let out = quoted.get(text);
  if (out === undefined) {
    out = JSON.stringify(text);
    if (quoted.size < MAX_QUOTED && text.length <= 32) quoted.set(text, out);
  }
  return out;
}

class Failure {
  constructor(field, reason) {
    this.field = field;
    this.reason = reason;
  }
}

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

// The numbers array, reused between calls (grown as needed). A getter in a
// problem may call solve() itself; that inner encode then finds it taken
// (null) and uses a fresh array, so the outer problem's numbers stay intact.
let spare = new Float64Array(64);

class Encoder {
  constructor() {
    this.out = '';
    this.numbers = spare ?? new Float64Array(64);
    spare = null;
    this.count = 0; // numbers written
    this.nodes = 0;
    // The path to the value being encoded, as keys (strings) and indices
    // (numbers); spelled out only for an error, e.g. `end.rotation[1]`.
    this.path = [];
  }

  field() {
    let field = '';
    for (const step of this.path) {
      if (typeof step === 'number') field += `[${step}]`;
      else field += field === '' ? step : `.${step}`;
    }
    return field === '' ? 'problem' : field;
  }

  fail(reason) {
    return new Failure(this.field(), reason);
  }

  unreadable(exception) {
    return this.fail(`cannot be read (it threw: ${describe(exception)})`);
  }

  value(value, depth) {
    if (++this.nodes > MAX_NODES) throw new Failure('problem', `too large: more than ${MAX_NODES} values`);
    switch (typeof value) {
      case 'number':
        if (this.count === this.numbers.length) {
          const grown = new Float64Array(2 * this.count);
          grown.set(this.numbers);
          this.numbers = grown;
        }
        this.numbers[this.count++] = value;
        this.out += '#';
        return;
      case 'string':
        this.out += quote(value);
        return;
      case 'boolean':
        this.out += value ? 'true' : 'false';
        return;
      case 'undefined':
        // An undefined property is left out (absent) before it gets here; the
        // problem itself or an array element undefined is an error as it is.
        throw this.fail(this.path.length === 0 ? 'expected an object, got undefined' : 'got undefined (use null, or leave the field out)');
      case 'bigint':
        throw this.fail('expected a number, got a BigInt');
      case 'symbol':
        throw this.fail('expected plain data, got a symbol');
      case 'function':
        throw this.fail('expected plain data, got a function');
      case 'object':
        break;
      default:
        throw this.fail('expected plain data (object, array, number, string, boolean or null)');
    }
    if (value === null) {
      this.out += 'null';
      return;
    }
    if (depth >= MAX_DEPTH) throw this.fail(`nested more than ${MAX_DEPTH} levels deep (a cycle?)`);
    let array;
    try {
      array = Array.isArray(value); // throws on a revoked Proxy
    } catch (exception) {
      throw this.unreadable(exception);
    }
    if (array || (ArrayBuffer.isView(value) && !(value instanceof DataView))) this.array(value, depth, array);
    else this.object(value, depth);
  }

  array(value, depth, array) {
    let length;
    try {
      length = value.length;
    } catch (exception) {
      throw this.unreadable(exception);
    }
    if (typeof length !== 'number' || !Number.isInteger(length) || length < 0) {
      throw this.fail('array has no valid length');
    }
    if (length > MAX_NODES) throw this.fail(`too long: ${length} elements`);
    // A typed array whose buffer was transferred (e.g. to a worker) reads as empty;
    // an error at this field then says so. (Node 20 has no ArrayBuffer#detached, so
    // an empty array over an empty buffer gets the hint too.)
    if (length === 0 && !array) {
      let bytes;
      try {
        bytes = value.buffer.byteLength;
      } catch (exception) {
        throw this.unreadable(exception);
      }
      if (bytes === 0) (this.emptyViews ??= []).push(this.field());
    }
    this.out += '[';
    const path = this.path;
    for (let i = 0; i < length; i++) {
      if (i > 0) this.out += ',';
      path.push(i);
      let element;
      try {
        element = value[i];
      } catch (exception) {
        throw this.unreadable(exception);
      }
      this.value(element, depth + 1);
      path.pop();
    }
    this.out += ']';
  }

  object(value, depth) {
    let keys;
    try {
      keys = Object.keys(value);
    } catch (exception) {
      throw this.unreadable(exception);
    }
    this.out += '{';
    const path = this.path;
    let first = true;
    for (const key of keys) {
      if (typeof key !== 'string') continue;
      path.push(key);
      let element;
      try {
        element = value[key];
      } catch (exception) {
        throw this.unreadable(exception);
      }
      if (element !== undefined) {
        this.out += first ? quote(key) : `,${quote(key)}`;
        this.out += ':';
        first = false;
        this.value(element, depth + 1);
      }
      path.pop();
    }
    this.out += '}';
  }
}

/**
 * `value` as the `{ text, numbers }` that `solveText` parses (see the top of
 * this file); `numbers` is a view of a reused array, valid until the next
 * call. `emptyViews` lists the fields that were empty typed arrays over an
 * empty (likely detached) buffer, if any. Throws the bindings' error (field path, reason) for anything that is
 * not plain data.
 */
export function encode(value) {
  const encoder = new Encoder();
  try {
    encoder.value(value, 0);
  } catch (failure) {
    if (failure instanceof Failure) {
      throw new Se3MotionError(`${failure.field}: ${failure.reason}`, { field: failure.field, code: 'invalid-input' });
    }
    throw failure;
  } finally {
    spare = encoder.numbers;
  }
  return { text: encoder.out, numbers: encoder.numbers.subarray(0, encoder.count), emptyViews: encoder.emptyViews };
}
