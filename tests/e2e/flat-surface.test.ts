// An uploaded flat surface (a planar OBJ polygon) first shows its face, not its edge: the first
// view of a flat model looks along its thinnest side.

import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { canvasPixels, launch, openApp, openModelBy, pixel, silhouette } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** A 20 cm square in the plane `flat` = 0, as one OBJ polygon: open, so it stays a surface. */
function planarSquare(flat: 'x' | 'y'): string {
  const corners = [
    [-0.1, -0.1],
    [0.1, -0.1],
    [0.1, 0.1],
    [-0.1, 0.1],
  ];
  const vertex = ([a, b]: number[]) => (flat === 'y' ? `v ${a} 0 ${b}` : `v 0 ${a} ${b}`);
  const file = join(mkdtempSync(join(tmpdir(), 'myomorph-flat-')), `flat-${flat}.obj`);
  writeFileSync(file, `${corners.map(vertex).join('\n')}\nf 1 2 3 4\n`);
  return file;
}

describe('a flat uploaded surface', () => {
  for (const flat of ['y', 'x'] as const) {
    it(`lying in the ${flat} = 0 plane is first seen face-on`, async () => {
      const { page, errors } = await openApp(browser, inject('baseUrl'));
      await openModelBy(page, () => page.setInputFiles('#upload', planarSquare(flat)));
      const shown = await canvasPixels(page);
      const square = silhouette(shown, pixel(shown, 1, 1));
      // Edge-on it would be a line a pixel or two high; face-on it is a square of a good part
      // of the view.
      expect(square.count, `pixels of the square (${shown.width}×${shown.height} view)`).toBeGreaterThan(0.05 * shown.width * shown.height);
      expect(square.height, 'the square is seen face-on, not as a line').toBeGreaterThan(0.25 * shown.height);
      expect(errors).toEqual([]);
      await page.context().close();
    });
  }
});
