// The mechanics a physiology lab reads: the table of each muscle's lengths, velocity, forces and
// moment about the elbow, the net moment, the plot of force and moment against the elbow's
// angle beside OpenSim arm26's, and the contraction's duration, in the link and the controls.

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import type { ViewerState } from '../../web/api/messages';
import limits from '../../web/limits.json';
import { launch, openApp, openModelBy, redrawAfter, settledLink } from './browser';

/** Every field of the mechanics table, by its embedding API name, for a model with a hinge. */
const FIELDS = ['length', 'fibre_length', 'pennation', 'velocity', 'active_force', 'passive_force', 'force', 'moment_arm', 'moment'];
const ARM_MUSCLES = ['BIClong', 'BICshort', 'BRA', 'TRIlong', 'TRIlat', 'TRImed'];

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** A number as the page writes it: a true minus sign, maybe a dash for none. */
function reading(text: string | null): number {
  return Number((text ?? '').trim().replace('−', '-'));
}

/** The mechanics table: each muscle's row, by name, as numbers by field. */
async function mechanicsRows(page: Page): Promise<Record<string, Record<string, number>>> {
  const rows = await page.evaluate(() =>
    [...document.querySelectorAll('#mechanics tbody tr')].map((row) => ({
      name: row.querySelector('th')!.textContent!,
      cells: Object.fromEntries([...row.querySelectorAll('td')].map((td) => [td.dataset.field!, td.textContent!])),
    })),
  );
  return Object.fromEntries(rows.map(({ name, cells }) => [name, Object.fromEntries(Object.entries(cells).map(([f, v]) => [f, reading(v)]))]));
}

/** The state the embedding API gives, asked for from the page itself (its own window is a host too). */
async function getState(page: Page): Promise<ViewerState> {
  return page.evaluate(
    () =>
      new Promise<ViewerState>((resolve) => {
        const listen = (event: MessageEvent) => {
          if (event.data?.myomorph !== 1 || event.data.id !== 'mechanics-test' || event.data.type !== 'state') return;
          window.removeEventListener('message', listen);
          resolve(event.data.state);
        };
        window.addEventListener('message', listen);
        window.postMessage({ myomorph: 1, type: 'getState', id: 'mechanics-test' }, '*');
      }),
  );
}

/** How many pixels of the moment plot's canvas are drawn on (the page owns that canvas, so it can read it). */
async function momentPlotPixels(page: Page): Promise<{ drawn: number; data: number[] }> {
  return page.evaluate(() => {
    const canvas = document.getElementById('moment-plot') as HTMLCanvasElement;
    const { data } = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height);
    let drawn = 0;
    for (let i = 3; i < data.length; i += 4) if (data[i]! > 0) drawn++;
    return { drawn, data: Array.from(data) };
  });
}

describe('the mechanics table', () => {
  it('shows every muscle of the arm with each field, units in the headers, and the net moment', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1&frame=15');
    const rows = await mechanicsRows(page);
    expect(Object.keys(rows)).toEqual(ARM_MUSCLES);
    for (const [name, cells] of Object.entries(rows)) {
      expect(Object.keys(cells), name).toEqual(FIELDS);
      for (const [field, value] of Object.entries(cells)) expect(Number.isFinite(value), `${name} ${field}: ${value}`).toBe(true);
      expect(cells.force, `${name}: total force is active plus passive`).toBeCloseTo(cells.active_force! + cells.passive_force!, 0);
      expect(Math.sign(cells.moment!), `${name}: the moment turns the elbow as the moment arm says`).toBe(Math.sign(cells.moment_arm!));
    }
    expect(rows.BIClong!.moment_arm, 'biceps flexes').toBeGreaterThan(0);
    expect(rows.TRIlong!.moment_arm, 'triceps extends').toBeLessThan(0);
    const headers = await page.locator('#mechanics thead th').allTextContents();
    for (const unit of ['(cm)', '(l/l₀)', '(°)', '(l₀/s)', '(N)', '(N·m)']) expect(headers.some((h) => h.includes(unit)), `a header in ${unit}`).toBe(true);
    const net = (await page.locator('#net-moment').textContent()) ?? '';
    expect(await page.locator('#net-moment').isVisible()).toBe(true);
    expect(net).toMatch(/^Elbow at \d+\.\d°: net moment −?\d+\.\d\d N·m, (flexing|extending|balanced)\.$/);
    const sum = Object.values(rows).reduce((total, cells) => total + cells.moment!, 0);
    expect(reading(net.match(/net moment (\S+) N·m/)![1]!), 'the net moment is the muscles’ moments together').toBeCloseTo(sum, 1);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('marks the selected muscle’s row, as the readouts table does', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&select=BICshort');
    const selected = page.locator('#mechanics tbody tr.selected');
    expect(await selected.count()).toBe(1);
    expect(await selected.getAttribute('data-part')).toBe('BICshort');
    expect(await selected.getAttribute('aria-current')).toBe('true');
    await redrawAfter(page, () => page.evaluate(() => window.postMessage({ myomorph: 1, type: 'select', part: 'TRIlat' }, '*')));
    expect(await page.locator('#mechanics tbody tr.selected').getAttribute('data-part')).toBe('TRIlat');
    await page.context().close();
  });

  const SIZES = { desktop: { width: 1280, height: 800 }, phone: { width: 390, height: 844 } };
  for (const [name, viewport] of Object.entries(SIZES)) {
    it(`scrolls within its own box on a ${name}, every column reachable beside the muscle's name`, async () => {
      for (const lang of ['en', 'ru']) {
        const { page } = await openApp(browser, inject('baseUrl'), `?v=1&preset=arm&degree=1&lang=${lang}`, { viewport });
        const fit = await page.evaluate(() => {
          const box = document.getElementById('mechanics-scroll')!;
          const panel = box.closest('details')!;
          const [boxBefore, panelBox] = [box.getBoundingClientRect(), panel.getBoundingClientRect()];
          box.scrollLeft = box.scrollWidth;
          const heads = [...box.querySelectorAll('thead th')].map((th) => th.getBoundingClientRect());
          const name = box.querySelector('tbody th')!.getBoundingClientRect();
          return {
            box: { left: boxBefore.left, right: boxBefore.right },
            panel: { left: panelBox.left, right: panelBox.right, scrollWidth: panel.scrollWidth, clientWidth: panel.clientWidth },
            scrolled: box.scrollLeft,
            columns: heads.length,
            last: { left: heads.at(-1)!.left, right: heads.at(-1)!.right },
            name: { left: name.left, right: name.right },
            pageOverflow: document.documentElement.scrollWidth - document.documentElement.clientWidth,
          };
        });
        const at = `${lang}: ${JSON.stringify(fit)}`;
        expect(fit.columns, at).toBe(1 + FIELDS.length);
        expect(fit.box.left, `${at}: the box starts inside its panel`).toBeGreaterThanOrEqual(fit.panel.left - 0.5);
        expect(fit.box.right, `${at}: the box ends inside its panel`).toBeLessThanOrEqual(fit.panel.right + 0.5);
        expect(fit.panel.scrollWidth, `${at}: the panel scrolls sideways`).toBeLessThanOrEqual(fit.panel.clientWidth);
        expect(fit.pageOverflow, `${at}: the page scrolls sideways`).toBeLessThanOrEqual(0);
        expect(fit.last.right, `${at}: the last column, scrolled to, ends inside the box`).toBeLessThanOrEqual(fit.box.right + 0.5);
        expect(fit.last.left, `${at}: the last column, scrolled to, is in view`).toBeGreaterThanOrEqual(fit.name.right - 0.5);
        expect(Math.abs(fit.name.left - fit.box.left), `${at}: the muscle's name stays at the left`).toBeLessThanOrEqual(1);
        await page.context().close();
      }
    });
  }
});

describe('the plot against the elbow angle', () => {
  it('is drawn for the arm, with a legend for every muscle and arm26, and its marker follows the frame', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1');
    // The curves are computed after the model's first frames, and the plot shown when they come.
    await expect.poll(() => page.locator('#moment-figure').isVisible()).toBe(true);
    const last = await momentPlotPixels(page);
    expect(last.drawn, 'pixels drawn on the plot').toBeGreaterThan(3000);
    const legend = await page.locator('#moment-legend li[data-part]').evaluateAll((items) => items.map((li) => [li.getAttribute('data-part'), li.querySelectorAll('svg').length]));
    expect(legend, 'each muscle: its curve and its arm26 reference').toEqual(ARM_MUSCLES.map((m) => [m, 2]));
    const description = (await page.locator('#moment-plot').getAttribute('aria-label')) ?? '';
    expect(description).toMatch(/^Force and moment of each muscle against the joint angle/);
    for (const muscle of ARM_MUSCLES) expect(description).toContain(`${muscle} `);
    expect(description).toContain('arm26:');
    await redrawAfter(page, () => page.locator('#scrub').fill('0'));
    const first = await momentPlotPixels(page);
    const moved = first.data.filter((v, i) => v !== last.data[i]).length;
    expect(moved, 'the marker moved with the elbow').toBeGreaterThan(20);
    await page.context().close();
  });

  it('is hidden for the fusiform preset, as are the net moment and the moment columns', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm');
    await expect.poll(() => page.locator('#moment-figure').isVisible()).toBe(true);
    await expect.poll(() => page.locator('#force-plot').isVisible()).toBe(true);
    await openModelBy(page, () => page.selectOption('#preset', 'fusiform'));
    expect(await page.locator('#moment-figure').isVisible()).toBe(false);
    expect(await page.locator('#net-moment').isVisible()).toBe(false);
    expect(await page.locator('#mechanics thead th[data-field="moment"]').count()).toBe(0);
    expect(await page.locator('#mechanics tbody tr').count()).toBe(1);
    expect(await page.locator('#force-plot').isVisible(), 'the force-length plot stays').toBe(true);
    await page.context().close();
  });
});

describe('the duration', () => {
  it('set to quasi-static (duration=0) round-trips and makes every velocity 0', async () => {
    const query = '?v=1&preset=arm&degree=1&frame=15&duration=0';
    const { page } = await openApp(browser, inject('baseUrl'), query);
    // Written again after a change, the link keeps the duration, and reopens it.
    await redrawAfter(page, () => page.locator('#labels').check());
    const link = await settledLink(page);
    expect(link).toBe(`${query}&labels=1`);
    const reopened = await openApp(browser, `${inject('baseUrl')}${link}`);
    expect(await reopened.page.locator('#quasi-static').isChecked()).toBe(true);
    expect((await getState(reopened.page)).params.duration).toBe('0');
    await reopened.page.context().close();
    expect(await page.locator('#quasi-static').isChecked()).toBe(true);
    expect(await page.locator('#duration-value').textContent()).toBe('quasi-static');
    const rows = await mechanicsRows(page);
    expect(Object.values(rows).map((cells) => cells.velocity), 'velocities in the table').toEqual(ARM_MUSCLES.map(() => 0));
    const state = await getState(page);
    expect(state.params.duration).toBe('0');
    expect(state.muscles.map((m) => Math.abs(m.velocity)), 'velocities in getState').toEqual(ARM_MUSCLES.map(() => 0));
    // Timed again, the same frame moves: shortening fibres have a velocity.
    await redrawAfter(page, () => page.locator('#quasi-static').uncheck());
    expect(new URLSearchParams(await settledLink(page)).has('duration'), 'back to the default duration').toBe(false);
    const timed = await getState(page);
    expect(timed.muscles.some((m) => Math.abs(m.velocity) > 0.01), JSON.stringify(timed.muscles.map((m) => m.velocity))).toBe(true);
    await page.context().close();
  });

  it('is a control in seconds that the link carries', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1');
    await redrawAfter(page, () => page.locator('#duration').fill('2.5'));
    expect(await page.locator('#duration-value').textContent()).toBe('2.5 s');
    expect(new URLSearchParams(await settledLink(page)).get('duration')).toBe('2.5');
    await redrawAfter(page, () => page.locator('#quasi-static').check());
    expect(new URLSearchParams(await settledLink(page)).get('duration')).toBe('0');
    await redrawAfter(page, () => page.locator('#quasi-static').uncheck());
    expect(new URLSearchParams(await settledLink(page)).get('duration'), 'unticked, the last duration comes back').toBe('2.5');
    await page.context().close();
  });

  it('opens a link made before it existed with the default, and clamps one out of range with a notice', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1&frame=10');
    expect(await page.locator('#status').isVisible(), 'no notice for a link without a duration').toBe(false);
    expect((await getState(page)).params.duration).toBe(String(limits.duration.default));
    expect(Number(await page.inputValue('#duration'))).toBe(limits.duration.default);
    await redrawAfter(page, () => page.locator('#labels').check());
    expect(await settledLink(page), 'written again, the link leaves the default out').toBe('?v=1&preset=arm&degree=1&frame=10&labels=1');
    expect(errors).toEqual([]);
    await page.context().close();

    const clamped = await openApp(browser, inject('baseUrl'), `?v=1&preset=arm&duration=${limits.duration.max * 10}`);
    await expect.poll(() => clamped.page.locator('#status').textContent()).toContain('duration (clamped');
    expect((await getState(clamped.page)).params.duration).toBe(String(limits.duration.max));
    expect(Number(await clamped.page.inputValue('#duration'))).toBe(limits.duration.max);
    await clamped.page.context().close();
  });
});
