// Turns pointer, wheel, touch and key input on the canvas into camera and light changes in the
// store. Orbit: drag; zoom: wheel, pinch, + and −; pan: right-drag, two fingers, shift + arrows.
// A drag that starts on a light's marker moves that light in the plane facing the camera.
// A press of one pointer released within a few pixels of where it went down is a tap, which
// picks the part under it (the few pixels it may have orbited meanwhile stay orbited).

import { LIMITS, type Camera as Cam, type Store } from './state';
import { quantize, wrapDegrees } from './link';

/** The core viewer's vertical field of view (`viewer::FOV_Y_DEGREES`), for pan distances. */
export const FOV_Y_DEGREES = 40;
const ORBIT_DEGREES_PER_PIXEL = 0.4;
const KEY_ORBIT_DEGREES = 5;
const KEY_ZOOM = 1.1;
const MARKER_HIT_RADIUS = 14;
/** How far (CSS pixels) a pointer may wander between press and release and still be a tap. */
const TAP_SLOP = 5;


/** The camera's right and up directions in world space (orientation = Ry(yaw)·Rx(pitch)). */
export function viewAxes(cam: Readonly<Cam>): { right: [number, number, number]; up: [number, number, number] } {
  const yaw = (cam[0] * Math.PI) / 180;
  const pitch = (cam[1] * Math.PI) / 180;
  return {
    right: [Math.cos(yaw), 0, -Math.sin(yaw)],
    up: [Math.sin(pitch) * Math.sin(yaw), Math.cos(pitch), Math.sin(pitch) * Math.cos(yaw)],
  };
}

// Every camera these return is rounded as a link rounds it, so the view a user reaches by
// dragging is exactly the one its link reopens.

export function orbit(cam: Readonly<Cam>, dYaw: number, dPitch: number): Cam {
  const pitch = Math.min(LIMITS.pitch.max, Math.max(LIMITS.pitch.min, cam[1] + dPitch));
  return [wrapDegrees(cam[0] + dYaw), quantize(pitch), ...cam.slice(2).map(quantize)] as Cam;
}

export function zoom(cam: Readonly<Cam>, factor: number): Cam {
  const distance = Math.min(LIMITS.distance.max, Math.max(LIMITS.distance.min, cam[2] * factor));
  return [quantize(cam[0]), quantize(cam[1]), quantize(distance), ...cam.slice(3).map(quantize)] as Cam;
}

/** Moves the target so the scene follows a drag of (dx, dy) pixels on a view `height` pixels tall. */
export function pan(cam: Readonly<Cam>, dx: number, dy: number, height: number): Cam {
  const metresPerPixel = (2 * cam[2] * Math.tan(((FOV_Y_DEGREES / 2) * Math.PI) / 180)) / height;
  const { right, up } = viewAxes(cam);
  const mx = -dx * metresPerPixel;
  const my = dy * metresPerPixel;
  const p = LIMITS.position;
  const move = (i: number) => quantize(Math.min(p.max, Math.max(p.min, cam[3 + i]! + right[i]! * mx + up[i]! * my)));
  return [quantize(cam[0]), quantize(cam[1]), quantize(cam[2]), move(0), move(1), move(2)];
}

/** The frame shown: its size in pixels, and the projection of its camera. */
export interface FrameProjector {
  readonly width: number;
  readonly height: number;
  project(x: number, y: number, z: number): { x: number; y: number; depth: number } | null;
  unproject(x: number, y: number, depth: number): [number, number, number] | null;
}

export interface CameraInputOptions {
  store: Store;
  /**
   * The camera in use: the state's, or the one framing the model while the state has none; null
   * before the first frame, when input waits.
   */
  camera(): Readonly<Cam> | null;
  canvas: HTMLCanvasElement;
  /** The frame shown; null before the first, when input waits. */
  view(): FrameProjector | null;
  onSelectLight(index: number): void;
  /** A tap (a click, or a touch) at (x, y) in the shown frame's pixels. */
  onTap(x: number, y: number): void;
  /**
   * The input moving the view has stopped: the last pointer of a drag is up, or a key that moved
   * the camera is let go (a wheel has no end, and settles by itself).
   */
  onSettle(): void;
}

export function attachCameraInput(options: CameraInputOptions): void {
  options.canvas.addEventListener('contextmenu', (event) => event.preventDefault());
  attachPointers(options);
  attachWheel(options);
  attachKeys(options);
}

interface Point {
  x: number;
  y: number;
}

/** What a drag moves: the camera round its target, the target, or one light at a depth. */
type Drag = 'orbit' | 'pan' | { light: number; depth: number };

/** A pointer's position in the shown frame's pixels, which the canvas's CSS box scales. */
function toFrame(canvas: HTMLCanvasElement, frame: FrameProjector, event: PointerEvent): Point {
  const rect = canvas.getBoundingClientRect();
  return {
    x: ((event.clientX - rect.left) * frame.width) / rect.width,
    y: ((event.clientY - rect.top) * frame.height) / rect.height,
  };
}

/** The light whose marker lies nearest `at`, within reach of a finger, and its depth; or null. */
function lightUnder(canvas: HTMLCanvasElement, store: Store, frame: FrameProjector, at: Point): { light: number; depth: number } | null {
  const scale = frame.width / canvas.getBoundingClientRect().width || 1;
  let best: { light: number; depth: number; distance: number } | null = null;
  store.state.lights.forEach((l, light) => {
    const p = frame.project(l.x, l.y, l.z);
    if (!p) return;
    const distance = Math.hypot(p.x - at.x, p.y - at.y);
    if (distance <= MARKER_HIT_RADIUS * scale && (!best || distance < best.distance)) best = { light, depth: p.depth, distance };
  });
  return best;
}

/** Dragging: orbit, pan (right button, shift, or two fingers, which also pinch to zoom) and lights; and taps. */
function attachPointers({ store, camera, canvas, view, onSelectLight, onTap, onSettle }: CameraInputOptions): void {
  const pointers = new Map<number, Point>();
  let drag: Drag | null = null;
  let pinchDistance = 0;
  /** Where the press that may become a tap went down (client pixels); null once it cannot. */
  let tap: { x: number; y: number } | null = null;

  canvas.addEventListener('pointerdown', (event) => {
    const frame = view();
    if (!frame) return;
    canvas.focus();
    canvas.setPointerCapture(event.pointerId);
    const at = toFrame(canvas, frame, event);
    pointers.set(event.pointerId, at);
    tap = pointers.size === 1 && event.button === 0 ? { x: event.clientX, y: event.clientY } : null;
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()] as [Point, Point];
      pinchDistance = Math.hypot(a.x - b.x, a.y - b.y);
      drag = 'pan';
      return;
    }
    const hit = event.button === 0 && store.state.lights.length > 0 ? lightUnder(canvas, store, frame, at) : null;
    if (hit) {
      onSelectLight(hit.light);
      drag = hit;
      tap = null;
    } else {
      drag = event.button === 2 || event.shiftKey ? 'pan' : 'orbit';
    }
  });

  canvas.addEventListener('pointermove', (event) => {
    const previous = pointers.get(event.pointerId);
    const frame = view();
    if (!previous || drag === null || !frame) return;
    const at = toFrame(canvas, frame, event);
    pointers.set(event.pointerId, at);
    if (tap && Math.hypot(event.clientX - tap.x, event.clientY - tap.y) > TAP_SLOP) tap = null;
    const cam = camera();
    if (!cam) return;
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()] as [Point, Point];
      const distance = Math.hypot(a.x - b.x, a.y - b.y);
      let next = pan(cam, (at.x - previous.x) / 2, (at.y - previous.y) / 2, frame.height);
      if (pinchDistance > 0 && distance > 0) next = zoom(next, pinchDistance / distance);
      pinchDistance = distance;
      store.update({ cam: next });
    } else if (drag === 'orbit') {
      store.update({ cam: orbit(cam, -(at.x - previous.x) * ORBIT_DEGREES_PER_PIXEL, -(at.y - previous.y) * ORBIT_DEGREES_PER_PIXEL) });
    } else if (drag === 'pan') {
      store.update({ cam: pan(cam, at.x - previous.x, at.y - previous.y, frame.height) });
    } else {
      moveLight(store, frame, drag, at);
    }
  });

  const release = (event: PointerEvent): void => {
    const at = pointers.get(event.pointerId);
    const known = pointers.delete(event.pointerId);
    if (pointers.size === 0) drag = null;
    if (known && pointers.size === 0) onSettle();
    if (event.type === 'pointerup' && tap && at) onTap(at.x, at.y);
    tap = null;
  };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
}

/** Moves a dragged light to the pixel `at`, keeping its depth: in the plane facing the camera. */
function moveLight(store: Store, frame: FrameProjector, { light, depth }: { light: number; depth: number }, at: Point): void {
  const point = frame.unproject(at.x, at.y, depth);
  if (!point) return;
  const [x, y, z] = point.map(quantize) as [number, number, number];
  store.update({ lights: store.state.lights.map((l, i) => (i === light ? { ...l, x, y, z } : l)) });
}

function attachWheel({ store, camera, canvas }: CameraInputOptions): void {
  canvas.addEventListener(
    'wheel',
    (event) => {
      // Embedded in a course page, a plain wheel scrolls the page; ctrl (or a pinch) zooms.
      if (store.state.embed && !event.ctrlKey) return;
      event.preventDefault();
      const cam = camera();
      if (cam) store.update({ cam: zoom(cam, Math.exp(event.deltaY * 0.0015)) });
    },
    { passive: false },
  );
}

/** The camera a key moves `cam` to (arrows orbit, shift + arrows pan, + and − zoom); null for other keys. */
function keyCamera(cam: Readonly<Cam>, key: string, shift: boolean, height: number): Cam | null {
  const step = height / 20;
  switch (key) {
    case 'ArrowLeft':
      return shift ? pan(cam, -step, 0, height) : orbit(cam, -KEY_ORBIT_DEGREES, 0);
    case 'ArrowRight':
      return shift ? pan(cam, step, 0, height) : orbit(cam, KEY_ORBIT_DEGREES, 0);
    case 'ArrowUp':
      return shift ? pan(cam, 0, -step, height) : orbit(cam, 0, -KEY_ORBIT_DEGREES);
    case 'ArrowDown':
      return shift ? pan(cam, 0, step, height) : orbit(cam, 0, KEY_ORBIT_DEGREES);
    case '+':
    case '=':
      return zoom(cam, 1 / KEY_ZOOM);
    case '-':
    case '_':
      return zoom(cam, KEY_ZOOM);
    default:
      return null;
  }
}

function attachKeys({ store, camera, canvas, view, onSettle }: CameraInputOptions): void {
  /** The keys down that moved the camera: letting one go settles the view. */
  const moving = new Set<string>();
  canvas.addEventListener('keyup', (event) => {
    if (moving.delete(event.key)) onSettle();
  });
  canvas.addEventListener('keydown', (event) => {
    const cam = camera();
    if (!cam) return;
    // A key pans by a twentieth of the view's height, which is the same distance whatever the
    // height in pixels, so before the first frame the canvas's CSS height serves.
    const next = keyCamera(cam, event.key, event.shiftKey, view()?.height ?? canvas.clientHeight);
    if (!next) return;
    event.preventDefault();
    moving.add(event.key);
    store.update({ cam: next });
  });
}
