// Readouts that teach: each muscle's length, volume and force at the shown frame, and the Hill
// force-length curve with the current operating point. The drawing part shows each frame's
// readouts here as the frame arrives; the readouts panel places the table and the plot.

import type { Translate } from '../i18n';
import type { ForceCurve, MuscleReadout } from '../render-protocol';
import { h } from '../ui/dom';

function signedPercent(now: number, relaxed: number): string {
  if (relaxed === 0) return '—';
  const change = ((now - relaxed) / relaxed) * 100;
  const rounded = Math.abs(change) < 0.05 ? 0 : change;
  return `${rounded > 0 ? '+' : rounded < 0 ? '−' : '±'}${Math.abs(rounded).toFixed(1)}%`;
}

function renderReadoutTable(table: HTMLTableElement, muscles: readonly MuscleReadout[], t: Translate): void {
  const head = h(
    'thead',
    {},
    h('tr', {}, ...[t('muscle'), t('length'), t('volume'), t('change'), t('force')].map((label) => h('th', { scope: 'col' }, label))),
  );
  const body = h(
    'tbody',
    {},
    ...muscles.map((m) =>
      h(
        'tr',
        {},
        h('th', { scope: 'row' }, m.name),
        h('td', {}, `${(m.length * 100).toFixed(2)} cm`, h('br'), h('small', {}, signedPercent(m.length, m.relaxedLength))),
        h('td', {}, `${(m.volume * 1e6).toFixed(2)} cm³`),
        h('td', {}, signedPercent(m.volume, m.relaxedVolume)),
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

/** The readouts table and force plot, showing the readouts of the frame last drawn. */
export class ReadoutsView {
  readonly table = h('table', { id: 'readouts', class: 'readouts' });
  readonly plot = h('canvas', { id: 'force-plot', class: 'force-plot', width: '320', height: '180', role: 'img' });
  readonly #curve: ForceCurve;
  readonly #t: Translate;
  #shown: readonly MuscleReadout[] = [];

  constructor(curve: ForceCurve, t: Translate) {
    this.#curve = curve;
    this.#t = t;
  }

  /** The readouts shown. */
  get muscles(): readonly MuscleReadout[] {
    return this.#shown;
  }

  /** Shows `muscles`, the readouts of a frame of the model named `modelName`. */
  show(muscles: readonly MuscleReadout[], modelName: string): void {
    const t = this.#t;
    this.#shown = muscles;
    renderReadoutTable(this.table, muscles, t);
    drawForcePlot(this.plot, this.#curve, muscles, t);
    this.plot.setAttribute('aria-label', `${t('forceLength', { muscle: modelName })}. ${describeForcePlot(muscles)}`);
  }
}
