// npm/encode.js, the package's only reader of JS values: it walks the problem
// (running getters and Proxy traps in JS, before wasm is entered) into one
// Float64Array tape, which solveTape decodes (src/value/tape.rs). Every case
// where a reading could go wrong, each with the literal message it must give
// or the plain-data problem it must equal:
// non-finite numbers, -0, the extremes of the double range, lone surrogates,
// __proto__ keys, typed arrays, undefined, holes, getters, proxies, cycles,
// BigInts, symbols, functions and boxed primitives.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Se3MotionError, solve, solveInto } from 'se3-motion';
import { cubeProblem, slabProblem } from './helpers.mjs';

function outcome(f) {
  try {
    return { result: f() };
  } catch (error) {
    return { error: { message: error.message, field: error.field, code: error.code, name: error.name } };
  }
}

/** `problem` is rejected, through solve and solveInto, with exactly `message`. */
function assertRejected(problem, message, label = message) {
  const field = message.slice(0, message.indexOf(': '));
  for (const [how, call] of [
    ['solve', () => solve(problem)],
    ['solveInto', () => solveInto(problem, new Float64Array(16 * 9))],
  ]) {
    const { error } = outcome(call);
    assert.ok(error, `${label} (${how}): must be rejected`);
    assert.deepEqual(error, { message, field, code: 'invalid-input', name: 'Se3MotionError' }, `${label} (${how})`);
  }
}

/** `problem` gives bit for bit the motion of `plain` (plain data), through solve and solveInto. */
function assertSameAs(problem, plain, label) {
  const expected = solve(plain);
  assert.deepEqual(solve(problem), expected, label);
  const a = new Float64Array(16 * expected.samples);
  const b = new Float64Array(16 * expected.samples);
  assert.deepEqual(solveInto(problem, a), solveInto(plain, b), `${label} (solveInto)`);
  assert.deepEqual(a, b, `${label} (solveInto poses)`);
}

const slab = (extra) => slabProblem({ samples: 9, ...extra });
const withEnd = (extra) => ({ ...slab(), end: { ...slab().end, ...extra } });

test('non-finite numbers reach the core as themselves, not as null', () => {
  for (const x of [NaN, Infinity, -Infinity]) {
    assertRejected(slab({ samples: x }), `samples: expected an integer, got ${x}`);
    assertRejected(slab({ tolerance: x }), `tolerance: expected a finite number, got ${x}`);
    assertRejected(withEnd({ position: [8, x, 12] }), `end.position[1]: expected a finite number, got ${x}`);
    assertRejected(slab({ body: { inertia: [52, 4, 52], mass: x } }), `body.mass: expected a finite number, got ${x}`);
  }
});

test('numbers are exact: -0, 1e21, 5e-324, the largest double, 2^53 + 2', () => {
  assertRejected(slab({ samples: -0 }), 'samples: must be at least 2, got -0');
  assertRejected(slab({ samples: 1e21 }), 'samples: must be at most 100000, got 1e21');
  assertRejected(slab({ samples: 5e-324 }), 'samples: expected an integer, got 5e-324');
  assertRejected(slab({ samples: Number.MAX_VALUE }), 'samples: must be at most 100000, got 1.7976931348623157e308');
  assertRejected(slab({ samples: 2 ** 53 + 2 }), 'samples: must be at most 100000, got 9007199254740994');
  assertRejected(slab({ mesh: 2 ** 31 }), 'mesh: must be at most 20000, got 2147483648');
  assertRejected(slab({ tolerance: 5e-324 }), 'tolerance: must be at least 1e-14, got 5e-324');
  assertRejected(slab({ tolerance: 1e-300 }), 'tolerance: must be at least 1e-14, got 1e-300');
  assertRejected(withEnd({ position: [-0, 5e-324, 1e21] }), 'end.position[2]: magnitude must be at most 1e15, got 1e21');
  assertRejected(withEnd({ position: [1e300, 0, 0] }), 'end.position[0]: magnitude must be at most 1e15, got 1e300');
});

test('numbers cross bit for bit: the final position is the given d(1)', () => {
  // A straight-line geodesic from d(0) = 0 ends at exactly d(1) = d(0) + (d(1) − d(0)).
  let state = 12345;
  const next = () => (state = (Math.imul(state, 1103515245) + 12345) >>> 0) / 2 ** 32;
  const values = [0.1 + 0.2, 1 / 3, Math.PI / 7, Math.E / 10, -Math.SQRT2 / 3, 2 ** -30, 1e-17, 123456789.12345678, -12345678901234.567, 5e-324];
  for (let i = 0; i < 200; i++) values.push((next() - 0.5) * 10 ** Math.floor(next() * 30 - 15));
  for (const x of values) {
    const position = [x, 3 * x, -7 * x]; // no product rounds to ±0 (0 + −0 would be +0)
    const motion = solve(withEnd({ position }));
    assert.deepEqual(Array.from(motion.positions.subarray(3 * 8)), position, String(x));
  }
});

test('strings and keys: lone surrogates, escapes, non-ASCII, __proto__', () => {
  // A lone surrogate becomes U+FFFD, as TextEncoder makes it; keys that are not
  // identifiers are quoted in the field path.
  const keys = [
    ['\ud800', '"\ufffd"'],
    ['\udc00x', '"\ufffdx"'],
    ['a\ud83d', '"a\ufffd"'],
    ['\ud83d\ude00', '"😀"'],
    ['é', '"é"'],
    ['"quoted"\\', '"\\"quoted\\"\\\\"'],
    ['line\nbreak', '"line\\nbreak"'],
    ['', '""'],
    [' ', '" "'],
    ['__proto__', '__proto__'],
    ['constructor', 'constructor'],
    ['\u0000', '"\\u0000"'],
  ];
  const top = 'expected one of "kind", "method", "body", "start", "end", "samples", "mesh", "tolerance", "maxIterations", "kinematics", "branch"';
  for (const [key, spelled] of keys) {
    const problem = slab();
    Object.defineProperty(problem, key, { value: 1, enumerable: true, writable: true, configurable: true });
    assertRejected(problem, `${spelled}: unknown field; ${top}`);
    const nested = slab();
    Object.defineProperty(nested.body, key, { value: [1], enumerable: true, writable: true, configurable: true });
    const hint = key === '\udc00x' ? ' (did you mean "box"?)' : '';
    assertRejected(nested, `body.${spelled}: unknown field${hint}; expected one of "inertia", "box", "mass"`);
  }
  const kinds = 'kind: expected one of "geodesic", "minimum-acceleration", got the string';
  assertRejected(slab({ kind: 'geo\ud800desic' }), `${kinds} "geo\ufffddesic" (did you mean "geodesic"?)`);
  assertRejected(slab({ kind: '\udfff' }), `${kinds} "\ufffd"`);
  assertRejected(slab({ kind: 'g\u00e9od\u00e9sique' }), `${kinds} "géodésique"`);
  assertRejected(slab({ kind: 'geodesic\u0000' }), `${kinds} "geodesic\\u0000" (did you mean "geodesic"?)`);
  assertRejected(slab({ kind: '😀'.repeat(30) }), `${kinds} "${'😀'.repeat(24)}"…`);
  // __proto__ as JSON.parse makes it (an own property), nested too.
  assertRejected(
    JSON.parse(`{"__proto__": {"kind": "geodesic"}, ${JSON.stringify(slab()).slice(1)}`),
    `__proto__: unknown field; ${top}`,
  );
});

test('undefined properties are absent; typed arrays read as arrays; undefined elements and holes are errors', () => {
  const holes = [0, 0, 0];
  delete holes[1];
  assertSameAs(slab({ mesh: undefined, tolerance: undefined }), slab(), 'undefined properties are absent');
  assertSameAs(withEnd({ position: new Float64Array([8, 10, 12]) }), withEnd({ position: [8, 10, 12] }), 'Float64Array');
  assertSameAs(withEnd({ position: new Float32Array([8, 10, 12.5]) }), withEnd({ position: [8, 10, 12.5] }), 'Float32Array');
  assertSameAs(withEnd({ position: new Int8Array([8, 10, 12]) }), withEnd({ position: [8, 10, 12] }), 'Int8Array');
  assertSameAs(withEnd({ position: Object.assign([8, 10, 12], { extra: 1 }) }), withEnd({ position: [8, 10, 12] }), 'array properties');
  assertSameAs({ ...slab(), start: { ...slab().start, quaternion: undefined } }, slab(), 'undefined quaternion');
  const box = { box: [1, 2, 3], mass: 12 };
  assertSameAs(
    cubeProblem({ samples: 5, body: { ...box, box: new Uint8Array([1, 2, 3]) }, kind: 'geodesic' }),
    cubeProblem({ samples: 5, body: box, kind: 'geodesic' }),
    'Uint8Array',
  );
  assertRejected(withEnd({ position: new BigInt64Array(3) }), 'end.position[0]: expected a number, got a BigInt');
  assertRejected(withEnd({ position: [8, undefined, 12] }), 'end.position[1]: expected a value, got undefined (an array element cannot be left out)');
  assertRejected(withEnd({ position: holes }), 'end.position[1]: expected a value, got undefined (an array element cannot be left out)');
  assertRejected(slab({ body: [undefined] }), 'body[0]: expected a value, got undefined (an array element cannot be left out)');
  assertRejected(withEnd({ position: [8, null, 12] }), 'end.position[1]: expected a finite number, got null');
  assertRejected(undefined, 'problem: expected an object, got undefined');
  assertRejected(null, 'problem: expected an object, got null');
  assertRejected(withEnd({ position: new DataView(new ArrayBuffer(24)) }), 'end.position: expected plain data, got a DataView');
});

test('a typed array whose buffer was transferred away is reported as possibly detached', () => {
  const position = new Float64Array([8, 10, 12]);
  structuredClone(position.buffer, { transfer: [position.buffer] });
  assertRejected(
    withEnd({ position }),
    'end.position: expected 3 finite numbers, got an empty array (is its buffer detached, e.g. transferred to a worker?)',
  );
  // A plain empty array gets no such hint.
  assertRejected(withEnd({ position: [] }), 'end.position: expected 3 finite numbers, got an empty array');
});

test('getters that throw, proxies, cycles, depth and size: errors naming the field', () => {
  const revocable = Proxy.revocable({}, {});
  revocable.revoke();
  const cyclicThroughAField = slab();
  cyclicThroughAField.end.position = cyclicThroughAField;
  const cyclicArray = [1, 2];
  cyclicArray.push(cyclicArray);
  let deep = [1];
  for (let i = 0; i < 20; i++) deep = [deep];
  const cases = [
    [{ ...slab(), get end() { throw new TypeError('no end'); } }, 'end: cannot be read (it threw: no end)'],
    [{ ...slab(), get end() { throw 'a string'; } }, 'end: cannot be read (it threw: a string)'],
    [{ ...slab(), get end() { throw Object.create(Error.prototype); } }, 'end: cannot be read (it threw: an Error)'],
    [{ ...slab(), get end() { throw 17; } }, 'end: cannot be read (it threw: a non-Error value)'],
    [withEnd({ position: new Proxy([1, 2, 3], { get() { throw new RangeError('trap'); } }) }), 'end.position: cannot be read (it threw: trap)'],
    [withEnd({ position: Object.defineProperty(new Float64Array(0), 'buffer', { get() { throw new Error('no buffer'); } }) }), 'end.position: cannot be read (it threw: no buffer)'],
    [withEnd({ position: revocable.proxy }), "end.position: cannot be read (it threw: Cannot perform 'IsArray' on a proxy that has been revoked)"],
    [new Proxy(slab(), { ownKeys() { throw new Error('keys'); } }), 'problem: cannot be read (it threw: keys)'],
    // An object where numbers belong has no fields, so the cycle stops there.
    [cyclicThroughAField, 'end.position: expected 3 finite numbers, got an object'],
    [withEnd({ position: cyclicArray }), 'end.position[2][2][2][2][2][2]: nested more than 8 levels deep (a cycle?)'],
    [withEnd({ position: deep }), 'end.position[0][0][0][0][0][0]: nested more than 8 levels deep (a cycle?)'],
    [withEnd({ position: new Array(70000).fill(0) }), 'end.position: too long: 70000 elements'],
    [withEnd({ position: Array.from({ length: 300 }, () => new Array(300).fill(0)) }), 'problem: too large: more than 65536 values'],
    // 20,000 strings of 256 code units or more: more tape entries than the bound.
    [withEnd({ position: new Array(20_000).fill('y'.repeat(300)) }), 'problem: too large: more than 4194304 entries encoded'],
    [slab({ samples: 10n }), 'samples: expected a number, got a BigInt'],
    [slab({ samples: Symbol('s') }), 'samples: expected plain data, got a symbol'],
    [slab({ samples: () => 9 }), 'samples: expected plain data, got a function'],
    [slab({ samples: new Number(9) }), 'samples: expected an integer, got an object'],
    [slab({ kind: new String('geodesic') }), 'kind: expected one of "geodesic", "minimum-acceleration", got an object'],
    [() => 1, 'problem: expected plain data, got a function'],
    [Symbol('p'), 'problem: expected plain data, got a symbol'],
    [10n, 'problem: expected a number, got a BigInt'],
    [slab({ start: [0, 0, 0] }), 'start: expected an object, got an array of 3'],
  ];
  for (const [problem, message] of cases) assertRejected(problem, message);
  // A transparent Proxy is read like its target.
  assertSameAs(new Proxy(slab(), {}), slab(), 'Proxy');
});

// Regression (a fresh-eyes review, session 12): a back-reference under an unknown
// key (body.self = problem) was walked until the depth bound and reported as
// "body.self.body.self…: nested more than 8 levels deep", never as the unknown
// field it is; a Map read as {} ("body.mass: missing"); a DataView as an object.
test('unknown fields are rejected by name whatever they hold; Maps, Sets and Promises are named', () => {
  const cyclic = slab();
  cyclic.body.self = cyclic;
  const unknownBody = 'body.self: unknown field; expected one of "inertia", "box", "mass"';
  assert.equal(outcome(() => solve(cyclic)).error?.message, unknownBody);
  for (const held of [() => 1, 10n, Symbol('s'), { get x() { throw new Error('not read'); } }, new Array(70000).fill(0), new Map()]) {
    const problem = slab();
    problem.body.self = held;
    assert.equal(outcome(() => solve(problem)).error?.message, unknownBody, String(typeof held));
  }
  // Undefined is absent, as for every key; but its getter is not run, so an accessor is an unknown field.
  const absent = slab();
  absent.body.self = undefined;
  assertSameAs(absent, slab(), 'an unknown key holding undefined');
  let runs = 0;
  const accessor = slab();
  Object.defineProperty(accessor.body, 'self', { enumerable: true, get: () => (runs++, undefined) });
  assert.equal(outcome(() => solve(accessor)).error?.message, unknownBody);
  assert.equal(runs, 0, 'the getter of an unknown key must not run');
  const body = slab().body;
  assertRejected(slab({ body: new Map(Object.entries(body)) }), 'body: expected a plain object, got a Map (Object.fromEntries(map) makes one)');
  assertRejected(withEnd({ position: new Set([8, 10, 12]) }), 'end.position: expected an array, got a Set ([...set] makes one)');
  assertRejected(slab({ body: Promise.resolve(body) }), 'body: expected plain data, got a Promise (await it first)');
  assertRejected(slab({ start: new Date(0) }), 'start: expected plain data, got a Date');
  assertRejected(withEnd({ position: new ArrayBuffer(24) }), 'end.position: expected plain data, got an ArrayBuffer');
  assertRejected(new Map(Object.entries(slab())), 'problem: expected a plain object, got a Map (Object.fromEntries(map) makes one)');
  // Class instances with their fields as own properties are plain data.
  class Body {
    constructor() {
      Object.assign(this, body);
    }
  }
  assertSameAs(slab({ body: new Body() }), slab(), 'a class instance');
});

// Regression (review of the package, session 13): a key that is a field of another object of
// the format (`start.mass`, a top-level `position`) had its value read like a field's, so a getter
// there ran and a Map there was described, instead of the key being named as unknown.
test('regression: a field of another object is an unknown field here, and its value is not read', () => {
  let runs = 0;
  const start = { ...slab().start };
  Object.defineProperty(start, 'mass', { enumerable: true, get: () => { runs++; throw new Error('read'); } });
  assertRejected(slab({ start }), 'start.mass: unknown field; expected one of "rotation", "quaternion", "position", "angularVelocity", "velocity"');
  assert.equal(runs, 0);
  assertRejected(slab({ position: new Map() }), 'position: unknown field; expected one of "kind", "method", "body", "start", "end", "samples", "mesh", "tolerance", "maxIterations", "kinematics", "branch"');
  assertRejected(slab({ body: { ...slab().body, rotation: { get x() { throw new Error('read'); } } } }), 'body.rotation: unknown field; expected one of "inertia", "box", "mass"');
  assertRejected(withEnd({ kind: 'geodesic' }), 'end.kind: unknown field; expected one of "rotation", "quaternion", "position", "angularVelocity", "velocity"');
  // Inside a value (an object where numbers belong), no key is a field: the value is described.
  assertRejected(withEnd({ rotation: { x: 1, y: 2, z: { get w() { throw new Error('read'); } } } }), 'end.rotation: expected 3 finite numbers, got an object');
});

// Regression (review of the tape, session 7): a string of 2.1 million characters
// or more hit the tape's bound and lost its field ("problem: too large"); a string
// crosses as at most its first 256 code units, and the message quotes at most
// 40 characters, so every long string gets the message a short long one gets.
test('very long strings and keys are rejected at their field, whatever their length', () => {
  const message = (problem) => outcome(() => solve(problem)).error?.message;
  for (const length of [300, 2_100_000, 5_000_000]) {
    const kind = message(slab({ kind: 'x'.repeat(length) }));
    assert.equal(kind, 'kind: expected one of "geodesic", "minimum-acceleration", got the string "xxxxxxxxxxxxxxxxxxxxxxxx"…', `${length}`);
    const key = message(withEnd({ ['k'.repeat(length)]: 1 }));
    assert.equal(key, message(withEnd({ ['k'.repeat(300)]: 1 })), `${length}`);
    assert.match(key, /^end\."k{40}"…: unknown field; expected one of /);
  }
  // A cut through a surrogate pair past the quoted part changes nothing either.
  const emoji = '😀'.repeat(200); // 400 code units
  assert.equal(message(slab({ kind: emoji })), `kind: expected one of "geodesic", "minimum-acceleration", got the string "${'😀'.repeat(24)}"…`);
});

test('a getter that calls solve() itself does not disturb the outer problem', () => {
  const inner = slab({ samples: 5 });
  const problem = slab();
  let innerSamples;
  Object.defineProperty(problem, 'end', {
    enumerable: true,
    get() {
      innerSamples = solve(inner).samples; // encodes into its own numbers array
      return slab().end;
    },
  });
  assertSameAs(problem, slab(), 're-entrant getter');
  assert.equal(innerSamples, 5);
});

test('a Se3MotionError from the encoder is the exported class, like the core errors', () => {
  assert.throws(() => solve(slab({ samples: 1n })), (error) => error instanceof Se3MotionError && error.field === 'samples');
  assert.throws(() => solve(slab({ samples: 1 })), (error) => error instanceof Se3MotionError && error.field === 'samples');
});
