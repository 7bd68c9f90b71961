// The mechanics a physiology lab reads off a muscle, at the frame shown: musculotendon length,
// normalised fibre length, pennation, fibre velocity, active, passive and total force, and, for a
// model with a hinge, each muscle's moment arm and moment about it, with the net moment and the
// joint's angle under the table.
//
// The table is wider than the panel, so it scrolls sideways in a box of its own (focusable, so a
// keyboard scrolls it too) with the muscle's name held at the left; the rest of the panel keeps
// its width. Units are in the headers, so the cells are bare numbers at a lab's precision. The
// selected muscle's row is marked as in the readouts table. The formatting is pure, and tested.

import type { MessageKey, Translate } from '../i18n';
import type { Joint, MuscleReadout } from '../render-protocol';
import { fillMuscleTable, h } from '../ui/dom';

/** One column: its header, the field it shows (the embedding API's name for it), and how. */
export interface MechanicsColumn {
  header: MessageKey;
  field: string;
  /** The value in the header's unit; null where the muscle has none. */
  value(m: MuscleReadout): number | null;
  digits: number;
  /** Shown only for a model with a hinge. */
  hinge?: true;
}

const DEGREES = 180 / Math.PI;

export const MECHANICS_COLUMNS: readonly MechanicsColumn[] = [
  { header: 'colLength', field: 'length', value: (m) => m.length * 100, digits: 2 },
  { header: 'colFibreLength', field: 'fibre_length', value: (m) => m.fibreLength, digits: 3 },
  { header: 'colPennation', field: 'pennation', value: (m) => m.pennation * DEGREES, digits: 1 },
  { header: 'colVelocity', field: 'velocity', value: (m) => m.velocity, digits: 2 },
  { header: 'colActiveForce', field: 'active_force', value: (m) => m.activeForce, digits: 1 },
  { header: 'colPassiveForce', field: 'passive_force', value: (m) => m.passiveForce, digits: 1 },
  { header: 'colForce', field: 'force', value: (m) => m.force, digits: 1 },
  { header: 'colMomentArm', field: 'moment_arm', value: (m) => (m.momentArm === null ? null : m.momentArm * 100), digits: 2, hinge: true },
  { header: 'colMoment', field: 'moment', value: (m) => m.moment, digits: 2, hinge: true },
];

/**
 * `value` with `digits` decimals, a true minus sign for negatives and never "−0.00" (a value
 * that rounds to zero reads as zero); a dash for none.
 */
export function formatReading(value: number | null, digits: number): string {
  if (value === null || !Number.isFinite(value)) return '—';
  const text = Math.abs(value).toFixed(digits);
  return value < 0 && Number(text) !== 0 ? `−${text}` : text;
}

/** A joint's name in the page's language, where the page knows it. */
export function jointName(name: string, t: Translate): string {
  return name === 'elbow' ? t('jointElbow') : name;
}

/** The columns for these muscles: the moment arm and moment only where there is a hinge. */
export function columnsFor(muscles: readonly MuscleReadout[]): readonly MechanicsColumn[] {
  const hinged = muscles.some((m) => m.momentArm !== null);
  return MECHANICS_COLUMNS.filter((c) => hinged || !c.hinge);
}

/** The line under the table: the joint's angle and the net moment about it; null without a hinge. */
export function netMomentText(joints: readonly Joint[], netMoment: number | null, t: Translate): string | null {
  const [joint] = joints;
  if (!joint || netMoment === null || !Number.isFinite(netMoment)) return null;
  // A moment that reads as 0.00 is balanced, whatever its sign.
  const direction = Math.abs(netMoment) < 0.005 ? 'balanced' : netMoment > 0 ? 'flexing' : 'extending';
  const angle = formatReading(joint.angle * DEGREES, 1);
  return t('netMoment', { joint: jointName(joint.name, t), angle, moment: formatReading(netMoment, 2), direction: t(direction) });
}

function renderTable(table: HTMLTableElement, muscles: readonly MuscleReadout[], selected: string | null, t: Translate): void {
  const columns = columnsFor(muscles).map((c) => ({
    header: t(c.header),
    attributes: { 'data-field': c.field },
    cell: (m: MuscleReadout) => [formatReading(c.value(m), c.digits)],
  }));
  fillMuscleTable(table, muscles, selected, t('muscle'), columns);
}

/** The mechanics table and the net moment under it, showing the frame last drawn. */
export class MechanicsView {
  readonly element: HTMLElement;
  readonly #table = h('table', { id: 'mechanics', class: 'readouts mechanics', 'aria-labelledby': 'mechanics-title' });
  readonly #net = h('p', { id: 'net-moment', class: 'net-moment' });
  readonly #t: Translate;

  constructor(t: Translate) {
    this.#t = t;
    const scroll = h('div', { id: 'mechanics-scroll', class: 'table-scroll', role: 'region', tabindex: '0', 'aria-labelledby': 'mechanics-title' }, this.#table);
    this.element = h(
      'section',
      { id: 'mechanics-section', class: 'mechanics-section', 'aria-labelledby': 'mechanics-title' },
      h('h3', { id: 'mechanics-title', class: 'readouts-title' }, t('mechanics')),
      scroll,
      this.#net,
      h('p', { class: 'hint' }, t('mechanicsHint')),
    );
  }

  /** Shows the muscles, joints and net moment of a frame, marking the muscle `selected`. */
  show(muscles: readonly MuscleReadout[], joints: readonly Joint[], netMoment: number | null, selected: string | null): void {
    renderTable(this.#table, muscles, selected, this.#t);
    const net = netMomentText(joints, netMoment, this.#t);
    this.#net.textContent = net ?? '';
    this.#net.hidden = net === null;
  }
}
