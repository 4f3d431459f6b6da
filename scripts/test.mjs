// The project's one test command (`npm test`, called by .ci/run):
// sets up a fresh machine, then runs every suite — Rust (native), wasm under Node,
// the packed npm package under node --test, and the demo in headless Chromium.
import { ensureChromium, ensureNodeModules, ensureWasmToolchain, run } from './setup.mjs';

const started = Date.now();
function step(name) {
  console.log(`\n=== ${name} (${((Date.now() - started) / 1000).toFixed(0)} s) ===`);
}

step('set-up');
ensureWasmToolchain();
ensureNodeModules();
ensureChromium();

step('cargo fmt --check');
run('cargo', ['fmt', '--all', '--check']);

step('cargo clippy');
run('cargo', ['clippy', '--all-targets', '--', '-D', 'warnings']);
// The bindings and the wasm test suites exist only for wasm32 (criterion's benches do not build there).
run('cargo', ['clippy', '--target', 'wasm32-unknown-unknown', '--lib', '--tests', '--', '-D', 'warnings']);

step('native Rust tests (cargo test)');
run('cargo', ['test']);

step('wasm and npm package tests');
const { testJs } = await import('./test-js.mjs');
await testJs();

step('demo end-to-end tests (headless Chromium)');
const { testE2e } = await import('./test-e2e.mjs');
await testE2e();

console.log(`\nAll suites passed in ${((Date.now() - started) / 1000).toFixed(0)} s.`);
