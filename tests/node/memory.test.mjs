// 100,000 solves (valid and invalid, solve and both forms of solveInto) leave memory flat:
// wasm linear memory exactly (the allocator never returns memory, so any leak
// would grow it), the JS heap and RSS within a few MB after GC.
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { pathToFileURL } from 'node:url';
import v8 from 'node:v8';
import vm from 'node:vm';
import { solve, solveInto } from 'se3-motion';
import { cubeProblem, slabProblem } from './helpers.mjs';

v8.setFlagsFromString('--expose-gc');
const gc = vm.runInNewContext('gc');

// The wasm-bindgen glue the package's Node entry instantiated (same URL, same instance):
// initSync() returns the existing exports, one of which is the module's linear memory (under a
// minified name: scripts/minify.mjs).
const installed = dirname(createRequire(import.meta.url).resolve('se3-motion/package.json'));
const glue = await import(pathToFileURL(join(installed, 'npm', 'dist', 'se3_motion.js')).href);
const memories = Object.values(glue.initSync()).filter((value) => value instanceof WebAssembly.Memory);
assert.equal(memories.length, 1, 'the module exports one memory');
const [memory] = memories;

const problems = [
  cubeProblem({ kind: 'geodesic', samples: 11 }),
  slabProblem({ method: 'projection', samples: 11 }),
  cubeProblem({ method: 'projection', samples: 11 }),
  slabProblem({ samples: 3.5 }),
  { ...slabProblem(), body: { inertia: [1, 1, 3], mass: 1 } },
  { ...slabProblem(), get start() { throw new Error('hostile'); } },
  null,
];
const relaxation = slabProblem({ method: 'relaxation', samples: 11 });
const poses = new Float64Array(16 * 11);
const buffers = { quaternions: new Float64Array(4 * 11), positions: new Float64Array(3 * 11) };

function round(count) {
  for (let n = 0; n < count; n++) {
    const problem = problems[n % problems.length];
    try {
      if (n % 5 === 0) solveInto(problem, poses);
      else if (n % 5 === 1) solveInto(problem, buffers);
      else solve(problem);
    } catch (error) {
      if (error.name !== 'Se3MotionError') throw error;
    }
    if (n % 50 === 0) solve(relaxation);
  }
}

function measure() {
  gc();
  gc();
  return { wasm: memory.buffer.byteLength, heap: process.memoryUsage().heapUsed, rss: process.memoryUsage().rss };
}

test('memory stays flat over 100,000 solves', () => {
  round(10_000); // warm-up: the allocator reaches its working set
  const start = measure();
  round(100_000);
  const end = measure();
  const mb = (x) => (x / 2 ** 20).toFixed(1);
  console.log(`wasm ${mb(start.wasm)} → ${mb(end.wasm)} MB, heap ${mb(start.heap)} → ${mb(end.heap)} MB, rss ${mb(start.rss)} → ${mb(end.rss)} MB`);
  assert.equal(end.wasm, start.wasm, 'wasm linear memory grew');
  assert.ok(end.heap - start.heap < 4 * 2 ** 20, 'JS heap grew by more than 4 MB');
  assert.ok(end.rss - start.rss < 32 * 2 ** 20, 'RSS grew by more than 32 MB');
});
