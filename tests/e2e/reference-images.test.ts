// The wasm build, run in Chromium, renders the scenes of myomorph_core::reference_scenes and must
// match the reviewed PNGs in tests/reference/ that the native test
// (rust/core/tests/reference_images.rs) compares with. The match is exact, as natively: the
// wasm frames are bit for bit the native ones. On a mismatch the wasm frame and a diff image go
// to tests/output/<name>.wasm.png and <name>.wasm.diff.png.

import { mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { serveStatic } from '../../scripts/static-server.mjs';
import { launch } from './browser';

const root = join(import.meta.dirname, '..', '..');
const referenceDir = join(root, 'tests', 'reference');
const outputDir = join(root, 'tests', 'output');
const referenceNames = readdirSync(referenceDir)
  .filter((file) => file.endsWith('.png'))
  .map((file) => file.slice(0, -'.png'.length))
  .sort();

interface Frame {
  name: string;
  width: number;
  height: number;
  rgba: Uint8Array;
}

type PageFrames = { name: string; width: number; height: number; rgba: string }[] | { error: string };

let browser: Browser;
let closeServer: () => Promise<void>;
const frames = new Map<string, Frame>();

beforeAll(async () => {
  // The page imports ../../web/pkg/, so this server serves the repository root.
  const server = await serveStatic(root, '/', root);
  closeServer = server.close;
  browser = await launch();
  const page = await browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(error.message));
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(message.text());
  });
  await page.goto(`${server.origin}/tests/reference-page/index.html`);
  await page
    .waitForFunction(() => 'referenceFrames' in window, undefined, { timeout: 30_000 })
    .catch(() => {
      throw new Error(`the reference page did not start: ${errors.join('; ') || 'no error logged'}`);
    });
  const result = await page.evaluate(() => (window as unknown as { referenceFrames: Promise<PageFrames> }).referenceFrames);
  if ('error' in result) throw new Error(`the reference page failed: ${result.error}`);
  for (const { name, width, height, rgba } of result) {
    frames.set(name, { name, width, height, rgba: new Uint8Array(Buffer.from(rgba, 'base64')) });
  }
});
afterAll(async () => {
  await browser?.close();
  await closeServer?.();
});

/**
 * Compares a wasm frame with its reference PNG exactly and returns null when they match;
 * otherwise writes the frame and a diff image (differing pixels red, others a faint grey copy)
 * and returns the count, bounding box and first differing pixels.
 */
function mismatch(frame: Frame): string | null {
  const reference = PNG.sync.read(readFileSync(join(referenceDir, `${frame.name}.png`)));
  const { width, height, rgba } = frame;
  if (reference.width !== width || reference.height !== height) {
    return `${frame.name}: reference is ${reference.width}×${reference.height}, wasm frame is ${width}×${height}`;
  }
  const diff = new PNG({ width, height });
  const differing: { x: number; y: number; got: number[]; expected: number[] }[] = [];
  for (let i = 0; i < width * height; i++) {
    const got = Array.from(rgba.subarray(i * 4, i * 4 + 4));
    const expected = Array.from(reference.data.subarray(i * 4, i * 4 + 4));
    const same = got.every((v, c) => v === expected[c]);
    const grey = Math.floor((got[0]! + got[1]! + got[2]!) / 12);
    diff.data.set(same ? [grey, grey, grey, 255] : [255, 0, 0, 255], i * 4);
    if (!same) differing.push({ x: i % width, y: Math.floor(i / width), got, expected });
  }
  if (differing.length === 0) return null;
  mkdirSync(outputDir, { recursive: true });
  const actual = new PNG({ width, height });
  actual.data.set(rgba);
  writeFileSync(join(outputDir, `${frame.name}.wasm.png`), PNG.sync.write(actual));
  writeFileSync(join(outputDir, `${frame.name}.wasm.diff.png`), PNG.sync.write(diff));
  const xs = differing.map((d) => d.x);
  const ys = differing.map((d) => d.y);
  const first = differing
    .slice(0, 5)
    .map((d) => `(${d.x},${d.y}) got [${d.got}] expected [${d.expected}]`)
    .join(', ');
  return (
    `${frame.name}: ${differing.length} of ${width * height} pixels differ, ` +
    `within x ${Math.min(...xs)}..=${Math.max(...xs)} y ${Math.min(...ys)}..=${Math.max(...ys)}; ` +
    `first: ${first}; see tests/output/${frame.name}.wasm.diff.png`
  );
}

describe('the wasm build in Chromium', () => {
  it('renders a scene for every reference PNG and no other', () => {
    expect([...frames.keys()].sort()).toEqual(referenceNames);
  });

  it.each(referenceNames)('renders %s exactly like its reference PNG', (name) => {
    const frame = frames.get(name);
    if (!frame) throw new Error(`the wasm build has no reference scene ${name}`);
    expect(mismatch(frame)).toBeNull();
  });
});
