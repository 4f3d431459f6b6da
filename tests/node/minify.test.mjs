// The build's renaming of the module's imports and exports (scripts/minify.mjs), and
// what the shipped module holds of the machine that built it.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { pathToFileURL } from 'node:url';
import { repo } from './helpers.mjs';

const { renameGlue } = await import(pathToFileURL(join(repo, 'scripts', 'minify.mjs')).href);
const installed = dirname(createRequire(import.meta.url).resolve('se3-motion/package.json'));

// The glue's layout as wasm-bindgen writes it, reduced.
const glue = `
export function solveTape(tape) {
    const ptr0 = passArrayF64ToWasm0(tape, wasm.__wbindgen_malloc);
    return wasm.solveTape(ptr0, wasm.memory.buffer);
}
function __wbg_get_imports() {
    const import0 = {
        __wbg_error_b6f8ea2ad78938dc: function(arg0, arg1) { console.error(arg0, arg1); },
        __wbg_toString_7bb9a2f0f0470751: function(arg0) { return arg0.toString(); },
    };
    return { __proto__: null, "./se3_motion_bg.js": import0 };
}
`;
const renames = {
  imports: [
    ['./se3_motion_bg.js', '__wbg_error_b6f8ea2ad78938dc', 'a', 'b'],
    ['./se3_motion_bg.js', '__wbg_toString_7bb9a2f0f0470751', 'a', 'a'],
  ],
  exports: [['__wbindgen_malloc', 'c'], ['solveTape', 'd'], ['memory', 'e']],
};

test('the glue is renamed with the module: import keys, import modules and export reads', () => {
  const renamed = renameGlue(glue, renames);
  assert.match(renamed, /wasm\.c\);\n {4}return wasm\.d\(ptr0, wasm\.e\.buffer\)/);
  assert.match(renamed, / {8}b: function\(arg0, arg1\) \{ console\.error/);
  assert.match(renamed, / {8}a: function\(arg0\) \{ return arg0\.toString/);
  assert.match(renamed, /"a": import0/);
  // The glue's own exports keep their names: only what it reads from the module changes.
  assert.match(renamed, /export function solveTape\(tape\)/);
  assert.doesNotMatch(renamed, /__wbg_[a-z_]+_[0-9a-f]{16}|"\.\/se3_motion_bg\.js"|wasm\.__/);
});

test('a glue layout the renaming does not know fails the build instead of the package', () => {
  assert.throws(() => renameGlue(glue.replace('wasm.memory', 'wasm.table'), renames), /reads `wasm\.table`/);
  assert.throws(() => renameGlue(glue.replace('__wbg_error_b6f8ea2ad78938dc: function', '__wbg_error_b6f8ea2ad78938dc(arg0, arg1)'), renames), /import key/);
  assert.throws(() => renameGlue(glue.replace('"./se3_motion_bg.js": import0', "'./se3_motion_bg.js': import0"), renames), /import module/);
  const split = { ...renames, imports: [renames.imports[0], ['./se3_motion_bg.js', '__wbg_toString_7bb9a2f0f0470751', 'b', 'a']] };
  assert.throws(() => renameGlue(glue, split), /went to two modules/);
});

test('the shipped module is minified as the glue expects, and holds no build-machine path', async () => {
  const bytes = readFileSync(join(installed, 'npm/dist/se3_motion_bg.wasm'));
  const module = new WebAssembly.Module(bytes);
  for (const { module: from, name } of WebAssembly.Module.imports(module)) {
    assert.ok(from.length <= 2 && name.length <= 2, `import ${from}.${name}`);
  }
  for (const { name } of WebAssembly.Module.exports(module)) assert.ok(name.length <= 2, `export ${name}`);
  const text = bytes.toString('latin1');
  // Panic locations name dependencies as `nalgebra-0.33.3/src/…`, not by the builder's cargo registry.
  assert.ok(text.includes('nalgebra-0.'), 'a dependency\'s panic location is kept');
  assert.doesNotMatch(text, /registry[/\\]src|\/root\/|\/home\/|[A-Z]:\\/);
});
