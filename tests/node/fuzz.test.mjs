// Thousands of malformed problems: every one either solves to finite numbers or
// throws a Se3MotionError naming a field; none traps the module or throws a
// non-Error, and a valid problem gets bit-identical answers before and after.
// The mutations that are plain JSON data are also solved by the native CLI
// (serde_json reading JSON.stringify's text): the same message, or the same motion.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { test } from 'node:test';
import { types } from 'node:util';
import { Se3MotionError, solve, solveInto } from 'se3-motion';
import { arrayFields, cli, cubeProblem, random, slabProblem, strides } from './helpers.mjs';

const CASES = Number(process.env.SE3_MOTION_FUZZ_CASES ?? 4000);

function hostile() {
  const revocable = Proxy.revocable({}, {});
  revocable.revoke();
  return [
    new Proxy({}, { ownKeys() { throw new TypeError('ownKeys trap'); } }),
    new Proxy([1, 2, 3], { get() { throw new RangeError('get trap'); } }),
    new Proxy({ a: 1 }, { getOwnPropertyDescriptor() { throw 'a string thrown'; } }),
    revocable.proxy,
    { get rotation() { throw new Error('getter'); }, position: [0, 0, 0] },
    Object.defineProperty([0, 0, 0], 1, { get() { throw null; }, enumerable: true }),
  ];
}

/** Values that do not belong anywhere, or only sometimes; built once, never descended into. */
const JUNK = (() => {
  const values = [
    null, undefined, NaN, Infinity, -Infinity, 1e308, -1e308, 2 ** 53 + 2, 3.5, -1, 0, -0, 1, 2, 1e-320,
    '', 'geodesic', 'relaxation', 'auto', '3', true, false,
    [], [1], [1, 2], [0, 0, 0], [1, 2, 3, 4], [NaN, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [[1, 2, 3]], ['1', '2', '3'],
    {}, { inertia: [1, 1, 1] }, { box: [1, 1, 1], mass: 1 }, { rotation: [0, 0, 0] },
    () => 0, function named() {}, class {}, Symbol('junk'), 10n, -(2n ** 70n),
    new Float64Array(3), new Float32Array([1, 2, 3, 4]), new BigInt64Array(3), new Uint8Array(3), new DataView(new ArrayBuffer(24)),
    new Date(0), new Map([['a', 1]]), new Set([1]), /regex/, new Error('an error as data'), Promise.resolve(1),
    new Array(5), Array.from({ length: 100 }, (_, i) => i), new Array(1e6),
    Object.create(null), new Number(3), new String('abc'), new Boolean(true),
    ...hostile(),
  ];
  const deep = [];
  let cursor = deep;
  for (let i = 0; i < 100; i++) cursor = cursor[0] = [];
  const cyclic = { a: 1 };
  cyclic.self = cyclic;
  values.push(deep, cyclic);
  return values;
})();
const junkObjects = new WeakSet(JUNK.filter((v) => (typeof v === 'object' && v !== null) || typeof v === 'function'));

function junk(next) {
  return JUNK[Math.floor(next() * JUNK.length)];
}

/** Every [parent, key] in the tree, so that any node can be replaced or deleted. */
function slots(root) {
  const found = [];
  const walk = (node) => {
    if (node === null || typeof node !== 'object' || junkObjects.has(node)) return;
    for (const key of Object.keys(node)) {
      found.push([node, key]);
      walk(node[key]);
    }
  };
  walk(root);
  return found;
}

const validBases = () => [
  slabProblem({ samples: 7 }),
  slabProblem({ samples: 7, method: 'projection' }),
  cubeProblem({ samples: 7 }),
  cubeProblem({ samples: 7, method: 'projection' }),
  cubeProblem({ samples: 7, kind: 'geodesic' }),
  { ...slabProblem({ samples: 5 }), start: { quaternion: [0, 0, 0, 1], position: [0, 0, 0] } },
];

function mutate(next) {
  const bases = validBases();
  const problem = bases[Math.floor(next() * bases.length)];
  const roll = next();
  if (roll < 0.03) return junk(next); // the whole problem
  const count = 1 + Math.floor(next() * 3);
  for (let i = 0; i < count; i++) {
    const all = slots(problem);
    const [parent, key] = all[Math.floor(next() * all.length)];
    const action = next();
    if (action < 0.15) delete parent[key];
    else if (action < 0.25) parent[`unknown${Math.floor(next() * 3)}`] = junk(next);
    else if (action < 0.35 && typeof parent[key] === 'number') parent[key] *= [1e20, -1, 0, 1 + 1e-9, 1e-20][Math.floor(next() * 5)];
    else parent[key] = junk(next);
  }
  return problem;
}

function assertFinite(result, label) {
  for (const field of arrayFields) {
    assert.ok(result[field] instanceof Float64Array, `${label}: ${field}`);
    assert.ok(!result[field].some(Number.isNaN), `${label}: NaN in ${field}`);
  }
  for (const field of ['energy', 'iterations', 'residual']) assert.ok(Number.isFinite(result[field]), `${label}: ${field}`);
}

function assertCleanError(error, label) {
  assert.ok(!(error instanceof WebAssembly.RuntimeError), `${label}: trapped: ${error?.message}`);
  assert.ok(error instanceof Se3MotionError, `${label}: not a Se3MotionError: ${String(error)}`);
  assert.equal(typeof error.field, 'string', label);
  assert.ok(['invalid-input', 'unsupported', 'not-converged'].includes(error.code), `${label}: code ${error.code}`);
  assert.ok(error.message.startsWith(`${error.field}: `), `${label}: ${error.message}`);
}

test(`fuzz: ${CASES} malformed problems through solve and solveInto`, () => {
  const reference = slabProblem({ method: 'relaxation', samples: 21 });
  const before = solve(reference);
  const next = random(20261214);
  let solved = 0;
  let rejected = 0;
  for (let n = 0; n < CASES; n++) {
    const problem = mutate(next);
    const label = `case ${n}`;
    try {
      const result = solve(problem);
      assertFinite(result, label);
      solved++;
    } catch (error) {
      if (error instanceof assert.AssertionError) throw error;
      assertCleanError(error, label);
      rejected++;
    }
    if (n % 8 === 0) {
      const poses = next() < 0.5 ? new Float64Array(16 * 7) : junk(next);
      try {
        solveInto(problem, poses);
      } catch (error) {
        assertCleanError(error, `${label} (solveInto)`);
      }
    }
    if (n % 8 === 4) {
      // The buffers form: some of the motion's arrays (or a misspelt one), right-sized, wrong-sized or junk.
      const buffers = {};
      for (const [name, stride] of Object.entries(strides)) {
        const roll = next();
        if (roll < 0.4) buffers[name] = new Float64Array(stride * 7).fill(NaN);
        else if (roll < 0.45) buffers[name] = new Float64Array(stride * 7 + 1);
        else if (roll < 0.5) buffers[name] = junk(next);
      }
      if (next() < 0.05) buffers.quaternion = new Float64Array(4 * 7);
      try {
        solveInto(problem, buffers);
        for (const name of arrayFields) {
          const array = buffers[name];
          if (array instanceof Float64Array && array.length > 0) assert.ok(!array.some(Number.isNaN), `${label}: NaN in ${name}`);
        }
      } catch (error) {
        if (error instanceof assert.AssertionError) throw error;
        assertCleanError(error, `${label} (solveInto with buffers)`);
      }
    }
  }
  // The mutations must exercise both outcomes, or the fuzz tests nothing.
  assert.ok(rejected > CASES / 2, `rejected ${rejected}`);
  assert.ok(solved > 10, `solved ${solved}`);
  assert.deepEqual(solve(reference), before);
});

/**
 * True when `value` is JSON data that JSON.stringify writes as it is: finite
 * numbers other than -0, strings, booleans, null, plain arrays without holes
 * or extra properties, plain objects of data properties; no Proxy, not deeper
 * than the encoder's limit. For such a problem the native CLI, reading
 * JSON.stringify's text with serde_json, is an independent reader.
 */
function jsonFaithful(value, depth = 0) {
  switch (typeof value) {
    case 'number':
      return Number.isFinite(value) && !Object.is(value, -0);
    case 'string':
    case 'boolean':
      return true;
    case 'object':
      break;
    default:
      return false;
  }
  if (value === null) return true;
  if (depth >= 8 || types.isProxy(value)) return false;
  const keys = Object.keys(value);
  if (Array.isArray(value)) {
    if (Object.getPrototypeOf(value) !== Array.prototype || keys.length !== value.length || value.length > 1000) return false;
  } else {
    const prototype = Object.getPrototypeOf(value);
    if (prototype !== Object.prototype && prototype !== null) return false;
  }
  return keys.every((key) => {
    const descriptor = Object.getOwnPropertyDescriptor(value, key);
    return descriptor && 'value' in descriptor && jsonFaithful(descriptor.value, depth + 1);
  });
}

function outcome(f) {
  try {
    return { result: f() };
  } catch (error) {
    return { error: { message: error?.message, field: error?.field, code: error?.code } };
  }
}

const NATIVE_CASES = Math.min(400, CASES);

test(`fuzz: ${NATIVE_CASES} malformed JSON problems give the native CLI's answer`, () => {
  const next = random(20261215);
  let compared = 0;
  let rejected = 0;
  for (let n = 0; compared < NATIVE_CASES && n < 20 * NATIVE_CASES; n++) {
    const problem = mutate(next);
    if (!jsonFaithful(problem)) continue;
    compared += 1;
    const label = `case ${n}: ${JSON.stringify(problem).slice(0, 300)}`;
    const packaged = outcome(() => solve(problem));
    const native = spawnSync(cli, [], { input: JSON.stringify(problem), encoding: 'utf8', maxBuffer: 1 << 28 });
    if (native.status === 0) {
      assert.ok(packaged.result, `${label}: native solved, the package threw ${packaged.error?.message}`);
      const expected = JSON.parse(native.stdout);
      for (const key of ['kind', 'method', 'samples', 'iterations', 'mesh', 'branch']) {
        assert.equal(packaged.result[key], expected[key], `${label}: ${key}`);
      }
      const scale = Math.max(1, Math.abs(expected.energy));
      assert.ok(Math.abs(packaged.result.energy - expected.energy) <= 1e-9 * scale, `${label}: energy`);
    } else {
      rejected += 1;
      assert.ok(packaged.error, `${label}: native rejected it (${native.stderr.trim()}), the package solved it`);
      assert.equal(packaged.error.message, native.stderr.trim(), label);
    }
  }
  assert.equal(compared, NATIVE_CASES, 'not enough JSON-faithful mutations');
  assert.ok(rejected > NATIVE_CASES / 4 && rejected < NATIVE_CASES, `rejected ${rejected} of ${compared}`);
});
