// The one state object of the page: every setting a link can carry. The controls, the link and
// the renderer read and write this object through a Store, never each other.

export type ContractionType = 'isotonic' | 'isometric';
export type Shading = 'flat' | 'gouraud' | 'phong';
export type LoopMode = 'loop' | 'pingpong' | 'once';
/** exact: every frame from the contraction law; morph: a linear blend of relaxed and final. */
export type FrameMode = 'exact' | 'morph';
export type Language = 'en' | 'ru';
/** Panels of controls that can be shown, by the names `ui` takes in a link. */
export const PANELS = ['model', 'contraction', 'playback', 'frames', 'lights', 'view', 'look', 'readouts', 'share'] as const;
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
  frames: number;
  frame: number;
  mode: FrameMode;
  play: boolean;
  loop: LoopMode;
  /** Playback speed, 1 = 30 frames per second. */
  speed: number;
  shading: Shading;
  depth: number;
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
  /** null: the browser's language. */
  lang: Language | null;
  embed: boolean;
  /** Panels to show; null: all of them (or, embedded, none beyond the minimal controls). */
  ui: Panel[] | null;
}

export const LIMITS = {
  degree: { min: 0, max: 1 },
  k: { min: 0.1, max: 4 },
  frames: { min: 2, max: 240 },
  speed: { min: 0.1, max: 4 },
  pitch: { min: -89, max: 89 },
  // A mesh read in metres that was drawn in millimetres is large.
  position: { min: -100000, max: 100000 },
  depth: { min: 0, max: 7 },
  ambient: { min: 0, max: 1 },
  intensity: { min: 0, max: 10 },
  distance: { min: 0.01, max: 10000 },
  maxLights: 8,
} as const;

export function defaultState(): ViewState {
  return {
    preset: 'fusiform',
    model: null,
    units: 'auto',
    type: 'isotonic',
    degree: 0,
    k: 1.5,
    frames: 30,
    frame: 29,
    mode: 'exact',
    play: false,
    loop: 'pingpong',
    speed: 1,
    shading: 'flat',
    depth: 5,
    aa: true,
    striation: false,
    wire: false,
    cam: null,
    pos: [0, 0, 0],
    rot: [0, 0, 0],
    ambient: 0.15,
    lights: [{ x: 0.12, y: 0.18, z: 0.3, intensity: 0.9, colour: 'ffffff' }],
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

/**
 * The parameters the wasm viewer takes, in the JSON shape of `ViewParams` in the core crate;
 * `fit` is the camera that frames the model, used while the state names none.
 */
export function toViewParams(state: Readonly<ViewState>, fit: Readonly<Camera>): string {
  return JSON.stringify({
    type: state.type,
    degree: state.degree,
    k: state.k,
    frames: state.frames,
    frame: state.frame,
    mode: state.mode,
    shading: state.shading,
    depth: state.depth,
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
  });
}
