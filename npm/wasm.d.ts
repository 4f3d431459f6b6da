// `se3-motion/se3_motion_bg.wasm`: the module's file, for a bundler whose file
// loader turns the import into the URL it emits (esbuild --loader:.wasm=file),
// to hand to `init(new URL(wasmUrl, import.meta.url))`.
declare const wasmUrl: string;
export default wasmUrl;
