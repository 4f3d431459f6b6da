// The package as a user sees it: entry points, result shape, errors, types file.
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import * as pkg from 'se3-motion';
import { Se3MotionError, init, solve, solveInto } from 'se3-motion';
import { arrayFields, cubeProblem, paperProblems, slabProblem, strides } from './helpers.mjs';

const installed = dirname(createRequire(import.meta.url).resolve('se3-motion/package.json'));

test('exports exactly init, solve, solveInto and Se3MotionError', () => {
  assert.deepEqual(Object.keys(pkg).sort(), ['Se3MotionError', 'init', 'solve', 'solveInto']);
  for (const name of ['init', 'solve', 'solveInto']) assert.equal(typeof pkg[name], 'function');
  assert.ok(Se3MotionError.prototype instanceof Error);
});

test('init() is idempotent and harmless in Node', async () => {
  const before = solve(slabProblem({ samples: 5 }));
  await init();
  await Promise.all([init(), init()]);
  assert.equal(init(), init(), 'the same promise every time');
  assert.deepEqual(solve(slabProblem({ samples: 5 })), before);
});

test('the installed package ships only what users need, with its types and licenses', () => {
  const manifest = JSON.parse(readFileSync(join(installed, 'package.json'), 'utf8'));
  assert.equal(manifest.name, 'se3-motion');
  assert.equal(manifest.type, 'module');
  assert.equal(manifest.license, 'MIT OR Apache-2.0');
  assert.ok(existsSync(join(installed, manifest.types)), 'types file');
  for (const file of ['LICENSE-MIT', 'LICENSE-APACHE', 'npm/dist/se3_motion_bg.wasm']) {
    assert.ok(existsSync(join(installed, file)), file);
  }
  // The README's relative links and images resolve on the npm page (regression: the
  // screenshot and BENCHMARKS.md were not in the tarball).
  const readme = readFileSync(join(installed, 'README.md'), 'utf8');
  const targets = [...readme.matchAll(/\]\(([^)#\s]+)(#[^)]*)?\)/g)].map((m) => m[1]).filter((to) => !/^[a-z]+:/.test(to));
  assert.ok(targets.length >= 2, `relative links found: ${targets}`);
  for (const to of targets) assert.ok(existsSync(join(installed, to)), `README links ${to}, which the package lacks`);
  assert.ok(!existsSync(join(installed, 'src')), 'no Rust sources in the package');
  assert.ok(!existsSync(join(installed, 'Cargo.toml')), 'no Cargo.toml in the package');
  const wasmBytes = readFileSync(join(installed, 'npm/dist/se3_motion_bg.wasm')).length;
  // The target, ≤ 200 KB, as 200,000 bytes (BENCHMARKS.md has its history).
  assert.ok(wasmBytes <= 200_000, `.wasm is ${wasmBytes} bytes`);
  // Every runtime export is declared in the types.
  const types = readFileSync(join(installed, manifest.types), 'utf8');
  for (const name of Object.keys(pkg)) {
    assert.match(types, new RegExp(`export (declare )?(function|class) ${name}\\b`), name);
  }
  for (const name of ['Problem', 'Motion', 'MotionSummary', 'Kind', 'MethodOption', 'Method', 'Body', 'Endpoint']) {
    assert.match(types, new RegExp(`export (type|interface) ${name}\\b`), name);
  }
});

for (const [name, problem] of paperProblems()) {
  test(`result shape: ${name}`, () => {
    const motion = solve(problem);
    const samples = problem.samples;
    assert.equal(motion.kind, problem.kind);
    if (problem.method && problem.method !== 'auto') assert.equal(motion.method, problem.method);
    assert.equal(motion.samples, samples);
    for (const field of arrayFields) {
      assert.ok(motion[field] instanceof Float64Array, `${field} is a Float64Array`);
      assert.equal(motion[field].length, strides[field] * samples, `${field} length`);
      assert.ok(motion[field].every(Number.isFinite), `${field} finite`);
    }
    for (let k = 0; k < samples; k++) assert.equal(motion.times[k], k / (samples - 1));
    for (const field of ['energy', 'iterations', 'residual']) assert.equal(typeof motion[field], 'number', field);
    assert.ok(motion.energy > 0);
    assert.ok(Number.isInteger(motion.iterations) && motion.iterations >= 0);
    if (motion.method === 'projection') {
      assert.equal(typeof motion.singularityMargin, 'number');
      assert.ok(motion.singularityMargin > 0);
    } else {
      assert.equal(motion.singularityMargin, undefined);
    }
    if (motion.method === 'relaxation') {
      assert.ok(motion.iterations > 0 && motion.residual >= 0 && motion.residual < 1e-6);
      assert.ok(Number.isInteger(motion.mesh) && motion.mesh >= 3);
      assert.ok(['short', 'long'].includes(motion.branch));
    }
    // Nothing to free: plain data only.
    assert.equal(Object.getPrototypeOf(motion), Object.prototype);
    assert.equal(typeof motion.free, 'undefined');
  });
}

test('buffer layouts agree with each other: poses vs positions, quaternions, rotation vectors', () => {
  const m = solve(slabProblem({ method: 'relaxation', samples: 33 }));
  for (let k = 0; k < 33; k++) {
    const p = m.poses.subarray(16 * k, 16 * k + 16);
    // Column-major: translation in elements 12..14, bottom row [0 0 0 1] at 3, 7, 11, 15.
    for (let i = 0; i < 3; i++) assert.equal(p[12 + i], m.positions[3 * k + i]);
    assert.deepEqual([p[3], p[7], p[11], p[15]], [0, 0, 0, 1]);
    const [x, y, z, w] = m.quaternions.subarray(4 * k, 4 * k + 4);
    // R from the quaternion, R(i, j) at column-major index 4j + i.
    const r = [
      [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ];
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) assert.ok(Math.abs(p[4 * j + i] - r[i][j]) < 1e-12);
    // The rotation vector's angle and axis agree with the quaternion (up to sign and 2π).
    const s = m.rotationVectors.subarray(3 * k, 3 * k + 3);
    const theta = Math.hypot(...s);
    const half = Math.hypot(x, y, z);
    assert.ok(Math.abs(Math.abs(Math.sin(theta / 2)) - half) < 1e-9);
  }
  assert.deepEqual([...m.rotationVectors.subarray(0, 3)], [0, 0, 0]);
  const end = m.rotationVectors.subarray(3 * 32);
  assert.ok(Math.hypot(end[0] - Math.PI / 6, end[1] - Math.PI / 3, end[2] - Math.PI / 2) < 1e-9);
});

test('results are independent copies, not views into wasm memory', () => {
  const a = solve(slabProblem({ samples: 7 }));
  const copy = Float64Array.from(a.poses);
  solve(slabProblem({ samples: 1001, method: 'projection' }));
  assert.deepEqual(a.poses, copy);
  assert.ok(!(a.poses.buffer instanceof WebAssembly.Memory));
  assert.equal(a.poses.byteOffset, 0);
  assert.equal(a.poses.buffer.byteLength, 7 * 16 * 8);
});

test('bad input throws a Se3MotionError naming the field, as the CLI does', () => {
  const cases = [
    [null, 'problem'],
    [42, 'problem'],
    ['a string', 'problem'],
    [[1, 2], 'problem'],
    [() => 1, 'problem'],
    [slabProblem({ samples: 3.5 }), 'samples'],
    [slabProblem({ samples: 1 }), 'samples'],
    [slabProblem({ samples: 1e300 }), 'samples'],
    [slabProblem({ kind: 'fastest' }), 'kind'],
    [slabProblem({ method: 'magic' }), 'method'],
    [slabProblem({ colour: 'red' }), 'colour'],
    [slabProblem({ body: [52, 4, 52] }), 'body'],
    [slabProblem({ body: { inertia: [1, 1, 3], mass: 1 } }), 'body.inertia'],
    [slabProblem({ body: { inertia: [52, 4, NaN], mass: 12 } }), 'body.inertia[2]'],
    [slabProblem({ method: 'closed-form', body: { inertia: [50, 4, 52], mass: 12 } }), 'method'],
    [{ ...slabProblem(), end: { ...slabProblem().end, rotation: [1, 2] } }, 'end.rotation'],
    [{ ...slabProblem(), end: { ...slabProblem().end, rotation: () => 0 } }, 'end.rotation'],
    [{ ...slabProblem(), start: { ...slabProblem().start, quaternion: [0, 0, 0, 0] } }, 'start'],
    [{ ...slabProblem(), start: { position: [0, 0, 0], quaternion: [0, 0, 0, 0] } }, 'start.quaternion'],
    [{ ...slabProblem(), body: { inertia: [52, 4, 52], mass: 10n } }, 'body.mass'],
    [{ ...slabProblem(), mesh: Symbol('x') }, 'mesh'],
    [{ ...slabProblem(), get start() { throw new Error('no start for you'); } }, 'start'],
  ];
  for (const [problem, field] of cases) {
    assert.throws(
      () => solve(problem),
      (error) => {
        assert.ok(error instanceof Se3MotionError, `${field}: ${error}`);
        assert.ok(error instanceof Error);
        assert.equal(error.name, 'Se3MotionError');
        assert.ok(['invalid-input', 'unsupported', 'not-converged'].includes(error.code), error.code);
        assert.ok(error.field === field || error.field.startsWith(`${field}.`) || error.field.startsWith(`${field}[`), `${error.message} (wanted ${field})`);
        assert.ok(error.message.startsWith(`${error.field}: `), error.message);
        assert.ok(error.message.length > error.field.length + 6, error.message);
        return true;
      },
    );
  }
  // The module still works.
  assert.equal(solve(slabProblem({ samples: 3 })).poses.length, 48);
});

test('an error\'s stack starts at the caller, and its own keys are its data', () => {
  const thrownBy = (call) => {
    try {
      call();
    } catch (error) {
      return error;
    }
    assert.fail('no error');
  };
  const poses = new Float64Array(16 * 3);
  const errors = [
    thrownBy(function callsSolve() { solve(slabProblem({ samples: 3.5 })); }), // from the core
    thrownBy(function callsSolve() { solve(null); }), // from the encoder
    thrownBy(function callsSolve() { solve(slabProblem({ samples: 3, maxIterations: 1, method: 'relaxation' })); }),
    thrownBy(function callsSolve() { solveInto(slabProblem({ samples: 4 }), poses); }), // the buffer
    thrownBy(function callsSolve() { solveInto(slabProblem({ samples: 3 }), { poses, speed: poses }); }),
  ];
  for (const error of errors) {
    assert.ok(error instanceof Se3MotionError, String(error));
    const frames = error.stack.split('\n').filter((line) => /^\s+at /.test(line));
    assert.match(frames[0], /callsSolve/, error.stack);
    assert.doesNotMatch(error.stack, /se3-motion[/\\]npm/, error.stack);
    assert.ok(error.stack.startsWith(`Se3MotionError: ${error.message}`), error.stack);
    const keys = Object.keys(error);
    assert.deepEqual(keys.slice(0, 2), ['field', 'code'], `${keys}`);
    assert.ok(keys.every((key) => ['field', 'code', 'iterations', 'residual'].includes(key)), `${keys}`);
    assert.equal(error.name, 'Se3MotionError');
    assert.equal(String(error), `Se3MotionError: ${error.message}`);
  }
  assert.equal(errors[2].code, 'not-converged');
  assert.deepEqual(Object.keys(errors[2]), ['field', 'code', 'iterations', 'residual']);
});

test('the error message for a wrong array length is exactly the CLI one', () => {
  const problem = { ...slabProblem(), end: { ...slabProblem().end, rotation: [1, 2] } };
  assert.throws(() => solve(problem), { message: 'end.rotation: expected 3 finite numbers, got an array of 2' });
});

test('undefined properties are absent, as in JSON.stringify', () => {
  const a = solve(slabProblem({ samples: 9, mesh: undefined }));
  const b = solve(slabProblem({ samples: 9 }));
  assert.deepEqual(a, b);
});

test('typed arrays are accepted wherever an array of numbers is', () => {
  const plain = slabProblem({ samples: 9 });
  const typed = {
    ...plain,
    body: { inertia: new Float64Array([52, 4, 52]), mass: 12 },
    end: { ...plain.end, rotation: Float64Array.from(plain.end.rotation), position: new Float32Array([8, 10, 12]) },
  };
  assert.deepEqual(solve(typed), solve(plain));
});

test('branch: "long" takes the other way round, from JS as from JSON', () => {
  const problem = cubeProblem({ kind: 'geodesic', samples: 5 });
  const theta = Math.hypot(...problem.end.rotation);
  const long = solve({ ...problem, branch: 'long' });
  assert.deepEqual([long.branch, long.method], ['long', 'closed-form']);
  // The long one-parameter subgroup: E (11) = ω₀ᵀGω₀ + m‖Δd‖² with ω₀ = (θ − 2π)n, G = 4I,
  // m = 12, Δd = (8, 10, 12); the relaxation's to its tolerance.
  const energy = 4 * (2 * Math.PI - theta) ** 2 + 12 * 308;
  assert.ok(Math.abs(long.energy - energy) < 1e-13 * energy, `${long.energy} vs ${energy}`);
  const relaxed = solve({ ...problem, method: 'relaxation', branch: 'long' });
  assert.deepEqual([relaxed.branch, relaxed.method], ['long', 'relaxation']);
  assert.ok(Math.abs(relaxed.energy - energy) < 1e-8 * energy, `${relaxed.energy} vs ${energy}`);
  const short = solve({ ...problem, branch: null });
  assert.deepEqual([short.branch, short.method], ['short', 'closed-form']);
  assert.throws(() => solve({ ...problem, method: 'projection', branch: 'long' }), {
    name: 'Se3MotionError',
    field: 'branch',
    code: 'unsupported',
  });
  assert.throws(() => solve({ ...problem, branch: 'Long' }), { field: 'branch', message: /did you mean "long"/ });
});

test('auto returns the cheapest motion found where the relaxation cannot converge', () => {
  // ‖ω‖ ≈ 1,700 rad/s at the ends: the relaxation leaves its exponential chart either way round.
  const spins = {
    start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [1000, -1000, 1000], velocity: [1, 1, 1] },
    end: { rotation: [0.5, 1, 1.5], position: [8, 10, 12], angularVelocity: [-1000, 1000, 1000], velocity: [1, 5, 3] },
  };
  const problem = cubeProblem({ ...spins, samples: 21 });
  assert.throws(() => solve({ ...problem, method: 'relaxation' }), { name: 'Se3MotionError', code: 'not-converged' });
  const motion = solve(problem);
  assert.equal(motion.method, 'projection');
  assert.ok(Number.isFinite(motion.energy) && motion.energy > 0, `${motion.energy}`);
  assert.deepEqual(motion.poses, solve({ ...problem, method: 'projection' }).poses);
  // It meets the end conditions: ω(1) and the final position.
  const last = motion.samples - 1;
  assert.deepEqual([...motion.positions.subarray(3 * last)].map((x) => Math.round(x * 1e9) / 1e9), [8, 10, 12]);
  const w1 = motion.angularVelocities.subarray(3 * last);
  assert.ok(Math.hypot(w1[0] + 1000, w1[1] - 1000, w1[2] - 1000) < 1e-6 * 1732, `${w1}`);
  // A way round asked for is the relaxation's alone.
  assert.throws(() => solve({ ...problem, branch: 'short' }), { code: 'not-converged' });
});
