// Every pose, read the way three.js users read it, is a rigid transform that
// agrees with the quaternion and position buffers.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { solve, solveInto } from 'se3-motion';
import { paperProblems, random, three } from './helpers.mjs';

const THREE = await three();

function assertRigid(matrix, label) {
  const e = matrix.elements;
  assert.deepEqual([e[3], e[7], e[11], e[15]], [0, 0, 0, 1], `${label}: bottom row`);
  const rotation = new THREE.Matrix3().setFromMatrix4(matrix);
  const r = rotation.elements;
  // RᵀR = I: the columns are orthonormal.
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      const dot = r[3 * i] * r[3 * j] + r[3 * i + 1] * r[3 * j + 1] + r[3 * i + 2] * r[3 * j + 2];
      assert.ok(Math.abs(dot - (i === j ? 1 : 0)) < 1e-12, `${label}: column ${i}·${j} = ${dot}`);
    }
  }
  assert.ok(Math.abs(rotation.determinant() - 1) < 1e-12, `${label}: det = ${rotation.determinant()}`);
}

for (const [name, problem] of paperProblems()) {
  test(`Matrix4.fromArray of each pose is a rigid transform: ${name}`, () => {
    const motion = solve(problem);
    const matrix = new THREE.Matrix4();
    const position = new THREE.Vector3();
    const quaternion = new THREE.Quaternion();
    const scale = new THREE.Vector3();
    for (let k = 0; k < motion.samples; k++) {
      matrix.fromArray(motion.poses, 16 * k);
      assertRigid(matrix, `${name}, sample ${k}`);
      matrix.decompose(position, quaternion, scale);
      assert.ok(Math.abs(scale.x - 1) + Math.abs(scale.y - 1) + Math.abs(scale.z - 1) < 1e-12);
      assert.ok(position.distanceTo(new THREE.Vector3().fromArray(motion.positions, 3 * k)) < 1e-12);
      // The quaternion buffer is the same rotation (q and −q are one rotation).
      const q = new THREE.Quaternion().fromArray(motion.quaternions, 4 * k);
      assert.ok(Math.abs(Math.abs(q.dot(quaternion)) - 1) < 1e-12, `${name}, sample ${k}: quaternion`);
      // Matrix4.compose rebuilds the same pose.
      const rebuilt = new THREE.Matrix4().compose(position, q, new THREE.Vector3(1, 1, 1));
      for (let i = 0; i < 16; i++) assert.ok(Math.abs(rebuilt.elements[i] - motion.poses[16 * k + i]) < 1e-12);
    }
  });
}

test('rigid for arbitrary start rotations and bodies (seeded)', () => {
  const next = random(7);
  const vector = (scale) => [0, 0, 0].map(() => (2 * next() - 1) * scale);
  const matrix = new THREE.Matrix4();
  for (let n = 0; n < 40; n++) {
    const a = 1 + 9 * next();
    const b = 1 + 9 * next();
    const problem = {
      kind: next() < 0.5 ? 'geodesic' : 'minimum-acceleration',
      method: next() < 0.5 ? 'projection' : 'auto',
      body: { box: [a, b, 1 + 9 * next()], mass: 1 + next() },
      start: { rotation: vector(3), position: vector(5), angularVelocity: vector(1), velocity: vector(1) },
      end: { rotation: vector(3), position: vector(5), angularVelocity: vector(1), velocity: vector(1) },
      samples: 17,
    };
    let motion;
    try {
      motion = solve(problem);
    } catch (error) {
      // A half-turn between the ends, or a non-converging relaxation, is reported, not a pose.
      assert.equal(error.name, 'Se3MotionError');
      continue;
    }
    for (let k = 0; k < 17; k++) assertRigid(matrix.fromArray(motion.poses, 16 * k), `random ${n}, sample ${k}`);
  }
});

test("the README's buffers recipe: an Object3D fed quaternions and positions by solveInto has the pose's matrix", () => {
  const problem = paperProblems()[0][1];
  const n = problem.samples;
  const poses = new Float64Array(16 * n);
  const buffers = { quaternions: new Float64Array(4 * n), positions: new Float64Array(3 * n) };
  solveInto(problem, poses);
  solveInto(problem, buffers);
  const object = new THREE.Object3D();
  const expected = new THREE.Matrix4();
  for (let k = 0; k < n; k++) {
    object.quaternion.fromArray(buffers.quaternions, 4 * k);
    object.position.fromArray(buffers.positions, 3 * k);
    object.updateMatrix();
    expected.fromArray(poses, 16 * k);
    const worst = Math.max(...object.matrix.elements.map((x, i) => Math.abs(x - expected.elements[i])));
    assert.ok(worst < 1e-14, `sample ${k}: ${worst}`);
  }
});

// Regression (review of the package, session 13): `rotation: object.rotation` (an Euler) was
// "expected 3 finite numbers, got an object", with no word of the quaternion that works.
test('regression: a three.js Euler given as a rotation says to give the quaternion instead', () => {
  const object = new THREE.Object3D();
  object.rotation.set(0.3, -1.1, 2.0);
  assert.throws(
    () => solve({ kind: 'geodesic', body: { inertia: [4, 4, 4], mass: 12 }, start: { rotation: object.rotation, position: [0, 0, 0] }, end: { rotation: [0, 0, 0], position: [1, 2, 3] } }),
    {
      field: 'start.rotation',
      message: "start.rotation: expected 3 finite numbers, got a three.js Euler (Euler angles are not a rotation vector: give the object's quaternion instead, as quaternion: object.quaternion)",
    },
  );
});

// Regression (review of the package, session 17): three.js objects of the wrong kind were
// described as plain arrays or objects ("got an array of 4", "got an object"), or, for an
// Object3D as an end, by the Euler inside it.
test('regression: a three.js object of the wrong kind is named, with what to give instead', () => {
  const object = new THREE.Object3D();
  const base = { kind: 'geodesic', body: { inertia: [4, 4, 4], mass: 12 }, start: { rotation: [0, 0, 0], position: [0, 0, 0] }, end: { rotation: [0, 0, 1], position: [1, 2, 3] } };
  const cases = [
    [{ ...base, end: object }, 'end', /got a three\.js Object3D \(give its pose: \{ quaternion: object\.quaternion, position: object\.position \}\)$/],
    [{ ...base, start: { rotation: new THREE.Quaternion(), position: [0, 0, 0] } }, 'start.rotation', /got a three\.js Quaternion \(give it as quaternion instead of rotation\)$/],
    [{ ...base, start: { quaternion: new THREE.Vector3(), position: [0, 0, 0] } }, 'start.quaternion', /got a three\.js Vector3/],
    [{ ...base, end: { rotation: [0, 0, 1], position: new THREE.Matrix4() } }, 'end.position', /got a three\.js Matrix4$/],
    [{ ...base, end: { rotation: new THREE.Vector4(), position: [1, 2, 3] } }, 'end.rotation', /got a three\.js Vector4$/],
  ];
  for (const [problem, field, message] of cases) {
    assert.throws(() => solve(problem), (error) => error.name === 'Se3MotionError' && error.field === field && message.test(error.message), field);
  }
  // The module still works, and the right objects are still read.
  assert.equal(solve({ ...base, start: { quaternion: object.quaternion, position: object.position } }).samples, 101);
});

test('three.js Vector3 and Quaternion objects are read as the arrays they hold', () => {
  // An Object3D's own pose as the ends, and its velocities as Vector3s.
  const start = new THREE.Object3D();
  start.position.set(0.5, -1, 2);
  start.quaternion.setFromAxisAngle(new THREE.Vector3(1, 2, 2).normalize(), 0.7);
  const end = new THREE.Object3D();
  end.position.set(8, 10, 12);
  end.quaternion.setFromEuler(new THREE.Euler(0.3, -1.1, 2.0));
  const spin = new THREE.Vector3(1, 2, 3);
  const given = {
    kind: 'minimum-acceleration',
    body: { inertia: [4, 4, 4], mass: 12 },
    start: { quaternion: start.quaternion, position: start.position, angularVelocity: spin, velocity: new THREE.Vector3(1, 1, 1) },
    end: { quaternion: end.quaternion, position: end.position, angularVelocity: [2, 1, 1], velocity: [1, 5, 3] },
    samples: 21,
  };
  const arrays = {
    ...given,
    start: { quaternion: start.quaternion.toArray(), position: start.position.toArray(), angularVelocity: [1, 2, 3], velocity: [1, 1, 1] },
    end: { ...given.end, quaternion: end.quaternion.toArray(), position: end.position.toArray() },
  };
  const motion = solve(given);
  assert.deepEqual(motion.poses, solve(arrays).poses);
  // The motion starts and ends at the objects' poses.
  const matrix = new THREE.Matrix4();
  start.updateMatrix();
  end.updateMatrix();
  for (const [k, object] of [[0, start], [20, end]]) {
    matrix.fromArray(motion.poses, 16 * k);
    const worst = Math.max(...matrix.elements.map((x, i) => Math.abs(x - object.matrix.elements[i])));
    assert.ok(worst < 1e-12, `sample ${k}: ${worst}`);
  }
  // Still checked as what they hold: a quaternion is not a rotation vector (named since session 17).
  assert.throws(() => solve({ ...given, start: { ...given.start, quaternion: undefined, rotation: start.quaternion } }), {
    name: 'Se3MotionError',
    field: 'start.rotation',
    message: /start\.rotation: expected 3 finite numbers \(a rotation vector\), got a three\.js Quaternion/,
  });
  // A getter that throws is named, as for any other value.
  const broken = new THREE.Vector3();
  Object.defineProperty(broken, 'x', {
    get() {
      throw new Error('no x');
    },
  });
  assert.throws(() => solve({ ...given, end: { ...given.end, position: broken } }), {
    field: 'end.position',
    message: /end\.position: cannot be read \(it threw: no x\)/,
  });
});
