// The wasm package and the native CLI (target/release/se3-motion) give the same
// motion to 1e-12 on the paper's cases: the bindings add nothing and lose nothing.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { solve } from 'se3-motion';
import { arrayFields, cli, exampleProblems, paperProblems } from './helpers.mjs';

const dir = mkdtempSync(join(tmpdir(), 'se3-motion-native-'));
after(() => rmSync(dir, { recursive: true, force: true }));

function native(problem) {
  const file = join(dir, 'problem.json');
  writeFileSync(file, JSON.stringify(problem));
  const result = spawnSync(cli, [file], { encoding: 'utf8', maxBuffer: 1 << 28 });
  assert.equal(result.status, 0, `CLI failed: ${result.stderr}`);
  return JSON.parse(result.stdout);
}

function close(a, b) {
  return Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(a));
}

test('the native CLI is built', () => assert.ok(existsSync(cli), cli));

for (const [name, problem] of [...paperProblems(), ...exampleProblems()]) {
  test(`wasm equals native to 1e-12: ${name}`, () => {
    const wasm = solve(problem);
    const expected = native(problem);
    for (const key of ['kind', 'method', 'iterations', 'mesh', 'branch']) assert.equal(wasm[key], expected[key], key);
    for (const key of ['energy', 'residual', 'singularityMargin']) {
      if (expected[key] === undefined || expected[key] === null) {
        assert.equal(wasm[key], undefined, key);
      } else {
        assert.ok(close(wasm[key], expected[key]), `${key}: wasm ${wasm[key]}, native ${expected[key]}`);
      }
    }
    let worst = 0;
    for (const field of arrayFields) {
      assert.equal(wasm[field].length, expected[field].length, `${field} length`);
      for (let i = 0; i < wasm[field].length; i++) {
        const a = wasm[field][i];
        const b = expected[field][i];
        worst = Math.max(worst, Math.abs(a - b) / Math.max(1, Math.abs(b)));
        assert.ok(close(b, a), `${field}[${i}]: wasm ${a}, native ${b}`);
      }
    }
    // Bitwise equality is not required (libm differs between targets), 1e-12 is.
    assert.ok(worst <= 1e-12);
  });
}
