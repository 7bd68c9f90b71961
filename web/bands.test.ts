import { describe, expect, it } from 'vitest';
import { BALANCED, balanceRows, MIN_BAND_ROWS, RowCosts, splitRows } from './bands';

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

  it('leaves every band its fewest rows, however costly its rows', () => {
    for (const costly of [0, 1, 3]) {
      const cost = (y: number): number => (Math.floor(y / 25) === costly ? 1000 : 1e-6);
      settle(100, 4, cost, 6);
    }
  });
});
