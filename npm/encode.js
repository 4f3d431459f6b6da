// Encodes a user's problem for the wasm module (its `solveTape`) as one
// Float64Array, the tape: each value is a token and its payload (the format is
// in src/value/tape.rs). A number crosses as itself (no decimal conversion;
// NaN, ±Infinity and -0 stay what they are, so the messages can name them),
// every key and enumerated value of the problem format as an index into the
// module's vocabulary, and any other string as its UTF-16 code units (the
// core turns a lone surrogate into U+FFFD, as the TextEncoder that carries
// other JS strings into wasm does), at most the first 256 of them: no string of
// the format is that long, and a message quotes at most 40 characters of one,
// so a longer string is rejected with the same message whatever its length.
// Nothing is concatenated or parsed.
//
// This is the package's only reader of JS values (tests/node/encode.test.mjs):
// `undefined` properties are left out, `undefined` elsewhere is an error,
// typed arrays read as arrays, three.js Vector3 and Quaternion objects as
// [x, y, z] and [x, y, z, w], and getters that throw, Proxy traps, BigInts,
// symbols, functions, cycles, built-ins such as Map, Set and Promise, and
// oversized values are errors naming the field (`field: reason`, as the core's
// messages). The value of a key outside the vocabulary is not read: the core
// rejects the key itself as an unknown field; so is the value of a key that is a
// field of another object of the format (`start.mass`). All user code (getters, Proxy
// traps) runs here, before wasm is entered, and the problem crosses the
// boundary in one call instead of one call per value read.

import { Se3MotionError } from './error.js';

const MAX_DEPTH = 8;
const MAX_NODES = 1 << 16;
/** three.js value types that are neither a Vector3 nor a Quaternion, named in messages. */
const THREE_TYPES = ['Vector2', 'Vector4', 'Matrix3', 'Matrix4', 'Color', 'Box3', 'Sphere'];
const MAX_TAPE = 1 << 22; // entries (32 MiB)
const MAX_STRING = 256; // UTF-16 code units of a string that cross (see the top)
const MAX_SPARE = 1 << 16; // entries of a tape kept for the next call (512 KiB)

// Tokens (src/value/tape.rs).
const NULL = 0;
const FALSE = 1;
const TRUE = 2;
const NUMBER = 3;
const ARRAY = 4;
const OBJECT = 5;
const WORD = 6;
const TEXT = 7;

// Built-ins with no own properties to read (see Encoder#opaque).
const OPAQUE = new Set(['WeakMap', 'WeakSet', 'WeakRef', 'Date', 'RegExp', 'ArrayBuffer', 'SharedArrayBuffer', 'DataView']);

/** For a key that is not read: `undefined` if its value is undefined (absent), else `null`; no getter runs. */
function presence(object, key) {
  const descriptor = Object.getOwnPropertyDescriptor(object, key);
  if (descriptor === undefined || ('value' in descriptor && descriptor.value === undefined)) return undefined;
  return null;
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

// The tape, reused between calls (grown as needed). A getter in a problem may
// call solve() itself; that inner encode then finds it taken (null) and uses a
// fresh array, so the outer problem's tape stays intact.
let spare = new Float64Array(256);

class Encoder {
  constructor({ words, fields }) {
    this.words = words; // Map: vocabulary word → index
    this.fields = fields; // the field names of the problem, of its body and of an end (Sets)
    this.tape = spare ?? new Float64Array(256);
    spare = null;
    this.count = 0; // entries written
    this.nodes = 0;
    // The path to the value being encoded, as keys (strings) and indices
    // (numbers); spelled out only for an error, e.g. `end.rotation[1]`.
    this.path = [];
  }

  /** Room for `n` more entries. */
  reserve(n) {
    const needed = this.count + n;
    if (needed <= this.tape.length) return;
    if (needed > MAX_TAPE) throw new Failure('problem', `too large: more than ${MAX_TAPE} entries encoded`);
    const grown = new Float64Array(Math.min(Math.max(2 * this.tape.length, needed), MAX_TAPE));
    grown.set(this.tape.subarray(0, this.count));
    this.tape = grown;
  }

  /** A token and its payload. */
  pair(token, payload) {
    this.reserve(2);
    this.tape[this.count++] = token;
    this.tape[this.count++] = payload;
  }

  string(text) {
    const index = this.words.get(text);
    if (index !== undefined) {
      this.pair(WORD, index);
      return;
    }
    const n = Math.min(text.length, MAX_STRING);
    this.pair(TEXT, n);
    this.reserve(n);
    const tape = this.tape;
    for (let i = 0; i < n; i++) tape[this.count++] = text.charCodeAt(i);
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
        this.pair(NUMBER, value);
        return;
      case 'string':
        this.string(value);
        return;
      case 'boolean':
        this.reserve(1);
        this.tape[this.count++] = value ? TRUE : FALSE;
        return;
      case 'undefined':
        // An undefined property is left out (absent) before it gets here; the
        // problem itself or an array element undefined (a hole, or a missing
        // component of a vector-like object) is an error as it is.
        throw this.fail(this.path.length === 0 ? 'expected an object, got undefined' : 'expected a value, got undefined (an array element cannot be left out)');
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
      this.reserve(1);
      this.tape[this.count++] = NULL;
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
    else {
      const opaque = this.opaque(value);
      if (opaque !== undefined) throw this.fail(opaque);
      const components = this.threeComponents(value);
      if (components !== undefined) this.array(components, depth, true);
      else this.object(value, depth);
    }
  }

  /**
   * Why `value` cannot stand for an object of the format, for the built-ins
   * whose contents are not own properties (a Map would otherwise read as {}
   * and be reported as missing every field); `undefined` for anything else,
   * class instances with their fields as own properties included.
   */
  opaque(value) {
    let tag;
    try {
      tag = Object.prototype.toString.call(value).slice(8, -1);
    } catch (exception) {
      throw this.unreadable(exception);
    }
    if (tag === 'Map') return 'expected a plain object, got a Map (Object.fromEntries(map) makes one)';
    if (tag === 'Set') return 'expected an array, got a Set ([...set] makes one)';
    if (tag === 'Promise') return 'expected plain data, got a Promise (await it first)';
    if (OPAQUE.has(tag)) return `expected plain data, got ${/^[AEIOU]/.test(tag) ? 'an' : 'a'} ${tag}`;
    return undefined;
  }

  /**
   * A three.js `Vector3` as [x, y, z] and a `Quaternion` as [x, y, z, w] (its
   * components are prototype getters, not own keys), so that `mesh.position` and
   * `mesh.quaternion` can be given as they are; an `Euler` is an error that says
   * to give the quaternion; `undefined` for anything else.
   */
  threeComponents(value) {
    try {
      const key = this.path[this.path.length - 1];
      if (value.isVector3 === true) {
        if (key === 'quaternion') throw this.fail('expected a unit quaternion [x, y, z, w], got a three.js Vector3 (give a Quaternion, or the rotation vector as rotation)');
        return [value.x, value.y, value.z];
      }
      if (value.isQuaternion === true) {
        if (key === 'rotation') throw this.fail('expected 3 finite numbers (a rotation vector), got a three.js Quaternion (give it as quaternion instead of rotation)');
        return [value.x, value.y, value.z, value.w];
      }
      // Euler angles are no rotation vector: read as [x, y, z], they would be a wrong rotation.
      if (value.isEuler === true) {
        throw this.fail("expected 3 finite numbers, got a three.js Euler (Euler angles are not a rotation vector: give the object's quaternion instead, as quaternion: object.quaternion)");
      }
      // An object's own pose is what an end takes, not the object.
      if (value.isObject3D === true) {
        throw this.fail('expected plain data, got a three.js Object3D (give its pose: { quaternion: object.quaternion, position: object.position })');
      }
      for (const type of THREE_TYPES) {
        if (value[`is${type}`] === true) throw this.fail(`expected plain data, a three.js Vector3 or a Quaternion, got a three.js ${type}`);
      }
    } catch (exception) {
      if (exception instanceof Failure) throw exception;
      throw this.unreadable(exception);
    }
    return undefined;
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
    this.pair(ARRAY, length);
    const path = this.path;
    for (let i = 0; i < length; i++) {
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
  }

  /** The fields of the object at this path: the problem, its body or an end; none elsewhere. */
  fieldsHere() {
    const path = this.path;
    if (path.length === 0) return this.fields[0];
    if (path.length !== 1) return undefined;
    if (path[0] === 'body') return this.fields[1];
    return path[0] === 'start' || path[0] === 'end' ? this.fields[2] : undefined;
  }

  object(value, depth) {
    let keys;
    try {
      keys = Object.keys(value);
    } catch (exception) {
      throw this.unreadable(exception);
    }
    this.pair(OBJECT, 0);
    const at = this.count - 1; // the entry count, known at the end
    const fields = this.fieldsHere();
    let entries = 0;
    const path = this.path;
    for (const key of keys) {
      if (typeof key !== 'string') continue;
      path.push(key);
      const field = fields?.has(key) === true;
      let element;
      try {
        // A key that is no field of this object (misspelt, or a field of another
        // object of the format, as `start.mass`) is rejected by the core by name
        // ("unknown field", with a suggestion), whatever it holds. Its value is
        // not read beyond whether it is undefined (absent): a getter there is
        // not run, and a back-reference or anything else unreadable cannot hide
        // that message.
        element = field ? value[key] : presence(value, key);
      } catch (exception) {
        throw this.unreadable(exception);
      }
      if (element !== undefined) {
        this.string(key);
        if (field) this.value(element, depth + 1);
        else {
          this.reserve(1);
          this.tape[this.count++] = NULL;
        }
        entries++;
      }
      path.pop();
    }
    this.tape[at] = entries;
  }
}

/**
 * `value` as the `{ tape, emptyViews }` that `solveTape` reads (see the top of
 * this file), with `vocabulary.words` the vocabulary (word → index) and
 * `vocabulary.fields` the field names of the problem, of its body and of an
 * end (three Sets); `tape` is a view of
 * a reused array, valid until the next call. `emptyViews` lists the fields that
 * were empty typed arrays over an empty (likely detached) buffer, if any.
 * Throws the bindings' error (field path, reason) for anything that is not
 * plain data.
 */
export function encode(value, vocabulary) {
  const encoder = new Encoder(vocabulary);
  try {
    encoder.value(value, 0);
  } catch (failure) {
    if (failure instanceof Failure) {
      throw new Se3MotionError(`${failure.field}: ${failure.reason}`, { field: failure.field, code: 'invalid-input' });
    }
    throw failure;
  } finally {
    // Not a huge one: one huge call must not pin its memory for good.
    spare = encoder.tape.length <= MAX_SPARE ? encoder.tape : null;
  }
  return { tape: encoder.tape.subarray(0, encoder.count), emptyViews: encoder.emptyViews };
}
