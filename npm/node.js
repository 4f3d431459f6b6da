// Node entry (package.json `exports` condition "node"): the wasm is compiled
// synchronously at import, so `import { solve } from 'se3-motion'` is ready to use.
import { readFileSync } from 'node:fs';
import { initSync } from './dist/se3_motion.js';
import { markReady } from './api.js';

initSync({ module: readFileSync(new URL('./dist/se3_motion_bg.wasm', import.meta.url)) });
markReady();

export { Se3MotionError, solve, solveInto } from './api.js';

const loaded = Promise.resolve();

/**
 * Already done at import in Node; kept so that the same code runs everywhere.
 * Returns the same resolved promise every time; `input` is not used.
 */
export function init() {
  return loaded;
}
