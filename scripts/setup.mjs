// Idempotent set-up of a fresh machine: installs only what is missing.
//   node scripts/setup.mjs [wasm] [node] [chromium]   (no argument: all)
// Imported by build, test and demo scripts, so each of them sets up what it needs.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = join(dirname(fileURLToPath(import.meta.url)), '..');

function log(message) {
  console.log(`[setup] ${message}`);
}

/** Runs a command with inherited stdio; throws with the command line on failure. */
export function run(command, args, options = {}) {
  const result = spawnSync(command, args, { stdio: 'inherit', cwd: root, ...options });
  if (result.error) throw new Error(`${command}: ${result.error.message}`);
  if (result.status !== 0) {
    throw new Error(`${command} ${args.join(' ')} exited with status ${result.status ?? result.signal}`);
  }
}

function output(command, args) {
  try {
    return execFileSync(command, args, { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
  } catch {
    return null;
  }
}

/** The exact wasm-bindgen version pinned by Cargo.lock. */
export function lockedWasmBindgenVersion() {
  const lock = readFileSync(join(root, 'Cargo.lock'), 'utf8');
  const match = lock.match(/name = "wasm-bindgen"\nversion = "([^"]+)"/);
  if (!match) throw new Error('Cargo.lock has no wasm-bindgen entry; run `cargo generate-lockfile`');
  return match[1];
}

export function ensureWasmToolchain() {
  const targets = output('rustup', ['target', 'list', '--installed']) ?? '';
  if (!targets.split('\n').includes('wasm32-unknown-unknown')) {
    log('adding the wasm32-unknown-unknown target');
    run('rustup', ['target', 'add', 'wasm32-unknown-unknown']);
  }
  const wanted = lockedWasmBindgenVersion();
  const have = (output('wasm-bindgen', ['--version']) ?? '').trim().split(' ')[1];
  const haveRunner = output('wasm-bindgen-test-runner', ['--version']) !== null;
  if (have !== wanted || !haveRunner) {
    log(`installing wasm-bindgen-cli ${wanted} (found ${have ?? 'none'}); this takes a few minutes`);
    // No --locked: the registry snapshot lacks one of its locked dependencies.
    run('cargo', ['install', 'wasm-bindgen-cli', '--version', `=${wanted}`, '--force']);
  }
}

export function ensureNodeModules() {
  const marker = join(root, 'node_modules', '.package-lock.json');
  const lock = join(root, 'package-lock.json');
  if (!existsSync(marker) || statSync(marker).mtimeMs < statSync(lock).mtimeMs) {
    log('installing npm packages (npm ci)');
    run('npm', ['ci', '--no-audit', '--no-fund']);
  }
}

export const chromiumPath = '/usr/bin/chromium';

export function ensureChromium() {
  if (existsSync(chromiumPath)) return;
  log('installing Debian chromium');
  const sudo = process.getuid && process.getuid() !== 0 ? ['sudo'] : [];
  const apt = (...args) => (sudo.length ? run('sudo', ['apt-get', ...args]) : run('apt-get', args));
  apt('update');
  apt('install', '-y', 'chromium');
  if (!existsSync(chromiumPath)) throw new Error(`apt-get installed chromium but ${chromiumPath} is missing`);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const wanted = new Set(process.argv.slice(2));
  const all = wanted.size === 0;
  if (all || wanted.has('wasm')) ensureWasmToolchain();
  if (all || wanted.has('node')) ensureNodeModules();
  if (all || wanted.has('chromium')) ensureChromium();
  log('ready');
}
