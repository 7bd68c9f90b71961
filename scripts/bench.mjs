#!/usr/bin/env node
// `npm run bench`: times both release wasm builds in headless Chromium, simd128 then scalar, and
// prints one JSON array in the shape of `myomorph bench` (engine "wasm") with a `build` field
// telling the two apart, followed by the page's own figures for the arm on a retina-size canvas
// (scripts/bench-page.mjs, engine "page"). Pass a scenario name to run only that one.

import { spawnSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serveStatic } from './static-server.mjs';
import { launchChromium } from './chromium.mjs';

const BUILDS = ['simd128', 'scalar'];

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const only = process.argv[2];
const server = await serveStatic(root, '/', root);
const browser = await launchChromium();
try {
  const results = [];
  for (const build of BUILDS) {
    // One page per build: each loads only the build it times, on a fresh heap.
    const page = await browser.newPage();
    page.setDefaultTimeout(300_000);
    const query = new URLSearchParams({ build, ...(only ? { scenario: only } : {}) });
    await page.goto(`${server.origin}/tests/bench/index.html?${query}`);
    const rows = await page.evaluate(() => window.benchmark);
    if (rows.error) throw new Error(`${build}: ${rows.error}`);
    results.push(...rows);
    await page.close();
  }
  if (!only || only.startsWith('arm-retina')) {
    const page = spawnSync('node', [join(root, 'scripts', 'bench-page.mjs')], { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
    if (page.status !== 0) throw new Error(`the page benchmark failed (exit code ${page.status})`);
    results.push(...JSON.parse(page.stdout).filter((row) => !only || row.scenario === only));
  }
  console.log(JSON.stringify(results, null, 2));
} finally {
  await browser.close();
  await server.close();
}
