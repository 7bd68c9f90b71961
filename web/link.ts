// The link is the state: every setting that is not an uploaded file travels in the query string.
//
// Version 1 writes `v=1` first and then only the parameters that differ from the version-1
// defaults, so links stay short; parsing starts from those defaults, so a link made before a
// parameter existed (`duration`) opens with that parameter's default. A value the page cannot use
// is clamped into range or ignored, and reported, so a tampered or truncated link always opens.
// The ranges are the core crate's, read from limits.json like the state's defaults.
//
// Part names (`select`, `hide`, `isolate`) are the model's, which opens after the link is read:
// any name is taken here, and the page drops those its model lacks once the model's parts are
// known (`keepKnownParts` in parts.ts). A list of names separates them with commas and writes
// each name percent-encoded, so a comma within a name reads as `%2C`.

import limits from './limits.json';
import {
  MESH_UNITS,
  PANELS,
  PRESETS,
  defaultState,
  type LightState,
  type Panel,
  type ViewState,
} from './state';

export const LINK_VERSION = '1';

/** The parameters in the order a link writes them. */
export const PARAM_NAMES = [
  'preset', 'model', 'units', 'type', 'degree', 'k', 'frames', 'frame', 'mode', 'duration', 'play', 'loop', 'speed', 'shading',
  'depth', 'detail', 'aa', 'striation', 'wire', 'cam', 'pos', 'rot', 'ambient', 'lights', 'select', 'hide', 'isolate', 'labels',
  'lang', 'embed', 'ui',
] as const;
export type ParamName = (typeof PARAM_NAMES)[number];

/** The page's parameter for how many workers draw (read by main.ts). */
export const WORKERS_PARAM = 'workers';

/**
 * Parameters of the page rather than of the view: read when it opens, not part of the state, and
 * so neither reported as unknown nor written back.
 */
const PAGE_PARAMS: ReadonlySet<string> = new Set([WORKERS_PARAM]);

/**
 * Parameters whose value is a list of names, each percent-encoded on its own: the link keeps
 * them as written (only `+` read as a space), since decoding the whole value would turn a comma
 * within a name into a separator.
 */
const NAME_LISTS: ReadonlySet<string> = new Set<ParamName>(['hide']);

/** Something in a link the page did not take as it stood. */
export interface Notice {
  param: string;
  /** What was done: the value was clamped into range, or ignored. */
  action: 'clamped' | 'ignored';
  detail: string;
}

/** Rounds to 6 significant digits: the precision a link keeps, and so the state too. */
export function quantize(value: number): number {
  if (!Number.isFinite(value) || value === 0) return 0;
  return Number(value.toPrecision(6));
}

function formatNumber(value: number): string {
  return String(quantize(value));
}

/** Wraps an angle in degrees into [-180, 180). */
export function wrapDegrees(angle: number): number {
  return quantize(((((angle + 180) % 360) + 360) % 360) - 180);
}

const HEX_COLOUR = /^[0-9a-f]{6}$/i;

interface Reader {
  notices: Notice[];
}

function parseNumber(r: Reader, name: string, raw: string, min: number, max: number, integer = false): number | null {
  const trimmed = raw.trim();
  const value = trimmed === '' ? NaN : Number(trimmed);
  if (!Number.isFinite(value)) {
    r.notices.push({ param: name, action: 'ignored', detail: `"${raw}" is not a number` });
    return null;
  }
  let result = integer ? Math.round(value) : value;
  if (result < min || result > max) {
    const clamped = Math.min(max, Math.max(min, result));
    r.notices.push({ param: name, action: 'clamped', detail: `${raw} is outside ${min}..${max}; using ${clamped}` });
    result = clamped;
  }
  return quantize(result);
}

function parseChoice<T extends string>(r: Reader, name: string, raw: string, choices: readonly T[]): T | null {
  if ((choices as readonly string[]).includes(raw)) return raw as T;
  r.notices.push({ param: name, action: 'ignored', detail: `"${raw}" is not one of ${choices.join(', ')}` });
  return null;
}

function parseFlag(r: Reader, name: string, raw: string): boolean | null {
  if (raw === '1') return true;
  if (raw === '0') return false;
  r.notices.push({ param: name, action: 'ignored', detail: `"${raw}" must be 0 or 1` });
  return null;
}

/** A list of numbers; the whole list is ignored when it has the wrong length or a non-number. */
function parseList(r: Reader, name: string, raw: string, length: number): number[] | null {
  const parts = raw.split(',');
  const values = parts.map((p) => (p.trim() === '' ? NaN : Number(p)));
  if (parts.length !== length || values.some((v) => !Number.isFinite(v))) {
    r.notices.push({ param: name, action: 'ignored', detail: `"${raw}" must be ${length} numbers separated by commas` });
    return null;
  }
  return values;
}

function clampInto(r: Reader, name: string, value: number, min: number, max: number): number {
  if (value >= min && value <= max) return quantize(value);
  const clamped = Math.min(max, Math.max(min, value));
  r.notices.push({ param: name, action: 'clamped', detail: `${value} is outside ${min}..${max}; using ${clamped}` });
  return quantize(clamped);
}

function parseLights(r: Reader, raw: string): LightState[] | null {
  if (raw === '') return [];
  const entries = raw.split(';');
  if (entries.length > limits.lights.max) {
    r.notices.push({ param: 'lights', action: 'clamped', detail: `${entries.length} lights given; keeping the first ${limits.lights.max}` });
  }
  const lights: LightState[] = [];
  entries.slice(0, limits.lights.max).forEach((entry, index) => {
    const fields = entry.split(',');
    const numbers = fields.slice(0, 4).map((f) => (f.trim() === '' ? NaN : Number(f)));
    const colour = fields[4] ?? '';
    if (fields.length !== 5 || numbers.some((n) => !Number.isFinite(n)) || !HEX_COLOUR.test(colour)) {
      r.notices.push({ param: 'lights', action: 'ignored', detail: `light ${index + 1} ("${entry}") must be x,y,z,intensity,RRGGBB` });
      return;
    }
    const [x, y, z, intensity] = numbers as [number, number, number, number];
    const p = limits.position;
    lights.push({
      x: clampInto(r, 'lights', x, p.min, p.max),
      y: clampInto(r, 'lights', y, p.min, p.max),
      z: clampInto(r, 'lights', z, p.min, p.max),
      intensity: clampInto(r, 'lights', intensity, limits.intensity.min, limits.intensity.max),
      colour: colour.toLowerCase(),
    });
  });
  return lights;
}

/** Accepts https URLs and URLs on the page's own origin; anything else could leak or mislead. */
export function acceptableModelUrl(raw: string, pageUrl: string): string | null {
  try {
    const url = new URL(raw, pageUrl);
    if (url.protocol === 'https:' || url.origin === new URL(pageUrl).origin) return url.href;
  } catch {
    // Not a URL at all: fall through to refusing it.
  }
  return null;
}

/** A query string's parameters, decoded as URLSearchParams decodes them, but name lists as written. */
function queryEntries(search: string): [string, string][] {
  const pairs = search.replace(/^\?/, '').split('&').filter((pair) => pair !== '');
  return pairs.map((pair) => {
    const [name = '', value = ''] = [...new URLSearchParams(pair)][0] ?? [];
    if (!NAME_LISTS.has(name)) return [name, value];
    const equals = pair.indexOf('=');
    return [name, equals < 0 ? '' : pair.slice(equals + 1).replace(/\+/g, '%20')];
  });
}

/** Reads a query string into a full state, starting from the defaults. */
export function parseLink(search: string, pageUrl = 'https://localhost/'): { state: ViewState; notices: Notice[] } {
  const entries = queryEntries(search);
  const notices: Notice[] = [];
  const version = entries.find(([name]) => name === 'v')?.[1];
  if (version !== undefined && version !== LINK_VERSION) {
    notices.push({ param: 'v', action: 'ignored', detail: `version "${version}" is unknown; reading the link as version ${LINK_VERSION}` });
  }
  const base = defaultState();
  const read = applyParams(base, entries.filter(([name]) => name !== 'v' && !PAGE_PARAMS.has(name)), pageUrl);
  // A link without `frame` opens on the last frame, whatever the frame count.
  if (!entries.some(([name]) => name === 'frame')) read.state.frame = read.state.frames - 1;
  return { state: read.state, notices: [...notices, ...read.notices] };
}

/** Reads one parameter's raw value into `state`, noting what it could not take. */
type ParamReader = (r: Reader, state: ViewState, raw: string, pageUrl: string) => void;

function readNumber(key: 'degree' | 'k' | 'duration' | 'frames' | 'speed' | 'depth' | 'ambient', integer = false): ParamReader {
  return (r, state, raw) => {
    const v = parseNumber(r, key, raw, limits[key].min, limits[key].max, integer);
    if (v !== null) state[key] = v;
  };
}

function readFlag(key: 'play' | 'aa' | 'striation' | 'wire' | 'labels' | 'embed'): ParamReader {
  return (r, state, raw) => {
    const v = parseFlag(r, key, raw);
    if (v !== null) state[key] = v;
  };
}

type ChoiceKey = 'preset' | 'units' | 'type' | 'mode' | 'loop' | 'shading' | 'detail' | 'lang';

function readChoice<K extends ChoiceKey>(key: K, choices: readonly (ViewState[K] & string)[]): ParamReader {
  return (r, state, raw) => {
    const v = parseChoice(r, key, raw, choices);
    if (v) state[key] = v;
  };
}

const readModel: ParamReader = (r, state, raw, pageUrl) => {
  const url = acceptableModelUrl(raw, pageUrl);
  if (url) state.model = url;
  else r.notices.push({ param: 'model', action: 'ignored', detail: `"${raw}" is not an https or same-origin URL` });
};

const readCamera: ParamReader = (r, state, raw) => {
  const v = parseList(r, 'cam', raw, 6);
  if (!v) return;
  const [yaw, pitch, distance, x, y, z] = v as [number, number, number, number, number, number];
  const p = limits.position;
  state.cam = [
    wrapDegrees(yaw),
    clampInto(r, 'cam', pitch, limits.pitch.min, limits.pitch.max),
    clampInto(r, 'cam', distance, limits.distance.min, limits.distance.max),
    clampInto(r, 'cam', x, p.min, p.max),
    clampInto(r, 'cam', y, p.min, p.max),
    clampInto(r, 'cam', z, p.min, p.max),
  ];
};

const readPosition: ParamReader = (r, state, raw) => {
  const v = parseList(r, 'pos', raw, 3);
  if (v) state.pos = v.map((c) => clampInto(r, 'pos', c, limits.position.min, limits.position.max)) as [number, number, number];
};

const readRotation: ParamReader = (r, state, raw) => {
  const v = parseList(r, 'rot', raw, 3);
  if (v) state.rot = v.map(wrapDegrees) as [number, number, number];
};

/** One part name; an empty value names none. */
function readPartName(key: 'select' | 'isolate'): ParamReader {
  return (_r, state, raw) => {
    state[key] = raw === '' ? null : raw;
  };
}

/** Percent-decodes one name of a name list; null when it is malformed. */
function decodeName(encoded: string): string | null {
  try {
    return decodeURIComponent(encoded);
  } catch {
    return null;
  }
}

const readHidden: ParamReader = (r, state, raw) => {
  const names = raw.split(',').filter((n) => n !== '');
  const decoded = names.map(decodeName);
  const malformed = names.filter((_, i) => decoded[i] === null);
  if (malformed.length) r.notices.push({ param: 'hide', action: 'ignored', detail: `malformed names: ${malformed.join(', ')}` });
  state.hide = [...new Set(decoded.filter((n): n is string => n !== null))];
};

const readPanels: ParamReader = (r, state, raw) => {
  const names = raw.split(',').filter((n) => n !== '');
  const unknown = names.filter((n) => !(PANELS as readonly string[]).includes(n));
  if (unknown.length) r.notices.push({ param: 'ui', action: 'ignored', detail: `unknown panels: ${unknown.join(', ')}` });
  state.ui = names.filter((n): n is Panel => (PANELS as readonly string[]).includes(n));
};

/** How each parameter but `frame` is read (`frame` depends on `frames`, so it is read last). */
const READERS: Record<Exclude<ParamName, 'frame'>, ParamReader> = {
  preset: readChoice('preset', PRESETS),
  model: readModel,
  units: readChoice('units', MESH_UNITS),
  type: readChoice('type', ['isotonic', 'isometric']),
  degree: readNumber('degree'),
  k: readNumber('k'),
  frames: readNumber('frames', true),
  mode: readChoice('mode', ['exact', 'morph']),
  duration: readNumber('duration'),
  play: readFlag('play'),
  loop: readChoice('loop', ['loop', 'pingpong', 'once']),
  speed: readNumber('speed'),
  shading: readChoice('shading', ['flat', 'gouraud', 'phong']),
  depth: readNumber('depth', true),
  detail: readChoice('detail', ['auto', 'fixed']),
  aa: readFlag('aa'),
  striation: readFlag('striation'),
  wire: readFlag('wire'),
  cam: readCamera,
  pos: readPosition,
  rot: readRotation,
  ambient: readNumber('ambient'),
  lights: (r, state, raw) => {
    const v = parseLights(r, raw);
    if (v) state.lights = v;
  },
  select: readPartName('select'),
  hide: readHidden,
  isolate: readPartName('isolate'),
  labels: readFlag('labels'),
  lang: readChoice('lang', ['en', 'ru']),
  embed: readFlag('embed'),
  ui: readPanels,
};

/**
 * Applies parameters, named and written as in a link, on top of `base`; what it cannot use is
 * left as in `base` and reported. The link and the embedding API both come through here.
 */
export function applyParams(
  base: Readonly<ViewState>,
  entries: Iterable<readonly [string, string]>,
  pageUrl: string,
): { state: ViewState; notices: Notice[] } {
  const state: ViewState = structuredClone(base) as ViewState;
  const r: Reader = { notices: [] };
  let frameRaw: string | null = null;
  for (const [name, raw] of entries) {
    if (name === 'frame') frameRaw = raw;
    else if (Object.hasOwn(READERS, name)) READERS[name as keyof typeof READERS](r, state, raw, pageUrl);
    else r.notices.push({ param: name, action: 'ignored', detail: 'not a Myomorph parameter' });
  }
  if (frameRaw !== null) {
    const v = parseNumber(r, 'frame', frameRaw, 0, state.frames - 1, true);
    if (v !== null) state.frame = v;
  }
  state.frame = Math.min(state.frame, state.frames - 1);
  return { state, notices: r.notices };
}

function serializeParam(state: Readonly<ViewState>, name: ParamName): string | null {
  switch (name) {
    case 'model':
      return state.model;
    case 'play':
    case 'aa':
    case 'striation':
    case 'wire':
    case 'labels':
    case 'embed':
      return state[name] ? '1' : '0';
    case 'degree':
    case 'k':
    case 'duration':
    case 'frames':
    case 'frame':
    case 'speed':
    case 'depth':
    case 'ambient':
      return formatNumber(state[name]);
    case 'cam':
      return state.cam === null ? null : state.cam.map(formatNumber).join(',');
    case 'pos':
    case 'rot':
      return state[name].map(formatNumber).join(',');
    case 'lights':
      return state.lights
        .map((l) => [l.x, l.y, l.z, l.intensity].map(formatNumber).concat(l.colour).join(','))
        .join(';');
    case 'ui':
      return state.ui === null ? null : state.ui.join(',');
    case 'select':
    case 'isolate':
      return state[name];
    case 'hide':
      return state.hide.map(encodeURIComponent).join(',');
    case 'lang':
      return state.lang;
    case 'preset':
    case 'units':
    case 'type':
    case 'mode':
    case 'loop':
    case 'shading':
    case 'detail':
      return state[name];
  }
}

/** Every parameter of the state as the string a link would carry (absent ones left out). */
export function allParams(state: Readonly<ViewState>): Record<string, string> {
  const out: Record<string, string> = {};
  for (const name of PARAM_NAMES) {
    const value = serializeParam(state, name);
    if (value !== null) out[name] = value;
  }
  return out;
}

/** Writes the state as a query string: `v=1`, then what differs from the defaults. */
export function serializeLink(state: Readonly<ViewState>): string {
  const defaults = defaultState();
  const parts = [`v=${LINK_VERSION}`];
  for (const name of PARAM_NAMES) {
    const value = serializeParam(state, name);
    // A link without `frame` opens on the last frame, whatever the frame count.
    const implied = name === 'frame' ? formatNumber(state.frames - 1) : serializeParam(defaults, name);
    if (value === null || value === implied) continue;
    // A name list is encoded already, name by name.
    const encoded = NAME_LISTS.has(name) ? value : encodeURIComponent(value).replace(/%2C/g, ',').replace(/%3B/g, ';');
    parts.push(`${name}=${encoded}`);
  }
  return `?${parts.join('&')}`;
}

/** Puts the state through the link's precision, so the page shows exactly what a link reopens. */
export function canonical(state: Readonly<ViewState>, pageUrl?: string): ViewState {
  return parseLink(serializeLink(state), pageUrl).state;
}
