// A course page embeds the viewer in a sandboxed iframe and drives it with postMessage, using the
// example host page in tests/host/.

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Frame, Page } from 'playwright-core';
import { launch } from './browser';

interface Reply {
  myomorph: number;
  type: string;
  id?: number;
  message?: string;
  dataUrl?: string;
  frame?: number;
  state?: {
    params: Record<string, string>;
    frame: number;
    frames: number;
    playing: boolean;
    muscles: { name: string; length: number; volume: number; force: number }[];
  };
}

let browser: Browser;
let page: Page;

function send(command: Record<string, unknown>): Promise<Reply> {
  return page.evaluate((c) => (window as unknown as { myomorph: { send(c: unknown): Promise<Reply> } }).myomorph.send(c), command);
}

function events(): Promise<Reply[]> {
  return page.evaluate(() => (window as unknown as { myomorph: { events: Reply[] } }).myomorph.events);
}

function viewerFrame(): Frame {
  const frame = page.frames().find((f) => f.url().includes('embed=1'));
  if (!frame) throw new Error('the viewer iframe is missing');
  return frame;
}

beforeAll(async () => {
  browser = await launch();
  const origin = new URL(inject('baseUrl')).origin;
  page = await (await browser.newContext({ viewport: { width: 900, height: 800 } })).newPage();
  const viewer = `${inject('baseUrl')}?v=1&embed=1&frames=10`;
  await page.goto(`${origin}/tests/host/index.html?viewer=${encodeURIComponent(viewer)}`);
  await page.evaluate(() => (window as unknown as { myomorph: { ready: Promise<unknown> } }).myomorph.ready);
});
afterAll(async () => {
  await browser?.close();
});

describe('the embedding API', () => {
  it('announces ready once the first frame is drawn', async () => {
    const ready = (await events()).filter((e) => e.type === 'ready');
    expect(ready).toHaveLength(1);
    expect(Number(await viewerFrame().evaluate(() => document.body.dataset.frames))).toBeGreaterThan(0);
  });

  it('shows only the minimal controls when embedded', async () => {
    const frame = viewerFrame();
    expect(await frame.locator('#mini-play').isVisible()).toBe(true);
    expect(await frame.locator('#mini-scrub').isVisible()).toBe(true);
    expect(await frame.locator('#mini-reset').isVisible()).toBe(true);
    expect(await frame.locator('#panel').isVisible()).toBe(false);
    expect(await frame.locator('header.bar').isVisible()).toBe(false);
  });

  it('answers getState with the parameters, frame and muscles in SI units', async () => {
    const reply = await send({ type: 'getState' });
    expect(reply.type).toBe('state');
    expect(reply.id).toBeTypeOf('number');
    expect(reply.state!.frames).toBe(10);
    expect(reply.state!.params.frames).toBe('10');
    const [muscle] = reply.state!.muscles;
    expect(muscle!.length).toBeGreaterThan(0.05);
    expect(muscle!.length).toBeLessThan(0.5);
    expect(muscle!.volume).toBeGreaterThan(1e-6);
    expect(muscle!.volume).toBeLessThan(1e-3);
  });

  it('sets parameters with the link checks and replies with the drawn state', async () => {
    const relaxed = await send({ type: 'seek', frame: 0 });
    const reply = await send({ type: 'set', params: { degree: 1, frame: '9', shading: 'phong' } });
    expect(reply.type).toBe('state');
    expect(reply.state!.params.degree).toBe('1');
    expect(reply.state!.params.shading).toBe('phong');
    expect(reply.state!.frame).toBe(9);
    expect(reply.state!.muscles[0]!.length).toBeLessThan(relaxed.state!.muscles[0]!.length);
    expect(await viewerFrame().inputValue('#shading')).toBe('phong');
  });

  it('refuses a bad parameter as an error that changes nothing', async () => {
    const before = await send({ type: 'getState' });
    const reply = await send({ type: 'set', params: { shading: 'glossy', degree: 0.2 } });
    expect(reply.type).toBe('error');
    expect(reply.message).toContain('shading');
    const after = await send({ type: 'getState' });
    expect(after.state!.params).toEqual(before.state!.params);
  });

  it('seeks, and sends a frame event when the shown frame changes', async () => {
    const reply = await send({ type: 'seek', frame: 4 });
    expect(reply.state!.frame).toBe(4);
    await expect.poll(async () => (await events()).some((e) => e.type === 'frame' && e.frame === 4)).toBe(true);
    const bad = await send({ type: 'seek', frame: 99 });
    expect(bad.type).toBe('error');
  });

  it('plays and pauses', async () => {
    const playing = await send({ type: 'play' });
    expect(playing.state!.playing).toBe(true);
    const frameEvents = (await events()).filter((e) => e.type === 'frame').length;
    await expect.poll(async () => (await events()).filter((e) => e.type === 'frame').length).toBeGreaterThan(frameEvents + 2);
    const paused = await send({ type: 'pause' });
    expect(paused.state!.playing).toBe(false);
  });

  it('returns a PNG snapshot of the frame as shown', async () => {
    const reply = await send({ type: 'snapshot' });
    expect(reply.type).toBe('snapshot');
    expect(reply.dataUrl!.startsWith('data:image/png;base64,')).toBe(true);
    const size = await page.evaluate(async (url) => {
      const image = new Image();
      image.src = url;
      await image.decode();
      return [image.naturalWidth, image.naturalHeight];
    }, reply.dataUrl!);
    const canvasSize = await viewerFrame().evaluate(() => {
      const c = document.getElementById('view') as HTMLCanvasElement;
      return [c.width, c.height];
    });
    expect(size).toEqual(canvasSize);
  });

  it('leaves a plain wheel to scroll the course page, zooming only with ctrl', async () => {
    const cancelled = await viewerFrame().evaluate(() => {
      const canvas = document.getElementById('view')!;
      const wheel = (ctrlKey: boolean) => {
        const event = new WheelEvent('wheel', { deltaY: 100, ctrlKey, cancelable: true, bubbles: true });
        canvas.dispatchEvent(event);
        return event.defaultPrevented;
      };
      return [wheel(false), wheel(true)];
    });
    expect(cancelled).toEqual([false, true]);
  });

  it('follows the size of its frame', async () => {
    const before = await viewerFrame().evaluate(() => (document.getElementById('view') as HTMLCanvasElement).width);
    await page.evaluate(() => {
      (document.getElementById('viewer') as HTMLIFrameElement).width = '480';
    });
    await expect
      .poll(() => viewerFrame().evaluate(() => (document.getElementById('view') as HTMLCanvasElement).width))
      .toBeLessThan(before);
  });

  it('answers unknown and malformed commands with an error', async () => {
    const unknown = await send({ type: 'explode' });
    expect(unknown.type).toBe('error');
    const malformed = await send({ type: 'set', params: 'degree=1' });
    expect(malformed.type).toBe('error');
  });
});
