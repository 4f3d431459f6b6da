// End-to-end tests of the demo: headless Debian Chromium (playwright-core, no browser download) against the
// built www/dist served on a free localhost port. Screenshots go to test-results/ (git-ignored).
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromiumPath, ensureChromium, ensureNodeModules, root } from './setup.mjs';
import { serveStatic } from './static-server.mjs';
import { buildSite } from './build-site.mjs';

/** Builds the site, serves it and runs tests/e2e; `args` go to `node --test` (e.g. --test-name-pattern=...). */
export async function testE2e({ args = [] } = {}) {
  ensureNodeModules();
  ensureChromium();
  const dist = join(root, 'www', 'dist');
  // Test the site as built from the current sources: build the package if it is missing, then the site.
  const { packageBrowserEntry } = await import('../www/vite.config.js');
  let built = true;
  try {
    packageBrowserEntry();
  } catch {
    built = false;
  }
  if (!built) {
    const { buildPackage } = await import('./build.mjs');
    await buildPackage();
  }
  await buildSite();
  if (!existsSync(join(dist, 'index.html'))) throw new Error('the site build wrote no www/dist/index.html');
  const results = join(root, 'test-results');
  mkdirSync(results, { recursive: true });
  const { server, url } = await serveStatic(dist);
  try {
    const files = readdirSync(join(root, 'tests', 'e2e'))
      .filter((f) => f.endsWith('.test.mjs'))
      .map((f) => join('tests', 'e2e', f));
    // Asynchronous child: this process keeps serving the site while the tests run.
    const status = await new Promise((resolve, reject) => {
      const child = spawn(process.execPath, ['--test', '--test-concurrency=1', ...args, ...files], {
        cwd: root,
        stdio: 'inherit',
        env: { ...process.env, E2E_BASE_URL: url, E2E_RESULTS: results, E2E_CHROMIUM: chromiumPath },
      });
      child.on('error', reject);
      child.on('exit', (code, signal) => resolve(code ?? signal));
    });
    if (status !== 0) throw new Error(`e2e tests failed (status ${status}); screenshots in test-results/`);
    console.log('[test-e2e] passed; screenshots in test-results/');
  } finally {
    server.close();
  }
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  testE2e({ args: process.argv.slice(2) }).catch((error) => {
    console.error(error.message);
    process.exit(1);
  });
}
