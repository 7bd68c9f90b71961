#!/usr/bin/env node
// Times the arm as the page draws it on a laptop with a device pixel ratio of 2 (issue 13's
// `arm-retina`): the built site in headless Chromium, the arm preset with Phong shading and three
// lights, its camera orbited and its frame stepped, and the stats line's own figure read after each step (from
// the call to every band on the canvas). Once with antialiasing (the still the page shows once
// the input stops) and once without (what it previews while the view moves), each with one worker
// and with one per core at the page's own detail (auto), and with one worker at depth 5 throughout
// (detail=fixed, as the native scenarios draw). Then the first frame a new visitor sees (`arm-retina-first`): a fresh
// browser context per visit, timed by the page itself from the wasm module being ready to the
// first image on the canvas (the stats line's tooltip, `data-first-frame-ms`). Prints JSON rows in
// the shape of `myomorph bench` (engine "page"); an antialiased row adds `still_over_preview`,
// the median over the changes timed of each still's figure over its own preview's
// (`data-preview-ms`), both of the same change.
//
//   node scripts/bench-page.mjs            (after `npm run setup`; builds the site into dist/)

import { spawnSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serveStatic } from './static-server.mjs';
import { launchChromium } from './chromium.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
/** The three lights of the `arm` benchmark scenario, as a link writes them. */
const LIGHTS = '-0.3,0.5,0.6,0.9,ffffff;0.7,0.2,0.4,0.6,ffd9b3;0.1,-0.5,-0.3,0.4,99b3ff';
const STEPS = 9;
/**
 * Changes made and not timed before the timed ones: the engine first runs each wasm function as
 * its baseline compiler made it and swaps in optimised code once the function has run hot, over
 * the first few frames, as the native benchmark's warm-up frames stand for.
 */
const WARM_UP = 4;
/** New visitors timed for the first frame. */
const VISITS = 5;

/**
 * How the view changes between the frames timed: the camera orbits (an arrow key on the view, as
 * while dragging), the camera is dragged (the pointer moved a few times, each move drawn before
 * the next, as a hand moves at the display's rate, then let go), or the contraction steps to
 * another frame (as while playing, which poses the arm again in every worker before it draws).
 * A key press and a step are changes made at once: their still's figure counts its preview too
 * (the stats line gives the time from the input stopping to the final image); a drag's does not
 * where the preview of its last move was shown before it was let go.
 */
const CHANGES = {
  orbit: async (page) => {
    await page.locator('#view').focus();
    await page.keyboard.press('ArrowLeft');
  },
  drag: async (page, i) => {
    const box = await page.locator('#view').boundingBox();
    const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
    const drawn = () => page.evaluate(() => Number(document.body.dataset.previews ?? 0) + Number(document.body.dataset.frames ?? 0));
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let k = 1; k <= 3; k++) {
      const before = await drawn();
      await page.mouse.move(x + (i % 2 ? -12 : 12) * k, y);
      await page.waitForFunction((n) => Number(document.body.dataset.previews ?? 0) + Number(document.body.dataset.frames ?? 0) > n && !('drawing' in document.body.dataset), before, { timeout: 60_000 });
    }
    await page.mouse.up();
  },
  frame: (page, i) => page.locator('#scrub').fill(String(3 + i * 2)),
};

/** The page at `origin/?query` in a fresh context: a 1280×800 laptop window at a device pixel ratio of 2. */
async function openRetina(browser, origin, query) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 2 });
  const page = await context.newPage();
  await page.goto(`${origin}/?${query}`);
  return { context, page };
}

/** The middle of `values` (sorted in place), or its upper middle for an even count. */
const median = (values) => values.sort((a, b) => a - b)[Math.floor(values.length / 2)];

/** The median and the least of the stats line's figure over `STEPS` changes of the view, at full quality. */
async function time(browser, origin, query, step) {
  const { context, page } = await openRetina(browser, origin, query);
  const settled = (after) =>
    page.waitForFunction((n) => Number(document.body.dataset.frames ?? 0) > n && !('drawPending' in document.body.dataset), after, { timeout: 60_000 });
  await settled(0);
  const times = [];
  // For a still that refined a preview, the still's figure over that preview's, both of the
  // same change: a ratio the VM's swings between pages opened minutes apart do not reach.
  const ratios = [];
  for (let i = 0; i < WARM_UP + STEPS; i++) {
    const [frames, previews] = await page.evaluate(() => [Number(document.body.dataset.frames), Number(document.body.dataset.previews ?? 0)]);
    await step(page, i);
    await settled(frames);
    const stats = await page.locator('#stats').textContent();
    if (i < WARM_UP) continue;
    const ms = Number(/([\d.]+) ms per frame/.exec(stats)[1]);
    times.push(ms);
    const previewed = await page.evaluate(() => ({ n: Number(document.body.dataset.previews ?? 0), ms: Number(document.body.dataset.previewMs) }));
    if (previewed.n > previews && previewed.ms > 0) ratios.push(ms / previewed.ms);
  }
  const size = await page.evaluate(() => {
    const canvas = document.getElementById('view');
    const box = canvas.getBoundingClientRect();
    return [Math.round(box.width * devicePixelRatio), Math.round(box.height * devicePixelRatio)];
  });
  const drew = /· (\d+) workers? ·/.exec(await page.locator('#stats').textContent());
  const workers = drew ? Number(drew[1]) : 1;
  await context.close();
  const ratio = ratios.length ? Number(median(ratios).toFixed(2)) : null;
  return { ms: median(times), best: Math.min(...times), size, workers, ratio };
}

/**
 * The median and the least over `VISITS` fresh contexts of the first frame's time after the module
 * was ready.
 * The render worker draws that frame alone, a draft; the band workers join for the next.
 */
async function firstFrame(browser, origin, query) {
  const times = [];
  for (let i = 0; i < VISITS; i++) {
    const { context, page } = await openRetina(browser, origin, query);
    await page.waitForFunction(() => 'firstFrameMs' in document.body.dataset, null, { timeout: 60_000 });
    times.push(Number(await page.evaluate(() => document.body.dataset.firstFrameMs)));
    await context.close();
  }
  return { ms: median(times), best: Math.min(...times) };
}

const build = spawnSync('npx', ['vite', 'build', '--logLevel', 'warn'], { cwd: root, stdio: 'inherit' });
if (build.status !== 0) throw new Error(`vite build failed (exit code ${build.status})`);
const server = await serveStatic(join(root, 'dist'), '/', root);
const browser = await launchChromium();
try {
  const rows = [];
  const cores = await (await browser.newPage()).evaluate(() => navigator.hardwareConcurrency);
  // The page's own detail (auto) with one worker and one per core, and every part at depth 5
  // (fixed, as the native scenario draws it) with one worker.
  const configurations = Object.entries(CHANGES).flatMap(([change, step]) =>
    [...new Set([1, Math.min(cores, 8)])]
      .map((workers) => ({ workers, detail: 'auto' }))
      .concat([{ workers: 1, detail: 'fixed' }])
      .flatMap(({ workers, detail }) => [0, 1].map((aa) => ({ change, step, workers, detail, aa }))),
  );
  for (const { change, step, workers, detail, aa } of configurations) {
    const query = `v=1&preset=arm&shading=phong&depth=5&detail=${detail}&frames=30&aa=${aa}&lights=${LIGHTS}&workers=${workers}`;
    const { ms, best, size, workers: drew, ratio } = await time(browser, server.origin, query, step);
    rows.push({
      scenario: aa ? 'arm-retina-still' : 'arm-retina',
      change,
      engine: 'page',
      width: size[0],
      height: size[1],
      shading: 'phong',
      detail,
      workers: drew,
      ms_per_frame: ms,
      best_ms_per_frame: best,
      frames_timed: STEPS,
      // A still's figure over its own preview's (the median of the changes timed).
      ...(ratio === null ? {} : { still_over_preview: ratio }),
    });
  }
  for (const workers of new Set([1, Math.min(cores, 8)])) {
    const query = `v=1&preset=arm&shading=phong&depth=5&frames=30&aa=1&lights=${LIGHTS}&workers=${workers}`;
    const { ms, best } = await firstFrame(browser, server.origin, query);
    const { width, height } = rows[0];
    rows.push({ scenario: 'arm-retina-first', change: 'open', engine: 'page', width, height, shading: 'phong', detail: 'auto', workers, ms_per_frame: ms, best_ms_per_frame: best, frames_timed: VISITS });
  }
  console.log(JSON.stringify(rows, null, 2));
} finally {
  await browser.close();
  await server.close();
}
