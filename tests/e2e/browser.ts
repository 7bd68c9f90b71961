// Drives Debian's Chromium (or MYOMORPH_CHROMIUM) through playwright-core; no test tool ever
// downloads a browser. The browser reaches no host but this machine (every other request goes
// to a proxy that is not there, and fails at once), and every page records the requests it
// makes, so a test sees if the app reaches for the network. Requests are not routed through
// playwright: with routing on, Chromium's downloads have gone missing (one save in a dozen, once
// on CI), and every request would wait on the test process.

import type { Browser, Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { launchChromium } from '../../scripts/chromium.mjs';

/**
 * A proxy on a port nothing listens on, for every host but this machine (Chromium sends
 * loopback addresses direct).
 */
const NO_NETWORK = '--proxy-server=http://127.0.0.1:9';

export async function launch(): Promise<Browser> {
  return launchChromium([NO_NETWORK]);
}

// The page marks on its body what it has drawn: `data-frames` counts full-quality frames (and
// `data-refined` those drawn right after a preview of the same state, which refine it;
// `data-previews` counts previews),
// `data-models` is the serial of the model the last of them showed (each model opened gets the
// next), and `data-draw-pending` is present while a full-quality frame of the latest state is
// still to come; `data-drawing` while a frame of any kind is being drawn; `data-pick-pending`
// while a tap on the view waits for the renderer to say what it hit. Tests wait on these for what
// they check, never on time.

/** Waits until the page has drawn at least `count` frames since it loaded. */
export async function waitForFrames(page: Page, count: number): Promise<void> {
  await page.waitForFunction((n) => Number(document.body.dataset.frames ?? 0) >= n, count, { timeout: 30_000 });
}

/**
 * Waits until the view shows the latest state at full quality, having drawn more than `frames`
 * full-quality frames (and showing a model numbered above `models`), and returns the count.
 */
export async function settledView(page: Page, { frames = -1, models = -1 } = {}): Promise<number> {
  await page.waitForFunction(
    (after) => {
      const body = document.body.dataset;
      return Number(body.frames ?? 0) > after.frames && Number(body.models ?? 0) > after.models && !('drawPending' in body);
    },
    { frames, models },
    { timeout: 30_000 },
  );
  return page.evaluate(() => Number(document.body.dataset.frames));
}

async function marks(page: Page): Promise<{ frames: number; models: number }> {
  return page.evaluate(() => ({ frames: Number(document.body.dataset.frames ?? 0), models: Number(document.body.dataset.models ?? 0) }));
}

export interface AppPage {
  page: Page;
  /** URLs the page tried to fetch from any other host. */
  foreignRequests: string[];
  /** Every URL the page and its workers requested, in order. */
  requests: string[];
  /** Messages the page logged as errors, and uncaught exceptions. */
  errors: string[];
}

export interface OpenOptions {
  viewport?: { width: number; height: number };
  deviceScaleFactor?: number;
  /** Run in the page before any of its scripts, in order, to take browser features away. */
  beforeLoad?: (() => void) | (() => void)[];
  /**
   * Whether to wait until the view shows the linked state at full quality (the default), or only
   * for its first frame: a view that plays never settles.
   */
  settle?: boolean;
}

export async function openApp(
  browser: Browser,
  baseUrl: string,
  query = '',
  { viewport = { width: 1000, height: 700 }, deviceScaleFactor = 1, beforeLoad, settle = true }: OpenOptions = {},
): Promise<AppPage> {
  const context = await browser.newContext({ viewport, deviceScaleFactor });
  const page = await context.newPage();
  const origin = new URL(baseUrl).origin;
  const foreignRequests: string[] = [];
  const requests: string[] = [];
  const errors: string[] = [];
  context.on('request', (request) => {
    const url = request.url();
    requests.push(url);
    if (!url.startsWith(origin) && !url.startsWith('data:') && !url.startsWith('blob:')) foreignRequests.push(url);
  });
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(message.text());
  });
  page.on('pageerror', (error) => errors.push(error.message));
  await page.addInitScript(() => {
    const violations: string[] = [];
    (window as unknown as { cspViolations: string[] }).cspViolations = violations;
    document.addEventListener('securitypolicyviolation', (e) => violations.push(`${e.violatedDirective}: ${e.blockedURI}`));
  });
  for (const script of beforeLoad ? [beforeLoad].flat() : []) await page.addInitScript(script);
  await page.goto(`${baseUrl}${query}`);
  if (settle) await settledView(page, { frames: 0 });
  else await waitForFrames(page, 1);
  return { page, foreignRequests, requests, errors };
}

/** The page's link (its query) once it has caught up with the latest change. */
export async function settledLink(page: Page): Promise<string> {
  await page.waitForFunction(() => !('linkPending' in document.body.dataset), undefined, { timeout: 30_000 });
  return page.evaluate(() => window.location.search);
}

/** Does `action`, which changes the state, and waits until the view shows the state it led to. */
export async function redrawAfter(page: Page, action: () => Promise<unknown>): Promise<void> {
  const { frames } = await marks(page);
  await action();
  await settledView(page, { frames });
}

/** Orbits the camera one step, as the left arrow key on the view does, and waits for the view. */
export async function orbitStep(page: Page): Promise<void> {
  await redrawAfter(page, async () => {
    await page.focus('#view');
    await page.keyboard.press('ArrowLeft');
  });
}

/**
 * Does `action`, which opens a model (a file, a preset, other units), and waits until the view
 * shows that model at full quality; the status line and the readouts then describe it.
 */
export async function openModelBy(page: Page, action: () => Promise<unknown>): Promise<void> {
  const { models } = await marks(page);
  await action();
  await settledView(page, { models });
}

/**
 * Clicks the view at pixel (x, y) of its frame (CSS pixels at a device scale factor of 1), as a
 * user picking a part does, and waits until the pick is done and the view shows what it led to.
 */
export async function pickAt(page: Page, x: number, y: number): Promise<void> {
  const box = (await page.locator('#view').boundingBox())!;
  await page.mouse.click(box.x + x, box.y + y);
  // The pick is marked pending as the click lands; a selection it changes asks for a frame before
  // the mark goes.
  await page.waitForFunction(() => !('pickPending' in document.body.dataset) && !('drawPending' in document.body.dataset), undefined, { timeout: 30_000 });
}

/**
 * Waits for `count` animation frames of the page: the beat playback advances on, so a player
 * still running would have moved on by then (30 frames a second to the page's 60).
 */
export async function animationFrames(page: Page, count: number): Promise<void> {
  await page.evaluate(
    (n) =>
      new Promise<void>((resolve) => {
        let left = n;
        const tick = () => (--left <= 0 ? resolve() : requestAnimationFrame(tick));
        requestAnimationFrame(tick);
      }),
    count,
  );
}

export interface Pixels {
  width: number;
  height: number;
  data: Uint8Array;
}

/**
 * Reads back the frame as the user gets it: the PNG that "Export PNG" saves, taken from the link
 * the page clicks to save it. (The page cannot read the view's canvas itself once a worker draws
 * on it.) The file is read in the page rather than through Chromium's downloads, which once
 * lost one of a test's dozen saves on CI (with playwright's request routing on, as it then was);
 * the save itself, file name and all, is tested in viewer.test.ts.
 */
export async function canvasPixels(page: Page): Promise<Pixels> {
  const saved = page.evaluate(
    () =>
      new Promise<string>((resolve, reject) => {
        // The page hands the PNG to a link by URL; note the Blob behind each URL made meanwhile.
        const blobs = new Map<string, Blob>();
        const createObjectURL = URL.createObjectURL;
        URL.createObjectURL = (object: Blob | MediaSource) => {
          const url = createObjectURL.call(URL, object);
          if (object instanceof Blob) blobs.set(url, object);
          return url;
        };
        const onClick = (event: MouseEvent): void => {
          const link = event.target;
          if (!(link instanceof HTMLAnchorElement) || !link.download) return;
          event.preventDefault();
          document.removeEventListener('click', onClick, true);
          URL.createObjectURL = createObjectURL;
          const blob = blobs.get(link.href);
          if (!blob) return reject(new Error(`the page saved ${link.href}, not a file it made`));
          blob.arrayBuffer().then((buffer) => {
            const bytes = new Uint8Array(buffer);
            let text = '';
            for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
            resolve(btoa(text));
          }, reject);
        };
        document.addEventListener('click', onClick, true);
        (document.getElementById('export-png') as HTMLButtonElement).click();
      }),
  );
  // Should the wait below end first, the page's closing later ends this one too.
  saved.catch(() => undefined);
  let timer: ReturnType<typeof setTimeout> | undefined;
  const nothing = new Promise<never>((_, reject) => {
    timer = setTimeout(() => {
      page
        .evaluate(() => ({ marks: { ...document.body.dataset }, alert: document.getElementById('alert')?.checkVisibility() ? document.getElementById('alert')?.textContent : null }))
        .then(
          (state) => reject(new Error(`Export PNG saved nothing in 30 s; the page: ${JSON.stringify(state)}`)),
          (error: unknown) => reject(new Error(`Export PNG saved nothing in 30 s (${String(error)})`)),
        );
    }, 30_000);
  });
  try {
    const png = PNG.sync.read(Buffer.from(await Promise.race([saved, nothing]), 'base64'));
    return { width: png.width, height: png.height, data: new Uint8Array(png.data) };
  } finally {
    clearTimeout(timer);
  }
}

export function pixel(p: Pixels, x: number, y: number): [number, number, number, number] {
  const i = (Math.round(y) * p.width + Math.round(x)) * 4;
  return [p.data[i]!, p.data[i + 1]!, p.data[i + 2]!, p.data[i + 3]!];
}

export function sameColour(a: readonly number[], b: readonly number[], tolerance = 2): boolean {
  return a.every((v, i) => Math.abs(v - b[i]!) <= tolerance);
}

/** Bounding box of every pixel that differs from `background`. */
export function silhouette(p: Pixels, background: readonly number[]) {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity, count = 0;
  for (let y = 0; y < p.height; y++) {
    for (let x = 0; x < p.width; x++) {
      if (!sameColour(pixel(p, x, y), background, 8)) {
        count++;
        minX = Math.min(minX, x);
        maxX = Math.max(maxX, x);
        minY = Math.min(minY, y);
        maxY = Math.max(maxY, y);
      }
    }
  }
  return { minX, minY, maxX, maxY, width: maxX - minX + 1, height: maxY - minY + 1, count };
}
