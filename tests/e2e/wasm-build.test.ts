// The page runs the simd128 wasm build where the browser has wasm SIMD (Chromium does) and the
// scalar build where it has not, downloading only the one it runs, in the render worker and in
// the main-thread fallback alike. A browser without SIMD is simulated by an init script that
// makes WebAssembly.validate reject the page's SIMD probe.

import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { canvasPixels, launch, openApp, pixel, silhouette, type OpenOptions, type Pixels } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

// Init scripts run in the page before its own scripts; each is sent as source, so each stands alone.

/** A browser without wasm SIMD: it finds no module using v128 instructions valid. */
function withoutSimd(): void {
  WebAssembly.validate = () => false;
}

/** A browser without wasm SIMD that cannot hand a canvas to a worker either. */
function withoutSimdOrOffscreenCanvas(): void {
  WebAssembly.validate = () => false;
  delete (window as { OffscreenCanvas?: unknown }).OffscreenCanvas;
}

/** Opens the app on a contracted muscle; `wasmFiles` names the .wasm files it downloaded. */
async function open(options: OpenOptions = {}): Promise<{ page: Page; errors: string[]; wasmFiles: string[] }> {
  const { page, errors, requests } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1', options);
  const wasmFiles = requests.map((url) => new URL(url).pathname.split('/').pop() ?? '').filter((file) => file.endsWith('.wasm'));
  return { page, errors, wasmFiles };
}

/** Checks that the page loaded its build within its Content-Security-Policy and drew the muscle. */
async function expectDrawsTheMuscle(page: Page): Promise<Pixels> {
  expect(await page.evaluate(() => (window as unknown as { cspViolations: string[] }).cspViolations)).toEqual([]);
  const frame = await canvasPixels(page);
  expect(silhouette(frame, pixel(frame, 1, 1)).count, 'pixels of the muscle').toBeGreaterThan(1000);
  return frame;
}

describe('the wasm build the page loads', () => {
  it('is simd128 in Chromium, which has wasm SIMD, and only that one is downloaded', async () => {
    const { page, errors, wasmFiles } = await open();
    expect(await page.evaluate(() => document.body.dataset.wasmBuild)).toBe('simd128');
    // Every worker loads the build the page chose, and no other.
    expect([...new Set(wasmFiles)]).toEqual([expect.stringMatching(/^myomorph_simd128_bg-[\w-]+\.wasm$/)]);
    expect(await page.locator('#stats').textContent()).toMatch(/ms per frame · \d+ workers? · WebAssembly SIMD$/);
    await expectDrawsTheMuscle(page);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('is scalar where the browser lacks wasm SIMD, and draws the very pixels simd128 draws', async () => {
    const { page, errors, wasmFiles } = await open({ beforeLoad: withoutSimd });
    expect(await page.evaluate(() => document.body.dataset.wasmBuild)).toBe('scalar');
    expect([...new Set(wasmFiles)]).toEqual([expect.stringMatching(/^myomorph_scalar_bg-[\w-]+\.wasm$/)]);
    expect(await page.locator('#stats').textContent()).toMatch(/ms per frame · \d+ workers? · WebAssembly without SIMD$/);
    const scalar = await expectDrawsTheMuscle(page);
    expect(errors).toEqual([]);
    await page.context().close();

    const simd = await open();
    const simd128 = await canvasPixels(simd.page);
    await simd.page.context().close();
    const differing = scalar.data.filter((value, i) => value !== simd128.data[i]).length;
    expect([scalar.width, scalar.height, differing], 'size and differing channels').toEqual([simd128.width, simd128.height, 0]);
  });

  it('is scalar on the main thread too, where the browser lacks both wasm SIMD and OffscreenCanvas', async () => {
    const { page, errors, wasmFiles } = await open({ beforeLoad: withoutSimdOrOffscreenCanvas });
    // A canvas handed to a worker would refuse the page a context.
    expect(await page.evaluate(() => (document.getElementById('view') as HTMLCanvasElement).getContext('2d') !== null)).toBe(true);
    expect(await page.evaluate(() => document.body.dataset.wasmBuild)).toBe('scalar');
    expect([...new Set(wasmFiles)]).toEqual([expect.stringMatching(/^myomorph_scalar_bg-[\w-]+\.wasm$/)]);
    await expectDrawsTheMuscle(page);
    expect(errors).toEqual([]);
    await page.context().close();
  });
});
