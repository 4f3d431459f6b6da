// The package, loaded once, and a timed call around it. Errors from the package carry `field` (a dotted path
// of the problem format) and a `field: reason` message; anything else is reported as a bug, not hidden.
import { init, solve } from 'se3-motion';

export { solve };

export async function loadSolver() {
  await init();
}

/** Solves and times one problem in the page (performance.now, so the figure is the browser's own). */
export function timedSolve(problem) {
  const start = performance.now();
  const motion = solve(problem);
  return { motion, ms: performance.now() - start };
}

/** Median time per solve over `count` runs of the same problem, for an accurate figure at sub-ms scales. */
export function measure(problem, count = 200) {
  const times = [];
  let deadline = performance.now() + 1500;
  for (let i = 0; i < count && performance.now() < deadline; i++) {
    const start = performance.now();
    solve(problem);
    times.push(performance.now() - start);
  }
  // performance.now() is coarsened (to 0.1 ms without cross-origin isolation): also time the whole batch.
  const batchStart = performance.now();
  const batch = Math.max(10, Math.min(200, times.length));
  for (let i = 0; i < batch; i++) solve(problem);
  const mean = (performance.now() - batchStart) / batch;
  times.sort((a, b) => a - b);
  return { median: times[times.length >> 1], mean, runs: times.length + batch };
}

/** `{ field, message }` of an error thrown by the package. */
export function describeError(error) {
  if (error && typeof error === 'object' && typeof error.message === 'string') {
    const field = error.field ?? error.message.match(/^([\w.[\]]+):\s/)?.[1] ?? '';
    return { field, message: error.message, known: Boolean(error.field) || field !== '' };
  }
  return { field: '', message: String(error), known: false };
}
