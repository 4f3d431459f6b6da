// Type-checked by types.test.mjs with only the ES2022 library: no DOM and no Node
// types, as in a server project, so the package's .d.ts must not need either.
import { init, solve, solveInto } from 'se3-motion';
import type { InitInput, Motion, Problem } from 'se3-motion';

await init();

// What the README and the problem format allow: null or undefined for an
// absent optional field, any typed array for three numbers.
const problem: Problem = {
  kind: 'minimum-acceleration',
  method: null,
  body: { box: [2, 10, 2], mass: 12 },
  start: { rotation: new Uint8Array(3), position: new Int32Array([0, 0, 0]), angularVelocity: [1, 2, 3], velocity: [1, 1, 1] },
  end: { rotation: [0.5, 1, 1.5], position: new Float32Array([8, 10, 12]), angularVelocity: [2, 1, 1], velocity: null },
  samples: 11,
  mesh: undefined,
  tolerance: null,
};
const motion: Motion = solve(problem);
const poses = new Float64Array(16 * 11);
solveInto(problem, poses);
const bytes: InitInput = new Uint8Array(0);

// @ts-expect-error: a string is not a Vector3
const bad: Problem = { ...problem, end: { ...problem.end, position: 'origin' } };

export { motion, bytes, bad };
