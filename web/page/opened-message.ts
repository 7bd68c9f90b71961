// What the status line says of a model once it is open: its name, muscles and triangles, the
// unit a mesh file was read in, and, for a model smaller than the view can frame (the summary's
// `small`), how small it is, since it then shows as a speck: most often a mesh whose coordinates
// were read in the wrong unit.

import type { Translate } from '../i18n';
import type { ModelSummary } from '../render-protocol';

/** The status line's name of each unit a mesh can be read in. */
const UNIT_NAMES = { m: 'unitNameM', cm: 'unitNameCm', mm: 'unitNameMm' } as const;

/** A length under a few millimetres (m) to two significant digits, in millimetres or micrometres. */
export function smallLength(metres: number, t: Translate): string {
  const [scaled, key] = metres >= 1e-4 ? [metres * 1e3, 'lengthMm' as const] : [metres * 1e6, 'lengthUm' as const];
  return t(key, { n: Number(scaled.toPrecision(2)).toLocaleString() });
}

/** The status line's message for the model `summary` describes, opened from the file `file`. */
export function openedMessage(file: string, summary: ModelSummary, t: Translate): string {
  const counts = { file, muscles: summary.muscles, triangles: summary.triangles.toLocaleString() };
  const units = summary.units ? t(UNIT_NAMES[summary.units]) : null;
  const said = units ? t('loadedMesh', { ...counts, units }) : t('loaded', counts);
  if (summary.small === null) return said;
  const size = smallLength(summary.small, t);
  const small = units ? t('smallMesh', { size, units, meshUnits: t('meshUnits') }) : t('smallModel', { size });
  return `${said} ${small}`;
}
