// Projects world points onto a drawn frame and back, on the main thread, from the view-projection
// matrix and its inverse that the renderer sends with each frame. The conventions are the core viewer's (`project`
// and `unproject` in viewer.rs): pixel y grows downwards, and depth is normalised-device z.

import type { FrameView } from './render-protocol';

/** A column-major 4×4 matrix. */
type Mat4 = [number, number, number, number, number, number, number, number, number, number, number, number, number, number, number, number];

function toMat4(values: ArrayLike<number>): Mat4 {
  return Array.from({ length: 16 }, (_, i) => values[i] ?? NaN) as Mat4;
}

export class Projection {
  readonly width: number;
  readonly height: number;
  readonly #matrix: Mat4;
  readonly #inverse: Mat4;

  constructor({ matrix, inverse, width, height }: Pick<FrameView, 'matrix' | 'inverse' | 'width' | 'height'>) {
    this.width = width;
    this.height = height;
    this.#matrix = toMat4(matrix);
    this.#inverse = toMat4(inverse);
  }

  /** Pixel position and depth of a world point; null when it is behind the camera. */
  project(x: number, y: number, z: number): { x: number; y: number; depth: number } | null {
    const [cx, cy, cz, cw] = transform(this.#matrix, x, y, z, 1);
    if (cw <= 0) return null;
    return { x: (cx / cw / 2 + 0.5) * this.width, y: (0.5 - cy / cw / 2) * this.height, depth: cz / cw };
  }

  /** The world point at a pixel position and a depth that `project` gave; null if there is none. */
  unproject(x: number, y: number, depth: number): [number, number, number] | null {
    const [px, py, pz, pw] = transform(this.#inverse, (x / this.width) * 2 - 1, 1 - (y / this.height) * 2, depth, 1);
    const point: [number, number, number] = [px / pw, py / pw, pz / pw];
    // A singular matrix (a degenerate camera) inverts to non-finite numbers.
    return point.every(Number.isFinite) ? point : null;
  }
}

/** `m` (column-major 4×4) times the column vector (x, y, z, w). */
function transform(m: Readonly<Mat4>, x: number, y: number, z: number, w: number): [number, number, number, number] {
  const row = (r: number) => m[r]! * x + m[4 + r]! * y + m[8 + r]! * z + m[12 + r]! * w;
  return [row(0), row(1), row(2), row(3)];
}
