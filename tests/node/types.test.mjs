// The shipped index.d.ts type-checks a realistic example (strict), and rejects
// the misuses marked @ts-expect-error in types/example.ts.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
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
