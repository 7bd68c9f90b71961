// The viewer as a student uses it: opening files, moving lights, scrubbing, exporting, the
// keyboard, languages and small screens.

import { mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { PNG } from 'pngjs';
import limits from '../../web/limits.json';
import { animationFrames, canvasPixels, launch, openApp, openModelBy, orbitStep, pixel, redrawAfter, sameColour, settledLink, settledView, silhouette, type Pixels } from './browser';

const FIXTURES = join(import.meta.dirname, '..', 'fixtures');
const INVALID_OBJ = ['issue-140-zero-face-idx.obj', 'invalid-relative-vertex-index.obj', 'invalid-relative-texture-index.obj', 'test-nan.obj'];
const INVALID_GLTF = ['invalid-accessor-past-view.gltf', 'invalid-external-buffer.gltf', 'invalid-index-out-of-range.gltf', 'invalid-json.gltf', 'invalid-truncated.glb'];

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/**
 * Records every volume the readouts table shows, from the page's first frame on (a `beforeLoad`
 * script): each frame's volumes are measured once it is on screen, and the table must never
 * show one without them.
 */
function recordVolumes(): void {
  const shown: string[] = [];
  (window as unknown as { volumesShown: string[] }).volumesShown = shown;
  new MutationObserver(() => {
    for (const cell of document.querySelectorAll('#readouts tbody tr td:nth-child(3)')) shown.push(cell.firstChild?.textContent ?? '');
  }).observe(document, { childList: true, subtree: true });
}

/** Every volume the table has shown ([recordVolumes]), at least `atLeast` of them, was measured. */
async function expectEveryVolumeMeasured(page: Page, atLeast: number): Promise<void> {
  const shown = await page.evaluate(() => (window as unknown as { volumesShown: string[] }).volumesShown);
  expect(shown.length).toBeGreaterThanOrEqual(atLeast);
  for (const volume of shown) {
    expect(volume).toMatch(/^\d+\.\d\d cm³$/);
    // A volume not measured reads 0.00 (NaN crosses from the worker as null).
    expect(Number.parseFloat(volume), volume).toBeGreaterThan(0);
  }
}

function differing(a: Pixels, b: Pixels): number {
  let count = 0;
  for (let i = 0; i < a.data.length; i += 4) if (a.data[i] !== b.data[i] || a.data[i + 1] !== b.data[i + 1] || a.data[i + 2] !== b.data[i + 2]) count++;
  return count;
}

/**
 * The times in milliseconds of the frames in a WebM file (its SimpleBlocks, and the Blocks of its
 * BlockGroups), read by walking its EBML elements and stepping into the Segment, its Clusters and
 * their BlockGroups.
 */
function webmFrameTimes(file: Uint8Array): number[] {
  const CONTAINERS = [0x18538067, 0x1f43b675, 0xa0]; // Segment, Cluster, BlockGroup
  const CLUSTER_TIMESTAMP = 0xe7;
  const BLOCK = 0xa1;
  const SIMPLE_BLOCK = 0xa3;
  const vint = (at: number, keepMarker: boolean): { value: number; length: number } => {
    const first = file[at]!;
    const length = Math.clz32(first) - 23;
    let value = keepMarker ? first : first & (0xff >> length);
    for (let i = 1; i < length; i++) value = value * 256 + file[at + i]!;
    return { value, length };
  };
  const times: number[] = [];
  let clusterTime = 0;
  for (let at = 0; at < file.length; ) {
    const id = vint(at, true);
    const size = vint(at + id.length, false);
    at += id.length + size.length;
    if (CONTAINERS.includes(id.value)) continue;
    if (id.value === CLUSTER_TIMESTAMP) {
      clusterTime = 0;
      for (let i = 0; i < size.value; i++) clusterTime = clusterTime * 256 + file[at + i]!;
    }
    if (id.value === SIMPLE_BLOCK || id.value === BLOCK) {
      const track = vint(at, false);
      // The block's timestamp: a signed 16-bit offset from its cluster's, after the track number.
      const relative = (((file[at + track.length]! << 8) | file[at + track.length + 1]!) << 16) >> 16;
      times.push(clusterTime + relative);
    }
    at += size.value;
  }
  return times;
}

/**
 * The times in milliseconds of the frames of an MP4 file's first track: its sample durations
 * (the `stts` box) in its media timescale (`mdhd`), read by walking the boxes on the way.
 */
function mp4FrameTimes(file: Uint8Array): number[] {
  const view = new DataView(file.buffer, file.byteOffset, file.byteLength);
  const CONTAINERS = ['moov', 'trak', 'mdia', 'minf', 'stbl'];
  let timescale = 0;
  const durations: number[] = [];
  const walk = (from: number, to: number): void => {
    for (let at = from; at + 8 <= to; ) {
      const size = view.getUint32(at);
      const type = String.fromCharCode(...file.subarray(at + 4, at + 8));
      if (CONTAINERS.includes(type)) walk(at + 8, at + size);
      // Version 0 of mdhd: flags, creation and modification times, then the timescale.
      if (type === 'mdhd' && !timescale) timescale = view.getUint32(at + 20);
      if (type === 'stts' && !durations.length) {
        const entries = view.getUint32(at + 12);
        for (let e = 0; e < entries; e++) {
          const count = view.getUint32(at + 16 + 8 * e);
          const delta = view.getUint32(at + 20 + 8 * e);
          for (let i = 0; i < count; i++) durations.push(delta);
        }
      }
      at += size;
    }
  };
  walk(0, file.length);
  let t = 0;
  return durations.map((d) => {
    const start = Math.round((1000 * t) / timescale);
    t += d;
    return start;
  });
}

/**
 * Plays a video file (`type` its MIME type) in a video element of the page, as a user's browser
 * would, and returns the picture shown at each of the given times (seconds) as pixels.
 */
async function playVideo(page: Page, file: Uint8Array, type: string, times: number[]): Promise<Pixels[]> {
  const pngs = await page.evaluate(
    async ({ base64, type, times }) => {
      const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
      const video = document.createElement('video');
      video.muted = true;
      video.src = URL.createObjectURL(new Blob([bytes], { type }));
      await new Promise((resolve, reject) => {
        video.onloadeddata = resolve;
        video.onerror = () => reject(new Error(`the video does not play: ${video.error?.message}`));
      });
      const images: string[] = [];
      for (const time of times) {
        // 'seeked' comes before the frame there is on the video element for drawImage, so wait
        // for the frame itself: the first presented whose media time is that of the frame
        // shown at `time` (the frames are 1/30 s apart and start at 0).
        const wanted = Math.floor(time * 30) / 30;
        await new Promise<void>((resolve) => {
          const onFrame = (_now: number, frame: { mediaTime: number }) => {
            if (Math.abs(frame.mediaTime - wanted) < 0.005) resolve();
            else video.requestVideoFrameCallback(onFrame);
          };
          video.requestVideoFrameCallback(onFrame);
          video.currentTime = time;
        });
        const canvas = new OffscreenCanvas(video.videoWidth, video.videoHeight);
        canvas.getContext('2d')!.drawImage(video, 0, 0);
        const png = new Uint8Array(await (await canvas.convertToBlob({ type: 'image/png' })).arrayBuffer());
        images.push(btoa(Array.from(png, (b) => String.fromCharCode(b)).join('')));
      }
      URL.revokeObjectURL(video.src);
      return images;
    },
    { base64: Buffer.from(file).toString('base64'), type, times },
  );
  return pngs.map((base64) => {
    const png = PNG.sync.read(Buffer.from(base64, 'base64'));
    return { width: png.width, height: png.height, data: new Uint8Array(png.data) };
  });
}

/** Opens `file` with the file input `selector`, and waits until the view shows the model it opened. */
async function upload(page: Page, file: string, selector = '#upload'): Promise<void> {
  await openModelBy(page, () => page.setInputFiles(selector, file));
}

/** Mean brightness of the muscle's pixels in a vertical band of the canvas (fractions of width). */
function bandBrightness(p: Pixels, background: readonly number[], from: number, to: number): number {
  let sum = 0;
  let n = 0;
  for (let y = 0; y < p.height; y++) {
    for (let x = Math.floor(from * p.width); x < to * p.width; x++) {
      const c = pixel(p, x, y);
      if (sameColour(c, background, 8)) continue;
      sum += c[0] + c[1] + c[2];
      n++;
    }
  }
  return n ? sum / n : 0;
}

describe('opening files', () => {
  it('renders every valid OBJ fixture and refuses the invalid ones, keeping the previous model', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'));
    const objs = readdirSync(join(FIXTURES, 'obj')).filter((f) => f.endsWith('.obj'));
    expect(objs.length).toBeGreaterThan(10);
    for (const file of objs.filter((f) => !INVALID_OBJ.includes(f))) {
      await upload(page, join(FIXTURES, 'obj', file));
      expect(await page.locator('#alert').isVisible(), `${file}: ${await page.locator('#alert').textContent()}`).toBe(false);
      expect(await page.locator('#status').textContent()).toContain(file);
      const image = await canvasPixels(page);
      expect(silhouette(image, pixel(image, 1, 1)).count, `${file} drew nothing`).toBeGreaterThan(50);
    }
    await upload(page, join(FIXTURES, 'obj', 'catmark_torus_creases0.obj'));
    const torus = await canvasPixels(page);
    for (const file of INVALID_OBJ) {
      await page.setInputFiles('#upload', join(FIXTURES, 'obj', file));
      const alert = page.locator('#alert');
      await expect.poll(() => alert.isVisible(), { message: file }).toBe(true);
      const text = (await alert.textContent()) ?? '';
      expect(text, file).toContain(file);
      expect(text, file).toMatch(/line \d+/);
      expect(differing(torus, await canvasPixels(page)), `${file} changed the picture`).toBe(0);
      await page.click('#alert-dismiss');
    }
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('opens glTF and GLB, morphing to a morph target, and refuses broken ones', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    await upload(page, join(FIXTURES, 'gltf', 'morph-cube.gltf'));
    await redrawAfter(page, () => page.locator('#scrub').fill('0'));
    const relaxed = await canvasPixels(page);
    await redrawAfter(page, () => page.locator('#degree').fill('1'));
    expect(differing(relaxed, await canvasPixels(page)), 'pixels changed by morphing to the target').toBeGreaterThan(500);
    await upload(page, join(FIXTURES, 'gltf', 'three-cubes.glb'));
    expect(await page.locator('#status').textContent()).toContain('three-cubes.glb');
    for (const file of INVALID_GLTF) {
      await page.setInputFiles('#upload', join(FIXTURES, 'gltf', file));
      await expect.poll(() => page.locator('#alert').isVisible(), { message: file }).toBe(true);
      expect(await page.locator('#alert').textContent()).toContain(file);
      await page.click('#alert-dismiss');
    }
    await page.context().close();
  });

  it('opens a file dropped on the page and refuses one over the size limit', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const text = readFileSync(join(FIXTURES, 'obj', 'catmark_torus_creases0.obj'), 'utf8');
    await openModelBy(page, () =>
      page.evaluate((contents) => {
        const data = new DataTransfer();
        data.items.add(new File([contents], 'dropped-torus.obj', { type: 'text/plain' }));
        document.getElementById('view')!.dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true }));
      }, text),
    );
    expect(await page.locator('#status').textContent()).toContain('dropped-torus.obj');
    // One mebibyte over the limit, which the page names in (binary) megabytes: 50 MB.
    const huge = join(mkdtempSync(join(tmpdir(), 'myomorph-')), 'huge.obj');
    writeFileSync(huge, Buffer.alloc(limits.fileBytes.max + 2 ** 20, 32));
    await page.setInputFiles('#upload', huge);
    await expect.poll(() => page.locator('#alert').isVisible()).toBe(true);
    expect(await page.locator('#alert').textContent()).toContain('huge.obj');
    expect(await page.locator('#alert').textContent()).toContain(`${limits.fileBytes.max / 2 ** 20} MB`);
    await page.context().close();
  });

  it('refuses a model too large to frame, one of triangles without area and a Myomorph model cut short, saying why, keeping the one shown', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const shown = await canvasPixels(page);
    const folder = mkdtempSync(join(tmpdir(), 'myomorph-'));
    // A cube a million kilometres on a side even in millimetres, the unit guessed for its size.
    const h = 5e11;
    const corners = Array.from({ length: 8 }, (_, i) => `v ${i & 1 ? h : -h} ${i & 2 ? h : -h} ${i & 4 ? h : -h}`);
    const faces = ['1 3 4 2', '5 6 8 7', '1 2 6 5', '3 7 8 4', '1 5 7 3', '2 4 8 6'].map((f) => `f ${f}`);
    writeFileSync(join(folder, 'survey.obj'), [...corners, ...faces].join('\n'));
    writeFileSync(join(folder, 'arm.json'), '{"format": "myomorph", "version": 1, "muscles": [');
    writeFileSync(join(folder, 'line.obj'), 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n');
    for (const [file, says] of [
      ['survey.obj', 'the camera can frame even read in millimetres'],
      ['arm.json', 'line 1, column 49'],
      ['line.obj', 'none of its triangles has any area'],
    ] as const) {
      await page.setInputFiles('#upload', join(folder, file));
      const alert = page.locator('#alert');
      await expect.poll(() => alert.isVisible(), { message: file }).toBe(true);
      expect(await alert.textContent()).toContain(`${file}: `);
      expect(await alert.textContent()).toContain(says);
      expect(differing(shown, await canvasPixels(page)), `${file} changed the picture`).toBe(0);
      await page.click('#alert-dismiss');
    }
    await page.context().close();
  });

  it('says it is reading the file, then opening it, then what it opened', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    await page.evaluate(() => {
      const status = document.getElementById('status')!;
      const seen: string[] = [];
      (window as unknown as { statuses: string[] }).statuses = seen;
      new MutationObserver(() => seen.push(status.textContent ?? '')).observe(status, { childList: true, characterData: true, subtree: true });
    });
    await upload(page, join(FIXTURES, 'obj', 'catmark_torus_creases0.obj'));
    const seen = await page.evaluate(() => (window as unknown as { statuses: string[] }).statuses);
    const step = (pattern: RegExp) => seen.findIndex((text) => pattern.test(text));
    const steps = [step(/^Loading catmark_torus_creases0\.obj/), step(/^Opening catmark_torus_creases0\.obj/), step(/^Opened catmark_torus_creases0\.obj/)];
    expect(steps.every((i) => i >= 0) && steps[0]! < steps[1]! && steps[1]! < steps[2]!, JSON.stringify(seen)).toBe(true);
    await page.context().close();
  });

  it('reads a mesh in the unit its size suggests, or the one the user picks, and frames it alike', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const status = page.locator('#status');
    // The volume cell's figure, above the change from relaxed.
    const volume = () => page.locator('#readouts tbody tr td:nth-child(3)').first().evaluate((cell) => cell.firstChild?.textContent);
    // cube.obj is 2 units on a side: metres, by its size.
    await upload(page, join(FIXTURES, 'obj', 'cube.obj'));
    expect(await status.textContent()).toMatch(/read in metres\.$/);
    expect(await volume()).toBe('8000000.00 cm³');
    const background = pixel(await canvasPixels(page), 1, 1);
    const inMetres = silhouette(await canvasPixels(page), background);
    // Picked: millimetres. The file is read again, 8 mm³ now, and framed as before.
    await openModelBy(page, () => page.selectOption('#units', 'mm'));
    expect(await status.textContent()).toMatch(/read in millimetres\.$/);
    expect(await volume()).toBe('0.01 cm³');
    const inMillimetres = silhouette(await canvasPixels(page), background);
    for (const edge of ['minX', 'maxX', 'minY', 'maxY'] as const) {
      expect(Math.abs(inMillimetres[edge] - inMetres[edge]), `${edge}: ${inMillimetres[edge]} in mm, ${inMetres[edge]} in m`).toBeLessThanOrEqual(2);
    }
    expect(new URLSearchParams(await settledLink(page)).get('units')).toBe('mm');
    // Guessed: a 200-unit cube is millimetres, 0.2 m on a side.
    await openModelBy(page, () => page.selectOption('#units', 'auto'));
    const folder = mkdtempSync(join(tmpdir(), 'myomorph-units-'));
    const big = readFileSync(join(FIXTURES, 'obj', 'cube.obj'), 'utf8').replace(/^v (.*)$/gm, (_, xyz: string) => `v ${xyz.trim().split(/\s+/).map((c) => Number(c) * 100).join(' ')}`);
    writeFileSync(join(folder, 'segmented-muscle.obj'), big);
    await upload(page, join(folder, 'segmented-muscle.obj'));
    expect(await status.textContent()).toMatch(/^Opened segmented-muscle\.obj: .* read in millimetres\.$/);
    expect(await volume()).toBe('8000.00 cm³');
    expect(await page.locator('#alert').isVisible()).toBe(false);
    await page.context().close();
  });

  it('says how small a model too small to fill the view is, and which unit to look at', async () => {
    const { page, errors } = await openApp(browser, inject('baseUrl'));
    const status = page.locator('#status');
    const folder = mkdtempSync(join(tmpdir(), 'myomorph-small-'));
    // cube.obj is 2 units on a side; this one half a unit: half a metre, by its size.
    const half = readFileSync(join(FIXTURES, 'obj', 'cube.obj'), 'utf8').replace(/^v (.*)$/gm, (_, xyz: string) => `v ${xyz.trim().split(/\s+/).map((c) => Number(c) / 4).join(' ')}`);
    writeFileSync(join(folder, 'half.obj'), half);
    await upload(page, join(folder, 'half.obj'));
    expect(await status.textContent()).toMatch(/^Opened half\.obj: .* read in metres\.$/);
    const inMetres = await canvasPixels(page);
    const framed = silhouette(inMetres, pixel(inMetres, 1, 1));
    // Read in millimetres it is 0.87 mm across, less than the 2 mm the view frames whole, and
    // the status line says so.
    await openModelBy(page, () => page.selectOption('#units', 'mm'));
    expect(await status.textContent()).toMatch(
      /read in millimetres\. It is only 0\.87 mm across, too small to fill the view: if its coordinates are not in millimetres, choose their unit under “Mesh units”\.$/,
    );
    // Framed as a model 2 mm across would be, it is less than half as wide as framed in metres.
    const shown = await canvasPixels(page);
    const small = silhouette(shown, pixel(shown, 1, 1));
    expect(small.count, 'the small model is drawn').toBeGreaterThan(0);
    expect(small.width * 2, `${small.width} pixels wide, ${framed.width} framed`).toBeLessThan(framed.width);
    // Back in metres it fills the view again, and there is nothing more to say.
    await openModelBy(page, () => page.selectOption('#units', 'm'));
    expect(await status.textContent()).toMatch(/read in metres\.$/);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('takes a second OBJ as the contracted shape of the first, and keeps it in other units', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1');
    const folder = mkdtempSync(join(tmpdir(), 'myomorph-contracted-'));
    // The torus squeezed along x and stretched along y, its volume kept: narrower on screen,
    // where a mesh muscle without a contracted shape would shorten along its axis and bulge.
    const torus = readFileSync(join(FIXTURES, 'obj', 'catmark_torus_creases0.obj'), 'utf8');
    const stretched = torus.replace(/^v (\S+) (\S+) (\S+)/gm, (_, x: string, y: string, z: string) => `v ${Number(x) / 1.25} ${Number(y) * 1.25} ${z}`);
    writeFileSync(join(folder, 'torus-contracted.obj'), stretched);
    await upload(page, join(FIXTURES, 'obj', 'catmark_torus_creases0.obj'));
    await upload(page, join(folder, 'torus-contracted.obj'), '#upload-contracted');
    expect(await page.locator('#alert').isVisible()).toBe(false);
    expect(await page.locator('#status').textContent()).toMatch(/^Opened torus-contracted\.obj: 1 muscle,/);
    // Read again in centimetres, both files: the status names the model's own file.
    await openModelBy(page, () => page.selectOption('#units', 'cm'));
    expect(await page.locator('#status').textContent()).toMatch(/^Opened catmark_torus_creases0\.obj: 1 muscle, .* read in centimetres\.$/);
    expect(await page.locator('#alert').isVisible()).toBe(false);
    // The last frame, shown, is still the squeezed shape: narrower than the first.
    expect(await page.locator('#frame-number').textContent()).toBe('30 of 30');
    const shown = await canvasPixels(page);
    const background = pixel(shown, 1, 1);
    const last = silhouette(shown, background);
    await redrawAfter(page, () => page.locator('#scrub').fill('0'));
    const first = silhouette(await canvasPixels(page), background);
    expect(last.width / first.width, `widths ${first.width} → ${last.width}`).toBeLessThan(0.9);
    await page.context().close();
  });
});

describe('lights, playback and export', () => {
  it('brightens the side a light moves to', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&shading=phong&lights=0,0.05,0.3,1,ffffff&ambient=0.05');
    const before = await canvasPixels(page);
    const background = pixel(before, 1, 1);
    await redrawAfter(page, () => page.locator('#light-x-number').fill('-0.4'));
    const after = await canvasPixels(page);
    // Left end minus right end of the muscle: about even with the light in front, clearly
    // positive once the light has moved to the left.
    const lean = (p: Pixels) => bandBrightness(p, background, 0.05, 0.3) - bandBrightness(p, background, 0.7, 0.95);
    expect(Math.abs(lean(before)), 'left/right imbalance with the light in front').toBeLessThan(20);
    expect(lean(after), 'left end brighter than the right after the light moved left').toBeGreaterThan(40);
    await page.context().close();
  });

  it('drags a light by its marker', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const box = (await page.locator('#view').boundingBox())!;
    const marker = await page.evaluate(() => {
      const link = new URLSearchParams(location.search);
      return link.get('lights');
    });
    expect(marker).toBeNull();
    // The default light sits up and to the right; find its marker as the brightest small spot.
    const image = await canvasPixels(page);
    let best = { x: 0, y: 0, v: 0 };
    for (let y = 0; y < image.height / 2; y++) {
      for (let x = image.width / 2; x < image.width; x++) {
        const [r, g, b] = pixel(image, x, y);
        if (r + g + b > best.v) best = { x, y, v: r + g + b };
      }
    }
    expect(best.v).toBeGreaterThan(700);
    await page.mouse.move(box.x + best.x, box.y + best.y);
    await page.mouse.down();
    await redrawAfter(page, () => page.mouse.move(box.x + best.x - 200, box.y + best.y, { steps: 5 }));
    await page.mouse.up();
    const lights = new URLSearchParams(await settledLink(page)).get('lights') ?? '';
    expect(Number(lights.split(',')[0]), `lights=${lights}`).toBeLessThan(0.12);
    await page.context().close();
  });

  it('changes the silhouette when the frame is scrubbed, stepped or picked from the filmstrip', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=8');
    const background = pixel(await canvasPixels(page), 1, 1);
    const last = silhouette(await canvasPixels(page), background);
    await redrawAfter(page, () => page.locator('#scrub').fill('0'));
    const first = silhouette(await canvasPixels(page), background);
    expect(first.width).toBeGreaterThan(last.width);
    expect(await page.locator('#frame-number').textContent()).toBe('1 of 8');
    await redrawAfter(page, () => page.click('#next-frame'));
    expect(await page.locator('#frame-number').textContent()).toBe('2 of 8');
    await expect.poll(() => page.locator('.thumb').count()).toBe(8);
    await redrawAfter(page, () => page.click('.thumb[data-frame="5"]'));
    expect(await page.locator('#frame-number').textContent()).toBe('6 of 8');
    expect(await page.locator('.thumb[data-frame="5"]').getAttribute('aria-selected')).toBe('true');
    await page.context().close();
  });

  it('plays and pauses', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=60&frame=0');
    await page.click('#play');
    await expect.poll(async () => (await page.locator('#frame-number').textContent()) !== '1 of 60').toBe(true);
    await page.click('#play');
    const paused = await page.locator('#frame-number').textContent();
    await animationFrames(page, 20);
    expect(await page.locator('#frame-number').textContent()).toBe(paused);
    await page.context().close();
  });

  it('says what to raise when Play has nothing to play, and nothing once it has', async () => {
    // A plain link opens at degree 0: every frame is the relaxed muscle.
    const { page, errors } = await openApp(browser, inject('baseUrl'));
    const status = page.locator('#status');
    await page.click('#play');
    await expect.poll(() => status.textContent()).toBe('Nothing moves: with Degree at 0% every frame shows the relaxed muscle. Raise Degree to see it contract.');
    await page.click('#play');
    // Isometric, the control is the tension; a contraction to play, and the line says nothing of it.
    await page.selectOption('#type', 'isometric');
    await page.click('#play');
    await expect.poll(() => status.textContent()).toContain('with Tension at 0%');
    await page.click('#play');
    await page.locator('#degree').fill('0.5');
    await page.evaluate(() => (document.getElementById('status')!.textContent = ''));
    await page.click('#play');
    await expect.poll(async () => (await page.locator('#frame-number').textContent()) !== '30 of 30').toBe(true);
    expect(await status.textContent()).toBe('');
    await page.click('#play');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('exports the frame as a PNG with the pixels shown on screen', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
    expect(download.suggestedFilename()).toBe('myomorph-frame-30.png');
    const png = PNG.sync.read(readFileSync((await download.path())!));
    // The statistics line lies over the view; the screenshot should show the frame alone.
    await page.evaluate(() => (document.getElementById('stats')!.style.visibility = 'hidden'));
    const shot = PNG.sync.read(await page.locator('#view').screenshot());
    expect([png.width, png.height]).toEqual([shot.width, shot.height]);
    const toPixels = (p: PNG): Pixels => ({ width: p.width, height: p.height, data: new Uint8Array(p.data) });
    expect(differing(toPixels(shot), toPixels(png)), 'pixels that differ between the PNG and the screen').toBe(0);
    await page.context().close();
  });

  for (const format of ['webm', 'mp4'] as const) {
    it(`records the whole contraction as ${format === 'webm' ? 'WebM' : 'MP4'} with every frame shown`, async () => {
      // The MP4 one on a view of odd size, which H.264 cannot code whole.
      const viewport = format === 'webm' ? { width: 1000, height: 700 } : { width: 1001, height: 701 };
      const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=6&aa=0', { viewport });
      const last = await canvasPixels(page);
      await redrawAfter(page, () => page.locator('#scrub').fill('0'));
      const first = await canvasPixels(page);
      if (format === 'mp4') expect(first.width % 2 === 1 || first.height % 2 === 1, `view ${first.width}×${first.height}`).toBe(true);
      const drawn = await page.evaluate(() => Number(document.body.dataset.frames));
      const button = format === 'webm' ? '#export-video' : '#export-mp4';
      const [download] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.click(button)]);
      expect(download.suggestedFilename()).toBe(`myomorph-contraction.${format}`);
      const file = readFileSync((await download.path())!);
      // Every frame, one every 1/30 s at speed 1 (to the millisecond).
      const times = [0, 33, 67, 100, 133, 167];
      if (format === 'webm') {
        expect([...file.subarray(0, 4)], 'WebM files start with the EBML magic').toEqual([0x1a, 0x45, 0xdf, 0xa3]);
        expect(webmFrameTimes(file), 'frame times in the video').toEqual(times);
      } else {
        expect(file.subarray(4, 8).toString(), 'MP4 files start with an ftyp box').toBe('ftyp');
        expect(mp4FrameTimes(file), 'frame times in the video').toEqual(times);
      }
      expect(await page.locator('#frame-number').textContent(), 'the shown frame is restored').toBe('1 of 6');
      expect(await page.locator(button).isDisabled(), 'the button is enabled again').toBe(false);
      // The recorder's captures draw the frames on the view; the view itself draws once more, to
      // show the frame it showed before.
      expect(await settledView(page, { frames: drawn }), 'frames the view drew itself').toBe(drawn + 1);

      // Played back, the video's first and last frames show what the view showed at those frames.
      const [played0, played5] = await playVideo(page, file, `video/${format}`, [0.01, 0.18]);
      const background = pixel(first, 1, 1);
      for (const [name, frame, shown] of [['first', played0!, first], ['last', played5!, last]] as const) {
        // MP4 (H.264) drops an odd last row or column.
        expect(Math.abs(frame.width - shown.width) + Math.abs(frame.height - shown.height), `${name} frame's size`).toBeLessThanOrEqual(format === 'mp4' ? 2 : 0);
        const got = silhouette(frame, background);
        const want = silhouette(shown, background);
        for (const edge of ['minX', 'maxX', 'minY', 'maxY'] as const) {
          expect(Math.abs(got[edge] - want[edge]), `${name} frame's ${edge}: ${got[edge]}, on screen ${want[edge]}`).toBeLessThanOrEqual(2);
        }
      }
      expect(silhouette(first, background).width - silhouette(last, background).width, 'the muscle shortens').toBeGreaterThan(10);
      await page.context().close();
    });
  }

  it('stops a recording when its button is pressed again, saving nothing', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=240&frame=100');
    let downloads = 0;
    page.on('download', () => downloads++);
    // A save clicks a link with a download name; the page notes each as it happens.
    await page.evaluate(() => {
      const saved: string[] = [];
      (window as unknown as { saved: string[] }).saved = saved;
      new MutationObserver((records) => {
        for (const node of records.flatMap((r) => [...r.addedNodes])) if (node instanceof HTMLAnchorElement && node.download) saved.push(node.download);
      }).observe(document.body, { childList: true });
    });
    const button = page.locator('#export-video');
    await button.click();
    await expect.poll(() => page.locator('#status').textContent()).toMatch(/^Recording frame \d+ of 240/);
    expect(await button.textContent()).toBe('Stop recording');
    expect(await page.locator('#export-mp4').isDisabled(), 'the other format waits').toBe(true);
    await button.click();
    await expect.poll(() => page.locator('#status').textContent()).toBe('Recording stopped; nothing was saved.');
    expect(await button.textContent()).toBe('Save contraction as WebM');
    expect(await page.locator('#export-mp4').isDisabled()).toBe(false);
    expect(await page.locator('#frame-number').textContent(), 'the shown frame is restored').toBe('101 of 240');
    expect(await page.evaluate(() => (window as unknown as { saved: string[] }).saved), 'files saved').toEqual([]);
    expect(downloads, 'files downloaded').toBe(0);
    expect(await page.locator('#alert').isVisible()).toBe(false);
    await page.context().close();
  });

  it('says so where the browser cannot encode video, keeping the frame shown', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=1&frames=6&frame=3', {
      beforeLoad: () => delete (window as { VideoEncoder?: unknown }).VideoEncoder,
    });
    await page.click('#export-video');
    await expect.poll(() => page.locator('#alert').isVisible()).toBe(true);
    expect(await page.locator('#alert').textContent()).toContain('cannot record WebM video');
    await page.click('#alert-dismiss');
    await page.click('#export-mp4');
    await expect.poll(() => page.locator('#alert').isVisible()).toBe(true);
    expect(await page.locator('#alert').textContent()).toContain('cannot record MP4 video');
    expect(await page.locator('#frame-number').textContent(), 'the shown frame is kept').toBe('4 of 6');
    await page.context().close();
  });

  it('copies the link and offers an iframe snippet for the chosen size and controls', async () => {
    const context = await browser.newContext({ viewport: { width: 1000, height: 700 } });
    await context.grantPermissions(['clipboard-read', 'clipboard-write']);
    const page = await context.newPage();
    await page.goto(`${inject('baseUrl')}?v=1&degree=0.5`);
    await page.waitForFunction(() => Number(document.body.dataset.frames ?? 0) >= 1);
    await page.click('#copy-link');
    await expect.poll(() => page.evaluate(() => navigator.clipboard.readText())).toContain('?v=1&degree=0.5');
    await page.click('#embed');
    await page.selectOption('#embed-size', '1024x640');
    await page.locator('#embed-ui-lights').check();
    const snippet = await page.inputValue('#embed-code');
    expect(snippet).toMatch(/^<iframe src="[^"]*\?v=1&amp;degree=0\.5&amp;embed=1&amp;ui=playback,lights"/);
    expect(snippet).toContain('width="1024" height="640"');
    expect(snippet).toContain('sandbox="allow-scripts allow-same-origin');
    await page.click('#embed-close');
    // The dialog's close event, which removes it, comes as a task of its own after the click.
    await page.locator('#embed-dialog').waitFor({ state: 'detached' });
    expect(await page.locator('#embed-dialog').count()).toBe(0);
    await context.close();
  });

  it('shows readouts with volume kept and a force for each muscle, from the first frame on', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1', { beforeLoad: recordVolumes });
    const rows = page.locator('#readouts tbody tr');
    expect(await rows.count()).toBeGreaterThanOrEqual(5);
    for (const text of await rows.allTextContents()) {
      expect(text).toMatch(/cm³/);
      expect(text).toMatch(/\d N/);
    }
    await expectEveryVolumeMeasured(page, await rows.count());
    // The volume a muscle's bellies enclose, measured on their meshes, stays within 0.5% of relaxed.
    const changes = await page.locator('#readouts tbody tr td:nth-child(3) small').allTextContents();
    expect(changes).toHaveLength(await rows.count());
    for (const change of changes) {
      expect(change).toMatch(/^[±+−]\d+\.\d%$/);
      expect(Math.abs(Number(change.slice(1, -1))), `volume change ${change}`).toBeLessThanOrEqual(0.5);
    }
    await page.context().close();
  });

  it('leaves the readouts be while the camera orbits, and shows the next frame of the contraction', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1&frames=8&frame=2', { beforeLoad: recordVolumes });
    // The moment curves come after the first frames, and the readouts show them when they do.
    await page.locator('#moment-figure').waitFor({ state: 'visible' });
    const table = () => page.locator('#readouts tbody').evaluate((body) => body.textContent);
    const before = await table();
    // The table's rows as they are now, to tell them from rows made again.
    await page.locator('#readouts tbody tr').first().evaluate((row) => row.setAttribute('data-kept', ''));
    for (let i = 0; i < 3; i++) await orbitStep(page);
    expect(await page.locator('#readouts tbody tr[data-kept]').count(), 'rows kept through the orbit').toBe(1);
    expect(await table()).toBe(before);
    await redrawAfter(page, () => page.locator('#scrub').fill('6'));
    expect(await page.locator('#readouts tbody tr[data-kept]').count(), 'rows kept after the frame changed').toBe(0);
    expect(await table()).not.toBe(before);
    for (const frame of ['3', '7', '0']) await redrawAfter(page, () => page.locator('#scrub').fill(frame));
    await expectEveryVolumeMeasured(page, 1);
    await page.context().close();
  });

  it('poses ahead past the last frame the frame playback goes on to: back in pingpong, round in loop', async () => {
    for (const [loop, after] of [['pingpong', '5'], ['loop', '1']] as const) {
      const { page, errors } = await openApp(browser, inject('baseUrl'), `?v=1&preset=arm&degree=1&frames=8&frame=3&loop=${loop}`);
      const posesAhead = () => page.evaluate(() => document.body.dataset.posesAhead);
      // Frame 3 to 5 to 7, the last: 7 was posed ahead; then 7 + 2 is past the end.
      for (const frame of ['5', '7']) await redrawAfter(page, () => page.locator('#scrub').fill(frame));
      expect(await posesAhead(), `${loop}: frame 7 posed ahead`).toBe('1');
      await redrawAfter(page, () => page.locator('#scrub').fill(after));
      expect(await posesAhead(), `${loop}: frame ${after} posed ahead`).toBe('2');
      expect(errors).toEqual([]);
      await page.context().close();
    }
  });

  it('poses ahead the frame a repeated step asks for, and shows it as its link does', async () => {
    const query = '?v=1&preset=arm&degree=1&frames=8';
    const { page, errors } = await openApp(browser, inject('baseUrl'), `${query}&frame=1`, { beforeLoad: recordVolumes });
    // Frame 1 to 3: once frame 3 is drawn, 5 is posed; the step to 5 takes it.
    await redrawAfter(page, () => page.locator('#scrub').fill('3'));
    expect(await page.evaluate(() => document.body.dataset.posesAhead)).toBeUndefined();
    await redrawAfter(page, () => page.locator('#scrub').fill('5'));
    expect(await page.evaluate(() => document.body.dataset.posesAhead), 'frames posed ahead of them').toBe('1');
    const table = (p: Page) => p.locator('#readouts tbody').evaluate((body) => body.textContent);
    const direct = await openApp(browser, inject('baseUrl'), `${query}&frame=5`);
    expect(await table(page)).toBe(await table(direct.page));
    expect(differing(await canvasPixels(page), await canvasPixels(direct.page)), 'pixels that differ').toBe(0);
    await expectEveryVolumeMeasured(page, 1);
    expect(errors).toEqual([]);
    expect(direct.errors).toEqual([]);
    await page.context().close();
    await direct.page.context().close();
  });

  it('counts posing a new frame of the contraction in the figure of the frame that shows it', async () => {
    // Without antialiasing every frame is drawn whole, at once: its figure is its own.
    const { page, errors } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1&frames=8&aa=0');
    await redrawAfter(page, () => page.locator('#scrub').fill('6'));
    const posed = Number(await page.evaluate(() => document.body.dataset.poseMs));
    expect(posed, 'milliseconds the new frame took to pose').toBeGreaterThan(0);
    const figure = Number(/([\d.]+) ms per frame/.exec((await page.locator('#stats').textContent()) ?? '')?.[1]);
    expect(figure, "the stats line's figure, its posing counted").toBeGreaterThanOrEqual(posed);
    expect(errors).toEqual([]);
    await page.context().close();
  });
});

describe('controls', () => {
  it('change nothing on the page while the camera orbits but what the camera changes', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1&frames=8');
    // The moment curves, which come after the first frames, are in the panel.
    await page.locator('#moment-figure').waitFor({ state: 'visible' });
    // Every change to the controls panel and the bar over a narrow view while the view orbits:
    // each sync writing what is shown already would have the browser lay out the panel again.
    await page.evaluate(() => {
      const changed: string[] = [];
      (window as unknown as { changed: string[] }).changed = changed;
      const where = (node: Node): string => {
        const element = node instanceof Element ? node : node.parentElement;
        return element ? `${element.tagName.toLowerCase()}#${element.id}` : '?';
      };
      const watch = new MutationObserver((records) => {
        for (const r of records) changed.push(`${r.type} ${where(r.target)} ${r.attributeName ?? ''}`);
      });
      for (const id of ['panel', 'mini-bar']) {
        watch.observe(document.getElementById(id)!, { childList: true, subtree: true, attributes: true, characterData: true });
      }
    });
    for (let i = 0; i < 3; i++) await orbitStep(page);
    expect(await page.evaluate(() => (window as unknown as { changed: string[] }).changed)).toEqual([]);
    // A change the panel shows still shows there.
    await redrawAfter(page, () => page.locator('#scrub').fill('5'));
    expect(await page.locator('#frame-number').textContent()).toMatch(/6/);
    await page.context().close();
  });
});

/**
 * The compositor's damage while `steps` run: each frame the browser drew, the rectangle of the
 * page it redrew (CSS pixels of the window, whose top lies some way above the page's).
 */
async function damageWhile(browser: Browser, page: Page, steps: () => Promise<void>): Promise<{ x: number; width: number; height: number }[]> {
  await browser.startTracing(page, { categories: ['viz'] });
  await steps();
  const trace = JSON.parse((await browser.stopTracing()).toString()) as { traceEvents: { name: string; args?: { root_damage_rect?: string } }[] };
  return trace.traceEvents
    .filter((e) => e.name === 'DirectRenderer::DrawFrame ProcessForOverlays' && e.args?.root_damage_rect)
    .map((e) => {
      const [x, , width, height] = e.args!.root_damage_rect!.split(/[ ,x]/).map(Number) as [number, number, number, number];
      return { x, width, height };
    });
}

describe('repainting', () => {
  it('redraws what a step of the contraction changes in the panel, not the whole panel', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&preset=arm&degree=1&frames=8', { viewport: { width: 1280, height: 800 }, deviceScaleFactor: 2 });
    // The moment curves come after the first frames, and lengthen the panel when they do.
    await page.locator('#moment-figure').waitFor({ state: 'visible' });
    await redrawAfter(page, () => page.locator('#scrub').fill('1'));
    const [panel, view] = await Promise.all(['#panel', '#view'].map((id) => page.locator(id).boundingBox()));
    expect(await page.locator('#panel').evaluate((p) => p.scrollHeight > p.clientHeight), 'the panel scrolls').toBe(true);
    // Each step changes the frame's readouts, plots, number and thumbnail in the panel, and the
    // muscle in the view.
    const damage = await damageWhile(browser, page, async () => {
      for (const frame of ['2', '3', '4', '5']) await redrawAfter(page, () => page.locator('#scrub').fill(frame));
    });
    const inView = damage.filter((d) => d.x + d.width <= view!.x + view!.width + 1);
    expect(inView.length, 'the browser drew no frame of the muscle moving: the trace says nothing').toBeGreaterThan(0);
    const wholePanel = damage.filter((d) => d.x <= panel!.x + 1 && d.x + d.width >= panel!.x + panel!.width - 1 && d.height >= panel!.height - 1);
    expect(wholePanel, 'frames that redrew the whole panel').toEqual([]);
    await page.context().close();
  });
});

describe('access', () => {
  it('works from the keyboard: arrows orbit the focused view, with a visible focus ring', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    await page.focus('#view');
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('+');
    const [yaw, pitch, distance] = (new URLSearchParams(await settledLink(page)).get('cam') ?? '').split(',').map(Number);
    expect([yaw, pitch]).toEqual([-5, 0]);
    expect(distance, 'distance after + (zoom in)').toBeLessThan(0.21);
    const outline = await page.evaluate(() => getComputedStyle(document.getElementById('view')!).outlineStyle);
    expect(outline).toBe('solid');
    await page.context().close();
  });

  it('labels every control and describes the canvas', async () => {
    const { page } = await openApp(browser, inject('baseUrl'));
    const unlabelled = await page.evaluate(() =>
      [...document.querySelectorAll('input, select, button, textarea')]
        .filter((e) => (e as HTMLElement).offsetParent !== null || (e as HTMLInputElement).type === 'file')
        .filter((e) => {
          const labelled = (e as HTMLInputElement).labels?.length || e.getAttribute('aria-label') || e.textContent?.trim();
          return !labelled;
        })
        .map((e) => e.outerHTML.slice(0, 80)),
    );
    expect(unlabelled).toEqual([]);
    expect(await page.locator('#view').getAttribute('aria-label')).toMatch(/Fusiform muscle, relaxed\. Frame 30 of 30/);
    await page.context().close();
  });

  it('speaks Russian when the link asks', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '?v=1&lang=ru');
    expect(await page.locator('label[for="degree"]').textContent()).toContain('Степень');
    expect(await page.evaluate(() => document.documentElement.lang)).toBe('ru');
    await page.context().close();
  });

  it('does not autoplay when the user prefers reduced motion', async () => {
    const context = await browser.newContext({ reducedMotion: 'reduce' });
    const page = await context.newPage();
    await page.goto(`${inject('baseUrl')}?v=1&play=1&degree=1&frame=0`);
    await page.waitForFunction(() => Number(document.body.dataset.frames ?? 0) >= 1);
    await animationFrames(page, 20);
    expect(await page.locator('#frame-number').textContent()).toBe('1 of 30');
    expect(await page.locator('#play').getAttribute('aria-pressed')).toBe('false');
    await context.close();
  });

  it('fits a phone screen without sideways scrolling', async () => {
    const { page } = await openApp(browser, inject('baseUrl'), '', { viewport: { width: 390, height: 844 } });
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    expect(overflow).toBeLessThanOrEqual(0);
    const canvas = (await page.locator('#view').boundingBox())!;
    expect(canvas.width).toBeGreaterThan(350);
    expect(canvas.height).toBeGreaterThan(250);
    // Play and the frame slider lie on the view, within the first screen, below it the panels.
    const play = page.locator('#mini-play');
    const bar = (await page.locator('#mini-bar').boundingBox())!;
    expect(bar.y + bar.height, 'the bar within the first screen').toBeLessThanOrEqual(844);
    await play.click();
    expect(await play.getAttribute('aria-pressed')).toBe('true');
    await expect.poll(() => page.locator('#frame-number').textContent()).not.toBe('30 of 30');
    await play.click();
    // Wider, the panels sit beside the view and the bar goes.
    await page.setViewportSize({ width: 1000, height: 700 });
    await expect.poll(() => page.locator('#mini-bar').isVisible()).toBe(false);
    await page.context().close();
  });
});

describe('layout', () => {
  const SIZES = { desktop: { width: 1280, height: 800 }, phone: { width: 390, height: 844 } };

  for (const [name, viewport] of Object.entries(SIZES)) {
    it(`fits the readouts table in its panel, force column and all, on a ${name}`, async () => {
      for (const lang of ['en', 'ru']) {
        const { page } = await openApp(browser, inject('baseUrl'), `?v=1&preset=arm&degree=1&lang=${lang}`, { viewport });
        const fit = await page.evaluate(() => {
          const table = document.getElementById('readouts')!;
          const box = table.parentElement!;
          const last = table.querySelector('thead th:last-child')!.getBoundingClientRect();
          return { scrollWidth: box.scrollWidth, clientWidth: box.clientWidth, lastRight: last.right, boxRight: box.getBoundingClientRect().right };
        });
        expect(fit.scrollWidth, `${lang}: the table's box scrolls sideways`).toBeLessThanOrEqual(fit.clientWidth);
        expect(fit.lastRight, `${lang}: the force column ends outside its box`).toBeLessThanOrEqual(fit.boxRight + 0.5);
        await page.context().close();
      }
    });

    it(`keeps the status line off the page's title on a ${name}`, async () => {
      // A link with much to adjust says so at length.
      const { page } = await openApp(browser, inject('baseUrl'), '?v=1&degree=9&shading=glossy&cam=a,b&frames=-3&bogus=1&select=nothing', { viewport });
      const status = page.locator('#status');
      await expect.poll(() => status.isVisible()).toBe(true);
      const [a, b] = [(await status.boundingBox())!, (await page.locator('h1').boundingBox())!];
      const overlap = a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
      expect(overlap, `status ${JSON.stringify(a)}, title ${JSON.stringify(b)}`).toBe(false);
      await page.context().close();
    });
  }
});
