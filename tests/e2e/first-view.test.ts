// The first thing a student sees: the default fusiform muscle, and the contraction slider.

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser } from 'playwright-core';
import { canvasPixels, launch, openApp, redrawAfter, pixel, sameColour, silhouette, type Pixels } from './browser';

// The default view: camera 0.22 m from the origin (framing the relaxed muscle), 40° vertical field of view; the muscle lies
// along x from -0.07 m to 0.07 m with a belly 0.1 m long and 0.015 m in half-width (y).
const DISTANCE = 0.22;
const HALF_FOV = (20 * Math.PI) / 180;

function toPixels(p: Pixels, x: number, y: number): [number, number] {
  const scale = p.height / 2 / (DISTANCE * Math.tan(HALF_FOV));
  return [p.width / 2 + x * scale, p.height / 2 - y * scale];
}

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

describe('the default scene', () => {
  it('shows the muscle inside its expected box and background outside it', async () => {
    const { page, foreignRequests, errors } = await openApp(browser, inject('baseUrl'));
    const image = await canvasPixels(page);
    const background = pixel(image, 1, 1);

    for (let x = -0.045; x <= 0.045; x += 0.005) {
      const [px, py] = toPixels(image, x, 0);
      expect(sameColour(pixel(image, px, py), background, 8), `belly pixel at x = ${x.toFixed(3)} m is background`).toBe(false);
    }
    for (let y = -0.012; y <= 0.012; y += 0.003) {
      const [px, py] = toPixels(image, 0, y);
      expect(sameColour(pixel(image, px, py), background, 8), `belly pixel at y = ${y.toFixed(3)} m is background`).toBe(false);
    }

    const box = silhouette(image, background);
    const [left, top] = toPixels(image, -0.085, 0.025);
    const [right, bottom] = toPixels(image, 0.085, -0.025);
    expect(box.minX, 'silhouette starts left of the expected box').toBeGreaterThanOrEqual(left);
    expect(box.maxX, 'silhouette ends right of the expected box').toBeLessThanOrEqual(right);
    expect(box.minY, 'silhouette reaches above the expected box').toBeGreaterThanOrEqual(top);
    expect(box.maxY, 'silhouette reaches below the expected box').toBeLessThanOrEqual(bottom);
    const [innerLeft] = toPixels(image, -0.066, 0);
    const [innerRight] = toPixels(image, 0.066, 0);
    expect(box.minX, 'the origin tendon is missing').toBeLessThanOrEqual(innerLeft);
    expect(box.maxX, 'the insertion tendon is missing').toBeGreaterThanOrEqual(innerRight);

    expect(foreignRequests).toEqual([]);
    expect(errors).toEqual([]);
    const policy = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
    expect(policy).toContain("script-src 'self' 'wasm-unsafe-eval'");
    expect(policy).not.toContain('unsafe-inline');
    expect(await page.evaluate(() => (window as unknown as { cspViolations: string[] }).cspViolations)).toEqual([]);
    await page.context().close();
  });

  it('shortens and widens the silhouette as the contraction slider moves', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const relaxedImage = await canvasPixels(page);
    const background = pixel(relaxedImage, 1, 1);
    const relaxed = silhouette(relaxedImage, background);

    const shapes = [relaxed];
    for (const degree of ['0.5', '1']) {
      await redrawAfter(page, () => page.locator('#degree').fill(degree));
      shapes.push(silhouette(await canvasPixels(page), background));
    }
    const [, half, full] = shapes;
    const scale = relaxedImage.height / 2 / (DISTANCE * Math.tan(HALF_FOV));

    // Full isotonic contraction shortens the 0.1 m belly by 30%: 0.03 m.
    const shortening = (relaxed.width - full!.width) / scale;
    expect(shortening, 'shortening in metres').toBeGreaterThan(0.025);
    expect(shortening, 'shortening in metres').toBeLessThan(0.035);
    expect(half!.width).toBeLessThan(relaxed.width);
    expect(half!.width).toBeGreaterThan(full!.width);
    // Volume is kept, so the belly widens by sqrt(1 / 0.7) ≈ 1.195.
    expect(full!.height / relaxed.height).toBeGreaterThan(1.12);
    expect(full!.height / relaxed.height).toBeLessThan(1.28);
    expect(half!.height).toBeGreaterThan(relaxed.height);
    expect(await page.locator('#degree-value').textContent()).toBe('100%');
    await page.context().close();
  });
});
