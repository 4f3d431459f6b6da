// The demo's pure helpers under Node (no browser): the compare-mode angle, the σ(t) unwrapping of the plots,
// the inertia ⇄ box conversions of the panel, the CSV export and the view's uncovered area, each against an
// independent computation.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { angleBetweenQuaternions, largestAngle, denseLargestAngle, COMPARE_SAMPLES } from '../../www/src/compare.js';
import { continuousSigma, energyDensity } from '../../www/src/series.js';
import { boxInertia, equivalentBox } from '../../www/src/inertia.js';
import { motionToCsv, CSV_COLUMNS } from '../../www/src/export.js';
import { clearRect } from '../../www/src/clear-rect.js';

// A small deterministic generator, so a failure is reproducible.
function rng(seed) {
  let s = seed >>> 0;
  return () => {
    s = (s * 1664525 + 1013904223) >>> 0;
    return s / 2 ** 32;
  };
}

/** Rodrigues' formula, row-major 3×3, written here independently of the code under test. */
function rotation(axis, angle) {
  const n = Math.hypot(...axis);
  const [x, y, z] = axis.map((v) => v / n);
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const C = 1 - c;
  return [
    [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
    [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
    [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
  ];
}

function quaternion(axis, angle) {
  const n = Math.hypot(...axis);
  const s = Math.sin(angle / 2) / n;
  return [axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)];
}

/** Angle of R₁ᵀR₂ from its trace. */
function matrixAngle(r1, r2) {
  let trace = 0;
  for (let i = 0; i < 3; i++) for (let k = 0; k < 3; k++) trace += r1[k][i] * r2[k][i];
  return Math.acos(Math.min(1, Math.max(-1, (trace - 1) / 2)));
}

test('angle between quaternions agrees with the trace of R₁ᵀR₂ and ignores quaternion signs', () => {
  const random = rng(7);
  for (let i = 0; i < 500; i++) {
    const a1 = [random() - 0.5, random() - 0.5, random() - 0.5];
    const a2 = [random() - 0.5, random() - 0.5, random() - 0.5];
    const t1 = 6 * random() - 3;
    const t2 = 6 * random() - 3;
    const expected = matrixAngle(rotation(a1, t1), rotation(a2, t2));
    const q1 = quaternion(a1, t1);
    const q2 = quaternion(a2, t2);
    const flipped = q2.map((v) => -v);
    assert.ok(Math.abs(angleBetweenQuaternions(q1, 0, q2, 0) - expected) < 1e-7, `case ${i}`);
    assert.ok(Math.abs(angleBetweenQuaternions(q1, 0, flipped, 0) - expected) < 1e-7, `case ${i}, flipped`);
  }
  // Accurate for tiny angles, where acos of the dot product would return 0 or noise.
  const q = quaternion([1, 2, 3], 0.7);
  const r = quaternion([1, 2, 3], 0.7 + 1e-9);
  assert.ok(Math.abs(angleBetweenQuaternions(q, 0, r, 0) - 1e-9) < 1e-15);
});

test('largest angle over a motion finds the maximum and its time', () => {
  const n = 101;
  const times = Float64Array.from({ length: n }, (_, k) => k / (n - 1));
  const first = { times, quaternions: new Float64Array(4 * n) };
  const second = { times, quaternions: new Float64Array(4 * n) };
  for (let k = 0; k < n; k++) {
    const t = times[k];
    first.quaternions.set(quaternion([0, 0, 1], 2 * t), 4 * k);
    // A deviation of 0.1·sin(πt) about x: largest, 0.1 rad, at t = 0.5.
    const deviation = quaternion([1, 0, 0], 0.1 * Math.sin(Math.PI * t));
    const [x1, y1, z1, w1] = quaternion([0, 0, 1], 2 * t);
    const [x2, y2, z2, w2] = deviation;
    second.quaternions.set(
      [w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2],
      4 * k,
    );
  }
  const { angle, at } = largestAngle(first, second);
  assert.ok(Math.abs(angle - 0.1) < 1e-12, `angle ${angle}`);
  assert.equal(at, 0.5);
});

test('compare mode looks for the largest angle on its own grid, not at the samples drawn', () => {
  // Two motions that agree at t = 0 and 1 and differ by 0.1·sin(πt) about x in between.
  const motion = (deviation, n) => {
    const times = Float64Array.from({ length: n }, (_, k) => k / (n - 1));
    const quaternions = new Float64Array(4 * n);
    times.forEach((t, k) => quaternions.set(quaternion([1, 0, 0], deviation * Math.sin(Math.PI * t)), 4 * k));
    return { times, quaternions };
  };
  const entries = [0, 0.1].map((deviation) => ({ problem: { deviation, samples: 2 }, motion: motion(deviation, 2) }));
  const asked = [];
  const solve = (problem) => {
    asked.push(problem.samples);
    return motion(problem.deviation, problem.samples);
  };
  const largest = denseLargestAngle(entries, solve);
  assert.deepEqual(asked, [COMPARE_SAMPLES, COMPARE_SAMPLES]);
  assert.ok(Math.abs(largest.angle - 0.1) < 1e-12, `angle ${largest.angle}`);
  assert.equal(largest.at, 0.5);
  assert.equal(largest.atSamples, false);
  // Already on the grid: no second solve.
  asked.length = 0;
  denseLargestAngle([0, 0.1].map((deviation) => ({ problem: {}, motion: motion(deviation, COMPARE_SAMPLES) })), solve);
  assert.deepEqual(asked, []);
  // When the solve on the grid fails, the samples drawn, and said so.
  const fallback = denseLargestAngle(entries, () => {
    throw new Error('not converged');
  });
  assert.equal(fallback.atSamples, true);
  assert.ok(fallback.angle < 1e-12);
});

test('σ(t) is unwrapped onto one continuous branch through the half turn', () => {
  const axis = [2, -1, 2].map((v) => v / 3);
  const n = 400;
  const logs = new Float64Array(3 * n);
  const angles = [];
  for (let k = 0; k < n; k++) {
    const theta = (5.5 * k) / (n - 1); // 0 → 5.5 rad, past π
    angles.push(theta);
    // The principal logarithm: angle in [0, π], the axis flipping past the half turn.
    const principal = theta <= Math.PI ? theta : theta - 2 * Math.PI;
    logs.set(axis.map((v) => v * principal), 3 * k);
  }
  const sigma = continuousSigma(logs);
  for (let k = 0; k < n; k++) {
    for (let i = 0; i < 3; i++) assert.ok(Math.abs(sigma[i][k] - axis[i] * angles[k]) < 1e-12, `sample ${k}`);
  }
});

test('energy density is ωᵀGω + m‖ḋ‖²', () => {
  const motion = { angularVelocities: Float64Array.of(1, 2, 3, 0, 0, 0), velocities: Float64Array.of(0, 0, 0, 1, 2, 2) };
  assert.deepEqual(Array.from(energyDensity(motion, [52, 4, 52], 12)), [52 + 16 + 468, 12 * 9]);
});

test('box inertia and the equivalent box are inverse, and non-physical inertia has no box', () => {
  const random = rng(3);
  for (let i = 0; i < 200; i++) {
    const box = [0.1 + 10 * random(), 0.1 + 10 * random(), 0.1 + 10 * random()];
    const mass = 0.1 + 50 * random();
    const back = equivalentBox(boxInertia(box, mass, 12), mass);
    box.forEach((v, j) => assert.ok(Math.abs(back[j] - v) < 1e-9 * Math.max(1, v), `case ${i}`));
  }
  assert.deepEqual(boxInertia([2, 10, 2], 12, 24), [52, 4, 52]); // the paper's slab, section 5
  assert.deepEqual(boxInertia([2, 2, 2], 12, 24), [4, 4, 4]); // the paper's cube
  assert.equal(equivalentBox([10, 1, 1], 1), null); // Gxx > Gyy + Gzz
  assert.equal(equivalentBox([1, 1, NaN], 1), null);
  assert.equal(equivalentBox([1, 1, 1], 0), null);
});

test('CSV export has one row per sample with the listed columns', () => {
  const n = 3;
  const motion = {
    times: Float64Array.of(0, 0.5, 1),
    positions: Float64Array.from({ length: 3 * n }, (_, i) => i),
    quaternions: Float64Array.from({ length: 4 * n }, (_, i) => 100 + i),
    rotationVectors: Float64Array.from({ length: 3 * n }, (_, i) => 200 + i),
    angularVelocities: Float64Array.from({ length: 3 * n }, (_, i) => 300 + i),
    velocities: Float64Array.from({ length: 3 * n }, (_, i) => 400 + i),
  };
  const rows = motionToCsv(motion).trim().split('\n');
  assert.equal(rows.length, n + 1);
  assert.deepEqual(rows[0].split(','), CSV_COLUMNS);
  assert.deepEqual(rows[2].split(',').map(Number), [0.5, 3, 4, 5, 104, 105, 106, 107, 203, 204, 205, 303, 304, 305, 403, 404, 405]);
});

test('the uncovered area avoids every overlay and keeps the largest smaller side', () => {
  // Nothing in the way: the whole view.
  assert.deepEqual(clearRect(800, 500, []), { x: 0, y: 0, width: 800, height: 500 });
  // A readout in the top right corner: beside it (500 × 500) beats below it (800 × 300).
  assert.deepEqual(clearRect(800, 500, [{ x: 500, y: 0, width: 300, height: 200 }]), { x: 0, y: 0, width: 500, height: 500 });
  // A wide readout: below it.
  assert.deepEqual(clearRect(600, 400, [{ x: 150, y: 0, width: 450, height: 120 }]), { x: 0, y: 120, width: 600, height: 280 });
  // Two overlays and a margin: the result keeps `margin` from both.
  const obstacles = [{ x: 10, y: 10, width: 200, height: 40 }, { x: 500, y: 10, width: 290, height: 150 }];
  const area = clearRect(800, 500, obstacles, 8);
  for (const o of obstacles) {
    const apart = area.x >= o.x + o.width + 8 || area.x + area.width <= o.x - 8 || area.y >= o.y + o.height + 8 || area.y + area.height <= o.y - 8;
    assert.ok(apart, `${JSON.stringify(area)} within 8 px of ${JSON.stringify(o)}`);
  }
  assert.deepEqual(area, { x: 0, y: 58, width: 492, height: 442 });
  // Overlays that leave no room at all: the whole view rather than nothing.
  assert.deepEqual(clearRect(100, 100, [{ x: 0, y: 0, width: 100, height: 100 }]), { x: 0, y: 0, width: 100, height: 100 });
});
