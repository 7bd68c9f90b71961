import { describe, expect, it } from 'vitest';
import { balanceRows, MIN_BAND_ROWS, splitRows } from './bands';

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

  it('keeps bands that took as long as each other', () => {
    const bands = splitRows(300, 3);
    expect(balanceRows(bands, [5, 5, 5])).toEqual(bands);
  });

  it('moves a cut half-way towards the row that would share the cost evenly', () => {
    // The top band took three times as long: evenly shared, the cut would be at row 33; half-way
    // there is 41.7, and cuts move in steps of 8 rows.
    expect(balanceRows(splitRows(100, 2), [3, 1])).toEqual([
      [0, 40],
      [40, 60],
    ]);
  });

  it('leaves bands alone that took within 15% of each other', () => {
    const bands = splitRows(100, 2);
    expect(balanceRows(bands, [1.14, 1])).toEqual(bands);
  });

  it('settles where every band takes about as long, when the drawing fills a few rows', () => {
    // The arm in the upper fifth of the view: those rows cost ten times the others.
    const cost = (y: number): number => (y < 200 ? 1 : 0.1);
    let bands = splitRows(1000, 4);
    for (let frame = 0; frame < 12; frame++) {
      bands = balanceRows(bands, times(bands, cost));
      covers(bands, 1000);
    }
    const spent = times(bands, cost);
    expect(Math.max(...spent) / Math.min(...spent)).toBeLessThan(1.15);
  });

  it('leaves every band its fewest rows, however costly its rows', () => {
    for (const spent of [
      [100, 0, 0, 0],
      [0, 0, 0, 100],
      [0, 100, 0, 0],
    ]) {
      let bands = splitRows(100, 4);
      for (let frame = 0; frame < 6; frame++) {
        bands = balanceRows(bands, spent);
        covers(bands, 100);
      }
      const costly = spent.indexOf(100);
      expect(bands[costly]![1], `band ${costly}`).toBe(MIN_BAND_ROWS);
    }
  });
});
