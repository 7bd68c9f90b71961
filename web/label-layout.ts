// Places the muscle labels over the view: each label near its anchor, none overlapping another,
// all inside the view. Pure, so it is tested alone; the labels overlay (page/labels.ts) measures
// the labels, calls this with every frame, and draws leader lines from anchors to labels.
//
// Boxes already over the view (the selection card, the status line, the playback bar) are kept
// clear like placed labels. Greedy, in a fixed order of candidate slots around each anchor (the slot a label took in the
// frame before is tried first, so labels do not hop between slots while the muscles move): a
// slot covering no other anchor is taken first, then any free slot, then the free position
// nearest the anchor on a fine grid over the whole view. When the greedy pass leaves a label
// without room (labels placed early can scatter the free space of a crowded view), every label
// is packed instead in rows from the top, in the order of their anchors, over the boxes to keep
// clear if need be; only where even rows cannot hold them all (more labels than the view holds)
// do labels overlap, still inside.

export interface Point {
  x: number;
  y: number;
}

export interface Size {
  width: number;
  height: number;
}

export interface LabelRequest extends Size {
  /** The point the label names, in the view's coordinates (y down). */
  anchor: Point;
  /** The slot it took in the last layout, tried first. */
  prefer?: number;
}

/** A placed label: its top-left corner, and the slot it took (-1: placed by the grid search). */
export interface Placement extends Point {
  slot: number;
}

/** Space kept between labels, and between a label and the anchor it names. */
const GAP = 3;
/** How far from its anchor a label sits, in the near and the far ring of slots. */
const RINGS = [10, 30];
/** Slot directions, as (x, y) from the anchor: beside it first, then above and below. */
const DIRECTIONS: readonly Point[] = [
  { x: 1, y: -1 }, { x: -1, y: -1 }, { x: 1, y: 1 }, { x: -1, y: 1 },
  { x: 1, y: 0 }, { x: -1, y: 0 }, { x: 0, y: -1 }, { x: 0, y: 1 },
];
/** The grid step of the search for a free position, in the view's units. */
const GRID = 4;

/** A rectangle by its top-left corner and size. */
export interface Box extends Point, Size {}

function overlaps(a: Box, b: Box): boolean {
  return a.x < b.x + b.width + GAP && b.x < a.x + a.width + GAP && a.y < b.y + b.height + GAP && b.y < a.y + a.height + GAP;
}

function covers(box: Box, point: Point): boolean {
  return point.x >= box.x - GAP && point.x <= box.x + box.width + GAP && point.y >= box.y - GAP && point.y <= box.y + box.height + GAP;
}

/** `box` moved the least distance to lie inside `bounds` (at the top left when it cannot fit). */
function inside(box: Box, bounds: Size): Box {
  const x = Math.max(0, Math.min(box.x, bounds.width - box.width));
  const y = Math.max(0, Math.min(box.y, bounds.height - box.height));
  return { ...box, x, y };
}

/** The box of slot `slot` for `label`, moved inside `bounds`. */
function slotBox(label: LabelRequest, slot: number, bounds: Size): Box {
  const direction = DIRECTIONS[slot % DIRECTIONS.length]!;
  const ring = RINGS[Math.floor(slot / DIRECTIONS.length)]!;
  const centre = {
    x: label.anchor.x + direction.x * (ring + label.width / 2),
    y: label.anchor.y + direction.y * (ring + label.height / 2),
  };
  return inside({ x: centre.x - label.width / 2, y: centre.y - label.height / 2, width: label.width, height: label.height }, bounds);
}

const SLOTS = DIRECTIONS.length * RINGS.length;

/** Slots in the order they are tried: the preferred one, then the rest in order. */
function slotOrder(prefer: number | undefined): number[] {
  const all = Array.from({ length: SLOTS }, (_, i) => i);
  return prefer !== undefined && prefer >= 0 && prefer < SLOTS ? [prefer, ...all.filter((i) => i !== prefer)] : all;
}

/** Positions along one axis for a label `size` long in `extent`, every GRID and at the far end. */
function gridSteps(size: number, extent: number): number[] {
  const last = Math.max(0, extent - size);
  const steps = Array.from({ length: Math.floor(last / GRID) + 1 }, (_, i) => i * GRID);
  return steps.at(-1) === last ? steps : [...steps, last];
}

/** The free position on the grid nearest the label's anchor; null when none is free. */
function nearestFree(label: LabelRequest, placed: readonly Box[], bounds: Size): Box | null {
  let best: Box | null = null;
  let bestDistance = Infinity;
  for (const y of gridSteps(label.height, bounds.height)) {
    for (const x of gridSteps(label.width, bounds.width)) {
      const box = { x, y, width: label.width, height: label.height };
      const distance = Math.hypot(x + label.width / 2 - label.anchor.x, y + label.height / 2 - label.anchor.y);
      if (distance < bestDistance && !placed.some((p) => overlaps(box, p))) {
        best = box;
        bestDistance = distance;
      }
    }
  }
  return best;
}

/** Places one label among those `placed` already, avoiding the `anchors` of all; null when no room is left. */
function placeOne(label: LabelRequest, placed: readonly Box[], anchors: readonly Point[], bounds: Size): Placement | null {
  const order = slotOrder(label.prefer);
  const free = (box: Box) => !placed.some((p) => overlaps(box, p));
  for (const clearOfAnchors of [true, false]) {
    for (const slot of order) {
      const box = slotBox(label, slot, bounds);
      if (free(box) && (!clearOfAnchors || !anchors.some((a) => covers(box, a)))) return { x: box.x, y: box.y, slot };
    }
  }
  const box = nearestFree(label, placed, bounds);
  return box && { x: box.x, y: box.y, slot: -1 };
}

/** Labels packed in rows from the top left, in `order`; a row full, the next starts below it. */
function packInRows(labels: readonly LabelRequest[], order: readonly number[], bounds: Size): Placement[] {
  const placements: Placement[] = new Array<Placement>(labels.length);
  let x = 0;
  let y = 0;
  let rowHeight = 0;
  for (const i of order) {
    const { width, height } = labels[i]!;
    if (x > 0 && x + width > bounds.width) {
      x = 0;
      y += rowHeight + GAP;
      rowHeight = 0;
    }
    const box = inside({ x, y, width, height }, bounds);
    placements[i] = { x: box.x, y: box.y, slot: -1 };
    x += width + GAP;
    rowHeight = Math.max(rowHeight, height);
  }
  return placements;
}

/**
 * Places every label inside `bounds` (0, 0 to width, height), none overlapping another or the
 * boxes in `avoid` while the view has room, each as near its anchor as the others allow. Returns
 * the placements in the order of `labels`.
 */
export function layoutLabels(labels: readonly LabelRequest[], bounds: Size, avoid: readonly Box[] = []): Placement[] {
  const anchors = labels.map((l) => l.anchor);
  // Top to bottom, so that neighbouring labels settle in the same order from frame to frame.
  const order = labels.map((_, i) => i).sort((a, b) => labels[a]!.anchor.y - labels[b]!.anchor.y || labels[a]!.anchor.x - labels[b]!.anchor.x);
  const placed: Box[] = [...avoid];
  const placements: Placement[] = new Array<Placement>(labels.length);
  for (const i of order) {
    const label = labels[i]!;
    const placement = placeOne(label, placed, anchors, bounds);
    if (!placement) return packInRows(labels, order, bounds);
    placements[i] = placement;
    placed.push({ x: placement.x, y: placement.y, width: label.width, height: label.height });
  }
  return placements;
}
