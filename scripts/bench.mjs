// `npm run bench`: median timings of the wasm package in one Node process, against
// a three.js baseline (slerp + lerp + compose per pose, into a Float64Array) and the
// native figures of the same cases (examples/bench_native.rs). Prints a markdown table.
//   node scripts/bench.mjs [--quick]
// Medians of batches of about 2 ms each, over interleaved rounds; no figure here is asserted by any test.
import { spawnSync } from 'node:child_process';
import v8 from 'node:v8';
import vm from 'node:vm';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { buildPackage, targetDir } from './build.mjs';
import { root, run } from './setup.mjs';

const quick = process.argv.includes('--quick');
const budgetMs = quick ? 150 : 600;
// --only=WORD keeps the cases whose name contains WORD (the targets then cover what ran).
const only = process.argv.find((a) => a.startsWith('--only='))?.slice(7);

const boundary = {
  start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [1, 2, 3], velocity: [1, 1, 1] },
  end: {
    rotation: [Math.PI / 6, Math.PI / 3, Math.PI / 2],
    position: [8, 10, 12],
    angularVelocity: [2, 1, 1],
    velocity: [1, 5, 3],
  },
};
const cube = { inertia: [4, 4, 4], mass: 12 };
const slab = { inertia: [52, 4, 52], mass: 12 };

/**
 * The benchmark cases: each method at samples 101 and 1001; the relaxation at mesh 1000 and 10000;
 * and, for reference only (no target), the closed form and the projection at 2 samples, which is
 * the fixed cost of a call.
 */
export function cases() {
  const list = [];
  const add = (name, problem, reference = false) => list.push({ name, problem: { ...boundary, ...problem }, reference });
  for (const samples of [101, 1001]) {
    add(`closed form, cube geodesic, samples ${samples}`, { kind: 'geodesic', method: 'closed-form', body: cube, samples });
    add(`closed form, slab geodesic (precession), samples ${samples}`, { kind: 'geodesic', method: 'closed-form', body: slab, samples });
    add(`projection, slab geodesic, samples ${samples}`, { kind: 'geodesic', method: 'projection', body: slab, samples });
    add(`projection, cube min. acceleration, samples ${samples}`, { kind: 'minimum-acceleration', method: 'projection', body: cube, samples });
    add(`relaxation, slab geodesic, samples ${samples}`, { kind: 'geodesic', method: 'relaxation', body: slab, samples });
    add(`relaxation, cube min. acceleration, samples ${samples}`, { kind: 'minimum-acceleration', method: 'relaxation', body: cube, samples });
  }
  for (const mesh of [1000, 10000]) {
    add(`relaxation, slab geodesic, mesh ${mesh}`, { kind: 'geodesic', method: 'relaxation', body: slab, samples: 101, mesh });
    add(`relaxation, cube min. acceleration, mesh ${mesh}`, { kind: 'minimum-acceleration', method: 'relaxation', body: cube, samples: 101, mesh });
  }
  add('closed form, cube geodesic, samples 2 (per call)', { kind: 'geodesic', method: 'closed-form', body: cube, samples: 2 }, true);
  add('projection, slab geodesic, samples 2 (per call)', { kind: 'geodesic', method: 'projection', body: slab, samples: 2 }, true);
  add('projection, cube min. acceleration, samples 2 (per call)', { kind: 'minimum-acceleration', method: 'projection', body: cube, samples: 2 }, true);
  return only ? list.filter(({ name }) => name.includes(only)) : list;
}

// The wasm cases and the three.js baseline are timed in ROUNDS interleaved rounds, and each
// figure is the median of all its batches: a slow or fast phase of the machine (this is a VM)
// then touches every figure alike instead of one case.
const ROUNDS = quick ? 1 : 3;

/**
 * Per-call seconds of `f` from batches of about 2 ms over about budgetMs / ROUNDS, after a
 * warm-up, appended to `samples` (which collects one figure's batches across rounds).
 */
function timeBatches(f, samples) {
  const now = () => Number(process.hrtime.bigint()) / 1e9;
  const budget = budgetMs / ROUNDS / 1000;
  let calls = 0;
  const warm = now();
  while (now() - warm < budget / 4 || calls < 3) {
    f();
    calls++;
  }
  const perCall = (now() - warm) / calls;
  const batch = Math.max(1, Math.ceil(2e-3 / perCall));
  const start = now();
  let taken = 0;
  while (now() - start < budget || taken < 5) {
    const t = now();
    for (let i = 0; i < batch; i++) f();
    samples.push((now() - t) / batch);
    taken++;
  }
}

function median(samples) {
  const sorted = [...samples].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
}

/** What a three.js user would do instead: slerp the rotation, lerp the position, compose, store. */
function threeBaseline(THREE, samples) {
  const q0 = new THREE.Quaternion(0, 0, 0, 1);
  const axis = new THREE.Vector3(...boundary.end.rotation);
  const q1 = new THREE.Quaternion().setFromAxisAngle(axis.clone().normalize(), axis.length());
  const d0 = new THREE.Vector3(...boundary.start.position);
  const d1 = new THREE.Vector3(...boundary.end.position);
  const q = new THREE.Quaternion();
  const d = new THREE.Vector3();
  const one = new THREE.Vector3(1, 1, 1);
  const m = new THREE.Matrix4();
  const out = new Float64Array(16 * samples);
  return () => {
    for (let k = 0; k < samples; k++) {
      const t = k / (samples - 1);
      q.slerpQuaternions(q0, q1, t);
      d.lerpVectors(d0, d1, t);
      m.compose(d, q, one);
      m.toArray(out, 16 * k);
    }
    return out;
  };
}

function nativeTimings(list) {
  run('cargo', ['build', '--release', '--example', 'bench_native']);
  const result = spawnSync(join(targetDir, 'release', 'examples', 'bench_native'), [], {
    input: JSON.stringify(list),
    encoding: 'utf8',
    env: { ...process.env, SE3_MOTION_BENCH_MS: String(budgetMs) },
    maxBuffer: 1 << 26,
  });
  if (result.status !== 0) throw new Error(`bench_native failed: ${result.stderr}`);
  return JSON.parse(result.stdout);
}

const format = (s) => (s >= 1e-3 ? `${(s * 1e3).toFixed(2)} ms` : `${(s * 1e6).toFixed(1)} µs`);

export async function bench() {
  await buildPackage();
  const { solve, solveInto } = await import(pathToFileURL(join(root, 'npm', 'node.js')).href);
  const THREE = await import(pathToFileURL(join(root, 'node_modules', 'three', 'build', 'three.module.js')).href);
  const list = cases();
  const native = nativeTimings(list);
  const rows = [];
  const wasm = {};
  // A full collection before each case, so that no case pays for the garbage of the one before it
  // (a 1,001-sample solve returns 264 KB of arrays; each case still pays for its own).
  v8.setFlagsFromString('--expose-gc');
  const collect = vm.runInNewContext('gc');
  const batches = new Map(); // figure → its batches, over all rounds
  const record = (key, f) => {
    if (!batches.has(key)) batches.set(key, []);
    timeBatches(f, batches.get(key));
  };
  const baselines = { 101: threeBaseline(THREE, 101), 1001: threeBaseline(THREE, 1001) };
  for (let round = 0; round < ROUNDS; round++) {
    for (const { name, problem } of list) {
      const n = problem.samples;
      const poses = new Float64Array(16 * n);
      const buffers = {
        times: new Float64Array(n),
        poses,
        positions: new Float64Array(3 * n),
        quaternions: new Float64Array(4 * n),
        rotationVectors: new Float64Array(3 * n),
        angularVelocities: new Float64Array(3 * n),
        velocities: new Float64Array(3 * n),
      };
      collect();
      solve(problem); // fails loudly here rather than inside a timing loop
      record(`${name}/solve`, () => solve(problem));
      collect();
      record(`${name}/solveInto`, () => solveInto(problem, poses));
      collect();
      // Every array of solve, into the caller's buffers: solve's work without its fresh arrays.
      record(`${name}/solveIntoAll`, () => solveInto(problem, buffers));
    }
    for (const samples of [101, 1001]) record(`three/${samples}`, baselines[samples]);
  }
  for (const { name, problem } of list) {
    const solveS = median(batches.get(`${name}/solve`));
    const intoS = median(batches.get(`${name}/solveInto`));
    const allS = median(batches.get(`${name}/solveIntoAll`));
    wasm[name] = { solve: solveS, solveInto: intoS, solveIntoAll: allS };
    const n = native[name];
    rows.push(
      `| ${name} | ${format(solveS)} | ${format(intoS)} | ${format(allS)} | ${format(n.solve)} | ${format(n.solveInto)} | ` +
        `${format(n.parseAndSolve)} | ${(solveS / n.solve).toFixed(2)}× (${(solveS / n.parseAndSolve).toFixed(2)}×) | ` +
        `${(allS / n.solve).toFixed(2)}× (${(allS / n.parseAndSolve).toFixed(2)}×) | ` +
        `${((intoS / problem.samples) * 1e9).toFixed(0)} ns |`,
    );
  }
  const baseline = {};
  for (const samples of [101, 1001]) baseline[samples] = median(batches.get(`three/${samples}`));

  console.log(`\n### se3-motion benchmark (Node ${process.version}, medians of ${ROUNDS} interleaved rounds)\n`);
  console.log(
    '| case | wasm solve | wasm solveInto | wasm solveInto, all 7 arrays | native solve | native solve_poses_into | native parse + solve | wasm/native (parse + solve) | all 7 arrays into buffers / native solve (parse + solve) | wasm solveInto per pose |',
  );
  console.log('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
  for (const row of rows) console.log(row);
  console.log(`\n| three.js baseline (slerp + lerp + compose into Float64Array) | per call | per pose |`);
  console.log('| --- | --- | --- |');
  for (const samples of [101, 1001]) {
    console.log(`| samples ${samples} | ${format(baseline[samples])} | ${((baseline[samples] / samples) * 1e9).toFixed(0)} ns |`);
  }

  console.log('\n### Targets\n');
  const check = (ok, text) => console.log(`- ${ok ? 'met' : 'MISSED'}: ${text}`);
  for (const samples of [101, 1001]) {
    for (const kind of ['slab geodesic', 'cube min. acceleration']) {
      const w = wasm[`projection, ${kind}, samples ${samples}`]?.solveInto;
      if (w === undefined) continue;
      const ratio = w / baseline[samples];
      check(ratio <= 1.5, `projection (${kind}) ≤ 1.5× three.js per pose at samples ${samples}: ${ratio.toFixed(2)}×`);
    }
  }
  // The cost of one more pose, without the per-call parts (reading the problem, the energy quadrature).
  const marginal = (t101, t1001) => (t1001 - t101) / 900;
  const baseMarginal = marginal(baseline[101], baseline[1001]);
  for (const kind of ['slab geodesic', 'cube min. acceleration']) {
    const [a, b] = [101, 1001].map((n) => wasm[`projection, ${kind}, samples ${n}`]?.solveInto);
    if (a === undefined || b === undefined) continue;
    const m = marginal(a, b);
    console.log(
      `- (for reference) projection (${kind}) per additional pose: ${(m * 1e9).toFixed(0)} ns, ` +
        `${(m / baseMarginal).toFixed(2)}× the baseline's ${(baseMarginal * 1e9).toFixed(0)} ns`,
    );
  }
  for (const kind of ['slab geodesic', 'cube min. acceleration']) {
    const perCall = wasm[`projection, ${kind}, samples 2 (per call)`]?.solveInto;
    if (perCall === undefined) continue;
    console.log(
      `- (for reference) projection (${kind}) per call (a 2-sample solveInto): ${format(perCall)}, ` +
        `${(perCall / baseline[101]).toFixed(2)}× the baseline's whole 101-sample call`,
    );
  }
  const slab101 = wasm['relaxation, slab geodesic, samples 101']?.solve;
  if (slab101 !== undefined) check(slab101 <= 0.3e-3, `relaxation slab geodesic, samples 101 ≤ 0.3 ms: ${format(slab101)}`);
  // wasm's solve parses a JS object; the native figure that does the same work parses JSON text.
  for (const [key, label] of [['parseAndSolve', 'native parse + solve'], ['solve', 'native solve of a parsed problem']]) {
    let worst = ['', 0];
    for (const { name, reference } of list) {
      if (reference) continue;
      const r = wasm[name].solve / native[name][key];
      if (r > worst[1]) worst = [name, r];
    }
    check(worst[1] <= 1.6, `wasm solve ≤ 1.6× ${label}: worst ${worst[1].toFixed(2)}× (${worst[0]})`);
  }
  // The same outputs without fresh JS arrays, which V8 pays for and native code does not.
  let worstAll = ['', 0];
  for (const { name, reference } of list) {
    if (reference) continue;
    const r = wasm[name].solveIntoAll / native[name].parseAndSolve;
    if (r > worstAll[1]) worstAll = [name, r];
  }
  console.log(
    `- (for reference) wasm solveInto of all 7 arrays into the caller's buffers against native parse + solve: ` +
      `worst ${worstAll[1].toFixed(2)}× (${worstAll[0]})`,
  );
  for (const kind of ['slab geodesic', 'cube min. acceleration']) {
    const [fine, coarse] = [wasm[`relaxation, ${kind}, mesh 10000`], wasm[`relaxation, ${kind}, mesh 1000`]];
    if (!fine || !coarse) continue;
    const r = fine.solve / coarse.solve;
    check(r <= 12, `10× the mesh ≤ 12× the time (${kind}): ${r.toFixed(1)}×`);
  }
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  await bench();
}
