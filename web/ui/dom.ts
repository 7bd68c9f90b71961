// Small builders for labelled controls. Each control reads its value from the state in `sync`
// and writes through the store in its event handler; controls never talk to each other. A panel,
// or any element grouping controls, is a control too, syncing those it holds.

import type { Store, ViewState } from '../state';
import type { MessageKey, Translate } from '../i18n';

export interface Control {
  element: HTMLElement;
  sync(state: Readonly<ViewState>): void;
}

/** The page's element `#id`, which index.html (or a part built before) must have given it. */
export function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const found = document.getElementById(id);
  if (!(found instanceof type)) throw new Error(`The page is missing its #${id} element.`);
  return found;
}

/**
 * Writes `text` into `node` unless it holds it already. Controls sync at every change of the
 * state, many times a second while the camera is dragged, and writing the same text replaces the
 * node's text, which the browser lays out and paints again (on two cores, beside the workers
 * drawing the frame the change asked for).
 */
export function setText(node: Node, text: string): void {
  if (node.textContent !== text) node.textContent = text;
}

/** Sets attribute `name` of `element` to `value` unless it has that value already (see setText). */
export function setAttribute(element: Element, name: string, value: string): void {
  if (element.getAttribute(name) !== value) element.setAttribute(name, value);
}

/** Sets the property `key` of `target` unless it has that value already (see setText). */
export function setProperty<T extends object, K extends keyof T>(target: T, key: K, value: T[K]): void {
  if (target[key] !== value) target[key] = value;
}

export function h<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attributes: Record<string, string> = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const element = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) element.setAttribute(name, value);
  element.append(...children);
  return element;
}

export interface RangeOptions {
  id: string;
  label: MessageKey;
  min: number;
  max: number;
  step: number;
  get(state: Readonly<ViewState>): number;
  set(value: number): Partial<ViewState>;
  format(value: number): string;
}

/** A slider with its value shown beside the label and a matching number field. */
export function range(store: Store, t: Translate, o: RangeOptions): Control {
  const output = h('output', { id: `${o.id}-value`, for: o.id });
  const slider = h('input', { id: o.id, type: 'range', min: String(o.min), max: String(o.max), step: String(o.step) });
  const label = h('label', { for: o.id }, h('span', {}, t(o.label)), output);
  slider.addEventListener('input', () => store.update(o.set(Number(slider.value))));
  return {
    element: h('div', { class: 'field' }, label, slider),
    sync(state) {
      const value = o.get(state);
      if (Number(slider.value) !== value) slider.value = String(value);
      setText(output, o.format(value));
    },
  };
}

export interface NumberOptions {
  id: string;
  label: string;
  step: number;
  min?: number;
  max?: number;
  get(state: Readonly<ViewState>): number;
  set(value: number): Partial<ViewState>;
}

/** A number field that ignores input it cannot read (an empty or half-typed value). */
export function numberField(store: Store, o: NumberOptions): Control {
  const input = h('input', { id: o.id, type: 'number', step: String(o.step), inputmode: 'decimal' });
  if (o.min !== undefined) input.min = String(o.min);
  if (o.max !== undefined) input.max = String(o.max);
  input.addEventListener('input', () => {
    const value = input.valueAsNumber;
    if (!Number.isFinite(value)) return;
    const clamped = Math.min(o.max ?? Infinity, Math.max(o.min ?? -Infinity, value));
    store.update(o.set(clamped));
  });
  return {
    element: h('div', { class: 'number' }, h('label', { for: o.id }, o.label), input),
    sync(state) {
      const value = o.get(state);
      if (document.activeElement !== input && input.valueAsNumber !== value) input.value = String(value);
    },
  };
}

export interface SelectOptions<T extends string> {
  id: string;
  label: MessageKey;
  options: readonly (readonly [T, MessageKey])[];
  get(state: Readonly<ViewState>): T;
  set(value: T): Partial<ViewState>;
}

export function select<T extends string>(store: Store, t: Translate, o: SelectOptions<T>): Control {
  const element = h('select', { id: o.id });
  for (const [value, key] of o.options) element.append(h('option', { value }, t(key)));
  element.addEventListener('change', () => store.update(o.set(element.value as T)));
  return {
    element: h('div', { class: 'field' }, h('label', { for: o.id }, t(o.label)), element),
    sync(state) {
      setProperty(element, 'value', o.get(state));
    },
  };
}

export interface CheckOptions {
  id: string;
  label: MessageKey;
  get(state: Readonly<ViewState>): boolean;
  set(value: boolean): Partial<ViewState>;
}

export function checkbox(store: Store, t: Translate, o: CheckOptions): Control {
  const input = h('input', { id: o.id, type: 'checkbox' });
  input.addEventListener('change', () => store.update(o.set(input.checked)));
  return {
    element: h('div', { class: 'check' }, input, h('label', { for: o.id }, t(o.label))),
    sync(state) {
      setProperty(input, 'checked', o.get(state));
    },
  };
}

export function button(id: string, text: string | Node, onClick: () => void, attributes: Record<string, string> = {}): HTMLButtonElement {
  const element = h('button', { id, type: 'button', ...attributes }, text);
  element.addEventListener('click', onClick);
  return element;
}

function isControl(child: Node | string | Control): child is Control {
  return typeof child === 'object' && 'sync' in child;
}

/** An element holding controls among its other children, synced as one control. */
export function group<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attributes: Record<string, string>,
  ...children: (Node | string | Control)[]
): { element: HTMLElementTagNameMap[K]; sync(state: Readonly<ViewState>): void } {
  const controls = children.filter(isControl);
  return {
    element: h(tag, attributes, ...children.map((child) => (isControl(child) ? child.element : child))),
    sync(state) {
      for (const control of controls) control.sync(state);
    },
  };
}

/** A collapsible panel; `name` is the one the link's `ui` parameter uses. */
export function panel(name: string, title: string, ...children: (Node | Control)[]): Control {
  return group('details', { class: 'section', 'data-panel': name, open: '' }, h('summary', {}, title), ...children);
}

/** A range's value as a whole percentage. */
export const percent = (v: number): string => `${Math.round(v * 100)}%`;

/** A range's value with `digits` decimals. */
export const fixed = (digits: number) => (v: number): string => v.toFixed(digits);

const ICONS = {
  previous: 'M6 5h2v14H6zM20 5v14L9 12z',
  next: 'M16 5h2v14h-2zM4 5l11 7-11 7z',
} as const;

/** A small inline SVG icon; the button around it carries the accessible name. */
export function icon(name: keyof typeof ICONS): SVGSVGElement {
  const ns = 'http://www.w3.org/2000/svg';
  const svg = document.createElementNS(ns, 'svg');
  svg.setAttribute('viewBox', '0 0 24 24');
  svg.setAttribute('width', '18');
  svg.setAttribute('height', '18');
  svg.setAttribute('aria-hidden', 'true');
  const path = document.createElementNS(ns, 'path');
  path.setAttribute('d', ICONS[name]);
  path.setAttribute('fill', 'currentColor');
  svg.append(path);
  return svg;
}

/** A column of a table with a row a muscle: its header, its cells' attributes, and a cell's content. */
export interface MuscleColumn<M> {
  header: string;
  attributes?: Record<string, string>;
  cell(muscle: M): (Node | string)[];
}

/**
 * Fills `table` with a row for each of `muscles`, its name as the row's header and then
 * `columns`' cells; the row of the muscle named `selected` is marked (partRowAttributes).
 */
export function fillMuscleTable<M extends { name: string }>(
  table: HTMLTableElement,
  muscles: readonly M[],
  selected: string | null,
  nameHeader: string,
  columns: readonly MuscleColumn<M>[],
): void {
  const header = (c: MuscleColumn<M>) => h('th', { scope: 'col', ...c.attributes }, c.header);
  const head = h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, nameHeader), ...columns.map(header)));
  const row = (m: M) =>
    h(
      'tr',
      partRowAttributes(m.name, selected),
      h('th', { scope: 'row' }, m.name),
      ...columns.map((c) => h('td', c.attributes ?? {}, ...c.cell(m))),
    );
  table.replaceChildren(head, h('tbody', {}, ...muscles.map(row)));
}

/**
 * Attributes of a row or list item that stands for one part: `data-part` names it, and the
 * selected part's row is marked for styling and, where `current`, for assistive technology.
 */
export function partRowAttributes(name: string, selected: string | null, current = true): Record<string, string> {
  if (name !== selected) return { 'data-part': name };
  return current ? { 'data-part': name, class: 'selected', 'aria-current': 'true' } : { 'data-part': name, class: 'selected' };
}
