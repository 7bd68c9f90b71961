// Projects world points onto a drawn frame and back, on the main thread, from the view-projection
// matrix the renderer sends with each frame. The conventions are the core viewer's (`project`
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
  readonly #inverse: Mat4 | null;

  constructor({ matrix, width, height }: FrameView) {
    this.width = width;
    this.height = height;
    this.#matrix = toMat4(matrix);
    this.#inverse = invert(this.#matrix);
  }

  /** Pixel position and depth of a world point; null when it is behind the camera. */
  project(x: number, y: number, z: number): { x: number; y: number; depth: number } | null {
    const [cx, cy, cz, cw] = transform(this.#matrix, x, y, z, 1);
    if (cw <= 0) return null;
    return { x: (cx / cw / 2 + 0.5) * this.width, y: (0.5 - cy / cw / 2) * this.height, depth: cz / cw };
  }

  /** The world point at a pixel position and a depth that `project` gave; null if there is none. */
  unproject(x: number, y: number, depth: number): [number, number, number] | null {
    if (!this.#inverse) return null;
    const [px, py, pz, pw] = transform(this.#inverse, (x / this.width) * 2 - 1, 1 - (y / this.height) * 2, depth, 1);
    return pw === 0 ? null : [px / pw, py / pw, pz / pw];
  }
}

/** `m` (column-major 4×4) times the column vector (x, y, z, w). */
function transform(m: Readonly<Mat4>, x: number, y: number, z: number, w: number): [number, number, number, number] {
  const row = (r: number) => m[r]! * x + m[4 + r]! * y + m[8 + r]! * z + m[12 + r]! * w;
  return [row(0), row(1), row(2), row(3)];
}

/** The inverse of a column-major 4×4 matrix by cofactors; null when it is singular. */
function invert(m: Readonly<Mat4>): Mat4 | null {
  const [a00, a01, a02, a03, a10, a11, a12, a13, a20, a21, a22, a23, a30, a31, a32, a33] = m;
  const b00 = a00 * a11 - a01 * a10;
  const b01 = a00 * a12 - a02 * a10;
  const b02 = a00 * a13 - a03 * a10;
  const b03 = a01 * a12 - a02 * a11;
  const b04 = a01 * a13 - a03 * a11;
  const b05 = a02 * a13 - a03 * a12;
  const b06 = a20 * a31 - a21 * a30;
  const b07 = a20 * a32 - a22 * a30;
  const b08 = a20 * a33 - a23 * a30;
  const b09 = a21 * a32 - a22 * a31;
  const b10 = a21 * a33 - a23 * a31;
  const b11 = a22 * a33 - a23 * a32;
  const det = b00 * b11 - b01 * b10 + b02 * b09 + b03 * b08 - b04 * b07 + b05 * b06;
  if (det === 0 || !Number.isFinite(det)) return null;
  const d = 1 / det;
  return [
    (a11 * b11 - a12 * b10 + a13 * b09) * d,
    (a02 * b10 - a01 * b11 - a03 * b09) * d,
    (a31 * b05 - a32 * b04 + a33 * b03) * d,
    (a22 * b04 - a21 * b05 - a23 * b03) * d,
    (a12 * b08 - a10 * b11 - a13 * b07) * d,
    (a00 * b11 - a02 * b08 + a03 * b07) * d,
    (a32 * b02 - a30 * b05 - a33 * b01) * d,
    (a20 * b05 - a22 * b02 + a23 * b01) * d,
    (a10 * b10 - a11 * b08 + a13 * b06) * d,
    (a01 * b08 - a00 * b10 - a03 * b06) * d,
    (a30 * b04 - a31 * b02 + a33 * b00) * d,
    (a21 * b02 - a20 * b04 - a23 * b00) * d,
    (a11 * b07 - a10 * b09 - a12 * b06) * d,
    (a00 * b09 - a01 * b07 + a02 * b06) * d,
    (a31 * b01 - a30 * b03 - a32 * b00) * d,
    (a20 * b03 - a21 * b01 + a22 * b00) * d,
  ];
}
