//! WebAssembly bindings (wasm32 only): thin wrappers over the core.
