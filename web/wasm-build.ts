// Which of the two wasm builds runs here, and loading it. The simd128 build (wasm SIMD, four
// lanes at a time) is for browsers that can compile it; the scalar build computes the same pixels
// without SIMD, for those that cannot (Safari before 16.4, for one). The page chooses once and
// tells the render worker, so the page knows which build runs and a test can force the fallback
// from the page alone (init scripts do not reach workers). Each build is its own chunk, so a
// browser downloads only the one it runs.

// Both builds' glue is generated from the same crate with the same interface, so the simd128
// build's types stand for either.
import type * as Glue from './pkg-simd128/myomorph_simd128.js';

export type WasmBuild = 'simd128' | 'scalar';

/**
 * The smallest module that uses a v128 instruction (wasm-feature-detect's SIMD probe): one
 * function returning `i8x16.popcnt(i8x16.splat(i32.const 0))`. Only an engine with wasm SIMD
 * finds it valid.
 */
export const SIMD_PROBE = new Uint8Array([
  0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11,
]);

/** The build this engine can run; `validate` is WebAssembly.validate, replaceable in tests. */
export function chooseWasmBuild(validate: (bytes: BufferSource) => boolean = (bytes) => WebAssembly.validate(bytes)): WasmBuild {
  return validate(SIMD_PROBE) ? 'simd128' : 'scalar';
}

/** A loaded build: its wasm-bindgen glue, and the wasm memory that frame buffers live in. */
export interface LoadedWasm {
  glue: typeof Glue;
  memory: WebAssembly.Memory;
}

/** Fetches, compiles and starts `build` (streaming compilation), and returns its glue. */
export async function loadWasm(build: WasmBuild): Promise<LoadedWasm> {
  // Two literal imports, so the bundler emits each build as a chunk of its own with its .wasm.
  const glue = build === 'simd128' ? await import('./pkg-simd128/myomorph_simd128.js') : await import('./pkg-scalar/myomorph_scalar.js');
  const exports = await glue.default();
  return { glue, memory: exports.memory };
}
