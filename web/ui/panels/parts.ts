// The parts panel: the model's parts grouped (muscles, bones, surfaces), each with a box to show
// or hide it, "isolate" (only the selection and the parts it attaches to) and "show all". The
// list follows the model (`PartsList.onChange`); the boxes follow the state, isolation included.

import type { MessageKey, Translate } from '../../i18n';
import { PART_KINDS, effectiveHidden, hideParts, isolatePart, showAllParts, showParts, type PartInfo, type PartKind, type PartText } from '../../parts';
import type { Store, ViewState } from '../../state';
import { button, h, panel, setProperty, type Control } from '../dom';

/** The model's parts as the panel needs them (page/parts.ts). */
export interface PartsList {
  readonly list: readonly PartInfo[];
  text(part: Readonly<PartInfo>): PartText;
  onChange(listener: () => void): void;
}

const GROUP_NAMES: Record<PartKind, MessageKey> = { muscle: 'groupMuscles', bone: 'groupBones', surface: 'groupSurfaces' };

/** One part's box, checked while the part is shown; its id is the part's id, since names may hold any character. */
function partToggle(store: Store, parts: PartsList, part: PartInfo, id: number): { name: string; input: HTMLInputElement; element: HTMLElement } {
  const input = h('input', { type: 'checkbox', id: `part-${id}`, 'data-part': part.name });
  input.addEventListener('change', () => {
    const state = store.state;
    store.update(input.checked ? showParts(state, parts.list, [part.name]) : hideParts(state, [part.name]));
  });
  const label = h('label', { for: `part-${id}`, title: part.name }, parts.text(part).name);
  return { name: part.name, input, element: h('div', { class: 'check' }, input, label) };
}

export function partsPanel(store: Store, t: Translate, parts: PartsList): Control {
  const groups = h('div', { id: 'part-groups' });
  const isolate = button('isolate', t('isolate'), () => {
    const selected = store.state.select;
    if (selected !== null) store.update(isolatePart(selected));
  });
  const showAll = button('show-all', t('showAll'), () => store.update(showAllParts()));
  let toggles: ReturnType<typeof partToggle>[] = [];
  const sync = (state: Readonly<ViewState>): void => {
    const hidden = new Set(effectiveHidden(state, parts.list));
    for (const toggle of toggles) setProperty(toggle.input, 'checked', !hidden.has(toggle.name));
    setProperty(isolate, 'disabled', state.select === null);
    setProperty(showAll, 'disabled', hidden.size === 0);
  };
  parts.onChange(() => {
    toggles = parts.list.map((part, id) => partToggle(store, parts, part, id));
    const fieldsets = PART_KINDS.map((kind) => {
      const ofKind = toggles.filter((_, id) => parts.list[id]!.kind === kind);
      return ofKind.length ? [h('fieldset', {}, h('legend', {}, t(GROUP_NAMES[kind])), ...ofKind.map((toggle) => toggle.element))] : [];
    });
    groups.replaceChildren(...fieldsets.flat());
    sync(store.state);
  });
  return panel(
    'parts',
    t('panelParts'),
    h('p', { class: 'hint' }, t('partsHint')),
    { element: groups, sync },
    h('div', { class: 'row wrap' }, isolate, showAll),
  );
}
