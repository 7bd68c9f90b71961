// The one state object of the page: every setting a link can carry. The controls, the link and
// the renderer read and write this object through a Store, never each other.
//
// The ranges and defaults of its numbers are the core crate's: a Rust test writes them to
// limits.json, so the page, the link and the renderer cannot drift apart.

import limits from './limits.json';

export type ContractionType = 'isotonic' | 'isometric';
export type Shading = 'flat' | 'gouraud' | 'phong';
export type LoopMode = 'loop' | 'pingpong' | 'once';
/** exact: every frame from the contraction law; morph: a linear blend of relaxed and final. */
export type FrameMode = 'exact' | 'morph';
/** `auto`: each part as deep as its size on screen needs, up to `depth`; `fixed`: every part at `depth`. */
export type Detail = 'auto' | 'fixed';
export type Language = 'en' | 'ru';
/** Panels of controls that can be shown, by the names `ui` takes in a link. */
export const PANELS = ['model', 'contraction', 'playback', 'frames', 'lights', 'view', 'look', 'parts', 'readouts', 'share'] as const;
export type Panel = (typeof PANELS)[number];
export const PRESETS = ['fusiform', 'biceps', 'bipennate', 'arm'] as const;
/** How a mesh file's coordinates are read: guessed from its size, or metres, cm or mm. */
export const MESH_UNITS = ['auto', 'm', 'cm', 'mm'] as const;
export type MeshUnits = (typeof MESH_UNITS)[number];

/** yaw°, pitch°, distance (m), target x, y, z (m). */
export type Camera = [number, number, number, number, number, number];

export interface LightState {
  x: number;
  y: number;
  z: number;
  intensity: number;
  /** sRGB as six hex digits, without '#'. */
  colour: string;
}

export interface ViewState {
  preset: string;
  /** URL of a model file to fetch instead of the preset, or null. */
  model: string | null;
  /** The unit of an opened mesh file's coordinates (Myomorph models say their own). */
  units: MeshUnits;
  type: ContractionType;
  /** Isotonic degree or isometric tension, 0..1, reached at the last frame. */
  degree: number;
  /** Isometric bulge control. */
  k: number;
  /**
   * Seconds the contraction takes from the first frame to the last, which fibre velocity and
   * the activation's lag follow from; 0 is quasi-static (no velocity, no lag).
   */
  duration: number;
  frames: number;
  frame: number;
  mode: FrameMode;
  play: boolean;
  loop: LoopMode;
  /** Playback speed, 1 = 30 frames per second. */
  speed: number;
  shading: Shading;
  /** Subdivision depth: the deepest a part is drawn at, or the depth of every part with `detail` fixed. */
  depth: number;
  detail: Detail;
  aa: boolean;
  striation: boolean;
  wire: boolean;
  /** yaw°, pitch°, distance (m), target x, y, z (m); null frames the model side-on. */
  cam: Camera | null;
  pos: [number, number, number];
  /** Degrees about x, y, z. */
  rot: [number, number, number];
  ambient: number;
  lights: LightState[];
  /** The selected part, by the model's name for it (the renderer tints it), or null. */
  select: string | null;
  /** Parts not drawn, by name. */
  hide: string[];
  /** A part shown with only the parts it attaches to, all others hidden; or null. */
  isolate: string | null;
  /** Whether every visible muscle's name is shown over the view. */
  labels: boolean;
  /** null: the browser's language. */
  lang: Language | null;
  embed: boolean;
  /** Panels to show; null: all of them (or, embedded, none beyond the minimal controls). */
  ui: Panel[] | null;
}

/**
 * Every limit the page shares with the core crate, as limits.json gives it: each number's `min`,
 * `max` and (where it has one) `default`, the most `lights` and their default list, the largest
 * frame side in pixels (`frameSize`), and the largest file a user may open (`fileBytes`).
 */
export const LIMITS = limits;

export function defaultState(): ViewState {
  return {
    preset: 'fusiform',
    model: null,
    units: 'auto',
    type: 'isotonic',
    degree: LIMITS.degree.default,
    k: LIMITS.k.default,
    duration: LIMITS.duration.default,
    frames: LIMITS.frames.default,
    frame: LIMITS.frames.default - 1,
    mode: 'exact',
    play: false,
    loop: 'pingpong',
    speed: LIMITS.speed.default,
    shading: 'flat',
    depth: LIMITS.depth.default,
    detail: 'auto',
    aa: true,
    striation: false,
    wire: false,
    cam: null,
    pos: [0, 0, 0],
    rot: [0, 0, 0],
    ambient: LIMITS.ambient.default,
    // Copies, so that no state shares its lights with the limits or with another state.
    lights: LIMITS.lights.default.map((light) => ({ ...light })),
    select: null,
    hide: [],
    isolate: null,
    labels: false,
    lang: null,
    embed: false,
    ui: null,
  };
}

export type Listener = (state: Readonly<ViewState>, changed: ReadonlySet<keyof ViewState>) => void;

/** Holds the state and tells subscribers which keys changed. */
export class Store {
  #state: ViewState;
  readonly #listeners = new Set<Listener>();

  constructor(initial: ViewState = defaultState()) {
    this.#state = initial;
  }

  get state(): Readonly<ViewState> {
    return this.#state;
  }

  subscribe(listener: Listener): () => void {
    this.#listeners.add(listener);
    return () => this.#listeners.delete(listener);
  }

  update(patch: Partial<ViewState>): void {
    const changed = new Set<keyof ViewState>();
    const next = { ...this.#state };
    for (const key of Object.keys(patch) as (keyof ViewState)[]) {
      const value = patch[key];
      if (value === undefined || sameValue(next[key], value)) continue;
      (next as Record<keyof ViewState, unknown>)[key] = value;
      changed.add(key);
    }
    if (next.frame > next.frames - 1) {
      next.frame = next.frames - 1;
      changed.add('frame');
    }
    if (changed.size === 0) return;
    this.#state = next;
    for (const listener of this.#listeners) listener(this.#state, changed);
  }
}

function sameValue(a: unknown, b: unknown): boolean {
  return a === b || JSON.stringify(a) === JSON.stringify(b);
}

/** The camera and model placement a reset returns to: the model framed, unmoved. */
export function defaultView(): Pick<ViewState, 'cam' | 'pos' | 'rot'> {
  const { pos, rot } = defaultState();
  return { cam: null, pos, rot };
}

/**
 * The parameters the wasm viewer takes, in the JSON shape of `ViewParams` in the core crate;
 * `fit` is the camera that frames the model, used while the state names none, and `hidden` the
 * names of the parts not drawn, isolation included (`effectiveHidden` in parts.ts).
 */
export function toViewParams(state: Readonly<ViewState>, fit: Readonly<Camera>, hidden: readonly string[]): string {
  return JSON.stringify({
    type: state.type,
    degree: state.degree,
    k: state.k,
    duration: state.duration,
    frames: state.frames,
    frame: state.frame,
    mode: state.mode,
    shading: state.shading,
    depth: state.depth,
    detail: state.detail,
    aa: state.aa,
    striation: state.striation,
    wire: state.wire,
    cam: state.cam ?? fit,
    pos: state.pos,
    rot: state.rot,
    ambient: state.ambient,
    lights: state.lights.map((l) => ({
      position: [l.x, l.y, l.z],
      intensity: l.intensity,
      colour: parseInt(l.colour, 16),
    })),
    selection: state.select,
    hidden,
  });
}
