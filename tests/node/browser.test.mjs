// The installed package in headless Chromium, as plain ES modules with no bundler
// (solve() before init() throws a clear error, init() is idempotent, then solve works),
// and bundled by Vite and by esbuild the way a web app would use it.
import assert from 'node:assert/strict';
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import { createServer } from 'node:http';
import { extname, join, normalize } from 'node:path';
import { pathToFileURL } from 'node:url';
import { after, before, test } from 'node:test';
import { repo, slabProblem } from './helpers.mjs';

const { chromium } = await import(pathToFileURL(join(repo, 'node_modules', 'playwright-core', 'index.mjs')).href);
const project = process.cwd(); // the temporary project that installed the tarball
const types = { '.js': 'text/javascript', '.html': 'text/html', '.wasm': 'application/wasm', '.json': 'application/json' };

const page = `<!doctype html>
<script type="importmap">{ "imports": { "se3-motion": "/node_modules/se3-motion/npm/browser.js" } }</script>
<script type="module">
  import { init, solve, solveInto, Se3MotionError } from 'se3-motion';
  const problem = ${JSON.stringify(slabProblem({ samples: 11 }))};
  const out = {};
  try { solve(problem); out.beforeInit = 'no error'; }
  catch (e) { out.beforeInit = { isClass: e instanceof Se3MotionError, code: e.code, field: e.field, message: e.message }; }
  try { await init('/missing.wasm'); out.badInit = 'no error'; }
  catch (e) { out.badInit = { isClass: e instanceof Se3MotionError, code: e.code, field: e.field, message: e.message, cause: e.cause instanceof Error }; }
  try { solve(problem); out.afterBadInit = 'no error'; }
  catch (e) { out.afterBadInit = { code: e.code, message: e.message }; }
  const first = init();
  out.samePromise = first === init();
  await Promise.all([first, init()]);
  await init();
  const motion = solve(problem);
  out.poses = Array.from(motion.poses);
  out.isFloat64 = motion.poses instanceof Float64Array;
  const poses = new Float64Array(16 * 11);
  out.summary = solveInto(problem, poses);
  out.same = poses.every((x, i) => x === motion.poses[i]);
  try { solve({ ...problem, samples: 3.5 }); } catch (e) { out.bad = { isClass: e instanceof Se3MotionError, field: e.field, message: e.message }; }
  window.result = out;
</script>`;

let server;
let browser;
before(async () => {
  server = createServer(async (request, response) => {
    const path = new URL(request.url, 'http://x').pathname;
    if (path === '/') {
      response.setHeader('content-type', 'text/html');
      return response.end(page);
    }
    try {
      const file = join(project, normalize(path));
      const body = await readFile(file);
      response.setHeader('content-type', types[extname(file)] ?? 'application/octet-stream');
      response.end(body);
    } catch {
      response.statusCode = 404;
      response.end();
    }
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  browser = await chromium.launch({ executablePath: process.env.SE3_MOTION_CHROMIUM ?? '/usr/bin/chromium', args: ['--no-sandbox'] });
});
after(async () => {
  await browser?.close();
  server?.close();
});

test('plain ESM in Chromium: init once, then solve and solveInto', async () => {
  const tab = await browser.newPage();
  const errors = [];
  tab.on('pageerror', (error) => errors.push(error.message));
  await tab.goto(`http://127.0.0.1:${server.address().port}/`);
  await tab.waitForFunction(() => window.result !== undefined || document.readyState === 'never', null, { timeout: 30_000 });
  const result = await tab.evaluate(() => window.result);
  assert.deepEqual(errors, []);
  assert.equal(result.beforeInit.isClass, true);
  assert.equal(result.beforeInit.code, 'not-initialized');
  assert.match(result.beforeInit.message, /await init\(\)/);
  // A failed load says where from and why, and init() may be retried.
  assert.equal(result.badInit.isClass, true);
  assert.equal(result.badInit.field, 'init');
  assert.equal(result.badInit.code, 'not-initialized');
  assert.equal(result.badInit.cause, true);
  assert.match(result.badInit.message, /^init: could not load the WebAssembly module from \/missing\.wasm: /);
  // Regression (review of the package, session 17): solve() after a failed init() said only "not loaded yet".
  assert.equal(result.afterBadInit.code, 'not-initialized');
  assert.equal(result.afterBadInit.message, result.badInit.message);
  assert.equal(result.samePromise, true);
  assert.equal(result.isFloat64, true);
  assert.equal(result.poses.length, 16 * 11);
  assert.equal(result.same, true);
  assert.equal(result.summary.samples, 11);
  assert.deepEqual(result.bad.isClass, true);
  assert.equal(result.bad.field, 'samples');
  // The browser computes what Node computes.
  const { solve } = await import('se3-motion');
  assert.deepEqual(result.poses, Array.from(solve(slabProblem({ samples: 11 })).poses));
});

test('bundled by Vite (production build): the .wasm is emitted as an asset and loads', async () => {
  const { build } = await import(pathToFileURL(join(repo, 'node_modules', 'vite', 'dist', 'node', 'index.js')).href);
  const app = join(project, 'vite-app');
  await mkdir(app, { recursive: true });
  await writeFile(join(app, 'index.html'), '<!doctype html><script type="module" src="./main.js"></script>');
  await writeFile(
    join(app, 'main.js'),
    `import { init, solve } from 'se3-motion';
     await init();
     const motion = solve(${JSON.stringify(slabProblem({ samples: 11 }))});
     window.result = { poses: Array.from(motion.poses), method: motion.method };`,
  );
  await build({ root: app, base: './', logLevel: 'silent', build: { outDir: 'dist', target: 'es2022' } });
  const tab = await browser.newPage();
  const errors = [];
  tab.on('pageerror', (error) => errors.push(error.message));
  await tab.goto(`http://127.0.0.1:${server.address().port}/vite-app/dist/index.html`);
  await tab.waitForFunction(() => window.result !== undefined, null, { timeout: 30_000 });
  const result = await tab.evaluate(() => window.result);
  assert.deepEqual(errors, []);
  const { solve } = await import('se3-motion');
  assert.deepEqual(result.poses, Array.from(solve(slabProblem({ samples: 11 })).poses));
});

test('regression: bundled by esbuild without the .wasm, init() says to import it and pass its URL', async () => {
  const esbuild = await import(pathToFileURL(join(repo, 'node_modules', 'esbuild', 'lib', 'main.js')).href);
  const app = join(project, 'esbuild-no-wasm');
  await mkdir(app, { recursive: true });
  await writeFile(join(app, 'index.html'), '<!doctype html><script type="module" src="./out/main.js"></script>');
  await writeFile(
    join(app, 'main.js'),
    `import { init } from 'se3-motion';
     init().then(() => { window.result = 'loaded'; }, (e) => { window.result = { field: e.field, message: e.message }; });`,
  );
  await esbuild.build({ entryPoints: [join(app, 'main.js')], bundle: true, platform: 'browser', format: 'esm', outdir: join(app, 'out'), logLevel: 'silent' });
  const tab = await browser.newPage();
  await tab.goto(`http://127.0.0.1:${server.address().port}/esbuild-no-wasm/index.html`);
  await tab.waitForFunction(() => window.result !== undefined, null, { timeout: 30_000 });
  const result = await tab.evaluate(() => window.result);
  assert.equal(result.field, 'init');
  assert.match(result.message, /^init: could not load the WebAssembly module from .*se3_motion_bg\.wasm: .*import se3-motion\/se3_motion_bg\.wasm as a file and pass its URL to `init\(…\)`$/);
});

test('bundled by esbuild: the .wasm imported as a file and passed to init()', async () => {
  // esbuild, unlike Vite, leaves `new URL(…, import.meta.url)` alone: the README's recipe.
  const esbuild = await import(pathToFileURL(join(repo, 'node_modules', 'esbuild', 'lib', 'main.js')).href);
  const problem = slabProblem({ samples: 11 });
  const app = join(project, 'esbuild-app');
  await mkdir(app, { recursive: true });
  await writeFile(join(app, 'index.html'), '<!doctype html><script type="module" src="./out/main.js"></script>');
  await writeFile(
    join(app, 'main.js'),
    `import { init, solve } from 'se3-motion';
     import wasmUrl from 'se3-motion/se3_motion_bg.wasm';
     await init(new URL(wasmUrl, import.meta.url));
     window.result = { poses: Array.from(solve(${JSON.stringify(problem)}).poses) };`,
  );
  await esbuild.build({
    entryPoints: [join(app, 'main.js')],
    bundle: true,
    platform: 'browser',
    format: 'esm',
    outdir: join(app, 'out'),
    loader: { '.wasm': 'file' },
    logLevel: 'silent',
  });
  const tab = await browser.newPage();
  const errors = [];
  tab.on('pageerror', (error) => errors.push(error.message));
  await tab.goto(`http://127.0.0.1:${server.address().port}/esbuild-app/index.html`);
  await tab.waitForFunction(() => window.result !== undefined, null, { timeout: 30_000 });
  assert.deepEqual(errors, []);
  const { solve } = await import('se3-motion');
  assert.deepEqual((await tab.evaluate(() => window.result)).poses, Array.from(solve(problem).poses));
});
