// solveInto: the animation-loop entry that writes poses into the caller's buffer.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Se3MotionError, solve, solveInto } from 'se3-motion';
import { cubeProblem, paperProblems, slabProblem } from './helpers.mjs';

for (const [name, problem] of paperProblems()) {
  test(`solveInto writes the same poses as solve and returns its scalars: ${name}`, () => {
    const motion = solve(problem);
    const poses = new Float64Array(16 * problem.samples).fill(NaN);
    const summary = solveInto(problem, poses);
    assert.deepEqual(poses, motion.poses);
    for (const key of ['kind', 'method', 'samples', 'energy', 'iterations', 'residual', 'mesh', 'branch', 'minSingularValue']) {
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
  const shadowed = new Float64Array(80).fill(3);
  Object.defineProperty(shadowed, 'length', { get() { throw new Error('hostile length'); } });
  assert.throws(() => solveInto(problem, shadowed), Se3MotionError);
  // A bad problem is reported before the buffer is touched.
  const untouched = new Float64Array(80).fill(5);
  assert.throws(() => solveInto({ ...problem, samples: 0 }, untouched), { field: 'samples' });
  assert.ok(untouched.every((x) => x === 5));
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
