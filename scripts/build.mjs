// Builds the npm package (npm/dist: wasm-bindgen `--target web` glue + optimized .wasm),
// then the demo site when its build script exists.
//   node scripts/build.mjs [--force]      (npm run build)
// From a fresh machine: installs the wasm32 target, wasm-bindgen-cli at Cargo.lock's
// version and the npm packages (wasm-opt comes from `binaryen`) when they are missing.
import { existsSync, mkdirSync, readdirSync, rmSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ensureNodeModules, ensureWasmToolchain, root, run } from './setup.mjs';

export const distDir = join(root, 'npm', 'dist');
/** Cargo's target directory (CARGO_TARGET_DIR when set). */
export const targetDir = process.env.CARGO_TARGET_DIR ? resolve(process.env.CARGO_TARGET_DIR) : join(root, 'target');
export const wasmFile = join(distDir, 'se3_motion_bg.wasm');
export const glueFile = join(distDir, 'se3_motion.js');
/** The issue's size target for the shipped .wasm, 200 KB as bytes (a warning when missed). */
export const targetWasmBytes = 200_000;
/** Hard ceiling: the build fails above it (the tests check it too). */
export const maxWasmBytes = 300 * 1024;

// wasm-opt must accept what rustc's wasm32 target emits by default
// (`rustc --print cfg --target wasm32-unknown-unknown`).
const wasmFeatures = [
  '--enable-bulk-memory',
  '--enable-mutable-globals',
  '--enable-nontrapping-float-to-int',
  '--enable-sign-ext',
  '--enable-reference-types',
  '--enable-multivalue',
  '--enable-simd', // the +simd128 build below
];

function log(message) {
  console.log(`[build] ${message}`);
}

function newestMtime(path) {
  if (!existsSync(path)) return 0;
  const stat = statSync(path);
  if (!stat.isDirectory()) return stat.mtimeMs;
  let newest = stat.mtimeMs;
  for (const entry of readdirSync(path)) newest = Math.max(newest, newestMtime(join(path, entry)));
  return newest;
}

/** True when npm/dist is newer than every input of the wasm build. */
function upToDate() {
  if (!existsSync(wasmFile) || !existsSync(glueFile)) return false;
  const inputs = ['src', 'Cargo.toml', 'Cargo.lock', 'scripts/build.mjs'].map((p) => newestMtime(join(root, p)));
  const built = Math.min(statSync(wasmFile).mtimeMs, statSync(glueFile).mtimeMs);
  return built > Math.max(...inputs);
}

/**
 * Builds npm/dist: cargo (release, wasm32) → wasm-bindgen --target web → wasm-opt -Os.
 * Skips the work when npm/dist is newer than src/**, Cargo.toml, Cargo.lock and this script.
 */
export async function buildPackage({ force = false } = {}) {
  ensureWasmToolchain();
  ensureNodeModules();
  if (!force && upToDate()) {
    log('npm/dist is up to date');
    return;
  }
  // Wasm SIMD (128-bit vectors: Chrome 91, Firefox 89, Safari 16.4, Node 16.4), and
  // LLVM's inlining threshold at 95 instead of -O3's 225: 4.6 KB smaller at 100, and
  // 0.5 KB more at 95 (session 12, for the moving frame of the relaxation); the same
  // speed in in-process A/Bs of all three methods (inlining keeps the arithmetic, so
  // the results are bit for bit the same). For this one invocation only, so that
  // native builds and the wasm tests keep their flags (CARGO_ENCODED_RUSTFLAGS,
  // \x1f-separated, replaces RUSTFLAGS, which stays unset here).
  const rustflags = ['-Ctarget-feature=+simd128', '-Cllvm-args=-inline-threshold=95'];
  log(`cargo build --release --lib --target wasm32-unknown-unknown (${rustflags.join(' ')})`);
  run('cargo', ['build', '--release', '--lib', '--target', 'wasm32-unknown-unknown'], {
    env: { ...process.env, CARGO_ENCODED_RUSTFLAGS: rustflags.join('\x1f') },
  });
  const raw = join(targetDir, 'wasm32-unknown-unknown', 'release', 'se3_motion.wasm');
  rmSync(distDir, { recursive: true, force: true });
  mkdirSync(distDir, { recursive: true });
  log('wasm-bindgen --target web');
  run('wasm-bindgen', [raw, '--target', 'web', '--out-dir', distDir, '--out-name', 'se3_motion', '--no-typescript']);
  // -Os: 1.4 KB smaller than -O3 at the same speed (within 1% for the projection and the
  // closed form, 2.5% slower for a 101-sample relaxation; tested with scripts/bench.mjs cases),
  // which keeps the .wasm within 200,000 bytes. -Oz is no smaller here.
  log('wasm-opt -Os --converge');
  const wasmOpt = join(root, 'node_modules', '.bin', 'wasm-opt');
  // Rust's wasm32 layout leaves low memory unused and a fresh instance's memory is zeroed.
  // --converge: -Os again until nothing changes (88 bytes, the same speed, a few seconds).
  const flags = ['-Os', '--converge', '--low-memory-unused', '--zero-filled-memory', '--strip-debug', '--strip-producers'];
  run(wasmOpt, [wasmFile, ...flags, ...wasmFeatures, '-o', wasmFile]);
  const size = statSync(wasmFile).size;
  log(`se3_motion_bg.wasm: ${size} bytes (${(size / 1024).toFixed(1)} KiB)`);
  if (size > targetWasmBytes) {
    log(`WARNING: over the ${targetWasmBytes}-byte target (look for what links core::fmt float printing or serde error formatting)`);
  }
  if (size > maxWasmBytes) {
    throw new Error(`se3_motion_bg.wasm is ${size} bytes, over the ${maxWasmBytes}-byte ceiling`);
  }
}

/** `npm run build`: the package, then the demo site if the demo's build script exists. */
export async function build({ force = false } = {}) {
  await buildPackage({ force });
  const site = join(root, 'scripts', 'build-site.mjs');
  if (existsSync(site)) await (await import('./build-site.mjs')).buildSite();
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  await build({ force: process.argv.includes('--force') });
}
