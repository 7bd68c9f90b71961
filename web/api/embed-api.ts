// The postMessage API for a page that embeds the viewer in an iframe: the implementation of the
// messages declared in messages.ts.
//
// Every command gets exactly one reply, sent to the sender's window and origin; `state` replies
// wait until the frame they describe has been drawn. Parameters go through the same checks as the
// link (`applyParams`): a value that would be ignored in a link makes the whole command an error
// that changes nothing. Part names are checked against the model shown, which a link cannot do
// (it is read before the model opens), except in a `set` that opens another model: that model
// keeps the names it has, as it would from a link.

import { errorMessage } from '../errors';
import { allParams, applyParams } from '../link';
import { effectiveHidden, hideParts, showParts, unknownParts, type PartInfo } from '../parts';
import type { Joint, MuscleReadout } from '../render-protocol';
import type { Store, ViewState } from '../state';
import {
  PROTOCOL,
  type Command,
  type CommandId,
  type FromViewer,
  type JointState,
  type MuscleState,
  type Params,
  type Reply,
  type StateReply,
  type ViewerEvent,
} from './messages';

const DEGREES = 180 / Math.PI;

/** A muscle's readout as the API gives it: named in snake case, pennation in degrees. */
export function muscleState(m: Readonly<MuscleReadout>): MuscleState {
  return {
    name: m.name,
    length: m.length,
    volume: m.volume,
    fibre_length: m.fibreLength,
    pennation: m.pennation * DEGREES,
    velocity: m.velocity,
    active_force: m.activeForce,
    passive_force: m.passiveForce,
    force: m.force,
    moment_arm: m.momentArm,
  };
}

/** A joint as the API gives it, its angle in degrees. */
export function jointState(joint: Readonly<Joint>): JointState {
  return { name: joint.name, angle: joint.angle * DEGREES };
}

export interface ApiHost {
  store: Store;
  /** Runs `callback` once a frame that started after this call has been drawn. */
  afterDraw(callback: () => void): void;
  /** Calls `listener` after every frame drawn, with the frame shown and whether it was a preview. */
  onDraw(listener: (frame: number, preview: boolean) => void): void;
  /** The muscles of the frame shown. */
  muscles(): MuscleState[];
  /** The joints of the frame shown. */
  joints(): JointState[];
  /** The parts of the model shown, by id. */
  parts(): readonly PartInfo[];
  /** Calls `listener` with each part the user selects (null: the selection cleared). */
  onUserSelect(listener: (part: string | null) => void): void;
  /** The frame shown, as a PNG data URL. */
  snapshot(): Promise<string>;
  pageUrl(): string;
}

interface Peer {
  window: MessageEventSource;
  origin: string;
}

function post(peer: Peer, message: FromViewer): void {
  // A sandboxed frame without allow-same-origin has the opaque origin "null", which postMessage
  // cannot target; '*' is the only way to answer it.
  const target = peer.origin === 'null' || peer.origin === '' ? '*' : peer.origin;
  (peer.window as Window).postMessage(message, target);
}

function announce(peer: Peer, event: ViewerEvent): void {
  post(peer, { myomorph: PROTOCOL, ...event });
}

export function stateReply(host: ApiHost): StateReply {
  const s = host.store.state;
  const parts = host.parts();
  return {
    type: 'state',
    state: {
      params: allParams(s),
      frame: s.frame,
      frames: s.frames,
      playing: s.play,
      muscles: host.muscles(),
      joints: host.joints(),
      selection: s.select,
      hidden: effectiveHidden(s, parts),
      labels: s.labels,
      parts: parts.map(({ name, kind }) => ({ name, kind })),
    },
  };
}

/** Whether `data` is a message for this viewer: an object carrying the protocol's version. */
function isForViewer(data: unknown): data is Record<string, unknown> {
  return typeof data === 'object' && data !== null && (data as { myomorph?: unknown }).myomorph === PROTOCOL;
}

function readParams(params: unknown): Params | string {
  if (typeof params !== 'object' || params === null || Array.isArray(params)) return '`params` must be an object';
  for (const [name, value] of Object.entries(params)) {
    const usable = typeof value === 'string' || (typeof value === 'number' && Number.isFinite(value));
    if (!usable) return `params.${name} must be a string or a finite number`;
  }
  return params as Params;
}

function readPartList(type: 'hide' | 'show', parts: unknown): Command | string {
  if (!Array.isArray(parts) || !parts.every((p): p is string => typeof p === 'string')) return `${type} needs \`parts\`, an array of part names`;
  return { type, parts };
}

/**
 * Reads a message for the viewer as one of its commands; a string says why it is none. A seek is
 * checked against the `frames` shown; part names are checked when the command runs.
 */
export function readCommand(message: Readonly<Record<string, unknown>>, frames: number): Command | string {
  switch (message.type) {
    case 'getState':
    case 'play':
    case 'pause':
    case 'snapshot':
      return { type: message.type };
    case 'seek': {
      const frame = message.frame;
      if (typeof frame !== 'number' || !Number.isInteger(frame) || frame < 0 || frame >= frames) {
        return `seek needs an integer frame from 0 to ${frames - 1}, got ${JSON.stringify(frame)}`;
      }
      return { type: 'seek', frame };
    }
    case 'set': {
      const params = readParams(message.params);
      return typeof params === 'string' ? params : { type: 'set', params };
    }
    case 'select': {
      const part = message.part;
      return typeof part === 'string' || part === null ? { type: 'select', part } : 'select needs `part`, a part name or null';
    }
    case 'hide':
    case 'show':
      return readPartList(message.type, message.parts);
    case 'labels':
      return typeof message.on === 'boolean' ? { type: 'labels', on: message.on } : 'labels needs `on`, true or false';
    default:
      return `unknown command ${JSON.stringify(message.type)}; expected set, play, pause, seek, select, hide, show, labels, getState or snapshot`;
  }
}

/** Why `names` cannot be used with the model's `parts`, naming those it lacks; null when it has them all. */
function unknownNames(names: readonly string[], parts: readonly PartInfo[]): string | null {
  const unknown = unknownParts(names, parts);
  if (unknown.length === 0) return null;
  return `unknown part ${unknown.map((n) => JSON.stringify(n)).join(', ')}; the model's parts are ${parts.map((p) => p.name).join(', ')}`;
}

/**
 * The state `set` leads to, with the same checks as a link, and the part names it gives checked
 * against the model shown unless it opens another; or why it cannot be set.
 */
function setChange(params: Params, host: ApiHost): Partial<ViewState> | string {
  const entries = Object.entries(params).map(([name, value]) => [name, String(value)] as const);
  const { state, notices } = applyParams(host.store.state, entries, host.pageUrl());
  const refused = notices.filter((n) => n.action === 'ignored');
  if (refused.length) return refused.map((n) => `${n.param}: ${n.detail}`).join('; ');
  if (Object.hasOwn(params, 'preset') || Object.hasOwn(params, 'model')) return state;
  const named = [
    ...(Object.hasOwn(params, 'select') && state.select !== null ? [state.select] : []),
    ...(Object.hasOwn(params, 'isolate') && state.isolate !== null ? [state.isolate] : []),
    ...(Object.hasOwn(params, 'hide') ? state.hide : []),
  ];
  return unknownNames(named, host.parts()) ?? state;
}

/** The change a command other than `snapshot` asks of the state (none, for `getState`), or why it cannot be made. */
export function stateChange(command: Exclude<Command, { type: 'snapshot' }>, host: ApiHost): Partial<ViewState> | string {
  const state = host.store.state;
  const parts = host.parts();
  switch (command.type) {
    case 'getState':
      return {};
    case 'play':
    case 'pause':
      return { play: command.type === 'play' };
    case 'seek':
      return { frame: command.frame, play: false };
    case 'set':
      return setChange(command.params, host);
    case 'select': {
      const why = command.part === null ? null : unknownNames([command.part], parts);
      return why ?? { select: command.part };
    }
    case 'hide':
      return unknownNames(command.parts, parts) ?? hideParts(state, command.parts);
    case 'show':
      return unknownNames(command.parts, parts) ?? showParts(state, parts, command.parts);
    case 'labels':
      return { labels: command.on };
  }
}

export class EmbedApi {
  readonly #host: ApiHost;
  readonly #peers: Peer[] = [];
  #ready = false;
  #shownFrame = -1;

  constructor(host: ApiHost) {
    this.#host = host;
    window.addEventListener('message', (event) => this.#receive(event));
    host.onDraw((frame, preview) => {
      if (frame !== this.#shownFrame) {
        this.#shownFrame = frame;
        this.#announceFrame(frame);
      }
      if (!preview) this.#announceReady();
    });
    host.onUserSelect((part) => {
      for (const peer of this.#peers) announce(peer, { type: 'select', part });
    });
  }

  /** Tells the embedding page the viewer has drawn its first frame. */
  #announceReady(): void {
    if (this.#ready) return;
    this.#ready = true;
    if (window.parent !== window) announce({ window: window.parent, origin: '*' }, { type: 'ready' });
  }

  /** Tells every page that has spoken to the viewer which frame is now shown, and its muscles and joints. */
  #announceFrame(frame: number): void {
    if (this.#peers.length === 0) return;
    const host = this.#host;
    const event: ViewerEvent = { type: 'frame', frame, frames: host.store.state.frames, muscles: host.muscles(), joints: host.joints() };
    for (const peer of this.#peers) announce(peer, event);
  }

  #receive(event: MessageEvent): void {
    const data: unknown = event.data;
    if (!isForViewer(data) || !event.source) return;
    const peer: Peer = { window: event.source, origin: event.origin };
    if (!this.#peers.some((p) => p.window === peer.window)) this.#peers.push(peer);
    const id: { id?: CommandId } = typeof data.id === 'string' || typeof data.id === 'number' ? { id: data.id } : {};
    const reply = (r: Reply): void => post(peer, { myomorph: PROTOCOL, ...r, ...id });
    const fail = (why: string): void => reply({ type: 'error', message: why, command: String(data.type ?? '') });
    const command = readCommand(data, this.#host.store.state.frames);
    if (typeof command === 'string') fail(command);
    else this.#run(command, reply, fail);
  }

  #run(command: Command, reply: (r: Reply) => void, fail: (why: string) => void): void {
    const host = this.#host;
    if (command.type === 'snapshot') {
      host.afterDraw(() => {
        host.snapshot().then(
          (dataUrl) => reply({ type: 'snapshot', dataUrl }),
          (error: unknown) => fail(errorMessage(error)),
        );
      });
      return;
    }
    const change = stateChange(command, host);
    if (typeof change === 'string') {
      fail(change);
      return;
    }
    host.store.update(change);
    host.afterDraw(() => reply(stateReply(host)));
  }
}
