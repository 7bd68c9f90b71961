// A course page embeds the viewer in a sandboxed iframe and drives it with postMessage, using the
// example host page in tests/host/ and the message types the API publishes (web/api/messages.ts).

import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Frame, Page } from 'playwright-core';
import type { Command, FromViewer } from '../../web/api/messages';
import { launch } from './browser';

let browser: Browser;
let page: Page;

/** Sends a command (or, for testing refusals, anything else) and resolves with its reply. */
function send(command: Command | { type: string; [field: string]: unknown }): Promise<FromViewer> {
  return page.evaluate((c) => (window as unknown as { myomorph: { send(c: unknown): Promise<FromViewer> } }).myomorph.send(c), command);
}

/** `message`, checked to be of `type`. */
function as<T extends FromViewer['type']>(message: FromViewer, type: T): Extract<FromViewer, { type: T }> {
  expect(message.type, JSON.stringify(message)).toBe(type);
  return message as Extract<FromViewer, { type: T }>;
}

function events(): Promise<FromViewer[]> {
  return page.evaluate(() => (window as unknown as { myomorph: { events: FromViewer[] } }).myomorph.events);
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
    const reply = as(await send({ type: 'getState' }), 'state');
    expect(reply.id).toBeTypeOf('number');
    expect(reply.state.frames).toBe(10);
    expect(reply.state.params.frames).toBe('10');
    const [muscle] = reply.state.muscles;
    expect(muscle!.length).toBeGreaterThan(0.05);
    expect(muscle!.length).toBeLessThan(0.5);
    expect(muscle!.volume).toBeGreaterThan(1e-6);
    expect(muscle!.volume).toBeLessThan(1e-3);
  });

  it('sets parameters with the link checks and replies with the drawn state', async () => {
    const relaxed = as(await send({ type: 'seek', frame: 0 }), 'state');
    const reply = as(await send({ type: 'set', params: { degree: 1, frame: '9', shading: 'phong' } }), 'state');
    expect(reply.state.params.degree).toBe('1');
    expect(reply.state.params.shading).toBe('phong');
    expect(reply.state.frame).toBe(9);
    expect(reply.state.muscles[0]!.length).toBeLessThan(relaxed.state.muscles[0]!.length);
    expect(await viewerFrame().inputValue('#shading')).toBe('phong');
  });

  it('refuses a bad parameter as an error that changes nothing', async () => {
    const before = as(await send({ type: 'getState' }), 'state');
    const reply = as(await send({ type: 'set', params: { shading: 'glossy', degree: 0.2 } }), 'error');
    expect(reply.message).toContain('shading');
    const after = as(await send({ type: 'getState' }), 'state');
    expect(after.state.params).toEqual(before.state.params);
  });

  it('seeks, and sends a frame event when the shown frame changes', async () => {
    const reply = as(await send({ type: 'seek', frame: 4 }), 'state');
    expect(reply.state.frame).toBe(4);
    await expect.poll(async () => (await events()).some((e) => e.type === 'frame' && e.frame === 4)).toBe(true);
    as(await send({ type: 'seek', frame: 99 }), 'error');
  });

  it('plays and pauses', async () => {
    const playing = as(await send({ type: 'play' }), 'state');
    expect(playing.state.playing).toBe(true);
    const frameEvents = (await events()).filter((e) => e.type === 'frame').length;
    await expect.poll(async () => (await events()).filter((e) => e.type === 'frame').length).toBeGreaterThan(frameEvents + 2);
    const paused = as(await send({ type: 'pause' }), 'state');
    expect(paused.state.playing).toBe(false);
  });

  it('returns a PNG snapshot of the frame as shown', async () => {
    const reply = as(await send({ type: 'snapshot' }), 'snapshot');
    expect(reply.dataUrl.startsWith('data:image/png;base64,')).toBe(true);
    const size = await page.evaluate(async (url) => {
      const image = new Image();
      image.src = url;
      await image.decode();
      return [image.naturalWidth, image.naturalHeight];
    }, reply.dataUrl);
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
    as(await send({ type: 'explode' }), 'error');
    as(await send({ type: 'set', params: 'degree=1' }), 'error');
    as(await send({ type: 'hide', parts: 'fusiform' }), 'error');
  });

  it('lists the parts, the selection, the hidden parts and the labels in its state', async () => {
    const { state } = as(await send({ type: 'getState' }), 'state');
    expect(state.parts).toEqual([{ name: 'fusiform', kind: 'muscle' }]);
    expect([state.selection, state.hidden, state.labels]).toEqual([null, [], false]);
  });

  it('selects, labels, hides and shows parts, each replied to with the drawn state', async () => {
    const selected = as(await send({ type: 'select', part: 'fusiform' }), 'state');
    expect(selected.state.selection).toBe('fusiform');
    expect(selected.state.params.select).toBe('fusiform');
    const frame = viewerFrame();
    expect(await frame.locator('#part-card').getAttribute('data-part')).toBe('fusiform');
    expect(as(await send({ type: 'labels', on: true }), 'state').state.labels).toBe(true);
    expect(await frame.locator('#view-labels g[data-part="fusiform"]').count()).toBe(1);
    const hidden = as(await send({ type: 'hide', parts: ['fusiform'] }), 'state');
    expect(hidden.state.hidden).toEqual(['fusiform']);
    expect(hidden.state.selection, 'a hidden part is no longer selected').toBeNull();
    expect(await frame.locator('#view-labels g').count(), 'no label for a hidden muscle').toBe(0);
    expect(as(await send({ type: 'show', parts: ['fusiform'] }), 'state').state.hidden).toEqual([]);
    as(await send({ type: 'labels', on: false }), 'state');
  });

  it('refuses a part the model lacks, changing nothing', async () => {
    const before = as(await send({ type: 'getState' }), 'state');
    for (const command of [{ type: 'select', part: 'BIClong' }, { type: 'hide', parts: ['fusiform', 'humerus'] }, { type: 'show', parts: ['humerus'] }] as const) {
      const reply = as(await send(command), 'error');
      expect(reply.message, command.type).toContain('unknown part');
    }
    expect(as(await send({ type: 'getState' }), 'state').state).toEqual(before.state);
  });

  it('tells the host when the user picks a part, and not when the host selects one', async () => {
    as(await send({ type: 'select', part: null }), 'state');
    const selects = async () => (await events()).filter((e) => e.type === 'select');
    const before = (await selects()).length;
    await viewerFrame().locator('#view').click();
    await expect.poll(async () => (await selects()).slice(before)).toEqual([{ myomorph: 1, type: 'select', part: 'fusiform' }]);
    expect(as(await send({ type: 'getState' }), 'state').state.selection).toBe('fusiform');
    as(await send({ type: 'select', part: null }), 'state');
    expect((await selects()).length, 'a host selecting raises no event').toBe(before + 1);
  });

  it('drives a lesson in the arm: select a muscle, play, pause at a frame', async () => {
    as(await send({ type: 'set', params: { preset: 'arm' } }), 'state');
    const paused = await page.evaluate(() => (window as unknown as { myomorph: { lesson(frame: number): Promise<FromViewer> } }).myomorph.lesson(6));
    const { state } = as(paused, 'state');
    expect([state.frame, state.playing, state.selection, state.labels]).toEqual([6, false, 'BIClong', true]);
    expect(state.parts.filter((p) => p.kind === 'bone').map((p) => p.name)).toEqual(['humerus', 'ulna', 'radius']);
    expect(await viewerFrame().locator('#part-card-name').textContent()).toBe('Biceps brachii, long head');
  });

  it('gives the elbow in degrees and each muscle’s mechanics, in getState and in frame events', async () => {
    as(await send({ type: 'set', params: { preset: 'arm', degree: 1, duration: 1 } }), 'state');
    const relaxed = as(await send({ type: 'seek', frame: 0 }), 'state').state;
    const { state } = as(await send({ type: 'seek', frame: 5 }), 'state');
    const [elbow] = state.joints;
    expect(state.joints.map((j) => j.name)).toEqual(['elbow']);
    // Degrees, not radians: the arm's range is 0° to 130°, and a full isotonic sweep flexes it.
    expect(elbow!.angle).toBeGreaterThanOrEqual(0);
    expect(elbow!.angle).toBeLessThanOrEqual(130);
    expect(elbow!.angle - relaxed.joints[0]!.angle, `elbow ${relaxed.joints[0]!.angle}° → ${elbow!.angle}°`).toBeGreaterThan(10);
    const shown = (await viewerFrame().locator('#net-moment').textContent()) ?? '';
    expect(shown, 'the page says the same angle').toContain(`Elbow at ${elbow!.angle.toFixed(1)}°`);
    for (const m of state.muscles) {
      const fields = [m.length, m.volume, m.fibre_length, m.pennation, m.velocity, m.active_force, m.passive_force, m.force, m.moment_arm];
      expect(fields.every((v) => typeof v === 'number' && Number.isFinite(v)), `${m.name}: ${JSON.stringify(m)}`).toBe(true);
      expect(m.fibre_length, m.name).toBeGreaterThan(0.3);
      expect(m.fibre_length, m.name).toBeLessThan(2);
      expect(m.pennation, `${m.name}: pennation in degrees`).toBeLessThan(60);
      expect(m.force, m.name).toBeCloseTo(m.active_force + m.passive_force, 6);
    }
    const byName = Object.fromEntries(state.muscles.map((m) => [m.name, m]));
    expect(byName.BIClong!.moment_arm, 'biceps flexes (metres)').toBeGreaterThan(0.005);
    expect(byName.BIClong!.moment_arm).toBeLessThan(0.1);
    expect(byName.TRIlong!.moment_arm, 'triceps extends').toBeLessThan(0);
    expect(byName.BIClong!.velocity, 'biceps shortens as the elbow flexes').toBeLessThan(0);
    const lastFrame = async () => (await events()).filter((e) => e.type === 'frame').at(-1);
    await expect.poll(async () => {
      const e = await lastFrame();
      return e?.type === 'frame' ? [e.frame, e.muscles.length] : null;
    }).toEqual([5, state.muscles.length]);
    const frame = await lastFrame();
    if (frame?.type !== 'frame') throw new Error('no frame event');
    expect(frame.muscles.map((m) => m.name)).toEqual(state.muscles.map((m) => m.name));
    expect(Object.keys(frame.muscles[0]!).sort()).toEqual(Object.keys(state.muscles[0]!).sort());
    expect(frame.joints).toEqual(state.joints);
  });

  it('takes a quasi-static duration, every velocity 0, and back', async () => {
    const quasiStatic = as(await send({ type: 'set', params: { duration: 0 } }), 'state').state;
    expect(quasiStatic.params.duration).toBe('0');
    expect(quasiStatic.muscles.map((m) => Math.abs(m.velocity))).toEqual(quasiStatic.muscles.map(() => 0));
    const timed = as(await send({ type: 'set', params: { duration: '2' } }), 'state').state;
    expect(timed.params.duration).toBe('2');
    expect(timed.muscles.some((m) => m.velocity !== 0)).toBe(true);
    as(await send({ type: 'set', params: { duration: 'slow' } }), 'error');
  });
});
