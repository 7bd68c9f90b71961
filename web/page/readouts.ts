// Readouts that teach: each muscle's length and volume (each with its change from relaxed, under
// it, which keeps the table narrow enough for the panel) and force at the shown frame, and the Hill
// force-length curve with the current operating point. The drawing part shows each frame's
// readouts here as the frame arrives; the readouts panel places the table and the plot. The
// selected muscle's row is marked, and brought into view in the panel when the selection changes.

import type { Translate } from '../i18n';
import type { ForceCurve, MuscleReadout } from '../render-protocol';
import { h } from '../ui/dom';

function signedPercent(now: number, relaxed: number): string {
  if (relaxed === 0) return '—';
  const change = ((now - relaxed) / relaxed) * 100;
  const rounded = Math.abs(change) < 0.05 ? 0 : change;
  return `${rounded > 0 ? '+' : rounded < 0 ? '−' : '±'}${Math.abs(rounded).toFixed(1)}%`;
}

function renderReadoutTable(table: HTMLTableElement, muscles: readonly MuscleReadout[], selected: string | null, t: Translate): void {
  const head = h(
    'thead',
    {},
    h('tr', {}, ...[t('muscle'), t('length'), t('volume'), t('force')].map((label) => h('th', { scope: 'col' }, label))),
  );
  const body = h(
    'tbody',
    {},
    ...muscles.map((m) =>
      h(
        'tr',
        m.name === selected ? { 'data-part': m.name, class: 'selected', 'aria-current': 'true' } : { 'data-part': m.name },
        h('th', { scope: 'row' }, m.name),
        h('td', {}, `${(m.length * 100).toFixed(2)} cm`, h('br'), h('small', {}, signedPercent(m.length, m.relaxedLength))),
        h('td', {}, `${(m.volume * 1e6).toFixed(2)} cm³`, h('br'), h('small', {}, signedPercent(m.volume, m.relaxedVolume))),
        h('td', {}, `${m.force.toFixed(1)} N`),
      ),
    ),
  );
  table.replaceChildren(head, body);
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
function describeForcePlot(muscles: readonly MuscleReadout[]): string {
  return muscles
    .map((m) => `${m.name}: fibre length ${m.fibreLength.toFixed(2)} of optimal, ${m.force.toFixed(0)} N of ${m.maxForce.toFixed(0)} N`)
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

/** The readouts table and force plot, showing the readouts of the frame last drawn. */
export class ReadoutsView {
  readonly table = h('table', { id: 'readouts', class: 'readouts' });
  readonly plot = h('canvas', { id: 'force-plot', class: 'force-plot', width: '320', height: '180', role: 'img' });
  readonly #curve: ForceCurve;
  readonly #t: Translate;
  #shown: readonly MuscleReadout[] = [];
  /** The muscle whose row was last brought into view, while it stays selected. */
  #revealed: string | null = null;

  constructor(curve: ForceCurve, t: Translate) {
    this.#curve = curve;
    this.#t = t;
  }

  /** The readouts shown. */
  get muscles(): readonly MuscleReadout[] {
    return this.#shown;
  }

  /** Shows `muscles`, the readouts of a frame of the model named `modelName`, marking the muscle `selected`. */
  show(muscles: readonly MuscleReadout[], modelName: string, selected: string | null): void {
    const t = this.#t;
    this.#shown = muscles;
    renderReadoutTable(this.table, muscles, selected, t);
    // A row not laid out (the panel closed or hidden) is revealed once it is.
    const row = this.table.querySelector<HTMLElement>('tr.selected');
    if (!row || row.getClientRects().length === 0) this.#revealed = null;
    else if (selected !== this.#revealed) {
      revealInScrollBox(row);
      this.#revealed = selected;
    }
    drawForcePlot(this.plot, this.#curve, muscles, t);
    this.plot.setAttribute('aria-label', `${t('forceLength', { muscle: modelName })}. ${describeForcePlot(muscles)}`);
  }
}
