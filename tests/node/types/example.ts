// Type-checked against the installed package by types.test.mjs (tsc --noEmit, strict).
// Each @ts-expect-error line must be an error, or tsc fails: the types are not too loose.
import { init, solve, solveInto, Se3MotionError } from 'se3-motion';
// The .wasm subpath, as esbuild's file loader gives it (README, "Quick start: browser").
import wasmUrl from 'se3-motion/se3_motion_bg.wasm';
import type { InitInput, Motion, MotionBuffers, MotionSummary, Problem, Method, Kind, Branch, ErrorCode } from 'se3-motion';

await init();
const wasmHref: string = new URL(wasmUrl, import.meta.url).href;
void wasmHref;

const problem: Problem = {
  kind: 'geodesic',
  method: 'relaxation',
  body: { inertia: [52, 4, 52], mass: 12 },
  start: { rotation: [0, 0, 0], position: [0, 0, 0] },
  end: { quaternion: [0, 0, 0.7071067811865476, 0.7071067811865476], position: [8, 10, 12] },
  samples: 101,
  mesh: 40,
  tolerance: 1e-10,
  maxIterations: 30,
  kinematics: 'exact',
};

const motion: Motion = solve(problem);
const poses: Float64Array = motion.poses;
// Regression (review of the package, session 13): the arrays were typed Float64Array, which
// TypeScript 5.7+ reads as "over any ArrayBufferLike", so neither of these compiled.
const ownBuffer: ArrayBuffer = motion.positions.buffer;
const blob = new Blob([motion.poses]);
void ownBuffer;
void blob;
const method: Method = motion.method;
const kind: Kind = motion.kind;
const branch: Branch | undefined = motion.branch;
const sigma: number | undefined = motion.singularityMargin;
const summary: MotionSummary = solveInto({ ...problem, body: { box: [2, 10, 2], mass: 12 } }, new Float64Array(16 * 101));
const energy: number = summary.energy;
const buffers: MotionBuffers = { quaternions: new Float64Array(4 * 101), positions: new Float64Array(3 * 101), poses: null };
const fromBuffers: MotionSummary = solveInto(problem, buffers);
// @ts-expect-error: a misspelt buffer name
solveInto(problem, { quaternion: new Float64Array(4 * 101) });
// @ts-expect-error: buffers are Float64Arrays
solveInto(problem, { positions: new Float32Array(3 * 101) });

try {
  solve(problem);
} catch (error) {
  if (error instanceof Se3MotionError) {
    const field: string = error.field;
    const code: ErrorCode = error.code;
    console.log(field, code, error.message);
  }
}

const longWay: Problem = { ...problem, branch: 'long' };
// @ts-expect-error: a branch is short or long
const sideways: Problem = { ...problem, branch: 'sideways' };
// @ts-expect-error: unknown kind
const badKind: Problem = { ...problem, kind: 'fastest' };
// @ts-expect-error: `auto` is an option, never a result
const badMethod: Method = 'auto';
// @ts-expect-error: rotation and quaternion are exclusive
const both: Problem = { ...problem, start: { rotation: [0, 0, 0], quaternion: [0, 0, 0, 1], position: [0, 0, 0] } };
// @ts-expect-error: a body is inertia or box, not both
const twoBodies: Problem = { ...problem, body: { inertia: [1, 1, 1], box: [1, 1, 1], mass: 1 } };
// @ts-expect-error: numbers, not strings
const shortVector: Problem = { ...problem, start: { rotation: ['0', '0', '0'], position: [0, 0, 0] } };
// three.js objects as they are (structurally: a Vector3 and a Quaternion of three.js).
const vector3 = { isVector3: true, x: 1, y: 2, z: 3 } as const;
const quaternion = { isQuaternion: true, x: 0, y: 0, z: 0, w: 1 } as const;
const fromThree: Problem = { ...problem, start: { quaternion, position: vector3 } };
// @ts-expect-error: a Quaternion is not a Vector3
const quaternionAsPosition: Problem = { ...problem, start: { quaternion, position: quaternion } };
// Computed arrays need no cast (their length is checked at run time), and the unused
// alternative may be given as null.
const computed: number[] = [8, 10, 12].map((x) => 2 * x);
const loose = {
  kind: 'geodesic' as const,
  body: { inertia: [52, 4, 52], mass: 12, box: null },
  start: { rotation: computed, quaternion: null, position: new Float32Array(3) },
  end: { quaternion: [0, 0, 0, 1], rotation: undefined, position: computed, velocity: null },
};
solve(loose);
const own = new Se3MotionError('samples: expected an integer', { field: 'samples', code: 'invalid-input', cause: 1 });
// @ts-expect-error: an error code is one of ErrorCode
new Se3MotionError('x', { field: 'samples', code: 'bad' });
// With the DOM library, init() takes what wasm-bindgen's loader does.
const sources: InitInput[] = [
  'se3_motion_bg.wasm',
  new URL('https://example.com/se3_motion_bg.wasm'),
  new Request('https://example.com/se3_motion_bg.wasm'),
  fetch('se3_motion_bg.wasm'),
  new Uint8Array(8).buffer,
  new WebAssembly.Module(new Uint8Array(8)),
];
// @ts-expect-error: not a source of wasm
init(42);
// @ts-expect-error: solveInto takes a Float64Array
solveInto(problem, new Array<number>(1616));
// @ts-expect-error: the summary has no buffers
summary.poses;

console.log(sources, poses, method, kind, branch, sigma, energy, fromBuffers, longWay, sideways, badKind, badMethod, both, twoBodies, shortVector, own, fromThree, quaternionAsPosition);
