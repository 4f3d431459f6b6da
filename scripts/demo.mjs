// `npm run demo`: from a fresh machine, set up, build the package and the site, and serve www/dist on
// http://127.0.0.1:5173/ (strict port: fails rather than moving to another one).
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { ensureNodeModules, ensureWasmToolchain, root } from './setup.mjs';
import { buildSite } from './build-site.mjs';
import { serveStatic } from './static-server.mjs';

const HOST = '127.0.0.1';
const PORT = 5173;

ensureWasmToolchain();
ensureNodeModules();
if (existsSync(join(root, 'scripts', 'build.mjs'))) {
  const build = await import('./build.mjs');
  if (typeof build.buildPackage === 'function') await build.buildPackage();
}
await buildSite();

try {
  const { url } = await serveStatic(join(root, 'www', 'dist'), { host: HOST, port: PORT });
  console.log(`\n  se3-motion demo: ${url}\n  (serving www/dist; Ctrl-C to stop)\n`);
} catch (error) {
  console.error(error.code === 'EADDRINUSE' ? `port ${PORT} on ${HOST} is in use; stop whatever holds it and retry` : error.message);
  process.exit(1);
}
