// The renderer runs in a worker: the main thread never runs it while the slowest preset plays with
// antialiasing, the filmstrip comes from the worker, and a browser that cannot hand a canvas to
// a worker gets the same renderer on the main thread. Several workers draw a frame in bands, and
// the image is the one a single worker draws. Far parts are drawn with fewer triangles.

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { canvasPixels, launch, openApp, orbitStep, pickAt, pixel, redrawAfter, sameColour, settledLink, silhouette } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/**
 * Runs in the page before its scripts: counts the wasm modules the main thread instantiates
 * (init scripts do not reach workers, so the worker's own instance is not counted).
 */
function countWasmInstances(): void {
  const counted = window as unknown as { wasmInstances: number };
  counted.wasmInstances = 0;
  for (const name of ['instantiate', 'instantiateStreaming'] as const) {
    const original = WebAssembly[name] as (...args: unknown[]) => Promise<unknown>;
    Object.defineProperty(WebAssembly, name, {
      value: (...args: unknown[]) => {
        counted.wasmInstances++;
        return original.apply(WebAssembly, args);
      },
    });
  }
}

function wasmInstances(page: Page): Promise<number> {
  return page.evaluate(() => (window as unknown as { wasmInstances: number }).wasmInstances);
}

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
  it('keeps the wasm renderer off the main thread while the arm plays with antialiasing', async () => {
    // What keeps the page answering is where the frames are made, not how long they take (which
    // depends on the machine): the main thread must never instantiate the wasm module, while the
    // playing view keeps showing new frames. Counted in the page, so the fallback below can be
    // held to the same count.
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&aa=1&play=1', {
      viewport: { width: 1400, height: 900 },
      deviceScaleFactor: 2,
      settle: false,
      beforeLoad: countWasmInstances,
    });
    expect(await drawer(page)).toBe('worker');
    // Each frame shown relabels the canvas with the frame it shows; five different ones prove
    // the worker plays on.
    const shown = await page.evaluate(
      () =>
        new Promise<number>((resolve) => {
          const canvas = document.getElementById('view')!;
          const labels = new Set<string>();
          const watch = new MutationObserver(() => {
            labels.add(canvas.getAttribute('aria-label') ?? '');
            if (labels.size >= 5) {
              watch.disconnect();
              resolve(labels.size);
            }
          });
          watch.observe(canvas, { attributes: true, attributeFilter: ['aria-label'] });
        }),
    );
    expect(shown).toBeGreaterThanOrEqual(5);
    expect(await wasmInstances(page), 'wasm instances on the main thread').toBe(0);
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
    await expect.poll(painted).toEqual([true, true, true, true, true, true]);
    await page.context().close();
  });

  it('keeps the thumbnails while the camera orbits and draws them again from where it stopped', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=4');
    /** Each thumbnail's pixels, as a string; null for one not drawn yet (all background). */
    const thumbs = () =>
      page.evaluate(() =>
        [...document.querySelectorAll<HTMLCanvasElement>('.thumb canvas')].map((thumb) => {
          const data = thumb.getContext('2d')!.getImageData(0, 0, thumb.width, thumb.height).data;
          return data.some((v, i) => v !== data[i % 4]) ? data.join(',') : null;
        }),
      );
    await expect.poll(async () => (await thumbs()).every((t) => t !== null)).toBe(true);
    const before = await thumbs();
    await page.evaluate(() => document.querySelectorAll('.thumb canvas').forEach((c) => c.setAttribute('data-kept', '')));
    for (let i = 0; i < 6; i++) await orbitStep(page);
    // Each thumbnail is drawn again, from the new camera, in the canvas it had.
    await expect.poll(async () => (await thumbs()).map((t, i) => t !== null && t !== before[i])).toEqual([true, true, true, true]);
    expect(await page.locator('.thumb canvas[data-kept]').count()).toBe(4);
    await page.context().close();
  });

  it('renders on the main thread where the canvas cannot be handed to a worker', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1', {
      beforeLoad: [
        () => {
          delete (window as { OffscreenCanvas?: unknown }).OffscreenCanvas;
        },
        countWasmInstances,
      ],
    });
    expect(await drawer(page)).toBe('page');
    expect(await wasmInstances(page), 'wasm instances on the main thread').toBe(1);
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

describe('detail that follows the screen', () => {
  it('draws a far arm with fewer triangles than its depth, and all of them once detail is fixed', async () => {
    const far = '?v=1&preset=arm&depth=5&cam=0,0,6,0,0.3,0';
    const drawn = async (page: Page) => Number(/^([\d,]+) triangles/.exec((await page.locator('#stats').textContent()) ?? '')![1]!.replaceAll(',', ''));
    const fixed = await openApp(browser, inject('baseUrl'), `${far}&detail=fixed`);
    const all = await drawn(fixed.page);
    expect(all, 'triangles of the arm at depth 5').toBeGreaterThan(200_000);
    const auto = await openApp(browser, inject('baseUrl'), far);
    expect(await drawn(auto.page), 'triangles drawn far away').toBeLessThan(all / 3);
    await redrawAfter(auto.page, () => auto.page.locator('#detail').uncheck());
    expect(await drawn(auto.page), 'triangles drawn with detail fixed').toBe(all);
    expect(new URLSearchParams(await settledLink(auto.page)).get('detail')).toBe('fixed');
    expect([...fixed.errors, ...auto.errors]).toEqual([]);
    await fixed.page.context().close();
    await auto.page.context().close();
  });
});

describe('drawing with several workers', () => {
  it('stitches their bands into the image one worker draws, says how many drew and when the first frame came, and picks in every band', async () => {
    const open = (workers: number) => openApp(browser, inject('baseUrl'), `?v=1&preset=arm&aa=1&workers=${workers}`, { viewport: { width: 1000, height: 700 } });
    const [one, three] = [await open(1), await open(3)];
    const stats = (page: Page) => page.locator('#stats').textContent();
    // Band workers join once their viewers are ready, which may be after the first frames: step
    // the frame until all three draw one, then show the same frame with one worker.
    const frames = [12, 13];
    for (let i = 0; !/ · 3 workers · /.test((await stats(three.page)) ?? ''); i++) {
      await redrawAfter(three.page, () => three.page.locator('#scrub').fill(String(frames[i % 2])));
    }
    const frame = await three.page.locator('#scrub').inputValue();
    if ((await one.page.locator('#scrub').inputValue()) !== frame) await redrawAfter(one.page, () => one.page.locator('#scrub').fill(frame));
    expect(await stats(one.page)).toMatch(/ · 1 worker · /);
    const [alone, banded] = [await canvasPixels(one.page), await canvasPixels(three.page)];
    // The first frame, a draft refined at once (the page opened only once a full frame came),
    // says how long after the renderer was ready it came, and its size: under a million pixels,
    // the canvas's own.
    for (const { page } of [one, three]) {
      const ms = await page.evaluate(() => document.body.dataset.firstFrameMs);
      expect(Number(ms), 'ms from the module ready to the first frame').toBeGreaterThan(0);
      expect(await page.locator('#stats').getAttribute('title')).toBe(
        `The first frame, a draft of ${alone.width}×${alone.height} pixels, came ${ms} ms after the renderer was ready.`,
      );
    }
    expect([banded.width, banded.height]).toEqual([alone.width, alone.height]);
    const differing = alone.data.reduce((n, v, i) => n + (v === banded.data[i] ? 0 : 1), 0);
    expect(differing, 'channels that differ between one worker and three').toBe(0);
    // The middle of the longest run of the arm across the rows below the first band, which band
    // workers drew: a muscle or a bone, not a light's small marker.
    const background = pixel(alone, 1, 1);
    let [best, x, y] = [0, 0, 0];
    for (let row = Math.ceil(alone.height / 3) + 2; row < alone.height; row++) {
      let run = 0;
      for (let column = 0; column < alone.width; column++) {
        run = sameColour(pixel(alone, column, row), background, 8) ? 0 : run + 1;
        if (run > best) [best, x, y] = [run, column - Math.floor(run / 2), row];
      }
    }
    expect(best, 'pixels of the arm across a row below the first band').toBeGreaterThan(10);
    const selected: (string | null)[] = [];
    for (const { page } of [one, three]) {
      await pickAt(page, x, y);
      selected.push(new URLSearchParams(await settledLink(page)).get('select'));
    }
    expect(selected[0], 'what a click on the arm selects').not.toBeNull();
    expect(selected[1], 'the same click with three workers').toBe(selected[0]);
    expect([...one.errors, ...three.errors]).toEqual([]);
    await one.page.context().close();
    await three.page.context().close();
  });

  /** How many channels differ between what the canvases of pages `a` and `b` show, of the same size. */
  async function differingChannels(a: Page, b: Page): Promise<number> {
    const [shown, expected] = [await canvasPixels(a), await canvasPixels(b)];
    expect([shown.width, shown.height]).toEqual([expected.width, expected.height]);
    return expected.data.reduce((n, v, i) => n + (v === shown.data[i] ? 0 : 1), 0);
  }

  /**
   * Stops the page's clock: it moves on only as the test ticks it, a frame at a time, so the
   * delay after which a preview is refined (200 ms) never passes by itself, and each preview is
   * drawn before the input it shows is let go.
   */
  async function stopClock(page: Page) {
    await page.clock.install();
    await page.clock.pauseAt(Date.now() + 1000);
    const marks = () => page.evaluate(() => ({ ...document.body.dataset }));
    /** Moves the page's clock on by a frame (the scheduler's animation frame fires), then waits until no frame is being drawn. */
    const tick = async () => {
      await page.clock.runFor(16);
      await page.waitForFunction(() => !('drawing' in document.body.dataset), undefined, { timeout: 30_000, polling: 20 });
    };
    return {
      marks,
      /** Ticks the clock until a full frame of the latest state after `frames` is shown; how many frames' time that took. */
      ticksToStill: async (frames: number, most = 6) => {
        for (let ticks = 1; ticks <= most; ticks++) {
          await tick();
          const body = await marks();
          if (Number(body.frames) > frames && !('drawPending' in body)) return ticks;
        }
        return Infinity;
      },
      /** Drags the view from its middle by `step` three times, a tick after each move, and lets go. */
      drag: async ([dx, dy]: [number, number]) => {
        const box = (await page.locator('#view').boundingBox())!;
        const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
        await page.mouse.move(x, y);
        await page.mouse.down();
        for (let i = 1; i <= 3; i++) {
          await page.mouse.move(x + dx * i, y + dy * i);
          await tick();
        }
        await page.mouse.up();
      },
    };
  }

  it('draws the antialiased still as soon as a drag is released or a key let go, not once the preview delay has passed', async () => {
    // A retina canvas with antialiasing: its still is slow enough to preview while the view moves.
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&aa=1&workers=1', {
      viewport: { width: 1280, height: 800 },
      deviceScaleFactor: 2,
    });
    // Only the release itself can bring the still.
    const { marks, ticksToStill, drag } = await stopClock(page);
    let frames = Number((await marks()).frames);
    await drag([15, 0]);
    expect(await ticksToStill(frames), 'frames from the release to the still').toBeLessThanOrEqual(3);
    frames = Number((await marks()).frames);
    await page.locator('#view').press('ArrowLeft');
    expect(await ticksToStill(frames), 'frames from the key let go to the still').toBeLessThanOrEqual(3);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('refines the previews of a drag and of a key press into the stills a page opened on its link draws whole', async () => {
    // A retina canvas with antialiasing, two workers: the still is slow enough to preview while
    // the view moves, and each worker refines the preview of its band (its edges multisampled
    // over it, the rows beside its band drawn for their edges), in the preview's bands.
    const query = '?v=1&preset=arm&aa=1&workers=2';
    const retina = { viewport: { width: 1280, height: 800 }, deviceScaleFactor: 2 };
    const travelled = await openApp(browser, inject('baseUrl'), query, retina);
    const page = travelled.page;
    for (let i = 0; !/ · 2 workers · /.test((await page.locator('#stats').textContent()) ?? ''); i++) {
      await redrawAfter(page, () => page.locator('#scrub').fill(String(12 + (i % 2))));
    }
    const { marks, ticksToStill, drag } = await stopClock(page);
    let frames = Number((await marks()).frames);
    await drag([20, 5]);
    expect(await ticksToStill(frames, 20), 'a still after the drag').toBeLessThan(Infinity);
    frames = Number((await marks()).frames);
    await page.locator('#view').press('ArrowUp');
    expect(await ticksToStill(frames, 20), 'a still after the key').toBeLessThan(Infinity);
    const body = await marks();
    // Where a full frame is fast enough, nothing is previewed: the stills are drawn whole, and
    // must still be the fresh page's.
    if (Number(body.previews ?? 0) > 0) {
      expect(Number(body.refined ?? 0), 'stills that refined their preview').toBeGreaterThan(0);
      // What the last preview took, which the benchmark measures its still against.
      expect(body.previewMs, "the last preview's time").toMatch(/^\d+\.\d$/);
    }
    await page.clock.resume();
    const fresh = await openApp(browser, inject('baseUrl'), await settledLink(page), retina);
    expect(await differingChannels(page, fresh.page), "channels that differ between the refined still and a fresh page's").toBe(0);
    expect([...travelled.errors, ...fresh.errors]).toEqual([]);
    await page.context().close();
    await fresh.page.context().close();
  });

  it('drafts the first frame of a retina canvas at half its size, one pixel a CSS pixel, and draws the next at its own', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&aa=1&workers=2', {
      viewport: { width: 1280, height: 800 },
      deviceScaleFactor: 2,
    });
    const full = await canvasPixels(page);
    const box = await page.locator('#view').evaluate((canvas) => [canvas.clientWidth, canvas.clientHeight]);
    expect([full.width, full.height], 'the full frame: two pixels a CSS pixel').toEqual(box.map((side) => side * 2));
    expect(full.width * full.height, 'the canvas of a retina laptop').toBeGreaterThan(2 ** 20);
    const title = (await page.locator('#stats').getAttribute('title')) ?? '';
    const [, width, height] = /^The first frame, a draft of (\d+)×(\d+) pixels, came \d+ ms after/.exec(title) ?? [];
    expect([Number(width), Number(height)], title).toEqual([Math.ceil(full.width / 2), Math.ceil(full.height / 2)]);
    // The frame after the draft was drawn at the canvas's size, not a draft's pixels doubled:
    // pixels side by side differ across the arm; and it covers the canvas to its far corner.
    const background = pixel(full, 1, 1);
    let edges = 0;
    for (let y = 0; y < full.height; y += 2) {
      for (let x = 0; x + 1 < full.width; x += 2) edges += sameColour(pixel(full, x, y), pixel(full, x + 1, y), 0) ? 0 : 1;
    }
    expect(edges, 'pairs of pixels of a full-size frame that differ').toBeGreaterThan(1000);
    expect(sameColour(background, pixel(full, full.width - 2, full.height - 2)), 'the far corner: background').toBe(true);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('puts on the canvas only what changed, and the canvas then shows what a page opened on its link shows', async () => {
    // Each worker puts only the rectangle its frame changed since its own last frame, and all of
    // its band when the bands moved: a pixel left stale would show here, after zooming in and far
    // out again, orbiting, stepping frames and previews refined, while band workers join and the
    // bands move.
    const query = '?v=1&preset=arm&aa=1&workers=3';
    const travelled = await openApp(browser, inject('baseUrl'), query);
    const page = travelled.page;
    const stats = () => page.locator('#stats').textContent();
    // On the view, which keeps the focus no longer once the frame slider has been moved.
    const press = async (key: string) => {
      await page.focus('#view');
      await page.keyboard.press(key);
    };
    const moves = ['+', '+', 'ArrowLeft', '+', 'ArrowUp', '-', '-', '-', '-', 'ArrowRight', 'ArrowRight', '-', '-', 'ArrowDown'];
    for (const [i, key] of moves.entries()) {
      if (i % 3 === 2) await redrawAfter(page, () => page.locator('#scrub').fill(String(5 + i)));
      await redrawAfter(page, () => press(key));
    }
    // Several keys at once: previews drawn while they land, then the still.
    await redrawAfter(page, async () => {
      for (const key of ['ArrowLeft', 'ArrowLeft', '+', 'ArrowUp', '+']) await press(key);
    });
    // Band workers join once their viewers are ready: step frames until all three draw, then move again.
    for (let i = 0; !/ · 3 workers · /.test((await stats()) ?? ''); i++) {
      await redrawAfter(page, () => page.locator('#scrub').fill(String(12 + (i % 2))));
    }
    for (const key of ['-', 'ArrowLeft', '+', '+']) await redrawAfter(page, () => press(key));
    const link = await settledLink(page);
    const fresh = await openApp(browser, inject('baseUrl'), link);
    expect(await fresh.page.locator('#scrub').inputValue()).toBe(await page.locator('#scrub').inputValue());
    expect(await differingChannels(page, fresh.page), 'channels that differ between the travelled canvas and a fresh page\'s').toBe(0);
    expect([...travelled.errors, ...fresh.errors]).toEqual([]);
    await page.context().close();
    await fresh.page.context().close();
  });
});
