// Node entry (package.json `exports` condition "node"): the wasm is compiled
// synchronously at import, so `import { solve } from 'se3-motion'` is ready to use.
import { readFileSync } from 'node:fs';
import initWasm, { initSync } from './dist/se3_motion.js';
import { markReady, markUnavailable, notReady } from './api.js';
import { loadFailure } from './error.js';

export { Se3MotionError, solve, solveInto } from './api.js';

/** What to do when the .wasm is not next to this file: se3-motion was bundled into another one. */
const BUNDLED =
  '; if se3-motion was bundled, keep it external (esbuild --external:se3-motion) or pass the .wasm (se3-motion/se3_motion_bg.wasm) as a path, URL or bytes to `await init(…)`';

let loaded; // the promise every init() returns once the module is loaded

try {
  initSync({ module: readFileSync(new URL('./dist/se3_motion_bg.wasm', import.meta.url)) });
  markReady();
  loaded = Promise.resolve();
} catch (error) {
  // Bundled, this file no longer sits beside its .wasm (and in a CommonJS bundle
  // import.meta.url is undefined). The import still succeeds: solve() throws this
  // until init(input) has loaded the module from where the user put it.
  markUnavailable(loadFailure("the file beside se3-motion's code", error, BUNDLED));
}

/** A path, or a `file:` URL (string or URL): read here, as the import does. */
function fileOf(input) {
  if (input instanceof URL) return input.protocol === 'file:' ? input : undefined;
  if (typeof input !== 'string') return undefined;
  if (/^file:/i.test(input)) return new URL(input);
  // A URL scheme (http:, data:, …) but not a Windows drive letter (C:\…).
  return /^[a-z][a-z0-9+.-]+:/i.test(input) ? undefined : input;
}

/**
 * Done at import in Node: returns the same resolved promise every time, and
 * `input` is not used. Only if the import could not find the .wasm (se3-motion
 * bundled into another file) does `init(input)` load it: from a path or `file:`
 * URL, any other URL (fetched), a Response, bytes or a WebAssembly.Module.
 */
export function init(input) {
  if (loaded === undefined) {
    if (input === undefined || input === null) {
      loaded = Promise.reject(notReady());
    } else {
      // In the promise, so that a malformed file: URL rejects like any failed load.
      const loading = Promise.resolve().then(() => {
        const file = fileOf(input);
        return file === undefined ? initWasm({ module_or_path: input }) : initSync({ module: readFileSync(file) });
      });
      loaded = loading.then(() => markReady(), (error) => Promise.reject(loadFailure(input, error)));
    }
    // A failed load may be retried.
    loaded.catch(() => {
      loaded = undefined;
    });
  }
  return loaded;
}
