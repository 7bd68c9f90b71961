// Drives Debian's Chromium (or MYOMORPH_CHROMIUM) through playwright-core; no test tool ever
// downloads a browser. Every page refuses requests to any host but the test server, so a test
// fails if the app reaches for the network.

import { readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { launchChromium } from '../../scripts/chromium.mjs';

export async function launch(): Promise<Browser> {
  return launchChromium();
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
  /** Runs in the page before any of its scripts, to take browser features away. */
  beforeLoad?: () => void;
}

export async function openApp(
  browser: Browser,
  baseUrl: string,
  query = '',
  { viewport = { width: 1000, height: 700 }, deviceScaleFactor = 1, beforeLoad }: OpenOptions = {},
): Promise<AppPage> {
  const context = await browser.newContext({ viewport, deviceScaleFactor });
  const page = await context.newPage();
  const origin = new URL(baseUrl).origin;
  const foreignRequests: string[] = [];
  const requests: string[] = [];
  const errors: string[] = [];
  context.on('request', (request) => requests.push(request.url()));
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith(origin) || url.startsWith('data:') || url.startsWith('blob:')) return route.continue();
    foreignRequests.push(url);
    return route.abort();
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
  if (beforeLoad) await page.addInitScript(beforeLoad);
  await page.goto(`${baseUrl}${query}`);
  await waitForFrames(page, 1);
  return { page, foreignRequests, requests, errors };
}

/** Waits until the page has drawn at least `count` frames since it loaded. */
export async function waitForFrames(page: Page, count: number): Promise<void> {
  await page.waitForFunction((n) => Number(document.body.dataset.frames ?? 0) >= n, count, { timeout: 30_000 });
}

/** The page's link (its query) once it has caught up with the latest change. */
export async function settledLink(page: Page): Promise<string> {
  await page.waitForFunction(() => !('linkPending' in document.body.dataset), undefined, { timeout: 10_000 });
  return page.evaluate(() => window.location.search);
}

/** Does `action` and waits until the page has drawn a frame after it. */
export async function redrawAfter(page: Page, action: () => Promise<unknown>): Promise<void> {
  const before = await page.evaluate(() => Number(document.body.dataset.frames ?? 0));
  await action();
  await waitForFrames(page, before + 1);
}

export interface Pixels {
  width: number;
  height: number;
  data: Uint8Array;
}

/**
 * Reads back the frame as the user gets it: the PNG that "Export PNG" downloads. (The page
 * cannot read the view's canvas itself once a worker draws on it.)
 */
export async function canvasPixels(page: Page): Promise<Pixels> {
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.evaluate(() => (document.getElementById('export-png') as HTMLButtonElement).click()),
  ]);
  const png = PNG.sync.read(readFileSync((await download.path())!));
  return { width: png.width, height: png.height, data: new Uint8Array(png.data) };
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
