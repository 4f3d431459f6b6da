// Short import and export names for the shipped .wasm, with the wasm-bindgen glue
// rewritten to match. wasm-bindgen names an import `__wbg_<name>_<16 hex digits>` and
// repeats the module name "./se3_motion_bg.js" for each one, so names were about 1 KB
// of the module (session 18). Only the glue sees these names (npm/api.js calls the
// glue's functions), so both are renamed together at build time.
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';

/** Replaces the one occurrence of `from` in `text`; throws naming `what` unless there is exactly one. */
function replaceOnce(text, from, to, what) {
  const at = text.indexOf(from);
  if (at < 0 || text.indexOf(from, at + 1) >= 0) {
    throw new Error(`glue minification: expected exactly one ${what} \`${from}\` in the glue`);
  }
  return text.slice(0, at) + to + text.slice(at + from.length);
}

/**
 * The glue with its references renamed:
 * - `renames.imports`: `[module, name, newModule, newName]` for each import, keyed in
 *   the glue's imports object as `name: function` inside `"module": importN`;
 * - `renames.exports`: `[name, newName]`, read by the glue as `wasm.<name>`.
 * Throws when the glue does not have that layout, so that a wasm-bindgen upgrade that
 * changes it fails the build rather than the package.
 */
export function renameGlue(glue, renames) {
  const exports = new Map(renames.exports);
  let renamed = glue.replace(/\bwasm\.([A-Za-z_$][\w$]*)/g, (_, name) => {
    if (!exports.has(name)) {
      throw new Error(`glue minification: the glue reads \`wasm.${name}\`, which the module does not export`);
    }
    return `wasm.${exports.get(name)}`;
  });
  const modules = new Map();
  for (const [module, name, newModule, newName] of renames.imports) {
    renamed = replaceOnce(renamed, `${name}: function`, `${newName}: function`, 'import key');
    if (modules.has(module) && modules.get(module) !== newModule) {
      throw new Error(`glue minification: the imports of "${module}" went to two modules`);
    }
    modules.set(module, newModule);
  }
  if (new Set(modules.values()).size !== modules.size) {
    throw new Error('glue minification: two import modules became one, which the glue cannot express');
  }
  for (const [module, newModule] of modules) {
    renamed = replaceOnce(renamed, `${JSON.stringify(module)}: import`, `${JSON.stringify(newModule)}: import`, 'import module');
  }
  return renamed;
}

/**
 * Minifies `wasmFile`'s import modules, imports and exports in place with wasm-opt, and
 * renames `glueFile`'s references to them. The target_features section goes too: it is
 * for tools that link the module, and nothing links it after this. Last, the functions
 * are numbered by how often they are called, so that the most called take one-byte
 * indices (592 bytes; -Os does not reorder them).
 */
export function minifyInterface({ wasmOpt, wasmFile, glueFile, features }) {
  const before = WebAssembly.Module.imports(new WebAssembly.Module(readFileSync(wasmFile)));
  const printed = execFileSync(
    wasmOpt,
    [wasmFile, '--minify-imports-and-exports-and-modules', '--strip-target-features', '--reorder-functions', ...features, '-o', wasmFile],
    { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] },
  );
  const mapping = JSON.parse(printed);
  const after = WebAssembly.Module.imports(new WebAssembly.Module(readFileSync(wasmFile)));
  // The printed mapping gives each import's new name; the module gives its new module
  // (every new name is distinct, and --reorder-functions may move the imports).
  const imports = mapping.imports.map(([module, name, newName]) => {
    const moved = after.filter((i) => i.name === newName);
    if (!before.some((i) => i.module === module && i.name === name) || moved.length !== 1) {
      throw new Error(`glue minification: wasm-opt's mapping does not match the module's import ${module}.${name}`);
    }
    return [module, name, moved[0].module, newName];
  });
  writeFileSync(glueFile, renameGlue(readFileSync(glueFile, 'utf8'), { imports, exports: mapping.exports }));
}
