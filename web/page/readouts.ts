// Readouts that teach: each muscle's length and volume (each with its change from relaxed, under
// it, which keeps the table narrow enough for the panel) and force at the shown frame, and the Hill
// force-length curve with the current operating point; then the mechanics a lab would read
// (mechanics.ts) and, for a model with a hinge, force and moment against its angle
// (moment-plot.ts). The drawing part shows each frame's readouts here as the frame arrives; the
// readouts panel places them. The selected muscle's row is marked, and brought into view in the
// panel when the selection changes.

import type { Translate } from '../i18n';
import type { ForceCurve, FrameReport, Joint, MomentCurves, MuscleReadout } from '../render-protocol';
import { fillMuscleTable, h, type MuscleColumn } from '../ui/dom';
import { MechanicsView } from './mechanics';
import { MomentPlot } from './moment-plot';

function signedPercent(now: number, relaxed: number): string {
  if (relaxed === 0) return '—';
  const change = ((now - relaxed) / relaxed) * 100;
  const rounded = Math.abs(change) < 0.05 ? 0 : change;
  return `${rounded > 0 ? '+' : rounded < 0 ? '−' : '±'}${Math.abs(rounded).toFixed(1)}%`;
}

/** The readouts' columns: length and volume with their change from relaxed under them, and force. */
const readoutColumns = (t: Translate): MuscleColumn<MuscleReadout>[] => [
  { header: t('length'), cell: (m) => [`${(m.length * 100).toFixed(2)} cm`, h('br'), h('small', {}, signedPercent(m.length, m.relaxedLength))] },
  { header: t('volume'), cell: (m) => [`${(m.volume * 1e6).toFixed(2)} cm³`, h('br'), h('small', {}, signedPercent(m.volume, m.relaxedVolume))] },
  { header: t('force'), cell: (m) => [`${m.force.toFixed(1)} N`] },
];

function renderReadoutTable(table: HTMLTableElement, muscles: readonly MuscleReadout[], selected: string | null, t: Translate): void {
  fillMuscleTable(table, muscles, selected, t('muscle'), readoutColumns(t));
}

/** Draws the normalised active and passive force-length curves and each muscle's operating point. */
function drawForcePlot(canvas: HTMLCanvasElement, curve: ForceCurve, muscles: readonly MuscleReadout[], t: Translate): void {
  const context = canvas.getContext('2d');
  if (!context) return;
  const style = getComputedStyle(canvas);
  const ink = style.color || '#222';
  const { width, height } = canvas;
  const pad = { left: 36, right: 10, top: 10, bottom: 30 };
  const lMin = curve.length[0] ?? 0.4;
  const lMax = curve.length[curve.length.length - 1] ?? 1.6;
  const x = (l: number) => pad.left + ((l - lMin) / (lMax - lMin)) * (width - pad.left - pad.right);
  const y = (f: number) => height - pad.bottom - (Math.min(f, 1.5) / 1.5) * (height - pad.top - pad.bottom);

  context.clearRect(0, 0, width, height);
  context.strokeStyle = ink;
  context.fillStyle = ink;
  context.lineWidth = 1;
  context.font = '11px system-ui, sans-serif';
  context.beginPath();
  context.moveTo(pad.left, pad.top);
  context.lineTo(pad.left, height - pad.bottom);
  context.lineTo(width - pad.right, height - pad.bottom);
  context.stroke();
  for (const l of [0.5, 1, 1.5]) context.fillText(l.toFixed(1), x(l) - 8, height - pad.bottom + 13);
  for (const f of [0, 1]) context.fillText(f.toFixed(0), pad.left - 12, y(f) + 4);
  context.fillText(t('forceLengthAxis'), pad.left + 4, height - 4);

  const line = (values: Float64Array, colour: string, dash: number[]) => {
    context.strokeStyle = colour;
    context.setLineDash(dash);
    context.lineWidth = 2;
    context.beginPath();
    values.forEach((f, i) => {
      const px = x(curve.length[i]!);
      const py = y(f);
      if (i === 0) context.moveTo(px, py);
      else context.lineTo(px, py);
    });
    context.stroke();
    context.setLineDash([]);
  };
  line(curve.active, '#c0392b', []);
  line(curve.passive, '#2e86c1', [5, 3]);
  context.fillStyle = '#c0392b';
  context.fillText(t('active'), width - pad.right - 70, pad.top + 10);
  context.fillStyle = '#2e86c1';
  context.fillText(t('passive'), width - pad.right - 70, pad.top + 24);

  context.fillStyle = ink;
  for (const m of muscles) {
    const l = Math.min(lMax, Math.max(lMin, m.fibreLength));
    const f = m.maxForce > 0 ? m.force / m.maxForce : 0;
    context.beginPath();
    context.arc(x(l), y(f), 4, 0, Math.PI * 2);
    context.fill();
  }
}

/** A sentence describing the plot, for screen readers. */
function describeForcePlot(muscles: readonly MuscleReadout[], t: Translate): string {
  return muscles
    .map((m) => t('describeForcePoint', { muscle: m.name, length: m.fibreLength.toFixed(2), force: m.force.toFixed(0), max: m.maxForce.toFixed(0) }))
    .join('; ');
}

/**
 * Scrolls the nearest scrolling box around `row` (the panel beside the view) just enough to show
 * it. Not `scrollIntoView`, which would scroll the page too: on a phone, where the panels lie
 * below the view, picking a muscle would carry the view off screen.
 */
function revealInScrollBox(row: HTMLElement): void {
  let box = row.parentElement;
  while (box && !(box.scrollHeight > box.clientHeight && /auto|scroll/.test(getComputedStyle(box).overflowY))) box = box.parentElement;
  if (!box) return;
  const rowBox = row.getBoundingClientRect();
  const boxBox = box.getBoundingClientRect();
  if (rowBox.top < boxBox.top) box.scrollTop -= boxBox.top - rowBox.top;
  else if (rowBox.bottom > boxBox.bottom) box.scrollTop += rowBox.bottom - boxBox.bottom;
}

/** Everything of a frame that the readouts show, but the curves (compared as they are). */
function shownKey(frame: FrameReport, model: ShownModel, selected: string | null): string {
  return JSON.stringify([model.name, selected, frame.readouts, frame.joints, frame.netMoment]);
}

/** The model a frame shows, as the readouts need it: its name and its curves against the joint's angle. */
export interface ShownModel {
  name: string;
  curves: MomentCurves | null;
}

/** The readouts table and force plot, the mechanics table and the moment plot, showing the frame last drawn. */
export class ReadoutsView {
  readonly table = h('table', { id: 'readouts', class: 'readouts' });
  readonly plot = h('canvas', { id: 'force-plot', class: 'force-plot', width: '320', height: '180', role: 'img' });
  readonly #mechanics: MechanicsView;
  readonly #moments: MomentPlot;
  readonly #curve: ForceCurve;
  readonly #t: Translate;
  #shown: readonly MuscleReadout[] = [];
  #joints: readonly Joint[] = [];
  /** The muscle whose row was last brought into view, while it stays selected. */
  #revealed: string | null = null;
  /**
   * What the readouts show now ([shownKey]) and the curves they plot: a frame that changes
   * neither, as each frame of an orbit does not, leaves the tables and plots as they are.
   */
  #showing: { key: string; curves: MomentCurves | null } | null = null;

  constructor(curve: ForceCurve, t: Translate) {
    this.#curve = curve;
    this.#t = t;
    this.#mechanics = new MechanicsView(t);
    this.#moments = new MomentPlot(t);
    // The plots take their ink from the page's colours, which a dark theme changes.
    globalThis.matchMedia?.('(prefers-color-scheme: dark)').addEventListener('change', () => (this.#showing = null));
  }

  /** Everything the readouts panel places, in order. */
  get elements(): HTMLElement[] {
    return [this.table, this.plot, this.#mechanics.element, this.#moments.element];
  }

  /** The readouts shown. */
  get muscles(): readonly MuscleReadout[] {
    return this.#shown;
  }

  /** The joints of the frame shown (angles in radians). */
  get joints(): readonly Joint[] {
    return this.#joints;
  }

  /** Shows the readouts of `frame`, a frame of `model`, marking the muscle `selected`. */
  show(frame: FrameReport, model: ShownModel, selected: string | null): void {
    const t = this.#t;
    const muscles = frame.readouts;
    this.#shown = muscles;
    this.#joints = frame.joints;
    const key = shownKey(frame, model, selected);
    if (this.#showing?.key !== key || this.#showing.curves !== model.curves) {
      this.#showing = { key, curves: model.curves };
      renderReadoutTable(this.table, muscles, selected, t);
      drawForcePlot(this.plot, this.#curve, muscles, t);
      this.plot.setAttribute('aria-label', `${t('forceLength', { muscle: model.name })}. ${describeForcePlot(muscles, t)}`);
      this.#mechanics.show(muscles, frame.joints, frame.netMoment, selected);
      this.#moments.show(model.curves, frame.joints, selected);
    }
    // A row not laid out (the panel closed or hidden) is revealed once it is.
    const row = this.table.querySelector<HTMLElement>('tr.selected');
    if (!row || row.getClientRects().length === 0) this.#revealed = null;
    else if (selected !== this.#revealed) {
      revealInScrollBox(row);
      this.#revealed = selected;
    }
  }
}
