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
const project = join(fileURLToPath(new URL('.', import.meta.url)), 'types', 'tsconfig.json');

test('tsc --noEmit accepts the example and every @ts-expect-error is an error', () => {
  assert.ok(existsSync(tsc), `${tsc} (npm ci installs typescript)`);
  const result = spawnSync(tsc, ['--project', project], { encoding: 'utf8' });
  assert.equal(result.status, 0, `${result.stdout}${result.stderr}`);
});
