//! The wasm build's global allocator: Talc instead of the Rust target's
//! default dlmalloc, 5.4 KB smaller in the module and as fast in every
//! benchmark case (BENCHMARKS.md, session 17).
//!
//! The module is single-threaded (no `atomics` target feature), which
//! Talc's unsynchronized cell requires. Like dlmalloc it never returns
//! pages to the engine; tests/node/memory.test.mjs holds linear memory flat.

#[global_allocator]
static ALLOCATOR: talc::wasm::WasmDynamicTalc = talc::wasm::new_wasm_dynamic_allocator();
