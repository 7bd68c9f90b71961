// The renderer runs in a worker: the page keeps answering while the slowest preset plays with
// antialiasing, the filmstrip comes from the worker, and a browser that cannot hand a canvas to
// a worker gets the same renderer on the main thread.

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { canvasPixels, launch, openApp, pixel, redrawAfter, silhouette } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** Who draws on the view: the page itself, or a worker it handed the canvas to. */
function drawer(page: Page): Promise<'page' | 'worker'> {
  return page.evaluate(() => {
    try {
      return (document.getElementById('view') as HTMLCanvasElement).getContext('2d') ? 'page' : 'worker';
    } catch {
      // A canvas whose control was transferred refuses to give the page a context.
      return 'worker';
    }
  });
}

describe('rendering in a worker', () => {
  it('keeps the main thread free while the arm plays with antialiasing', async () => {
    // A large, sharp view (2096 pixels wide): each of the arm's frames then takes tens of
    // milliseconds wherever it runs. Rendered on the main thread (the fallback), the 2-core test
    // machine saw 25 to 30 tasks over 50 ms in 3 s, adding up to 1.6 to 1.9 s; in the worker, none.
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&aa=1&play=1', {
      viewport: { width: 1400, height: 900 },
      deviceScaleFactor: 2,
    });
    expect(await drawer(page)).toBe('worker');
    const run = await page.evaluate(async () => {
      const tasks: number[] = [];
      const longTasks = new PerformanceObserver((list) => tasks.push(...list.getEntries().map((e) => Math.round(e.duration))));
      longTasks.observe({ type: 'longtask' });
      // Each frame shown relabels the canvas with the frame it shows.
      const canvas = document.getElementById('view')!;
      const shown = new Set<string>();
      const labels = new MutationObserver(() => shown.add(canvas.getAttribute('aria-label') ?? ''));
      labels.observe(canvas, { attributes: true, attributeFilter: ['aria-label'] });
      await new Promise((resolve) => setTimeout(resolve, 3000));
      longTasks.disconnect();
      labels.disconnect();
      return { tasks, framesShown: shown.size, stats: document.getElementById('stats')!.textContent };
    });
    const summary = `long tasks ${JSON.stringify(run.tasks)} ms, ${run.framesShown} frames shown, last: ${run.stats}`;
    expect(run.framesShown, summary).toBeGreaterThanOrEqual(5);
    // A busy machine may stretch a short task past 50 ms now and then; rendering on the main
    // thread stretches every frame.
    expect(Math.max(0, ...run.tasks), summary).toBeLessThan(100);
    expect(run.tasks.reduce((a, b) => a + b, 0), summary).toBeLessThan(300);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('fills the filmstrip with thumbnails the worker renders', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=6');
    expect(await drawer(page)).toBe('worker');
    // The muscle lies across the middle of every thumbnail, on the background colour.
    const painted = () =>
      page.evaluate(() =>
        [...document.querySelectorAll<HTMLCanvasElement>('.thumb canvas')].map((thumb) => {
          const context = thumb.getContext('2d')!;
          const corner = context.getImageData(1, 1, 1, 1).data;
          const middle = context.getImageData(thumb.width / 2, thumb.height / 2, 1, 1).data;
          return corner[3] === 255 && middle.some((v, i) => Math.abs(v - corner[i]!) > 8);
        }),
      );
    await expect.poll(painted, { timeout: 15_000 }).toEqual([true, true, true, true, true, true]);
    await page.context().close();
  });

  it('renders on the main thread where the canvas cannot be handed to a worker', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1', {
      beforeLoad: () => {
        delete (window as { OffscreenCanvas?: unknown }).OffscreenCanvas;
      },
    });
    expect(await drawer(page)).toBe('page');
    const contracted = await canvasPixels(page);
    const background = pixel(contracted, 1, 1);
    expect(silhouette(contracted, background).count, 'pixels of the muscle').toBeGreaterThan(1000);
    await redrawAfter(page, () => page.locator('#degree').fill('0'));
    const relaxed = silhouette(await canvasPixels(page), background);
    expect(relaxed.width, 'the relaxed muscle is longer').toBeGreaterThan(silhouette(contracted, background).width);
    expect(await page.locator('#stats').textContent()).toMatch(/triangles · [\d.]+ ms/);
    expect(errors).toEqual([]);
    await page.context().close();
  });
});
