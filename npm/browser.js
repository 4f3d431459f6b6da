// Browser entry (plain ESM or a bundler such as Vite): `await init()` once, then solve().
import initWasm from './dist/se3_motion.js';
import { markReady, markUnavailable } from './api.js';
import { loadFailure } from './error.js';

export { Se3MotionError, solve, solveInto } from './api.js';

let loading;

/** What to do when the default URL (next to this file) fails: a bundler did not emit the .wasm. */
const NOT_EMITTED =
  "; if a bundler (esbuild, for one) did not emit the .wasm that `new URL('./dist/se3_motion_bg.wasm', import.meta.url)` names, import se3-motion/se3_motion_bg.wasm as a file and pass its URL to `init(…)`";

/**
 * Loads the WebAssembly module; idempotent (later calls return the same promise).
 * `input` optionally overrides where the .wasm comes from: a URL, a Response,
 * bytes or a WebAssembly.Module. By default it is fetched next to this file.
 * A failed load rejects with a Se3MotionError on field `init` (the browser's
 * error is its `cause`: e.g. a CompileError when a server answers the .wasm
 * URL with an HTML page), and may be retried; until then solve() throws that error.
 */
export function init(input) {
  if (loading === undefined) {
    const source = input ?? new URL('./dist/se3_motion_bg.wasm', import.meta.url);
    loading = initWasm({ module_or_path: source }).then(
      () => markReady(),
      (error) => {
        loading = undefined;
        // solve() then says why the module is missing, until a retry loads it.
        const failure = loadFailure(source, error, input === undefined ? NOT_EMITTED : '');
        markUnavailable(failure);
        throw failure;
      },
    );
  }
  return loading;
}
