import { describe, expect, it } from 'vitest';
import { BALANCED, balanceRows, BandWorkers, EMPTY_ROW_WORK, estimatedWork, MIN_BAND_ROWS, RowCosts, splitRows } from './bands';
import { bandBuffer, MODEL_CHANGES, type FromBand, type ToBand } from './band-protocol';

/** Each band's time if drawing row y costs `cost(y)`. */
function times(bands: [number, number][], cost: (y: number) => number): number[] {
  return bands.map(([first, rows]) => Array.from({ length: rows }, (_, i) => cost(first + i)).reduce((a, b) => a + b, 0));
}

describe('splitRows', () => {
  it('cuts an image into bands that cover every row once, in order', () => {
    expect(splitRows(10, 3)).toEqual([
      [0, 3],
      [3, 3],
      [6, 4],
    ]);
    expect(splitRows(2, 5)).toEqual([
      [0, 1],
      [1, 1],
    ]);
    expect(splitRows(7, 1)).toEqual([[0, 7]]);
  });
});

describe('balanceRows', () => {
  const covers = (bands: [number, number][], height: number): void => {
    let next = 0;
    for (const [first, rows] of bands) {
      expect(first).toBe(next);
      expect(rows).toBeGreaterThanOrEqual(MIN_BAND_ROWS);
      next = first + rows;
    }
    expect(next).toBe(height);
  };

  /** The ratio of the slowest band's time to the fastest's after `frames` balanced frames. */
  const settle = (height: number, count: number, cost: (y: number) => number, frames: number): number[] => {
    const costs = new RowCosts(height);
    let bands = splitRows(height, count);
    const ratios: number[] = [];
    for (let frame = 0; frame < frames; frame++) {
      const spent = times(bands, cost);
      ratios.push(Math.max(...spent) / Math.min(...spent));
      bands = balanceRows(costs, bands, spent);
      covers(bands, height);
    }
    return ratios;
  };

  it('keeps bands that took within 25% of each other', () => {
    const bands = splitRows(300, 3);
    expect(balanceRows(new RowCosts(300), bands, [5, 6.2, 5])).toEqual(bands);
  });

  it('cuts where the cost is shared evenly when rows cost the same within each band', () => {
    // The top band took three times as long: evenly shared, the cut is at row 33, on a step of 8.
    expect(balanceRows(new RowCosts(100), splitRows(100, 2), [3, 1])).toEqual([
      [0, 32],
      [32, 68],
    ]);
  });

  it('settles where every band takes about as long, when the drawing fills a few rows', () => {
    // The arm in the upper fifth of the view: those rows cost ten times the others.
    const ratios = settle(1000, 4, (y) => (y < 200 ? 1 : 0.1), 8);
    expect(ratios.at(-1)).toBeLessThanOrEqual(BALANCED);
  });

  it('does not swing past a narrow busy strip and back, as a share per band would', () => {
    // Rows 680 to 860 of a retina canvas cost fifty times the rest: where the arm's elbow is.
    const ratios = settle(1520, 2, (y) => (y >= 680 && y < 860 ? 50 : 1), 10);
    expect(Math.max(...ratios.slice(-4)), `slowest over fastest, frame by frame: ${ratios.map((r) => r.toFixed(2))}`).toBeLessThanOrEqual(BALANCED);
  });

  it('keeps the cut in the drawing when told where the triangles are, and settles there', () => {
    // The arm across the middle of a retina canvas, rows 600 to 920, its upper rows costing
    // twice the lower per triangle; the renderer's estimate spreads its triangles evenly.
    const cost = (y: number): number => (y >= 600 && y < 760 ? 2 : y >= 760 && y < 920 ? 1 : 0.01);
    const triangles = Float32Array.from({ length: 1520 }, (_, y) => (y >= 600 && y < 920 ? 400 : 0));
    const costs = new RowCosts(1520);
    let bands = splitRows(1520, 2);
    // The first frame's render worker took three times as long as it should have (a busy core).
    const first = times(bands, cost);
    const ratios: number[] = [];
    for (let frame = 0; frame < 6; frame++) {
      const spent = frame === 0 ? [3 * first[0]!, first[1]!] : times(bands, cost);
      bands = balanceRows(costs, bands, spent, triangles);
      covers(bands, 1520);
      // The cut moves within the drawing, never past it to leave a band with nothing drawn.
      expect(bands[1]![0], `frame ${frame}`).toBeGreaterThan(600);
      expect(bands[1]![0], `frame ${frame}`).toBeLessThan(920);
      const next = times(bands, cost);
      ratios.push(Math.max(...next) / Math.min(...next));
    }
    expect(Math.max(...ratios.slice(-3)), `slowest over fastest, frame by frame: ${ratios.map((r) => r.toFixed(2))}`).toBeLessThanOrEqual(BALANCED);
  });

  it('leaves every band its fewest rows, however costly its rows', () => {
    for (const costly of [0, 1, 3]) {
      const cost = (y: number): number => (Math.floor(y / 25) === costly ? 1000 : 1e-6);
      settle(100, 4, cost, 6);
    }
  });
});

describe('estimatedWork', () => {
  it('is the triangles of each row, plus a share of the average for rows with nothing drawn', () => {
    const work = estimatedWork([0, 30, 10, 0]);
    const floor = EMPTY_ROW_WORK * 10;
    expect([...work]).toEqual([floor, 30 + floor, 10 + floor, floor]);
  });

  it('weighs rows evenly when nothing is drawn, and reads values that are not counts as none', () => {
    expect([...estimatedWork([0, 0, 0])]).toEqual([1, 1, 1]);
    expect([...estimatedWork([NaN, -4, Infinity])]).toEqual([1, 1, 1]);
  });
});

describe('bandBuffer', () => {
  it('keeps the buffer handed back while a band fits in it, however its cut moved', () => {
    const spare = new ArrayBuffer(4 * 10 * 90);
    expect(bandBuffer(spare, 4 * 10 * 30, 4 * 10 * 90)).toBe(spare);
    expect(bandBuffer(spare, 4 * 10 * 90, 4 * 10 * 90)).toBe(spare);
  });

  it('makes a buffer with room for the whole image when there is none or it is too small', () => {
    expect(bandBuffer(null, 4 * 10 * 30, 4 * 10 * 90).byteLength).toBe(4 * 10 * 90);
    // The image grew past the buffer: room for the whole new one.
    const small = new ArrayBuffer(4 * 10 * 90);
    const grown = bandBuffer(small, 4 * 12 * 80, 4 * 12 * 100);
    expect(grown).not.toBe(small);
    expect(grown.byteLength).toBe(4 * 12 * 100);
  });
});

describe('BandWorkers', () => {
  /**
   * A band worker as band-worker.ts behaves: it queues what it is sent until told to `begin`, is
   * ready at once then, answers each change of model with `opened` (once `open()` is called, if
   * `holdOpening`), and each frame with a band; it records every message's op in `heard` and
   * each frame it was asked for in `asked`.
   */
  function fakeBandWorker(
    port: MessagePort,
    heard: ToBand['op'][],
    asked: Extract<ToBand, { op: 'draw' }>[] = [],
    holdOpening = false,
  ): { open(): void } {
    let held = 0;
    port.addEventListener('message', ({ data }: MessageEvent<ToBand>) => {
      const reply = (message: FromBand, transfer: Transferable[] = []): void => port.postMessage(message, transfer);
      heard.push(data.op);
      if (data.op === 'begin') reply({ op: 'ready' });
      if (MODEL_CHANGES.has(data.op)) {
        if (holdOpening) held++;
        else reply({ op: 'opened' });
      }
      if (data.op !== 'draw') return;
      asked.push(data);
      const pixels = new ArrayBuffer(4 * 10 * data.rows);
      reply({ op: 'drawn', id: data.id, first: data.first, rows: data.rows, pixels, changed: [0, 0, data.whole ? 10 : 3, data.rows], ms: 1 }, [pixels]);
    });
    port.start();
    return {
      open: () => {
        for (; held > 0; held--) port.postMessage({ op: 'opened' } satisfies FromBand);
      },
    };
  }

  /** Band workers at the far ends of `channels`, for an image 10 × 90. */
  function startBands(channels: readonly MessageChannel[]): BandWorkers {
    return BandWorkers.start(
      channels.map((c) => c.port1),
      'simd128',
      {} as WebAssembly.Module,
      10,
      90,
      { shading: 'phong', striation: false },
    );
  }

  it('lets band workers make their viewers only when told to begin, and counts them once they are ready', async () => {
    const heard: ToBand['op'][][] = [[], []];
    const channels = [new MessageChannel(), new MessageChannel()];
    channels.forEach((c, i) => fakeBandWorker(c.port2, heard[i]!));
    const bands = startBands(channels);
    bands.mirror({ op: 'preset', preset: 'arm' });
    await expect.poll(() => heard).toEqual([
      ['create', 'preset'],
      ['create', 'preset'],
    ]);
    expect(bands.count, 'the render worker alone until the band workers begin').toBe(1);
    expect(bands.request(false, 90, () => false).own, 'the render worker draws the whole frame').toEqual([0, 90]);
    bands.begin();
    await expect.poll(() => bands.count).toBe(3);
    expect(heard).toEqual([
      ['create', 'preset', 'begin'],
      ['create', 'preset', 'begin'],
    ]);
    channels.forEach((c) => (c.port1.close(), c.port2.close()));
  });

  it('draws without a band worker while it opens the model the render worker opened, and with it again once it has', async () => {
    const heard: ToBand['op'][] = [];
    const channels = [new MessageChannel(), new MessageChannel()];
    const slow = fakeBandWorker(channels[0]!.port2, heard, [], true);
    fakeBandWorker(channels[1]!.port2, []);
    const bands = startBands(channels);
    bands.begin();
    await expect.poll(() => bands.count).toBe(3);
    bands.mirror({ op: 'file', name: 'scan.obj', bytes: new Uint8Array(3), units: 'auto' });
    expect(bands.count, 'neither has said it opened the file yet').toBe(1);
    await expect.poll(() => bands.count, { message: 'the other has' }).toBe(2);
    const { own, others } = bands.request(false, 90, () => false);
    expect([own, (await Promise.all(others)).map((b) => [b.worker, b.first, b.rows])]).toEqual([[0, 45], [[2, 45, 45]]]);
    await expect.poll(() => heard).toContain('file');
    slow.open();
    await expect.poll(() => bands.count, { message: 'the slow one has opened it too' }).toBe(3);
    channels.forEach((c) => (c.port1.close(), c.port2.close()));
  });

  /**
   * The render worker and one band worker, ready: `frame` draws a preview or a full frame whose
   * own band took `ownMs` (the other's, 1 ms), balances the bands by it and returns the own band.
   */
  async function twoWorkers() {
    const channels = [new MessageChannel()];
    channels.forEach((c) => fakeBandWorker(c.port2, []));
    const bands = startBands(channels);
    bands.begin();
    await expect.poll(() => bands.count).toBe(2);
    return {
      frame: async (preview: boolean, ownMs: number): Promise<[number, number]> => {
        const { own, others } = bands.request(preview, 90, () => false);
        bands.balance(ownMs, await Promise.all(others));
        return own;
      },
      close: () => channels.forEach((c) => (c.port1.close(), c.port2.close())),
    };
  }

  it('draws previews and full frames in the same bands, so that a still after a preview moves no cut', async () => {
    const { frame, close } = await twoWorkers();
    // Full frames whose top band takes three times the other's (the first of each kind only
    // warms up), then one as long as the other's.
    expect(await frame(false, 3)).toEqual([0, 45]);
    expect(await frame(false, 3)).toEqual([0, 45]);
    const cut = await frame(false, 1);
    expect(cut[1]).toBeLessThan(45);
    // A preview, and the still after it, keep that cut.
    expect(await frame(true, 1)).toEqual(cut);
    expect(await frame(false, 1)).toEqual(cut);
    close();
  });

  it('draws a full frame right after a preview in the preview\'s bands, however that preview balanced them', async () => {
    const { frame, close } = await twoWorkers();
    // Previews, the first warming up; the second's top band takes three times the other's.
    expect(await frame(true, 3)).toEqual([0, 45]);
    expect(await frame(true, 3)).toEqual([0, 45]);
    // The still refines that preview in its bands; the frame after it takes the balanced cut.
    expect(await frame(false, 3), 'the still after the preview').toEqual([0, 45]);
    expect((await frame(true, 1))[1], 'the next preview').toBeLessThan(45);
    close();
  });

  it('asks a band worker for all its band unless it drew those same rows of the frame on the canvas', async () => {
    const asked: Extract<ToBand, { op: 'draw' }>[][] = [[], []];
    const channels = [new MessageChannel(), new MessageChannel()];
    channels.forEach((c, i) => fakeBandWorker(c.port2, [], asked[i]!));
    const bands = startBands(channels);
    bands.begin();
    // Both join once they have said they are ready.
    await expect.poll(() => bands.count).toBe(3);
    const first = bands.request(false, 90, () => false);
    expect(first.own).toEqual([0, 30]);
    const landed = await Promise.all(first.others);
    expect(landed.map((b) => [b.worker, b.first, b.rows, b.changed[2]])).toEqual([
      [1, 30, 30, 10],
      [2, 60, 30, 10],
    ]);
    for (const band of landed) bands.recycle(band);
    // The canvas shows worker 1's rows 30 to 60, and worker 2's rows elsewhere.
    const onCanvas = (worker: number, at: number, rows: number): boolean => worker === 1 && at === 30 && rows === 30;
    const second = await Promise.all(bands.request(false, 90, onCanvas).others);
    expect(asked.map((a) => a.map((m) => m.whole))).toEqual([
      [true, false],
      [true, true],
    ]);
    // Each worker gets back the buffer of its own last band.
    expect(asked.map((a) => a[1]!.pixels?.byteLength)).toEqual([4 * 10 * 30, 4 * 10 * 30]);
    expect(second.map((b) => b.changed[2])).toEqual([3, 10]);
    channels.forEach((c) => (c.port1.close(), c.port2.close()));
  });
});
