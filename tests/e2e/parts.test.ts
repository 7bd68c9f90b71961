// Pointing at parts as a teacher and a student do: clicking the biceps in the arm, hiding the
// humerus, a link that selects a muscle and labels the view, the keyboard, and names the model
// lacks. Where a part is on screen is found as a user would see it: the pixels its selection tint
// changes.

import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { canvasPixels, launch, openApp, pickAt, pixel, redrawAfter, sameColour, settledLink, type Pixels } from './browser';

interface PresetPart {
  name: string;
  notes?: Record<string, { name?: string }>;
}
const ARM = JSON.parse(readFileSync(join(import.meta.dirname, '..', '..', 'rust', 'core', 'src', 'presets', 'arm.json'), 'utf8')) as {
  muscles: PresetPart[];
  bones: PresetPart[];
};

/** The display name the arm preset gives a part in `language`. */
function displayName(name: string, language = 'en'): string {
  const part = [...ARM.muscles, ...ARM.bones].find((p) => p.name === name)!;
  return part.notes?.[language]?.name ?? name;
}

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** The colour of pixel `i` (counting rows from the top left). */
function colourAt(p: Pixels, i: number): number[] {
  return [...p.data.subarray(i * 4, i * 4 + 3)];
}

/** The pixels where two frames of the same size differ. */
function differing(a: Pixels, b: Pixels): boolean[] {
  return Array.from({ length: a.width * a.height }, (_, i) => !sameColour(colourAt(a, i), colourAt(b, i), 0));
}

/** A pixel of `mask` with all of its neighbours within `radius` in it too, nearest the mask's middle. */
function interiorPoint(mask: readonly boolean[], width: number, radius = 3): { x: number; y: number } {
  const height = mask.length / width;
  const inside = (x: number, y: number) => x >= 0 && y >= 0 && x < width && y < height && mask[y * width + x];
  const points: { x: number; y: number }[] = [];
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      let all = true;
      for (let dy = -radius; dy <= radius && all; dy++) for (let dx = -radius; dx <= radius && all; dx++) all = Boolean(inside(x + dx, y + dy));
      if (all) points.push({ x, y });
    }
  }
  expect(points.length, 'pixels deep inside the part').toBeGreaterThan(0);
  const mid = points.reduce((m, p) => ({ x: m.x + p.x / points.length, y: m.y + p.y / points.length }), { x: 0, y: 0 });
  return points.reduce((best, p) => (Math.hypot(p.x - mid.x, p.y - mid.y) < Math.hypot(best.x - mid.x, best.y - mid.y) ? p : best));
}

/** The pixels of the frame where part `name` is seen: those its selection tint changes. */
async function partPixels(query: string, name: string, viewport = { width: 1000, height: 700 }): Promise<{ plain: Pixels; mask: boolean[] }> {
  const plain = await openApp(browser, inject('baseUrl'), query, { viewport });
  const tinted = await openApp(browser, inject('baseUrl'), `${query}&select=${encodeURIComponent(name)}`, { viewport });
  const [a, b] = [await canvasPixels(plain.page), await canvasPixels(tinted.page)];
  await plain.page.context().close();
  await tinted.page.context().close();
  expect([b.width, b.height]).toEqual([a.width, a.height]);
  return { plain: a, mask: differing(a, b) };
}

async function card(page: Page): Promise<{ visible: boolean; part: string | null; role: string | null; name: string | null; about: string | null }> {
  const element = page.locator('#part-card');
  return {
    visible: await element.isVisible(),
    part: await element.getAttribute('data-part'),
    role: await element.getAttribute('data-role'),
    name: await page.locator('#part-card-name').textContent(),
    about: await page.locator('#part-card-about').textContent(),
  };
}

describe('picking', () => {
  it('selects the biceps a user clicks on: the card names it and its readouts row is marked and shown', async () => {
    const { plain, mask } = await partPixels('?v=1&preset=arm', 'BIClong');
    const biceps = interiorPoint(mask, plain.width);
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm');
    await pickAt(page, biceps.x, biceps.y);
    const shown = await card(page);
    expect(shown).toMatchObject({ visible: true, part: 'BIClong', role: 'selection', name: displayName('BIClong') });
    expect(shown.about).toMatch(/^Origin: .+\. Insertion: .+\. Action: .+\.$/);
    const row = page.locator('#readouts tr[data-part="BIClong"]');
    expect(await row.getAttribute('class')).toBe('selected');
    const [rowBox, panelBox] = [(await row.boundingBox())!, (await page.locator('#panel').boundingBox())!];
    expect(rowBox.y >= panelBox.y && rowBox.y + rowBox.height <= panelBox.y + panelBox.height, `row at ${rowBox.y}, panel ${panelBox.y}..${panelBox.y + panelBox.height}`).toBe(true);
    expect(await page.locator('#view').getAttribute('aria-label')).toContain(`Selected: ${displayName('BIClong')}.`);
    expect(new URLSearchParams(await settledLink(page)).get('select')).toBe('BIClong');
    // Empty space clears it.
    await pickAt(page, 10, 10);
    expect((await card(page)).visible).toBe(false);
    expect(await page.locator('#readouts tr.selected').count()).toBe(0);
    expect(new URLSearchParams(await settledLink(page)).has('select')).toBe(false);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('picks what the half-size draft shows while the frame after it is drawn at the canvas\'s size', async () => {
    // Where the biceps lies, in CSS pixels: at one device pixel a CSS pixel the frame is no draft.
    const viewport = { width: 1280, height: 800 };
    const { plain, mask } = await partPixels('?v=1&preset=arm', 'BIClong', viewport);
    const biceps = interiorPoint(mask, plain.width);
    // A retina laptop's canvas, whose first frame is a draft at half its size. The page's clock
    // stands still and moves on only as the test ticks it, an animation frame at a time, so the
    // test says when the page asks for the frame after the draft.
    const context = await browser.newContext({ viewport, deviceScaleFactor: 2 });
    await context.clock.install();
    await context.clock.pauseAt(Date.now() + 1000);
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(error.message));
    await page.goto(`${inject('baseUrl')}?v=1&preset=arm&workers=1`);
    const tick = () => page.clock.runFor(16);
    for (let ticks = 0; !(await page.evaluate(() => 'firstFrameMs' in document.body.dataset)); ticks++) {
      expect(ticks, 'animation frames before the draft came').toBeLessThan(5000);
      await tick();
    }
    const title = (await page.locator('#stats').getAttribute('title')) ?? '';
    const [, width, height] = /^The first frame, a draft of (\d+)×(\d+) pixels/.exec(title) ?? [];
    expect(Number(width) * Number(height), `the first frame, a draft (${title})`).toBeLessThanOrEqual(2 ** 20);
    // The page asks for the full-size frame; the click lands while the draft is still shown (a
    // full-size frame of the arm takes the renderer far longer than a click), so the renderer,
    // which handles calls in turn, picks once it has drawn that frame, from the draft's pixels.
    await tick();
    const box = (await page.locator('#view').boundingBox())!;
    await page.mouse.click(box.x + biceps.x, box.y + biceps.y);
    await page.waitForFunction(() => !('pickPending' in document.body.dataset), undefined, { timeout: 30_000, polling: 20 });
    expect(await page.locator('#part-card').getAttribute('data-part'), 'what the click selected').toBe('BIClong');
    expect(errors).toEqual([]);
    await context.close();
  });

  it('takes a drag for orbiting, not for a click', async () => {
    const { plain, mask } = await partPixels('?v=1&preset=arm', 'BIClong');
    const biceps = interiorPoint(mask, plain.width);
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm');
    const box = (await page.locator('#view').boundingBox())!;
    await page.mouse.move(box.x + biceps.x, box.y + biceps.y);
    await page.mouse.down();
    await redrawAfter(page, () => page.mouse.move(box.x + biceps.x + 40, box.y + biceps.y, { steps: 4 }));
    await page.mouse.up();
    const link = new URLSearchParams(await settledLink(page));
    expect(link.has('cam'), 'the drag orbits').toBe(true);
    expect(link.has('select'), 'and selects nothing').toBe(false);
    expect((await card(page)).visible).toBe(false);
    await page.context().close();
  });

  it('selects from the keyboard: ] highlights the first muscle, Enter selects it, Escape clears', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm');
    await page.focus('#view');
    await page.keyboard.press(']');
    expect(await card(page)).toMatchObject({ visible: true, part: 'BIClong', role: 'highlight' });
    await page.keyboard.press(']');
    expect((await card(page)).part).toBe('BICshort');
    await page.keyboard.press('[');
    await redrawAfter(page, () => page.keyboard.press('Enter'));
    expect(await card(page)).toMatchObject({ visible: true, part: 'BIClong', role: 'selection' });
    expect(await page.locator('#view').getAttribute('aria-label')).toContain(`Selected: ${displayName('BIClong')}.`);
    expect(new URLSearchParams(await settledLink(page)).get('select')).toBe('BIClong');
    await redrawAfter(page, () => page.keyboard.press('Escape'));
    expect((await card(page)).visible).toBe(false);
    expect(new URLSearchParams(await settledLink(page)).has('select')).toBe(false);
    await page.context().close();
  });
});

describe('hiding', () => {
  it('hides the humerus: its pixels are gone, it cannot be picked, and the readouts keep every muscle', async () => {
    const { plain, mask } = await partPixels('?v=1&preset=arm', 'humerus');
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm');
    await redrawAfter(page, () => page.locator('#part-groups input[data-part="humerus"]').uncheck());
    const hidden = await canvasPixels(page);
    const changed = differing(plain, hidden);
    const humerus = mask.filter(Boolean).length;
    const gone = mask.filter((m, i) => m && changed[i]).length;
    expect(humerus, 'humerus pixels').toBeGreaterThan(500);
    expect(gone / humerus, `${gone} of ${humerus} humerus pixels changed`).toBeGreaterThan(0.95);
    const point = interiorPoint(mask, plain.width);
    expect(sameColour(pixel(hidden, point.x, point.y), pixel(plain, point.x, point.y)), 'the humerus pixel picked').toBe(false);
    await pickAt(page, point.x, point.y);
    expect((await card(page)).part, 'what a click where the humerus was selects').not.toBe('humerus');
    expect(await page.locator('#readouts tbody tr').count()).toBe(ARM.muscles.length);
    expect(new URLSearchParams(await settledLink(page)).get('hide')).toBe('humerus');
    await page.context().close();
  });

  it('isolates the selection with the parts it attaches to, and shows all again', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&select=BIClong');
    const before = await canvasPixels(page);
    await redrawAfter(page, () => page.click('#isolate'));
    const shown = await page.locator('#part-groups input:checked').evaluateAll((inputs) => inputs.map((i) => i.getAttribute('data-part')));
    // The long head arises from the scapula, which the arm leaves out: it attaches to bones only.
    const bones = ARM.bones.map((b) => b.name);
    expect(shown[0]).toBe('BIClong');
    expect(shown.length, `shown: ${shown.join(', ')}`).toBeGreaterThan(1);
    expect(shown.slice(1).every((name) => bones.includes(name!)), `shown: ${shown.join(', ')}`).toBe(true);
    expect(new URLSearchParams(await settledLink(page)).get('isolate')).toBe('BIClong');
    const isolated = await canvasPixels(page);
    const background = pixel(before, 1, 1);
    const drawn = (p: Pixels) => Array.from({ length: p.width * p.height }, (_, i) => i).filter((i) => !sameColour(colourAt(p, i), background, 8)).length;
    expect(drawn(isolated), 'fewer pixels drawn').toBeLessThan(drawn(before));
    await redrawAfter(page, () => page.click('#show-all'));
    expect(await page.locator('#part-groups input:not(:checked)').count()).toBe(0);
    const link = new URLSearchParams(await settledLink(page));
    expect([link.has('isolate'), link.has('hide')]).toEqual([false, false]);
    await page.context().close();
  });
});

describe('links naming parts', () => {
  it('open with the muscle selected and every muscle labelled, apart and inside the view', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&select=BIClong&labels=1');
    expect(await card(page)).toMatchObject({ visible: true, part: 'BIClong', name: displayName('BIClong') });
    expect(await page.locator('#view-labels').isVisible()).toBe(true);
    const labels = await page.locator('#view-labels g.label').evaluateAll((groups) =>
      groups.map((g) => {
        const box = g.querySelector('rect')!.getBoundingClientRect();
        return { part: g.getAttribute('data-part'), text: g.textContent, selected: g.classList.contains('selected'), x: box.x, y: box.y, right: box.right, bottom: box.bottom };
      }),
    );
    expect(labels.map((l) => l.part).sort()).toEqual(ARM.muscles.map((m) => m.name).sort());
    for (const label of labels) expect(label.text).toBe(displayName(label.part!));
    expect(labels.filter((l) => l.selected).map((l) => l.part)).toEqual(['BIClong']);
    const view = (await page.locator('#view').boundingBox())!;
    for (const l of labels) {
      expect(l.x >= view.x && l.y >= view.y && l.right <= view.x + view.width && l.bottom <= view.y + view.height, `${l.part} inside the view`).toBe(true);
    }
    for (const [i, a] of labels.entries()) {
      for (const b of labels.slice(i + 1)) expect(a.x < b.right && b.x < a.right && a.y < b.bottom && b.y < a.bottom, `${a.part} and ${b.part} overlap`).toBe(false);
    }
    expect(await page.locator('#view-labels').evaluate((svg) => getComputedStyle(svg).pointerEvents)).toBe('none');
    expect(errors).toEqual([]);
    expect(await page.evaluate(() => (window as unknown as { cspViolations: string[] }).cspViolations)).toEqual([]);
    await page.context().close();
  });

  it('move the labels with the muscles frame by frame, in the page language', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&labels=1&degree=1&frame=0&lang=ru');
    const anchor = () => page.locator('#view-labels g[data-part="BIClong"] line').evaluate((line) => [line.getAttribute('x1'), line.getAttribute('y1')].map(Number));
    const relaxed = await anchor();
    await redrawAfter(page, () => page.locator('#scrub').fill('29'));
    const contracted = await anchor();
    expect(Math.hypot(contracted[0]! - relaxed[0]!, contracted[1]! - relaxed[1]!), `anchor ${relaxed} then ${contracted}`).toBeGreaterThan(5);
    expect(await page.locator('#view-labels g[data-part="BIClong"] text').textContent()).toBe(displayName('BIClong', 'ru'));
    await redrawAfter(page, () => page.locator('#labels').uncheck());
    expect(await page.locator('#view-labels').isVisible()).toBe(false);
    expect(new URLSearchParams(await settledLink(page)).has('labels')).toBe(false);
    await page.context().close();
  });

  it('ignore part names the model lacks, with a notice, and a new model drops those it lacks', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&select=FDS&hide=humerus,tibia');
    const status = (await page.locator('#status').textContent()) ?? '';
    expect(status).toContain('select (ignored: "FDS" is not a part of');
    expect(status).toContain('hide (ignored: "tibia" is not a part of');
    let link = new URLSearchParams(await settledLink(page));
    expect([link.get('select'), link.get('hide')]).toEqual([null, 'humerus']);
    await redrawAfter(page, () => page.locator('#part-groups input[data-part="BIClong"]').uncheck());
    await redrawAfter(page, () => page.selectOption('#preset', 'biceps'));
    await page.waitForFunction(() => !document.querySelector('#part-groups input[data-part="humerus"]'));
    link = new URLSearchParams(await settledLink(page));
    expect(link.has('hide'), `the biceps has no humerus: ${link}`).toBe(false);
    await page.context().close();
  });

  it('name the parts of the model file they open, not of the preset shown while it loads', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&model=/tests/fixtures/obj/cornell_box.obj&select=tall_block&hide=light');
    await expect.poll(() => page.locator('#status').textContent()).toMatch(/^Opened cornell_box\.obj: /);
    expect(await card(page)).toMatchObject({ visible: true, part: 'tall_block', name: 'tall_block' });
    expect(await page.locator('#part-card-kind').textContent()).toBe('Surface');
    expect(await page.locator('#part-groups input[data-part="light"]').isChecked()).toBe(false);
    const link = new URLSearchParams(await settledLink(page));
    expect([link.get('select'), link.get('hide')]).toEqual(['tall_block', 'light']);
    await page.context().close();
  });

  it('carry names with spaces and what a user hides, and reopen them', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=biceps&select=biceps%20long%20head');
    expect((await card(page)).part).toBe('biceps long head');
    await redrawAfter(page, () => page.locator('#part-groups input[data-part="biceps short head"]').uncheck());
    const link = await settledLink(page);
    expect(link).toContain('hide=biceps%20short%20head');
    const reopened = await openApp(browser, `${inject('baseUrl')}${link}`);
    expect(await settledLink(reopened.page)).toBe(link);
    expect(await reopened.page.locator('#part-groups input[data-part="biceps short head"]').isChecked()).toBe(false);
    await page.context().close();
    await reopened.page.context().close();
  });
});
