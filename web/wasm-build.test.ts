import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import binaryen from 'binaryen';
import { describe, expect, it } from 'vitest';
import { chooseWasmBuild, SIMD_PROBE } from './wasm-build';

/** A built package's module; binaryen reads it with the features its target_features section declares. */
function builtWasm(build: 'simd128' | 'scalar'): Uint8Array {
  return new Uint8Array(readFileSync(join(import.meta.dirname, `pkg-${build}`, `myomorph_${build}_bg.wasm`)));
}

/** The names a package's module exports: the shipped ones from web/, the test builds from tests/. */
function exportedNames(folder: string, build: 'simd128' | 'scalar'): string[] {
  const module = binaryen.readBinary(new Uint8Array(readFileSync(join(folder, `pkg-${build}`, `myomorph_${build}_bg.wasm`))));
  const names = Array.from({ length: module.getNumExports() }, (_, i) => binaryen.getExportInfo(module.getExportByIndex(i)).name);
  module.dispose();
  return names;
}

describe('choosing the wasm build', () => {
  it('chooses simd128 where the engine validates the SIMD probe, scalar where it does not', () => {
    expect(chooseWasmBuild(() => true)).toBe('simd128');
    expect(chooseWasmBuild(() => false)).toBe('scalar');
  });

  it('asks the engine about the probe alone', () => {
    const asked: BufferSource[] = [];
    chooseWasmBuild((bytes) => asked.push(bytes) > 0);
    expect(asked).toEqual([SIMD_PROBE]);
  });

  it('has a probe that is a valid module using v128 instructions', () => {
    // Node's V8 has wasm SIMD, so the probe must pass here; its instructions are SIMD ones, which
    // an engine without wasm SIMD rejects.
    expect(WebAssembly.validate(SIMD_PROBE)).toBe(true);
    expect(chooseWasmBuild()).toBe('simd128');
    const probe = binaryen.readBinary(SIMD_PROBE);
    const text = probe.emitText();
    probe.dispose();
    expect(text).toContain('i8x16.splat');
    expect(text).toContain('i8x16.popcnt');
  });
});

describe('the built wasm packages', () => {
  it('compiles the simd128 build with wasm SIMD', () => {
    const module = binaryen.readBinary(builtWasm('simd128'));
    const features = module.getFeatures();
    module.dispose();
    expect(features & binaryen.Features.SIMD128, 'SIMD in the target_features section').not.toBe(0);
  });

  it('keeps every SIMD instruction out of the scalar build, so engines without wasm SIMD compile it', () => {
    const module = binaryen.readBinary(builtWasm('scalar'));
    const declared = module.getFeatures();
    module.setFeatures(binaryen.Features.All & ~binaryen.Features.SIMD128);
    const valid = module.validate();
    module.dispose();
    expect(declared & binaryen.Features.SIMD128, 'SIMD in the target_features section').toBe(0);
    expect(valid, 'the scalar build validates with SIMD disabled').toBe(1);
  });

  it('leaves the benchmark and reference scenes out of the shipped builds, and in the test builds', () => {
    const scene = (name: string) => /^(benchscene|referencescene)_/.test(name);
    for (const build of ['simd128', 'scalar'] as const) {
      const shipped = exportedNames(import.meta.dirname, build);
      const tests = exportedNames(join(import.meta.dirname, '..', 'tests'), build);
      expect(shipped.filter(scene), `${build}: scene exports shipped`).toEqual([]);
      expect(tests.filter(scene).length, `${build}: scene exports of the test build`).toBeGreaterThan(4);
      expect(shipped.filter((name) => !scene(name)).every((name) => tests.includes(name)), `${build}: the test build has the shipped exports`).toBe(true);
    }
  });
});
