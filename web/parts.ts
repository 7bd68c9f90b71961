// The parts of a model, as the renderer lists them (`ModelSummary.parts`), and what the page makes
// of them: a part's index in the list is its id in picking and label anchors; the state names
// parts, since names are what a link and the embedding API carry and ids change with the model.
//
// Hiding is the state's `hide` list plus, with `isolate`, every part but the isolated one and the
// parts it attaches to; the renderer is sent that effective set. The functions here turn what a
// user or a host asks (hide, show, isolate, show all) into a change of the state, and are pure.

import type { Language, ViewState } from './state';

export type PartKind = 'muscle' | 'bone' | 'surface';

/** What a model file says of a part for people, in one language. */
export interface PartNotes {
  name?: string;
  origin?: string;
  insertion?: string;
  action?: string;
  about?: string;
}

/** One part of the model (`PartInfo` in the core crate's model summary). */
export interface PartInfo {
  /** As the model names it: what links and the embedding API use. */
  name: string;
  kind: PartKind;
  /** Ids of the parts it attaches to: a muscle's bones, a bone's muscles. */
  attached: number[];
  /** By language code; may be empty. */
  notes: Record<string, PartNotes>;
}

/** The state's part-naming fields. */
export type PartState = Pick<ViewState, 'select' | 'hide' | 'isolate'>;

/** The kinds in the order the page groups and cycles through them. */
export const PART_KINDS: readonly PartKind[] = ['muscle', 'bone', 'surface'];

/** A part's words for people: its display name and the fields of one line about it. */
export interface PartText {
  name: string;
  origin?: string;
  insertion?: string;
  action?: string;
  about?: string;
}

/** A part's notes in `language`, each field falling back to English, the name to the raw name. */
export function partText(part: Readonly<PartInfo>, language: Language): PartText {
  const own = part.notes[language] ?? {};
  const english = part.notes.en ?? {};
  const text: PartText = { name: own.name ?? english.name ?? part.name };
  for (const field of ['origin', 'insertion', 'action', 'about'] as const) {
    const value = own[field] ?? english[field];
    if (value !== undefined) text[field] = value;
  }
  return text;
}

/** The names of the parts not drawn: `hide`, and with `isolate` all but it and what it attaches to. */
export function effectiveHidden(state: Readonly<PartState>, parts: readonly PartInfo[]): string[] {
  const isolated = parts.findIndex((p) => p.name === state.isolate);
  const kept = isolated < 0 ? null : new Set([isolated, ...parts[isolated]!.attached]);
  return parts.filter((p, id) => state.hide.includes(p.name) || (kept !== null && !kept.has(id))).map((p) => p.name);
}

/** The parts drawn, muscles first, then bones, then surfaces: the order the keyboard cycles in. */
export function visibleParts(state: Readonly<PartState>, parts: readonly PartInfo[]): PartInfo[] {
  const hidden = new Set(effectiveHidden(state, parts));
  return PART_KINDS.flatMap((kind) => parts.filter((p) => p.kind === kind && !hidden.has(p.name)));
}

/** The names among `names` that no part of `parts` has. */
export function unknownParts(names: readonly string[], parts: readonly PartInfo[]): string[] {
  return names.filter((name) => !parts.some((p) => p.name === name));
}

/** Hides `names` too; a selection among them goes, since a hidden part cannot be seen or picked. */
export function hideParts(state: Readonly<PartState>, names: readonly string[]): Partial<PartState> {
  const hide = [...new Set([...state.hide, ...names])];
  return state.select !== null && names.includes(state.select) ? { hide, select: null } : { hide };
}

/**
 * Shows `names` again. While a part is isolated, the parts isolating hides become hidden by name
 * instead, so that showing one of them keeps the rest hidden.
 */
export function showParts(state: Readonly<PartState>, parts: readonly PartInfo[], names: readonly string[]): Partial<PartState> {
  const hidden = state.isolate === null ? state.hide : effectiveHidden(state, parts);
  return { hide: hidden.filter((name) => !names.includes(name)), isolate: null };
}

/** Shows only `name` and the parts it attaches to. */
export function isolatePart(name: string): Partial<PartState> {
  return { isolate: name, hide: [] };
}

export function showAllParts(): Partial<PartState> {
  return { hide: [], isolate: null };
}

/**
 * The state with the part names `parts` lacks taken out (a link is read before its model opens,
 * and a new model keeps only the names it has), and the names taken out, by field.
 */
export function keepKnownParts(state: Readonly<PartState>, parts: readonly PartInfo[]): { patch: Partial<PartState>; dropped: [keyof PartState, string][] } {
  const dropped: [keyof PartState, string][] = [];
  const patch: Partial<PartState> = {};
  for (const key of ['select', 'isolate'] as const) {
    const name = state[key];
    if (name !== null && unknownParts([name], parts).length) {
      patch[key] = null;
      dropped.push([key, name]);
    }
  }
  const unknown = unknownParts(state.hide, parts);
  if (unknown.length) {
    patch.hide = state.hide.filter((name) => !unknown.includes(name));
    dropped.push(...unknown.map((name) => ['hide', name] as [keyof PartState, string]));
  }
  return { patch, dropped };
}

/** The part after (`step` 1) or before (−1) `current` among `cycle`, wrapping; the first or last when `current` is not in it. */
export function cyclePart(cycle: readonly PartInfo[], current: string | null, step: 1 | -1): PartInfo | null {
  if (cycle.length === 0) return null;
  const at = cycle.findIndex((p) => p.name === current);
  const next = at < 0 ? (step === 1 ? 0 : cycle.length - 1) : (at + step + cycle.length) % cycle.length;
  return cycle[next]!;
}
