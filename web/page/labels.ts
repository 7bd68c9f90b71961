// Muscle labels over the view: with `labels` on, every visible muscle's display name, joined by a
// leader line to the anchor the renderer gives it on its belly in the frame shown, so the labels
// move with the muscles frame by frame. The layout (label-layout.ts) keeps them apart and inside
// the view, and off what else lies on the view (the card, the status and stats lines, the bar). An
// SVG over the canvas draws them; it takes no pointer input, so taps reach the view.
//
// Anchors are in the frame's device pixels, the overlay in CSS pixels; a label's size is measured
// once per name, since names do not change while a page lives.

import { layoutLabels, type Box, type LabelRequest, type Point } from '../label-layout';
import type { FrameReport } from '../render-protocol';
import type { Store } from '../state';
import type { Drawing } from './drawing';
import type { ModelParts } from './parts';

const SVG = 'http://www.w3.org/2000/svg';
/** Space between a label's text and its box, in CSS pixels. */
const PADDING = 3;

interface LabelShape {
  group: SVGGElement;
  line: SVGLineElement;
  box: SVGRectElement;
  text: SVGTextElement;
  /** The text's size and the distance from its top to its baseline; null until measured. */
  size: { width: number; height: number; ascent: number } | null;
}

function svg<K extends keyof SVGElementTagNameMap>(tag: K, attributes: Record<string, string | number> = {}): SVGElementTagNameMap[K] {
  const element = document.createElementNS(SVG, tag);
  for (const [name, value] of Object.entries(attributes)) element.setAttribute(name, String(value));
  return element;
}

/** The point of a box nearest `from`, where a leader line from `from` meets it. */
function nearestPoint(from: Point, x: number, y: number, width: number, height: number): Point {
  return { x: Math.max(x, Math.min(from.x, x + width)), y: Math.max(y, Math.min(from.y, y + height)) };
}

export interface LabelsOptions {
  store: Store;
  parts: ModelParts;
  /** Whose frames the labels follow. */
  drawing: Drawing;
  canvas: HTMLCanvasElement;
  /** The view, which the labels lie on. */
  stage: HTMLElement;
}

export class Labels {
  readonly #store: Store;
  readonly #parts: ModelParts;
  readonly #canvas: HTMLCanvasElement;
  readonly #stage: HTMLElement;
  readonly #overlay = svg('svg', { id: 'view-labels', class: 'labels', 'aria-hidden': 'true' });
  /** Each muscle's label, by name, kept while the page lives. */
  readonly #shapes = new Map<string, LabelShape>();
  /** The slot each label took in the last layout, by name. */
  readonly #slots = new Map<string, number>();

  constructor({ store, parts, drawing, canvas, stage }: LabelsOptions) {
    this.#store = store;
    this.#parts = parts;
    this.#canvas = canvas;
    this.#stage = stage;
    this.#overlay.toggleAttribute('hidden', true);
    stage.append(this.#overlay);
    drawing.onDraw((_frame, _preview, report) => this.#show(report));
    // Turned off, the labels go at once; turned on, they come with the frame drawn for it.
    store.subscribe((state, changed) => {
      if (changed.has('labels') && !state.labels) this.#overlay.toggleAttribute('hidden', true);
    });
  }

  /** Shows the labels of the frame `report` describes. */
  #show(report: FrameReport): void {
    const { view, anchors } = report;
    const on = this.#store.state.labels && view !== null && report.model === this.#parts.serial;
    this.#overlay.toggleAttribute('hidden', !on);
    if (!on) return;
    const width = this.#canvas.clientWidth;
    const height = this.#canvas.clientHeight;
    this.#overlay.setAttribute('viewBox', `0 0 ${width} ${height}`);
    const scale = width / view.width;
    const shown = this.#parts.list.flatMap((part, id) => {
      const x = anchors[id * 2] ?? NaN;
      const y = anchors[id * 2 + 1] ?? NaN;
      if (part.kind !== 'muscle' || !Number.isFinite(x) || !Number.isFinite(y)) return [];
      return [{ name: part.name, anchor: { x: x * scale, y: y * scale }, shape: this.#shape(part.name, this.#parts.text(part).name) }];
    });
    const requests: LabelRequest[] = shown.map(({ name, anchor, shape }) => {
      const size = shape.size ?? { width: 0, height: 0 };
      const prefer = this.#slots.get(name);
      return { anchor, width: size.width + 2 * PADDING, height: size.height + 2 * PADDING, ...(prefer === undefined ? {} : { prefer }) };
    });
    const placements = layoutLabels(requests, { width, height }, this.#covered());
    this.#overlay.replaceChildren(...shown.map(({ shape }) => shape.group));
    shown.forEach(({ name, anchor, shape }, i) => {
      const place = placements[i]!;
      const request = requests[i]!;
      this.#slots.set(name, place.slot);
      this.#draw(shape, anchor, place, request, name === this.#store.state.select);
    });
  }

  /** The boxes of what else is shown on the view, in the overlay's coordinates. */
  #covered(): Box[] {
    const origin = this.#canvas.getBoundingClientRect();
    return [...this.#stage.children].flatMap((child) => {
      if (child === this.#canvas || child === this.#overlay || child.getClientRects().length === 0) return [];
      const { x, y, width, height } = child.getBoundingClientRect();
      return [{ x: x - origin.x, y: y - origin.y, width, height }];
    });
  }

  /** The label of the muscle `name`, made and measured the first time. */
  #shape(name: string, text: string): LabelShape {
    let shape = this.#shapes.get(name);
    if (!shape) {
      const group = svg('g', { class: 'label', 'data-part': name });
      const line = svg('line', { class: 'leader' });
      const box = svg('rect', { rx: 3 });
      const label = svg('text');
      label.textContent = text;
      group.append(line, box, label);
      shape = { group, line, box, text: label, size: null };
      this.#shapes.set(name, shape);
    }
    if (!shape.size) {
      // Measured in place: the text takes the overlay's font only once it is in the page.
      this.#overlay.append(shape.group);
      const bounds = shape.text.getBBox();
      if (bounds.width > 0) shape.size = { width: bounds.width, height: bounds.height, ascent: -bounds.y };
    }
    return shape;
  }

  #draw(shape: LabelShape, anchor: Point, place: Point, size: { width: number; height: number }, selected: boolean): void {
    const end = nearestPoint(anchor, place.x, place.y, size.width, size.height);
    for (const [name, value] of Object.entries({ x1: anchor.x, y1: anchor.y, x2: end.x, y2: end.y })) shape.line.setAttribute(name, value.toFixed(1));
    for (const [name, value] of Object.entries({ x: place.x, y: place.y, width: size.width, height: size.height })) shape.box.setAttribute(name, value.toFixed(1));
    shape.text.setAttribute('x', (place.x + PADDING).toFixed(1));
    shape.text.setAttribute('y', (place.y + PADDING + (shape.size?.ascent ?? 0)).toFixed(1));
    shape.group.classList.toggle('selected', selected);
  }
}
