// Vite config for the demo. `base: './'` makes www/dist work from any static server and any sub-path.
// 'se3-motion' resolves to the package's own browser entry (the build of scripts/build.mjs), read from the
// root package.json's conditional `exports`, so the demo runs exactly the code users install.
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, '..');

/** Follows a conditional-exports target with the browser's conditions, as a bundler would. */
function pick(target, conditions) {
  if (typeof target === 'string') return target;
  if (Array.isArray(target)) {
    for (const t of target) {
      const found = pick(t, conditions);
      if (found) return found;
    }
    return null;
  }
  if (target && typeof target === 'object') {
    for (const [key, value] of Object.entries(target)) {
      if (conditions.includes(key)) {
        const found = pick(value, conditions);
        if (found) return found;
      }
    }
  }
  return null;
}

export function packageBrowserEntry() {
  const manifest = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
  const dot = manifest.exports && (typeof manifest.exports === 'string' ? manifest.exports : manifest.exports['.'] ?? manifest.exports);
  const relative =
    pick(dot, ['browser', 'import', 'module', 'default']) ?? manifest.browser ?? manifest.module ?? manifest.main;
  if (!relative) throw new Error('se3-motion: the root package.json has no browser entry in "exports"');
  const entry = resolve(root, relative);
  if (!existsSync(entry)) {
    throw new Error(`se3-motion: ${relative} is missing; build the package first with \`npm run build\``);
  }
  return entry;
}

export default defineConfig({
  root: here,
  base: './',
  resolve: { alias: { 'se3-motion': packageBrowserEntry() } },
  server: { host: '127.0.0.1', port: 5173, strictPort: true, fs: { allow: [root] } },
  preview: { host: '127.0.0.1', port: 5173, strictPort: true },
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    chunkSizeWarningLimit: 1500,
  },
});
