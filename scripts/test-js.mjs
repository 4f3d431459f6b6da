// The wasm and npm package suites:
//   1. tests/wasm_*.rs under Node (cargo test --target wasm32-unknown-unknown, runner
//      wasm-bindgen-test-runner from .cargo/config.toml);
//   2. the package as users get it: `npm pack`, `npm install <tgz>` into a fresh
//      temporary project, then `node --test` on tests/node/*.test.mjs copied there.
//   node scripts/test-js.mjs          (also exported as testJs() for scripts/test.mjs)
import { cpSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { buildPackage, targetDir } from './build.mjs';
import { chromiumPath, ensureChromium, root, run } from './setup.mjs';

/** The native CLI, for the native-vs-wasm comparisons of both suites. */
const cliPath = join(targetDir, 'release', 'se3-motion');

function buildCli() {
  log('cargo build --release --bin se3-motion (for the native-vs-wasm comparisons)');
  run('cargo', ['build', '--release', '--bin', 'se3-motion']);
}

function log(message) {
  console.log(`[test-js] ${message}`);
}

/**
 * Runs the wasm_bindgen_test suites (tests/wasm_*.rs) headless under Node: the
 * issue's `cargo test --target wasm32-unknown-unknown`, with the runner from
 * .cargo/config.toml; the native-only suites compile to nothing there.
 */
export function testWasm() {
  log('cargo test --target wasm32-unknown-unknown');
  run('cargo', ['test', '--target', 'wasm32-unknown-unknown'], {
    env: { ...process.env, SE3_MOTION_CLI: cliPath },
  });
}

/** Packs the package, installs it into a fresh project and runs the node --test suites there. */
export function testPackage() {
  ensureChromium();
  const project = mkdtempSync(join(tmpdir(), 'se3-motion-consumer-'));
  try {
    run('npm', ['pack', '--silent', '--pack-destination', project]);
    const tarball = readdirSync(project).find((name) => name.endsWith('.tgz'));
    if (!tarball) throw new Error('npm pack produced no tarball');
    writeFileSync(
      join(project, 'package.json'),
      `${JSON.stringify({ name: 'se3-motion-consumer', private: true, type: 'module' }, null, 2)}\n`,
    );
    // The package has no dependencies: this needs no network.
    run('npm', ['install', '--no-audit', '--no-fund', '--offline', `./${tarball}`], { cwd: project });
    cpSync(join(root, 'tests', 'node'), join(project, 'test'), { recursive: true });
    const files = readdirSync(join(project, 'test'))
      .filter((name) => name.endsWith('.test.mjs'))
      .sort()
      .map((name) => join('test', name));
    log(`node --test (${files.length} files) in ${project}`);
    run('node', ['--test', '--test-reporter=spec', ...files], {
      cwd: project,
      env: {
        ...process.env,
        SE3_MOTION_REPO: root,
        SE3_MOTION_CLI: cliPath,
        SE3_MOTION_CHROMIUM: chromiumPath,
      },
    });
  } finally {
    rmSync(project, { recursive: true, force: true });
  }
}

export async function testJs() {
  await buildPackage();
  buildCli();
  testWasm();
  testPackage();
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  await testJs();
}
