import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

/**
 * The size in bytes of each function body in a wasm module's code section, in order. A browser
 * compiles a function whole when it is first called and optimises it whole once it runs hot, so
 * one huge function holds up the first frames with code they do not run.
 */
function functionSizes(bytes: Uint8Array): number[] {
  let at = 8; // the magic number and the version
  const leb = (): number => {
    let value = 0;
    let shift = 0;
    for (;;) {
      const byte = bytes[at++] ?? 0;
      value += (byte & 0x7f) * 2 ** shift;
      shift += 7;
      if (byte < 0x80) return value;
    }
  };
  while (at < bytes.length) {
    const id = bytes[at++] ?? 0;
    const size = leb();
    const end = at + size;
    if (id === 10) {
      const count = leb();
      const sizes: number[] = [];
      for (let i = 0; i < count; i++) {
        const body = leb();
        sizes.push(body);
        at += body;
      }
      return sizes;
    }
    at = end;
  }
  return [];
}

/** The most a shipped function may be; the largest, the renderer's frame loop, is about 60 kB. */
const MAX_FUNCTION_BYTES = 100_000;

describe('the built wasm packages', () => {
  for (const flavour of ['simd128', 'scalar']) {
    it(`keep every function of the ${flavour} build under ${MAX_FUNCTION_BYTES / 1000} kB, the triangle loops out of line`, () => {
      const sizes = functionSizes(readFileSync(join(import.meta.dirname, `pkg-${flavour}`, `myomorph_${flavour}_bg.wasm`)));
      // Hundreds of functions: the code section was found and read whole.
      expect(sizes.length).toBeGreaterThan(300);
      expect(Math.max(...sizes)).toBeLessThan(MAX_FUNCTION_BYTES);
    });
  }

  it('reads the size of each function body of a module', () => {
    // A module of two functions, () -> () with bodies of 2 and 4 bytes.
    const module = Uint8Array.from([
      0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, // magic, version
      0x01, 0x04, 0x01, 0x60, 0x00, 0x00, // type section: one type, () -> ()
      0x03, 0x03, 0x02, 0x00, 0x00, // function section: two functions of type 0
      0x0a, 0x09, 0x02, 0x02, 0x00, 0x0b, 0x04, 0x00, 0x01, 0x01, 0x0b, // code: [end], [nop nop end]
    ]);
    expect(functionSizes(module)).toEqual([2, 4]);
    expect(functionSizes(module.subarray(0, 19))).toEqual([]);
  });
});
