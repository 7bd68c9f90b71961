// The link is the state: a link reopens exactly what was shown, and a tampered one still opens.

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { canvasPixels, launch, openApp, redrawAfter, settledLink } from './browser';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** Where two equally sized images differ: the count and the first few positions. */
function differingPixels(a: Uint8Array, b: Uint8Array, width: number): { count: number; first: string[] } {
  let count = 0;
  const first: string[] = [];
  for (let i = 0; i < a.length; i += 4) {
    if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) {
      count++;
      if (first.length < 5) first.push(`(${(i / 4) % width},${Math.floor(i / 4 / width)}) ${a.slice(i, i + 3).join('/')} vs ${b.slice(i, i + 3).join('/')}`);
    }
  }
  return { count, first };
}

describe('links', () => {
  it('reopen the same image and state after a user changes every kind of setting', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const historyBefore = await page.evaluate(() => history.length);
    await page.selectOption('#type', 'isometric');
    await page.locator('#degree').fill('0.8');
    await page.locator('#k').fill('2.5');
    await page.locator('#duration').fill('3.5');
    await page.locator('#frames').fill('12');
    await page.locator('#scrub').fill('7');
    await page.selectOption('#loop', 'loop');
    await page.locator('#speed').fill('2');
    await page.selectOption('#shading', 'phong');
    await page.locator('#depth').fill('4');
    await page.locator('#aa').uncheck();
    await page.locator('#striation').check();
    await page.locator('#wire').check();
    await page.locator('#ambient').fill('0.3');
    await page.click('#add-light');
    await page.locator('#light-x-number').fill('-0.2');
    await page.locator('#light-colour').fill('#3366ff');
    await page.locator('#pos-y').fill('0.01');
    await page.locator('#rot-z').fill('15');
    await page.locator('#labels').check();
    await page.focus('#view');
    await page.keyboard.press(']');
    await page.keyboard.press('Enter');
    await page.locator('#view').hover();
    await page.mouse.down();
    await redrawAfter(page, () => page.mouse.move(560, 330, { steps: 4 }));
    await page.mouse.up();

    const link = await settledLink(page);
    expect(link.startsWith('?v=1&')).toBe(true);
    for (const name of ['type', 'degree', 'k', 'duration', 'frames', 'frame', 'loop', 'speed', 'shading', 'depth', 'aa', 'striation', 'wire', 'cam', 'pos', 'rot', 'ambient', 'lights', 'select', 'labels']) {
      expect(new URLSearchParams(link).has(name), `link ${link} lacks ${name}`).toBe(true);
    }
    const before = await canvasPixels(page);
    const historyAfter = await page.evaluate(() => history.length);
    expect(historyAfter, 'changes added history entries').toBe(historyBefore);

    const reopened = await openApp(browser, `${inject('baseUrl')}${link}`);
    expect(await settledLink(reopened.page)).toBe(link);
    const after = await canvasPixels(reopened.page);
    expect([after.width, after.height]).toEqual([before.width, before.height]);
    const diff = differingPixels(before.data, after.data, before.width);
    expect(diff.count, `pixels that differ after reopening the link: ${diff.first.join('; ')}`).toBe(0);
    for (const id of ['#type', '#shading', '#loop']) {
      expect(await reopened.page.inputValue(id)).toBe(await page.inputValue(id));
    }
    expect(await reopened.page.locator('#part-card').getAttribute('data-part')).toBe('fusiform');
    expect(await reopened.page.locator('#view-labels g').count()).toBe(1);
    expect(await reopened.page.locator('#frame-number').textContent()).toBe('8 of 12');
    expect(await reopened.page.locator('#duration-value').textContent()).toBe('3.5 s');
    await page.context().close();
    await reopened.page.context().close();
  });

  it('that are tampered with open anyway, with a notice naming what was adjusted', async () => {
    const { page, errors } = await openApp(browser, `${inject('baseUrl')}?v=1&degree=9&shading=glossy&cam=a,b&frames=-3&bogus=1&workers=2`);
    const status = page.locator('#status');
    await expect.poll(() => status.isVisible()).toBe(true);
    const text = (await status.textContent()) ?? '';
    for (const name of ['degree', 'shading', 'cam', 'frames', 'bogus']) expect(text).toContain(name);
    expect(text, 'workers=2, the page\'s own and taken as it is').not.toContain('workers');
    expect(await page.inputValue('#shading')).toBe('flat');
    expect(await page.locator('#degree-value').textContent()).toBe('100%');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('open the model file a link names', async () => {
    const { page } = await openApp(browser, `${inject('baseUrl')}?v=1&model=/tests/fixtures/obj/catmark_torus_creases0.obj`);
    await expect.poll(() => page.locator('#status').textContent()).toMatch(/^Opened catmark_torus_creases0\.obj: /);
    expect(await page.locator('#alert').isVisible()).toBe(false);
    expect(await page.locator('#model-label').textContent()).toContain('catmark_torus_creases0.obj');
    expect(new URLSearchParams(await settledLink(page)).get('model')).toMatch(/\/tests\/fixtures\/obj\/catmark_torus_creases0\.obj$/);
    await page.context().close();
  });

  it('open a model file in the unit they name', async () => {
    const { page } = await openApp(browser, `${inject('baseUrl')}?v=1&units=cm&model=/tests/fixtures/obj/cube.obj`);
    await expect.poll(() => page.locator('#status').textContent()).toMatch(/^Opened cube\.obj: .* read in centimetres\.$/);
    expect(await page.inputValue('#units')).toBe('cm');
    // A 2 cm cube: 8 cm³.
    await expect.poll(() => page.locator('#readouts tbody tr td:nth-child(3)').first().evaluate((cell) => cell.firstChild?.textContent)).toBe('8.00 cm³');
    await page.context().close();
  });

  it('whose model URL fails fall back to the default preset and say why', async () => {
    const { page } = await openApp(browser, `${inject('baseUrl')}?v=1&model=missing-model.obj`);
    const alert = page.locator('#alert');
    await expect.poll(() => alert.isVisible()).toBe(true);
    expect(await alert.textContent()).toContain('missing-model.obj');
    expect(await alert.textContent()).toContain('404');
    expect(await page.inputValue('#preset')).toBe('fusiform');
    await page.context().close();
  });
});
