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

/** A loaded build: its wasm-bindgen glue, the wasm memory that frame buffers live in, and its compiled module. */
export interface LoadedWasm {
  glue: typeof Glue;
  memory: WebAssembly.Memory;
  /**
   * The compiled module, for the band workers to instantiate: one compilation for every worker,
   * whose code (optimised as it runs hot) they all share.
   */
  module: WebAssembly.Module;
}

/** Each build's .wasm, as a URL the bundler emits it under. */
function wasmUrl(build: WasmBuild): URL {
  return build === 'simd128'
    ? new URL('./pkg-simd128/myomorph_simd128_bg.wasm', import.meta.url)
    : new URL('./pkg-scalar/myomorph_scalar_bg.wasm', import.meta.url);
}

/**
 * Fetches and compiles `build`: streaming, where the host serves it as application/wasm (it
 * compiles while it downloads), else from its bytes once they have all arrived.
 */
async function compileWasm(build: WasmBuild): Promise<WebAssembly.Module> {
  const url = wasmUrl(build);
  const response = await fetch(url);
  if (!response.ok) throw new Error(`could not fetch ${url.pathname}: ${response.status} ${response.statusText}`);
  if (response.headers.get('Content-Type')?.split(';')[0]?.trim() === 'application/wasm') return WebAssembly.compileStreaming(response);
  return WebAssembly.compile(await response.arrayBuffer());
}

/** Starts `build` from `module` when given (compiled by another worker), else fetches and compiles it first. */
export async function loadWasm(build: WasmBuild, module?: WebAssembly.Module): Promise<LoadedWasm> {
  // Two literal imports, so the bundler emits each build as a chunk of its own with its .wasm.
  const glue = build === 'simd128' ? await import('./pkg-simd128/myomorph_simd128.js') : await import('./pkg-scalar/myomorph_scalar.js');
  const compiled = module ?? (await compileWasm(build));
  const exports = await glue.default({ module_or_path: compiled });
  return { glue, memory: exports.memory, module: compiled };
}
