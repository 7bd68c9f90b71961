// The one place that knows how to start a browser for tests and benchmarks: Debian's Chromium, or
// the one MYOMORPH_CHROMIUM names, driven by playwright-core. Nothing here downloads a browser.

import { existsSync } from 'node:fs';
import { chromium } from 'playwright-core';

export const CHROMIUM_FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];

/** @returns {string} */
export function chromiumPath() {
  const path = process.env.MYOMORPH_CHROMIUM ?? '/usr/bin/chromium';
  if (!existsSync(path)) {
    throw new Error(`No Chromium at ${path}: install Debian's chromium or set MYOMORPH_CHROMIUM.`);
  }
  return path;
}

/**
 * @param {string[]} [extraArgs] flags beside CHROMIUM_FLAGS
 * @returns {Promise<import('playwright-core').Browser>}
 */
export function launchChromium(extraArgs = []) {
  return chromium.launch({ executablePath: chromiumPath(), args: [...CHROMIUM_FLAGS, ...extraArgs], headless: true });
}
