// solveInto: the animation-loop entry that writes poses into the caller's buffer.
import assert from 'node:assert/strict';
import vm from 'node:vm';
import { test } from 'node:test';
import { Se3MotionError, solve, solveInto } from 'se3-motion';
import { cubeProblem, paperProblems, slabProblem, strides } from './helpers.mjs';

for (const [name, problem] of paperProblems()) {
  test(`solveInto writes the same poses as solve and returns its scalars: ${name}`, () => {
    const motion = solve(problem);
    const poses = new Float64Array(16 * problem.samples).fill(NaN);
    const summary = solveInto(problem, poses);
    assert.deepEqual(poses, motion.poses);
    for (const key of ['kind', 'method', 'samples', 'energy', 'iterations', 'residual', 'mesh', 'branch', 'singularityMargin']) {
      assert.equal(summary[key], motion[key], key);
    }
    for (const key of ['poses', 'times', 'positions', 'quaternions']) assert.equal(summary[key], undefined, key);
  });
}

test('solveInto writes into a view at an offset and leaves the rest of the buffer alone', () => {
  const problem = slabProblem({ samples: 11 });
  const backing = new Float64Array(16 * 11 + 8).fill(-7);
  const view = new Float64Array(backing.buffer, 4 * 8, 16 * 11);
  solveInto(problem, view);
  assert.deepEqual(view, solve(problem).poses);
  assert.ok(backing.subarray(0, 4).every((x) => x === -7));
  assert.ok(backing.subarray(4 + 16 * 11).every((x) => x === -7));
});

test('the same buffer is reused frame after frame', () => {
  const poses = new Float64Array(16 * 31);
  for (let frame = 0; frame < 50; frame++) {
    const problem = cubeProblem({ samples: 31, method: 'projection' });
    problem.end.position = [frame, 0, 0];
    solveInto(problem, poses);
    assert.equal(poses[16 * 30 + 12], frame, 'last pose ends at the new end position');
  }
});

test('a wrong buffer throws a Se3MotionError on field poses and writes nothing', () => {
  const problem = slabProblem({ samples: 5 });
  const bad = [
    undefined,
    null,
    [],
    new Array(80).fill(0),
    new Float32Array(80),
    new Float64Array(79),
    new Float64Array(81),
    new Float64Array(0),
    Object.create(Float64Array.prototype),
    new Proxy(new Float64Array(80), {}),
    new DataView(new ArrayBuffer(640)),
    80,
    'poses',
  ];
  for (const [index, poses] of bad.entries()) {
    assert.throws(
      () => solveInto(problem, poses),
      (error) => error instanceof Se3MotionError && error.field === 'poses' && error.code === 'invalid-input' && /^poses: /.test(error.message),
      `bad buffer ${index}`,
    );
  }
  const expected = 'poses: expected a Float64Array of length 16 × samples = 80, got';
  for (const [poses, got] of [
    [undefined, 'undefined'],
    [null, 'null'],
    [80, 'a number'],
    ['poses', 'a string'],
    [() => 0, 'a function'],
    [[], 'an Array (use new Float64Array(16 * samples))'],
    [new Float32Array(80), 'a Float32Array'],
    [new DataView(new ArrayBuffer(640)), 'a DataView'],
    [new Proxy(new Float64Array(80), {}), 'an object'],
    [new Float64Array(79), 'a Float64Array of length 79'],
  ]) {
    assert.throws(() => solveInto(problem, poses), { message: `${expected} ${got}` });
  }
  // A bad problem is reported before the buffer is touched.
  const untouched = new Float64Array(80).fill(5);
  assert.throws(() => solveInto({ ...problem, samples: 0 }, untouched), { field: 'samples' });
  assert.ok(untouched.every((x) => x === 5));
});

// Regression (review of the package, session 13): the poses form checked its buffer with
// `instanceof` in the bindings, so a Float64Array from a vm context or an iframe was refused
// ("got another kind of typed array or view") where the buffers form accepted it.
test('regression: a Float64Array of another realm is accepted for poses, in both forms', () => {
  const problem = slabProblem({ samples: 9 });
  const expected = solve(problem).poses;
  for (const form of ['poses', 'buffers']) {
    const poses = vm.runInNewContext('new Float64Array(16 * 9)');
    const summary = solveInto(problem, form === 'poses' ? poses : { poses });
    assert.deepEqual([...poses], [...expected], form);
    assert.equal(summary.samples, 9);
  }
});

// Regression (review of the package, session 13): a Float32Array given as poses was described
// as "another kind of typed array or view", while every other buffer named its type.
test('regression: the poses form names a wrong typed array as the buffers form does', () => {
  const problem = slabProblem({ samples: 5 });
  for (const target of [(a) => a, (a) => ({ poses: a })]) {
    assert.throws(() => solveInto(problem, target(new Float32Array(80))), {
      field: 'poses',
      message: 'poses: expected a Float64Array of length 16 × samples = 80, got a Float32Array',
    });
  }
});

test('the caller\'s own length and set properties are not run: the intrinsics read and write the buffer', () => {
  const problem = slabProblem({ samples: 5 });
  const poses = new Float64Array(80).fill(3);
  Object.defineProperty(poses, 'length', { get() { throw new Error('hostile length'); } });
  poses.set = () => { throw new Error('hostile set'); };
  solveInto(problem, poses);
  assert.deepEqual(Float64Array.from(poses.subarray(0, 80)), solve(problem).poses);
});

test('a detached buffer (transferred to a worker) is reported as possibly detached', () => {
  const poses = new Float64Array(16 * 5);
  structuredClone(poses.buffer, { transfer: [poses.buffer] });
  assert.equal(poses.length, 0);
  assert.throws(() => solveInto(slabProblem({ samples: 5 }), poses), {
    name: 'Se3MotionError',
    field: 'poses',
    message: /got a Float64Array of length 0 \(is its buffer detached/,
  });
});

// solveInto(problem, { poses, quaternions, … }): any of the motion's arrays into the caller's buffers.

/** One NaN-filled buffer per named array, for `samples` samples. */
function buffersFor(names, samples) {
  return Object.fromEntries(names.map((name) => [name, new Float64Array(strides[name] * samples).fill(NaN)]));
}

for (const [name, problem] of paperProblems()) {
  test(`solveInto with buffers writes every array of solve, bit for bit, and its scalars: ${name}`, () => {
    const motion = solve(problem);
    const buffers = buffersFor(Object.keys(strides), problem.samples);
    const summary = solveInto(problem, buffers);
    for (const key of Object.keys(strides)) assert.deepEqual(buffers[key], motion[key], key);
    for (const key of ['kind', 'method', 'samples', 'energy', 'iterations', 'residual', 'mesh', 'branch', 'singularityMargin']) {
      assert.equal(summary[key], motion[key], key);
    }
  });
}

test('solveInto with buffers writes only the arrays given; null and undefined mean absent', () => {
  const problem = cubeProblem({ samples: 17, method: 'projection' });
  const motion = solve(problem);
  for (const names of [['quaternions', 'positions'], ['poses'], ['times'], ['rotationVectors', 'velocities', 'angularVelocities']]) {
    const buffers = { ...buffersFor(names, 17), poses: names.includes('poses') ? undefined : null };
    if (names.includes('poses')) buffers.poses = new Float64Array(16 * 17);
    const summary = solveInto(problem, buffers);
    assert.equal(summary.energy, motion.energy);
    for (const key of names) assert.deepEqual(buffers[key], motion[key], `${names}: ${key}`);
  }
  // No buffer at all: the scalars alone.
  assert.deepEqual(solveInto(problem, {}), solveInto(problem, { times: undefined }));
  assert.equal(solveInto(problem, {}).energy, motion.energy);
  // An object without a prototype is a buffers object too.
  const bare = Object.assign(Object.create(null), buffersFor(['positions'], 17));
  solveInto(problem, bare);
  assert.deepEqual(bare.positions, motion.positions);
});

test('a frame loop of three.js-style quaternion and position updates reuses its buffers', () => {
  const buffers = buffersFor(['quaternions', 'positions'], 31);
  for (let frame = 0; frame < 20; frame++) {
    const problem = slabProblem({ samples: 31, method: 'projection' });
    problem.end.position = [frame, 1, 2];
    solveInto(problem, buffers);
    assert.deepEqual([...buffers.positions.subarray(90, 93)], [frame, 1, 2]);
    const q = buffers.quaternions.subarray(120, 124);
    assert.ok(Math.abs(Math.hypot(...q) - 1) < 1e-15);
  }
});

test('bad buffers throw a Se3MotionError on the buffer field, after the problem is checked, and write nothing', () => {
  const problem = slabProblem({ samples: 5 });
  const fresh = () => buffersFor(['positions', 'quaternions'], 5);
  const cases = [
    [{ quaternion: new Float64Array(20) }, 'quaternion', /^quaternion: unknown buffer; expected one of times, poses, positions/],
    [{ quaternions: [0, 0, 0, 1] }, 'quaternions', /^quaternions: expected a Float64Array of length 4 × samples = 20, got an Array/],
    // Regression (session 12's review): these were "another kind of typed array or view".
    [{ quaternions: new Float32Array(20) }, 'quaternions', /got a Float32Array$/],
    [{ quaternions: new DataView(new ArrayBuffer(160)) }, 'quaternions', /got a DataView$/],
    [{ quaternions: new Float64Array(19) }, 'quaternions', /got a Float64Array of length 19$/],
    [{ velocities: new Proxy(new Float64Array(15), {}) }, 'velocities', /got an object$/],
    [{ times: Object.create(Float64Array.prototype) }, 'times', /got an object$/],
    [{ times: 5 }, 'times', /got a number$/],
    [{ times: 'times' }, 'times', /got a string$/],
    [{ times: () => {} }, 'times', /got a function$/],
    [{ times: 5n }, 'times', /got a BigInt$/],
    [{ get times() { throw new Error('hostile'); } }, 'times', /^times: cannot be read \(its getter threw\)$/],
    [{ poses: [] }, 'poses', /^poses: expected a Float64Array of length 16 × samples = 80, got an Array/],
    [{ poses: new Float64Array(80), velocities: new Float64Array(14) }, 'velocities', /length 14$/],
  ];
  for (const [index, [extra, field, message]] of cases.entries()) {
    const good = fresh();
    const buffers = { ...good };
    Object.defineProperties(buffers, Object.getOwnPropertyDescriptors(extra));
    assert.throws(
      () => solveInto(problem, buffers),
      (error) => error instanceof Se3MotionError && error.field === field && error.code === 'invalid-input' && message.test(error.message),
      `case ${index}`,
    );
    // The good buffers beside the bad one were not written either.
    assert.ok(good.positions.every(Number.isNaN) && good.quaternions.every(Number.isNaN), `case ${index} wrote`);
  }
  // A shadowing length or set is not consulted: the intrinsics check and write the array.
  const shadowed = new Float64Array(20).fill(NaN);
  Object.defineProperty(shadowed, 'length', { get() { throw new Error('hostile length'); } });
  Object.defineProperty(shadowed, 'set', { value() { throw new Error('hostile set'); } });
  solveInto(problem, { quaternions: shadowed });
  assert.deepEqual([...shadowed], [...solve(problem).quaternions]);
  // The problem's own errors come first.
  assert.throws(() => solveInto({ ...problem, samples: 0 }, { quaternion: 1 }), { field: 'samples' });
  // A Proxy whose ownKeys trap throws.
  const trap = new Proxy({}, { ownKeys() { throw new Error('hostile keys'); } });
  assert.throws(() => solveInto(problem, trap), { name: 'Se3MotionError', field: 'buffers' });
  // And the module still works.
  assert.deepEqual(solveInto(problem, fresh()).energy, solve(problem).energy);
});

test('a detached buffer in the buffers form is reported as possibly detached', () => {
  const quaternions = new Float64Array(4 * 5);
  structuredClone(quaternions.buffer, { transfer: [quaternions.buffer] });
  assert.throws(() => solveInto(slabProblem({ samples: 5 }), { quaternions }), {
    name: 'Se3MotionError',
    field: 'quaternions',
    message: /got a Float64Array of length 0 \(is its buffer detached/,
  });
});

test('a getter of the buffers object may itself call solve without corrupting the outer call', () => {
  const problem = slabProblem({ samples: 9 });
  const expected = solve(problem);
  const inner = cubeProblem({ samples: 3 });
  const buffers = {
    get positions() {
      solve(inner);
      return this.storage;
    },
    storage: undefined,
  };
  // `storage` is not a buffer name: rejected, after the getter ran.
  assert.throws(() => solveInto(problem, buffers), { field: 'storage' });
  const ok = {
    store: new Float64Array(27),
    get positions() {
      solve(inner);
      return ok.store;
    },
  };
  Object.defineProperty(ok, 'store', { enumerable: false });
  solveInto(problem, ok);
  assert.deepEqual(ok.store, expected.positions);
});
