// Force and moment against the joint's angle, over its whole range: each muscle's curve from this
// model (solid) beside OpenSim arm26's for the same muscle (dashed, wider and fainter, in the same
// colour, so that both show where they agree), the net moment, and a line at the angle of the
// frame shown. Two panels share the angle axis: force above, moment below. A legend under the canvas names the colours and line styles in text, and
// the canvas's description says what the curves give at the angle shown, so the plot reads
// without seeing it.
//
// The curves come with the model (they do not change with the frame); only the marker and the
// selected muscle's emphasis follow the frame. Hidden for a model without a hinge. Drawn on a 2D
// canvas like the force-length plot; the legend's samples are SVG lines coloured by attribute,
// which the page's style policy allows.

import type { Translate } from '../i18n';
import { extent, niceTicks, valueAt } from '../moment-curves';
import type { Joint, MomentCurve, MomentCurves } from '../render-protocol';
import { h, partRowAttributes } from '../ui/dom';
import { formatReading, jointName } from './mechanics';

const DEGREES = 180 / Math.PI;
/** One colour a muscle, the same in its curve, its reference and its legend entry. */
const PALETTE = ['#c0392b', '#2e86c1', '#27ae60', '#8e44ad', '#d68910', '#16a085', '#c2185b', '#6d4c41'];
const DASH = [6, 4];
const MARKER_DASH = [2, 2];
const SVG = 'http://www.w3.org/2000/svg';

/** The colour of the muscle at `index` in model order. */
export function muscleColour(index: number): string {
  return PALETTE[index % PALETTE.length]!;
}

/** The angle (rad) of the curves' joint in the frame shown; NaN when the frame names none. */
export function jointAngle(curves: MomentCurves, joints: readonly Joint[]): number {
  return (joints.find((j) => j.name === curves.joint) ?? joints[0])?.angle ?? NaN;
}

/** What the plot shows at `angle` (rad), in words, for screen readers. */
export function describeMomentPlot(curves: MomentCurves, angle: number, t: Translate): string {
  const at = Number.isFinite(angle) ? angle : curves.angles[0]!;
  const n = (value: number, digits: number) => formatReading(value, digits);
  const muscles = curves.muscles.map((m) => {
    const values = { muscle: m.name, force: n(valueAt(curves.angles, m.force, at), 0), moment: n(valueAt(curves.angles, m.moment, at), 1) };
    const r = m.reference;
    if (!r) return t('describeMomentMuscle', values);
    return t('describeMomentReference', { ...values, refForce: n(valueAt(r.angles, r.force, at), 0), refMoment: n(valueAt(r.angles, r.moment, at), 1) });
  });
  return t('describeMomentPlot', {
    joint: jointName(curves.joint, t),
    from: n(curves.angles[0]! * DEGREES, 0),
    to: n(curves.angles.at(-1)! * DEGREES, 0),
    angle: n(at * DEGREES, 1),
    muscles: muscles.join('; '),
    net: n(valueAt(curves.angles, curves.netMoment, at), 1),
  });
}

/** A line drawn in a panel: values over angles (rad). */
interface Series {
  angles: readonly number[];
  values: readonly number[];
  colour: string;
  dash: readonly number[];
  width: number;
  alpha: number;
}

/** One panel of the plot: where it lies on the canvas, and the values its height spans. */
interface Panel {
  top: number;
  bottom: number;
  ticks: number[];
  title: string;
}

/** How a reference is drawn: dashed, wider and fainter than the model's own line, so that either shows where they coincide. */
const REFERENCE = { dash: DASH, widen: 2, alpha: 0.5 };

/**
 * The lines of each muscle and its reference, `curve` picking which curve: the references first,
 * under the model's lines, and the selected muscle's last of each.
 */
function muscleSeries(curves: MomentCurves, curve: 'force' | 'moment', selected: string | null): Series[] {
  const own: Series[] = [];
  const references: Series[] = [];
  curves.muscles.forEach((m: MomentCurve, i) => {
    const width = m.name === selected ? 3 : 1.5;
    own.push({ angles: curves.angles, values: m[curve], colour: muscleColour(i), dash: [], width, alpha: 1 });
    const r = m.reference;
    if (r && r[curve].length) {
      references.push({ angles: r.angles, values: r[curve], colour: muscleColour(i), dash: REFERENCE.dash, width: width + REFERENCE.widen, alpha: REFERENCE.alpha });
    }
  });
  const byWidth = (a: Series, b: Series) => a.width - b.width;
  return [...references.sort(byWidth), ...own.sort(byWidth)];
}

class PlotCanvas {
  readonly #c: CanvasRenderingContext2D;
  readonly #ink: string;
  readonly #left = 40;
  readonly #right: number;
  readonly #from: number;
  readonly #to: number;

  constructor(context: CanvasRenderingContext2D, ink: string, angles: readonly number[]) {
    this.#c = context;
    this.#ink = ink;
    this.#right = context.canvas.width - 8;
    this.#from = angles[0]!;
    this.#to = angles.at(-1)!;
  }

  x(angle: number): number {
    return this.#left + ((angle - this.#from) / (this.#to - this.#from)) * (this.#right - this.#left);
  }

  y(panel: Panel, value: number): number {
    const [low, high] = [panel.ticks[0]!, panel.ticks.at(-1)!];
    return panel.bottom - ((value - low) / (high - low || 1)) * (panel.bottom - panel.top);
  }

  axes(panel: Panel): void {
    const c = this.#c;
    c.strokeStyle = c.fillStyle = this.#ink;
    c.lineWidth = 1;
    c.setLineDash([]);
    c.beginPath();
    c.moveTo(this.#left, panel.top);
    c.lineTo(this.#left, panel.bottom);
    c.lineTo(this.#right, panel.bottom);
    c.stroke();
    c.textAlign = 'right';
    // As many decimals as the ticks' spacing needs: none for 200 N apart, one for 0.5.
    const step = (panel.ticks[1] ?? 1) - panel.ticks[0]!;
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    for (const tick of panel.ticks) c.fillText(formatReading(tick, digits), this.#left - 4, this.y(panel, tick) + 4);
    c.textAlign = 'left';
    c.fillText(panel.title, this.#left + 4, panel.top - 4);
    if (panel.ticks[0]! < 0 && panel.ticks.at(-1)! > 0) {
      c.globalAlpha = 0.4;
      c.beginPath();
      c.moveTo(this.#left, this.y(panel, 0));
      c.lineTo(this.#right, this.y(panel, 0));
      c.stroke();
      c.globalAlpha = 1;
    }
  }

  /** The angle axis under `panel`, ticked every 30°, with its title below. */
  angleAxis(panel: Panel, title: string): void {
    const c = this.#c;
    c.fillStyle = this.#ink;
    c.textAlign = 'center';
    for (let d = Math.ceil((this.#from * DEGREES) / 30) * 30; d <= this.#to * DEGREES + 1e-9; d += 30) {
      c.fillText(String(d), this.x(d / DEGREES), panel.bottom + 13);
    }
    c.fillText(title, (this.#left + this.#right) / 2, panel.bottom + 27);
    c.textAlign = 'left';
  }

  line(panel: Panel, s: Series): void {
    const c = this.#c;
    c.strokeStyle = s.colour;
    c.lineWidth = s.width;
    c.globalAlpha = s.alpha;
    c.setLineDash([...s.dash]);
    c.beginPath();
    let drawing = false;
    s.values.forEach((v, i) => {
      const angle = s.angles[i];
      if (!Number.isFinite(v) || angle === undefined) {
        drawing = false;
        return;
      }
      const [px, py] = [this.x(angle), this.y(panel, v)];
      if (drawing) c.lineTo(px, py);
      else c.moveTo(px, py);
      drawing = true;
    });
    c.stroke();
    c.setLineDash([]);
    c.globalAlpha = 1;
  }

  /** The line at the frame's angle, through both panels. */
  marker(top: Panel, bottom: Panel, angle: number): void {
    if (!Number.isFinite(angle)) return;
    const c = this.#c;
    const x = this.x(Math.min(this.#to, Math.max(this.#from, angle)));
    c.strokeStyle = c.fillStyle = this.#ink;
    c.lineWidth = 1;
    c.setLineDash(MARKER_DASH);
    c.beginPath();
    c.moveTo(x, top.top);
    c.lineTo(x, bottom.bottom);
    c.stroke();
    c.setLineDash([]);
    c.textAlign = x > this.#right - 30 ? 'right' : 'left';
    c.fillText(`${formatReading(angle * DEGREES, 0)}°`, x + (c.textAlign === 'right' ? -3 : 3), top.top + 10);
    c.textAlign = 'left';
  }
}

/** Draws both panels of the plot on `canvas`. */
function drawMomentPlot(canvas: HTMLCanvasElement, curves: MomentCurves, angle: number, selected: string | null, t: Translate): void {
  const context = canvas.getContext('2d');
  if (!context) return;
  context.clearRect(0, 0, canvas.width, canvas.height);
  context.font = '11px system-ui, sans-serif';
  const ink = getComputedStyle(canvas).color || '#222';
  const plot = new PlotCanvas(context, ink, curves.angles);
  const forces = muscleSeries(curves, 'force', selected);
  const moments = muscleSeries(curves, 'moment', selected);
  const net: Series = { angles: curves.angles, values: curves.netMoment, colour: ink, dash: [], width: 3, alpha: 1 };
  const half = canvas.height / 2;
  const force: Panel = { top: 18, bottom: half - 12, ticks: niceTicks(...extent([[0], ...forces.map((s) => s.values)])), title: t('forceAxisN') };
  const moment: Panel = { top: half + 12, bottom: canvas.height - 34, ticks: niceTicks(...extent([[0], net.values, ...moments.map((s) => s.values)])), title: t('momentAxisNm') };
  plot.axes(force);
  plot.axes(moment);
  plot.angleAxis(moment, t('angleAxis'));
  for (const s of forces) plot.line(force, s);
  for (const s of moments) plot.line(moment, s);
  plot.line(moment, net);
  plot.marker(force, moment, angle);
}

function svgElement<K extends keyof SVGElementTagNameMap>(tag: K, attributes: Record<string, string>): SVGElementTagNameMap[K] {
  const element = document.createElementNS(SVG, tag);
  for (const [name, value] of Object.entries(attributes)) element.setAttribute(name, value);
  return element;
}

/** A short line as the legend shows a curve: in `colour`, solid or with the canvas's `dash`, and as opaque as there. */
function lineSample(colour: string, dash: readonly number[], width = 2, alpha = 1): SVGSVGElement {
  const svg = svgElement('svg', { width: '24', height: '8', viewBox: '0 0 24 8', 'aria-hidden': 'true', class: 'legend-line' });
  const line = svgElement('line', { x1: '0', y1: '4', x2: '24', y2: '4', stroke: colour, 'stroke-width': String(width), 'stroke-opacity': String(alpha) });
  if (dash.length) line.setAttribute('stroke-dasharray', dash.join(' '));
  svg.append(line);
  return svg;
}

function referenceSample(colour: string): SVGSVGElement {
  return lineSample(colour, REFERENCE.dash, 2 + REFERENCE.widen, REFERENCE.alpha);
}

function renderLegend(legend: HTMLElement, curves: MomentCurves, selected: string | null, t: Translate): void {
  const muscles = curves.muscles.map((m, i) =>
    h(
      'li',
      partRowAttributes(m.name, selected, false),
      lineSample(muscleColour(i), []),
      ...(m.reference ? [referenceSample(muscleColour(i))] : []),
      m.name,
    ),
  );
  const key = h(
    'li',
    { class: 'legend-key' },
    h('span', {}, lineSample('currentColor', []), t('legendModel')),
    h('span', {}, referenceSample('currentColor'), t('legendReference')),
    h('span', {}, lineSample('currentColor', [], 3), t('legendNet')),
    h('span', {}, lineSample('currentColor', MARKER_DASH, 1), t('legendCurrent')),
  );
  legend.replaceChildren(...muscles, key);
}

/** The plot against the joint's angle and its legend; hidden while the model shown has no hinge. */
export class MomentPlot {
  readonly canvas = h('canvas', { id: 'moment-plot', class: 'force-plot moment-plot', width: '320', height: '340', role: 'img' });
  readonly #legend = h('ul', { id: 'moment-legend', class: 'plot-legend' });
  readonly element = h('figure', { id: 'moment-figure', class: 'moment-figure', hidden: '' }, this.canvas, this.#legend);
  readonly #t: Translate;
  #legendFor: { curves: MomentCurves; selected: string | null } | null = null;

  constructor(t: Translate) {
    this.#t = t;
  }

  /** Shows `curves` (null: hides the plot) with the angle of `joints` marked and the muscle `selected` drawn wider. */
  show(curves: MomentCurves | null, joints: readonly Joint[], selected: string | null): void {
    this.element.hidden = curves === null;
    if (!curves) return;
    const t = this.#t;
    const angle = jointAngle(curves, joints);
    drawMomentPlot(this.canvas, curves, angle, selected, t);
    this.canvas.setAttribute('aria-label', `${t('momentPlot')}. ${describeMomentPlot(curves, angle, t)}`);
    // The legend changes with the model and the selection only, not with every frame.
    if (this.#legendFor?.curves !== curves || this.#legendFor.selected !== selected) {
      renderLegend(this.#legend, curves, selected, t);
      this.#legendFor = { curves, selected };
    }
  }
}
