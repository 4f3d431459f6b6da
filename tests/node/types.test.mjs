// The shipped index.d.ts type-checks a realistic example (strict), and rejects
// the misuses marked @ts-expect-error in types/example.ts.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { repo } from './helpers.mjs';

const tsc = join(repo, 'node_modules', '.bin', 'tsc');
const types = fileURLToPath(new URL('types/', import.meta.url));

test('tsc --noEmit accepts the example and every @ts-expect-error is an error', () => {
  assert.ok(existsSync(tsc), `${tsc} (npm ci installs typescript)`);
  const result = spawnSync(tsc, ['--project', join(types, 'tsconfig.json')], { encoding: 'utf8' });
  assert.equal(result.status, 0, `${result.stdout}${result.stderr}`);
});

test('the types check without the DOM library or Node types (lib es2022 only)', () => {
  const result = spawnSync(tsc, ['--project', join(types, 'tsconfig.node-only.json')], { encoding: 'utf8' });
  assert.equal(result.status, 0, `${result.stdout}${result.stderr}`);
});

// TypeScript before 5.7 has no generic typed arrays: package.json sends it, by the `types@<5.7`
// condition (and typesVersions), to the same declarations with Float64Array<ArrayBuffer> spelled
// Float64Array. The example must check there too.
const tsc56 = join(repo, 'node_modules', 'typescript-5.6', 'bin', 'tsc');

test('TypeScript 5.6 checks the example against the types@<5.7 declarations', () => {
  assert.ok(existsSync(tsc56), `${tsc56} (npm ci installs typescript-5.6)`);
  for (const project of ['tsconfig.json', 'tsconfig.node-only.json']) {
    const result = spawnSync(process.execPath, [tsc56, '--project', join(types, project)], { encoding: 'utf8' });
    assert.equal(result.status, 0, `${project}: ${result.stdout}${result.stderr}`);
  }
});

// Regression (review of the package, session 17): typesVersions mapped every subpath to the main
// declarations, so under moduleResolution "node" (which reads typesVersions, not exports) the .wasm
// subpath had "no default export". Now it maps the main entry and the .wasm subpath only.
test('regression: TypeScript 5.6 with moduleResolution node resolves the .wasm subpath to its own declarations', () => {
  const result = spawnSync(process.execPath, [tsc56, '--project', join(types, 'tsconfig.node10.json'), '--traceResolution'], { encoding: 'utf8' });
  assert.equal(result.status, 0, result.stdout.split('\n').filter((l) => l.includes('error')).join('\n'));
  assert.match(result.stdout, /'se3-motion' was successfully resolved to '[^']*npm\/dist\/index-ts5\.6\.d\.ts'/);
  assert.match(result.stdout, /'se3-motion\/se3_motion_bg\.wasm' was successfully resolved to '[^']*npm\/wasm\.d\.ts'/);
});

test('the types@<5.7 declarations are index.d.ts with its generic typed arrays spelled plainly', () => {
  const installed = dirname(fileURLToPath(import.meta.resolve('se3-motion/package.json')));
  const modern = readFileSync(join(installed, 'npm', 'index.d.ts'), 'utf8');
  const legacy = readFileSync(join(installed, 'npm', 'dist', 'index-ts5.6.d.ts'), 'utf8');
  assert.ok(modern.includes('Float64Array<ArrayBuffer>'));
  assert.ok(!legacy.includes('Float64Array<'));
  assert.equal(legacy.slice(legacy.indexOf('\n') + 1), modern.replaceAll('Float64Array<ArrayBuffer>', 'Float64Array'));
});
