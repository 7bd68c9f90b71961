// Both wasm builds, simd128 and scalar, run in Chromium, render the scenes of
// myomorph_core::reference_scenes and must match the reviewed PNGs in tests/reference/ that the
// native test (rust/core/tests/reference_images.rs) compares with. The match is exact, as
// natively: each build's frames are bit for bit the native ones, so the browser's choice of build
// never changes a pixel. On a mismatch the wasm frame and a diff image go to
// tests/output/<name>.wasm-<build>.png and <name>.wasm-<build>.diff.png.

import { mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { serveStatic } from '../../scripts/static-server.mjs';
import type { WasmBuild } from '../../web/wasm-build';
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

const BUILDS: readonly WasmBuild[] = ['simd128', 'scalar'];

let browser: Browser;
let closeServer: () => Promise<void>;
const frames = new Map<WasmBuild, Map<string, Frame>>();

/** Renders every reference scene with `build` on the reference page. */
async function renderScenes(origin: string, build: WasmBuild): Promise<Map<string, Frame>> {
  const page = await browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(error.message));
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(message.text());
  });
  await page.goto(`${origin}/tests/reference-page/index.html?build=${build}`);
  await page
    .waitForFunction(() => 'referenceFrames' in window, undefined, { timeout: 30_000 })
    .catch(() => {
      throw new Error(`the reference page (${build}) did not start: ${errors.join('; ') || 'no error logged'}`);
    });
  const result = await page.evaluate(() => (window as unknown as { referenceFrames: Promise<PageFrames> }).referenceFrames);
  await page.close();
  if ('error' in result) throw new Error(`the reference page (${build}) failed: ${result.error}`);
  return new Map(result.map(({ name, width, height, rgba }) => [name, { name, width, height, rgba: new Uint8Array(Buffer.from(rgba, 'base64')) }]));
}

beforeAll(async () => {
  // The page imports ../pkg-<build>/ (tests/pkg-<build>/, the builds with the scenes), so this
  // server serves the repository root.
  const server = await serveStatic(root, '/', root);
  closeServer = server.close;
  browser = await launch();
  for (const build of BUILDS) frames.set(build, await renderScenes(server.origin, build));
});
afterAll(async () => {
  await browser?.close();
  await closeServer?.();
});

/**
 * Compares a frame of `build` with its reference PNG exactly and returns null when they match;
 * otherwise writes the frame and a diff image (differing pixels red, others a faint grey copy)
 * and returns the count, bounding box and first differing pixels.
 */
function mismatch(frame: Frame, build: WasmBuild): string | null {
  const reference = PNG.sync.read(readFileSync(join(referenceDir, `${frame.name}.png`)));
  const { width, height, rgba } = frame;
  if (reference.width !== width || reference.height !== height) {
    return `${frame.name}: reference is ${reference.width}×${reference.height}, ${build} frame is ${width}×${height}`;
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
  const output = `${frame.name}.wasm-${build}`;
  writeFileSync(join(outputDir, `${output}.png`), PNG.sync.write(actual));
  writeFileSync(join(outputDir, `${output}.diff.png`), PNG.sync.write(diff));
  const xs = differing.map((d) => d.x);
  const ys = differing.map((d) => d.y);
  const first = differing
    .slice(0, 5)
    .map((d) => `(${d.x},${d.y}) got [${d.got}] expected [${d.expected}]`)
    .join(', ');
  return (
    `${frame.name} (${build}): ${differing.length} of ${width * height} pixels differ, ` +
    `within x ${Math.min(...xs)}..=${Math.max(...xs)} y ${Math.min(...ys)}..=${Math.max(...ys)}; ` +
    `first: ${first}; see tests/output/${output}.diff.png`
  );
}

describe.each(BUILDS)('the %s wasm build in Chromium', (build) => {
  it('renders a scene for every reference PNG and no other', () => {
    expect([...(frames.get(build)?.keys() ?? [])].sort()).toEqual(referenceNames);
  });

  it.each(referenceNames)('renders %s exactly like its reference PNG', (name) => {
    const frame = frames.get(build)?.get(name);
    if (!frame) throw new Error(`the ${build} build has no reference scene ${name}`);
    expect(mismatch(frame, build)).toBeNull();
  });
});
