// Builds the static demo site: www → www/dist (Vite, base './', so any static server can serve the folder).
// The site imports 'se3-motion' from the package's own browser build, so build the package first.
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { root } from './setup.mjs';

export async function buildSite() {
  const { build } = await import('vite');
  await build({ configFile: join(root, 'www', 'vite.config.js'), logLevel: 'warn' });
  console.log(`[build-site] wrote ${join('www', 'dist')}`);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  buildSite().catch((error) => {
    console.error(error.message);
    process.exit(1);
  });
}
