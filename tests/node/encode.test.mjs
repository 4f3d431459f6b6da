// The package's one-string path (npm/encode.js → solveText → the Rust JSON
// parser) against the module's raw exports, which read the same JS value
// through catching imports (src/wasm/input.rs): for every value, the same
// result bit for bit or the same error (message, field, code). The cases are
// the ones where an encoding could go wrong: non-finite numbers, -0, the
// extremes of the double range, lone surrogates, __proto__ keys, typed arrays,
// undefined, getters and proxies.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Se3MotionError, solve, solveInto } from 'se3-motion';
import { cubeProblem, slabProblem } from './helpers.mjs';

// The wasm-bindgen glue of the installed package: the same module instance as
// the package's own (same URL), already initialized by its Node entry.
const raw = await import(new URL('./dist/se3_motion.js', import.meta.resolve('se3-motion')).href);

function outcome(f) {
  try {
    return { result: f() };
  } catch (error) {
    return { error: { message: error.message, field: error.field, code: error.code, name: error.name } };
  }
}

/** The package's answer and the raw reader's answer agree exactly. */
function assertSame(problem, label) {
  const text = outcome(() => solve(problem));
  const reader = outcome(() => raw.solve(problem));
  assert.deepEqual(text, reader, label);
  if (text.error) {
    assert.ok(text.error.message.startsWith(`${text.error.field}: `), `${label}: ${text.error.message}`);
  }
  // solveInto too, with a right-sized buffer when the problem parses.
  const samples = typeof problem?.samples === 'number' && problem.samples >= 2 && problem.samples <= 1e4 ? problem.samples : 101;
  const a = new Float64Array(16 * samples);
  const b = new Float64Array(16 * samples);
  assert.deepEqual(
    outcome(() => solveInto(problem, a)),
    outcome(() => raw.solveInto(problem, b)),
    `${label} (solveInto)`,
  );
  assert.deepEqual(a, b, `${label} (solveInto poses)`);
  return text;
}

const slab = (extra) => slabProblem({ samples: 9, ...extra });
const withEnd = (extra) => ({ ...slab(), end: { ...slab().end, ...extra } });

test('non-finite numbers reach the core as themselves, not as null', () => {
  for (const x of [NaN, Infinity, -Infinity]) {
    for (const problem of [slab({ samples: x }), slab({ tolerance: x }), withEnd({ position: [8, x, 12] }), slab({ body: { inertia: [52, 4, 52], mass: x } })]) {
      const { error } = assertSame(problem, String(x));
      assert.ok(error, `${x} must be rejected`);
      assert.ok(error.message.includes(String(x)), error.message);
      assert.ok(!error.message.includes('null'), error.message);
    }
  }
});

test('numbers are exact: -0, 1e21, 5e-324, the largest double, 17-digit values', () => {
  const cases = [
    slab({ samples: -0 }),
    slab({ samples: 1e21 }),
    slab({ samples: 5e-324 }),
    slab({ samples: Number.MAX_VALUE }),
    slab({ samples: 2 ** 53 + 2 }),
    slab({ mesh: 2 ** 31 }),
    slab({ tolerance: 5e-324 }),
    slab({ tolerance: 1e-300 }),
    withEnd({ position: [-0, 5e-324, 1e21] }),
    withEnd({ position: [1e300, 0, 0] }),
    withEnd({ rotation: [0.1 + 0.2, 1 / 3, Math.PI / 7] }),
    withEnd({ rotation: [Math.E / 10, -Math.SQRT2 / 3, 2 ** -30] }),
    withEnd({ rotation: [-1.0471975511965976, 1.5707963267948966, 1e-17], position: [1e-7, 123456789.12345678, -9007199254740993] }),
  ];
  for (const [i, problem] of cases.entries()) assertSame(problem, `case ${i}`);
  // A spread of random doubles at every scale, as positions (finite ones solve).
  let state = 12345;
  const next = () => (state = (Math.imul(state, 1103515245) + 12345) >>> 0) / 2 ** 32;
  for (let i = 0; i < 200; i++) {
    const x = (next() - 0.5) * 10 ** Math.floor(next() * 40 - 20);
    assertSame(withEnd({ position: [x, -x / 3, x * 7] }), `random ${x}`);
  }
});

test('the -0 of a field is kept (the messages tell it apart)', () => {
  const { error } = assertSame(slab({ samples: -0 }), '-0');
  assert.match(error.message, /-0/);
});

test('strings and keys: lone surrogates, escapes, non-ASCII, __proto__', () => {
  const keys = ['\ud800', '\udc00x', 'a\ud83d', '\ud83d\ude00', 'é', '"quoted"\\', 'line\nbreak', '', ' ', '__proto__', 'constructor', '\u0000'];
  for (const key of keys) {
    const problem = slab();
    Object.defineProperty(problem, key, { value: 1, enumerable: true, writable: true, configurable: true });
    const { error } = assertSame(problem, JSON.stringify(key));
    assert.equal(error.code, 'invalid-input');
    const nested = slab();
    Object.defineProperty(nested.body, key, { value: [1], enumerable: true, writable: true, configurable: true });
    assertSame(nested, `body.${JSON.stringify(key)}`);
  }
  for (const kind of ['geo\ud800desic', '\udfff', 'g\u00e9od\u00e9sique', 'geodesic\u0000', '😀'.repeat(30)]) {
    const { error } = assertSame(slab({ kind }), JSON.stringify(kind));
    assert.equal(error.field, 'kind');
  }
  // __proto__ as JSON.parse makes it (an own property), nested too.
  assertSame(JSON.parse(`{"__proto__": {"kind": "geodesic"}, ${JSON.stringify(slab()).slice(1)}`), 'JSON.parse __proto__');
});

test('undefined, typed arrays and holes read as they do through the reader', () => {
  const holes = [0, 0, 0];
  delete holes[1];
  const cases = [
    slab({ mesh: undefined, tolerance: undefined }),
    withEnd({ position: new Float64Array([8, 10, 12]) }),
    withEnd({ position: new Float32Array([8, 10, 12.5]) }),
    withEnd({ position: new Int8Array([8, 10, 12]) }),
    withEnd({ position: new BigInt64Array(3) }),
    withEnd({ position: [8, undefined, 12] }),
    withEnd({ position: holes }),
    withEnd({ position: new DataView(new ArrayBuffer(24)) }),
    withEnd({ position: Object.assign([8, 10, 12], { extra: 1 }) }),
    { ...slab(), start: { ...slab().start, quaternion: undefined } },
    cubeProblem({ samples: 5, body: { box: new Uint8Array([1, 2, 3]), mass: 12 }, kind: 'geodesic' }),
  ];
  for (const [i, problem] of cases.entries()) assertSame(problem, `case ${i}`);
});

test('getters that throw, proxies, cycles, depth and size fail identically', () => {
  const revocable = Proxy.revocable({}, {});
  revocable.revoke();
  const cyclic = slab();
  cyclic.body.self = cyclic;
  let deep = [1];
  for (let i = 0; i < 20; i++) deep = [deep];
  const cases = [
    { ...slab(), get end() { throw new TypeError('no end'); } },
    { ...slab(), get end() { throw 'a string'; } },
    { ...slab(), get end() { throw Object.create(Error.prototype); } },
    withEnd({ position: new Proxy([1, 2, 3], { get() { throw new RangeError('trap'); } }) }),
    withEnd({ position: revocable.proxy }),
    new Proxy(slab(), { ownKeys() { throw new Error('keys'); } }),
    new Proxy(slab(), {}),
    cyclic,
    slab({ deep }),
    slab({ big: new Array(70000).fill(0) }),
    slab({ many: Array.from({ length: 300 }, () => new Array(300).fill(0)) }),
    slab({ samples: 10n }),
    slab({ samples: Symbol('s') }),
    slab({ samples: () => 9 }),
    slab({ samples: new Number(9) }),
    slab({ kind: new String('geodesic') }),
  ];
  for (const [i, problem] of cases.entries()) {
    const { error } = assertSame(problem, `case ${i}`);
    if (i !== 6) assert.ok(error, `case ${i} must be rejected`);
  }
});

test('every valid paper problem gives the same motion through both paths', () => {
  for (const method of ['relaxation', 'projection', 'auto']) {
    assertSame(slabProblem({ method, samples: 33 }), `slab ${method}`);
    assertSame(cubeProblem({ method, samples: 33 }), `cube ${method}`);
  }
  assertSame(cubeProblem({ kind: 'geodesic', method: 'closed-form', samples: 33 }), 'closed form');
  assertSame({ ...slabProblem({ samples: 9 }), start: { quaternion: [0, 0, 0, 1], position: [0, 0, 0] } }, 'quaternion');
  // The long branch of the relaxation (a result field only it reports).
  assertSame(slabProblem({ method: 'relaxation', samples: 9, end: { ...slabProblem().end, rotation: [0, 0, 3.3] } }), 'near π');
});

test('a Se3MotionError from the encoder is the exported class, like the core errors', () => {
  assert.throws(() => solve(slab({ samples: 1n })), (error) => error instanceof Se3MotionError && error.field === 'samples');
  assert.throws(() => solve(slab({ samples: 1 })), (error) => error instanceof Se3MotionError && error.field === 'samples');
});
