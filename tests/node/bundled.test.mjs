// The installed package bundled by esbuild for Node, the way apps ship it: into one
// file that no longer sits beside the package's .wasm, the import still succeeds,
// solve() says what to do, and init(path) loads the .wasm (ESM and CommonJS bundles);
// kept external, it needs nothing. (esbuild for the browser: browser.test.mjs.)
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdir, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { test } from 'node:test';
import { repo, slabProblem } from './helpers.mjs';

const esbuild = await import(pathToFileURL(join(repo, 'node_modules', 'esbuild', 'lib', 'main.js')).href);
const project = process.cwd(); // the temporary project that installed the tarball
const wasmPath = join(project, 'node_modules', 'se3-motion', 'npm', 'dist', 'se3_motion_bg.wasm');
const problem = slabProblem({ samples: 11 });
const { solve } = await import('se3-motion');
const expected = Array.from(solve(problem).poses);

// The app: solve before init (must throw the bundling advice), init() without input
// (rejects), init(a wrong path) (rejects, retryable), init(the .wasm's path), solve.
const body = (wasm) => `
const problem = ${JSON.stringify(problem)};
const out = {};
try { solve(problem); out.before = 'no error'; }
catch (e) { out.before = { isClass: e instanceof Se3MotionError, field: e.field, code: e.code, message: e.message, cause: e.cause instanceof Error }; }
await init().then(() => { out.bare = 'no error'; }, (e) => { out.bare = e.message; });
await init('/no/such/se3_motion_bg.wasm').then(() => { out.wrong = 'no error'; }, (e) => { out.wrong = e.message; });
try {
  await init('file://[/x').then(() => { out.malformed = 'no error'; }, (e) => { out.malformed = e instanceof Se3MotionError ? e.field : 'not an Se3MotionError'; });
} catch (e) { out.malformed = 'threw ' + e.name; }
const loading = init(${JSON.stringify(wasm)});
out.same = loading === init();
await loading;
out.poses = Array.from(solve(problem).poses);
console.log(JSON.stringify(out));
`;
// A CommonJS app requires the package and has no top-level await.
const app = (format, wasm) =>
  format === 'cjs'
    ? `const { init, solve, Se3MotionError } = require('se3-motion');\n(async () => {${body(wasm)}})();`
    : `import { init, solve, Se3MotionError } from 'se3-motion';\n${body(wasm)}`;

async function bundleAndRun(format, external) {
  const dir = join(project, `esbuild-node-${format}${external ? '-external' : ''}`);
  await mkdir(dir, { recursive: true });
  const entry = join(dir, format === 'cjs' ? 'app.cjs' : 'app.mjs');
  await writeFile(entry, app(format, wasmPath));
  const outfile = join(dir, `out/app.${format === 'cjs' ? 'cjs' : 'mjs'}`);
  await esbuild.build({
    entryPoints: [entry],
    bundle: true,
    platform: 'node',
    format,
    outfile,
    logLevel: 'silent',
    external: external ? ['se3-motion'] : [],
  });
  const run = spawnSync(process.execPath, [outfile], { cwd: project, encoding: 'utf8' });
  assert.equal(run.status, 0, run.stderr);
  return JSON.parse(run.stdout.trim().split('\n').pop());
}

for (const format of ['esm', 'cjs']) {
  test(`bundled for Node (${format}): the import succeeds, solve() says how to load the .wasm, init(path) loads it`, async () => {
    const out = await bundleAndRun(format, false);
    assert.equal(out.before.isClass, true);
    assert.equal(out.before.field, 'init');
    assert.equal(out.before.code, 'not-initialized');
    assert.equal(out.before.cause, true);
    assert.match(out.before.message, /^init: could not load the WebAssembly module from the file beside se3-motion's code: /);
    assert.match(out.before.message, /keep it external \(esbuild --external:se3-motion\) or pass the \.wasm/);
    assert.equal(out.bare, out.before.message, 'init() without input rejects with the same advice');
    assert.match(out.wrong, /^init: could not load the WebAssembly module from \/no\/such\/se3_motion_bg\.wasm: ENOENT/);
    assert.equal(out.malformed, 'init', 'a malformed file: URL rejects with a Se3MotionError, never throws');
    assert.equal(out.same, true, 'init returns one promise while loading');
    assert.deepEqual(out.poses, expected);
  });
}

test('bundled for Node with se3-motion external: ready at import', async () => {
  const out = await bundleAndRun('esm', true);
  assert.equal(out.before, 'no error');
  assert.equal(out.bare, 'no error');
  assert.equal(out.wrong, 'no error', 'once loaded, init ignores its input');
  assert.equal(out.malformed, 'no error');
  assert.deepEqual(out.poses, expected);
});
