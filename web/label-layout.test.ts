import { describe, expect, it } from 'vitest';
import { layoutLabels, type LabelRequest, type Placement, type Size } from './label-layout';

const VIEW: Size = { width: 600, height: 400 };

/** A small deterministic generator (mulberry32), so a failing scene can be reproduced. */
function random(seed: number): () => number {
  let a = seed;
  return () => {
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function label(x: number, y: number, width = 80, height = 16): LabelRequest {
  return { anchor: { x, y }, width, height };
}

/** What is wrong with a layout: labels left out, outside the view, or overlapping; empty when none. */
function faults(labels: readonly LabelRequest[], placements: readonly Placement[], bounds: Size): string[] {
  const found: string[] = [];
  if (placements.length !== labels.length) found.push(`${placements.length} placements for ${labels.length} labels`);
  const boxes = placements.map((p, i) => ({ ...p, width: labels[i]!.width, height: labels[i]!.height }));
  boxes.forEach((b, i) => {
    if (![b.x, b.y].every(Number.isFinite)) found.push(`label ${i} not placed: ${b.x}, ${b.y}`);
    if (b.x < 0 || b.y < 0 || b.x + b.width > bounds.width || b.y + b.height > bounds.height) {
      found.push(`label ${i} at ${b.x}, ${b.y} (${b.width}×${b.height}) leaves the ${bounds.width}×${bounds.height} view`);
    }
    boxes.slice(i + 1).forEach((c, k) => {
      if (b.x < c.x + c.width && c.x < b.x + b.width && b.y < c.y + c.height && c.y < b.y + b.height) {
        found.push(`labels ${i} (${b.x}, ${b.y}) and ${i + k + 1} (${c.x}, ${c.y}) overlap`);
      }
    });
  });
  return found;
}

describe('label layout', () => {
  it('places each label of spread-out anchors right beside its anchor', () => {
    const labels = [label(100, 100), label(300, 200), label(500, 300)];
    const placements = layoutLabels(labels, VIEW);
    expect(faults(labels, placements, VIEW)).toEqual([]);
    placements.forEach((p, i) => {
      const { anchor, width, height } = labels[i]!;
      const distance = Math.hypot(p.x + width / 2 - anchor.x, p.y + height / 2 - anchor.y);
      expect(distance, `label ${i} is ${distance.toFixed(0)} from its anchor`).toBeLessThan(width);
      expect(p.slot, `label ${i} took a slot`).toBeGreaterThanOrEqual(0);
    });
  });

  it('keeps labels of one shared anchor apart and inside the view', () => {
    const labels = Array.from({ length: 12 }, () => label(300, 200, 110, 18));
    expect(faults(labels, layoutLabels(labels, VIEW), VIEW)).toEqual([]);
  });

  it('keeps labels of anchors at the corners and edges inside the view', () => {
    const labels = [label(0, 0), label(600, 0), label(0, 400), label(600, 400), label(300, 0), label(0, 200), label(599, 201)];
    expect(faults(labels, layoutLabels(labels, VIEW), VIEW)).toEqual([]);
  });

  it('finds room for every label in a crowded small view', () => {
    const small: Size = { width: 240, height: 160 };
    const labels = Array.from({ length: 16 }, (_, i) => label(120 + (i % 4), 80 + (i % 3), 100, 14));
    expect(faults(labels, layoutLabels(labels, small), small)).toEqual([]);
  });

  it('holds in random scenes: every label placed, inside, none overlapping', () => {
    const next = random(14);
    for (let scene = 0; scene < 200; scene++) {
      const count = 1 + Math.floor(next() * 15);
      const labels = Array.from({ length: count }, () => label(next() * VIEW.width, next() * VIEW.height, 40 + next() * 80, 14 + next() * 4));
      expect(faults(labels, layoutLabels(labels, VIEW), VIEW), `scene ${scene}`).toEqual([]);
    }
  });

  it('tries the slot a label took before first, so labels stay put while their anchors move', () => {
    const first = layoutLabels([label(300, 200)], VIEW)[0]!;
    const moved = layoutLabels([{ ...label(303, 198), prefer: 3 }], VIEW)[0]!;
    expect(first.slot).toBe(0);
    expect(moved.slot).toBe(3);
    const again = layoutLabels([{ ...label(306, 196), prefer: moved.slot }], VIEW)[0]!;
    expect(again.slot).toBe(3);
  });

  it('keeps labels off the boxes already over the view', () => {
    const card = { x: 0, y: 300, width: 300, height: 100 };
    const labels = Array.from({ length: 6 }, (_, i) => label(40 + i * 40, 330 + (i % 2) * 40));
    const placements = layoutLabels(labels, VIEW, [card]);
    expect(faults(labels, placements, VIEW)).toEqual([]);
    const onCard = placements.filter((p) => p.x < card.x + card.width && p.x + 80 > card.x && p.y < card.y + card.height && p.y + 16 > card.y);
    expect(onCard, 'labels on the card').toEqual([]);
  });

  it('avoids covering the other anchors where a free slot allows', () => {
    const labels = [label(300, 200), label(330, 180, 20, 10)];
    const [placement] = layoutLabels(labels, VIEW);
    const box = { ...placement!, width: 80, height: 16 };
    const covered = 330 >= box.x && 330 <= box.x + box.width && 180 >= box.y && 180 <= box.y + box.height;
    expect(covered, `label at ${box.x}, ${box.y} covers the other anchor`).toBe(false);
  });
});
