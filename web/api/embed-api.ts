// The postMessage API for a page that embeds the viewer in an iframe: the implementation of the
// messages declared in messages.ts.
//
// Every command gets exactly one reply, sent to the sender's window and origin; `state` replies
// wait until the frame they describe has been drawn. Parameters go through the same checks as the
// link (`applyParams`): a value that would be ignored in a link makes the whole command an error
// that changes nothing.

import { errorMessage } from '../errors';
import { allParams, applyParams } from '../link';
import type { Store, ViewState } from '../state';
import { PROTOCOL, type Command, type CommandId, type FromViewer, type MuscleState, type Params, type Reply, type StateReply, type ViewerEvent } from './messages';

export interface ApiHost {
  store: Store;
  /** Runs `callback` once a frame that started after this call has been drawn. */
  afterDraw(callback: () => void): void;
  /** Calls `listener` after every frame drawn, with the frame shown and whether it was a preview. */
  onDraw(listener: (frame: number, preview: boolean) => void): void;
  muscles(): MuscleState[];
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
  return {
    type: 'state',
    state: { params: allParams(s), frame: s.frame, frames: s.frames, playing: s.play, muscles: host.muscles() },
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

/**
 * Reads a message for the viewer as one of its commands; a string says why it is none. A seek is
 * checked against the `frames` shown.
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
    default:
      return `unknown command ${JSON.stringify(message.type)}; expected set, play, pause, seek, getState or snapshot`;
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
  }

  /** Tells the embedding page the viewer has drawn its first frame. */
  #announceReady(): void {
    if (this.#ready) return;
    this.#ready = true;
    if (window.parent !== window) announce({ window: window.parent, origin: '*' }, { type: 'ready' });
  }

  /** Tells every page that has spoken to the viewer which frame is now shown. */
  #announceFrame(frame: number): void {
    for (const peer of this.#peers) announce(peer, { type: 'frame', frame, frames: this.#host.store.state.frames });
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
    const replyStateAfterDraw = (): void => host.afterDraw(() => reply(stateReply(host)));
    switch (command.type) {
      case 'getState':
        replyStateAfterDraw();
        return;
      case 'play':
      case 'pause':
        host.store.update({ play: command.type === 'play' });
        replyStateAfterDraw();
        return;
      case 'seek':
        host.store.update({ frame: command.frame, play: false });
        replyStateAfterDraw();
        return;
      case 'set': {
        const entries = Object.entries(command.params).map(([name, value]) => [name, String(value)] as const);
        const { state, notices } = applyParams(host.store.state, entries, host.pageUrl());
        const refused = notices.filter((n) => n.action === 'ignored');
        if (refused.length) {
          fail(refused.map((n) => `${n.param}: ${n.detail}`).join('; '));
          return;
        }
        host.store.update(state as Partial<ViewState>);
        replyStateAfterDraw();
        return;
      }
      case 'snapshot':
        host.afterDraw(() => {
          host.snapshot().then(
            (dataUrl) => reply({ type: 'snapshot', dataUrl }),
            (error: unknown) => fail(errorMessage(error)),
          );
        });
    }
  }
}
