import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { initSync, Viewer } from './pkg-simd128/myomorph_simd128.js';
import { Projection } from './projection';
import { defaultState, toViewParams, type Camera } from './state';

beforeAll(() => {
  initSync({ module: readFileSync(join(import.meta.dirname, 'pkg-simd128', 'myomorph_simd128_bg.wasm')) });
});

/** A viewer showing the default scene from `cam`, and the main thread's projection of its frame. */
function viewerAndProjection(cam: Camera, width: number, height: number): { viewer: Viewer; projection: Projection } {
  const viewer = new Viewer(width, height);
  viewer.setParams(toViewParams({ ...defaultState(), cam }, cam, []));
  const both = viewer.viewProjection();
  return { viewer, projection: new Projection({ matrix: both.slice(0, 16), inverse: both.slice(16), width, height }) };
}

const POINTS: [number, number, number][] = [
  [0, 0, 0],
  [0.05, 0.1, 0.2],
  [-0.07, 0.02, -0.03],
  [0.3, -0.2, 0.1],
];

describe('projection on the main thread', () => {
  it('puts world points where the wasm viewer projects them', () => {
    const { viewer, projection } = viewerAndProjection([30, -20, 0.4, 0.01, 0, 0], 640, 400);
    for (const [x, y, z] of POINTS) {
      const wasm = viewer.project(x, y, z);
      const ours = projection.project(x, y, z)!;
      expect(ours, `point ${x}, ${y}, ${z}`).not.toBeNull();
      expect(Math.abs(ours.x - wasm[0]!), `x of ${x}, ${y}, ${z}: ${ours.x} vs ${wasm[0]}`).toBeLessThan(1e-3);
      expect(Math.abs(ours.y - wasm[1]!), `y of ${x}, ${y}, ${z}: ${ours.y} vs ${wasm[1]}`).toBeLessThan(1e-3);
      expect(Math.abs(ours.depth - wasm[2]!), `depth of ${x}, ${y}, ${z}`).toBeLessThan(1e-5);
    }
    viewer.free();
  });

  it('unprojects a pixel and depth back to the world point, as the wasm viewer does', () => {
    const { viewer, projection } = viewerAndProjection([-60, 15, 0.3, 0, 0.02, 0], 300, 500);
    for (const [x, y, z] of POINTS) {
      const p = projection.project(x, y, z)!;
      const back = projection.unproject(p.x, p.y, p.depth)!;
      const wasm = viewer.unproject(p.x, p.y, p.depth);
      back.forEach((v, i) => {
        expect(Math.abs(v - [x, y, z][i]!), `axis ${i} of ${x}, ${y}, ${z}: ${v}`).toBeLessThan(1e-6);
        expect(Math.abs(v - wasm[i]!), `axis ${i} against wasm: ${v} vs ${wasm[i]}`).toBeLessThan(1e-4);
      });
    }
    viewer.free();
  });

  it('sees nothing behind the camera', () => {
    const { viewer, projection } = viewerAndProjection([0, 0, 0.2, 0, 0, 0], 200, 200);
    expect(projection.project(0, 0, 1), 'a point behind the eye at z = 0.2').toBeNull();
    expect(viewer.project(0, 0, 1)).toHaveLength(0);
    viewer.free();
  });
});
