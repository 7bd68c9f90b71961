#!/usr/bin/env node
// `npm run bench`: times the release wasm build in headless Chromium and prints a JSON array in
// the same shape as `myomorph bench` (engine "wasm"). Pass a scenario name to run only that one.

import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serveStatic } from './static-server.mjs';
import { launchChromium } from './chromium.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const only = process.argv[2];
const server = await serveStatic(root, '/', root);
const browser = await launchChromium();
try {
  const page = await browser.newPage();
  page.setDefaultTimeout(300_000);
  const query = only ? `?scenario=${encodeURIComponent(only)}` : '';
  await page.goto(`${server.origin}/tests/bench/index.html${query}`);
  const results = await page.evaluate(() => window.benchmark);
  if (results.error) throw new Error(results.error);
  console.log(JSON.stringify(results, null, 2));
} finally {
  await browser.close();
  await server.close();
}
