// The postMessage API for a page that embeds the viewer in an iframe.
//
// Messages are objects with `myomorph: 1`, a `type` and an optional `id` that the reply carries
// back. Every command gets exactly one reply, sent to the sender's window and origin; `state`
// replies wait until the frame they describe has been drawn. Parameters go through the same
// checks as the link (`applyParams`): a value that would be ignored in a link makes the whole
// command an error that changes nothing.

import { allParams, applyParams } from './link';
import type { Store, ViewState } from './state';

export const PROTOCOL = 1;

export interface MuscleState {
  name: string;
  length: number;
  volume: number;
  force: number;
}

export interface ApiHost {
  store: Store;
  /** Runs `callback` once a frame that started after this call has been drawn. */
  afterDraw(callback: () => void): void;
  muscles(): MuscleState[];
  /** The frame shown, as a PNG data URL. */
  snapshot(): Promise<string>;
  pageUrl(): string;
}

interface Peer {
  window: MessageEventSource;
  origin: string;
}

type Reply = Record<string, unknown> & { type: string };

function send(peer: Peer, message: Reply): void {
  // A sandboxed frame without allow-same-origin has the opaque origin "null", which postMessage
  // cannot target; '*' is the only way to answer it.
  const target = peer.origin === 'null' || peer.origin === '' ? '*' : peer.origin;
  (peer.window as Window).postMessage({ myomorph: PROTOCOL, ...message }, target);
}

export function stateMessage(host: ApiHost): Reply {
  const s = host.store.state;
  return {
    type: 'state',
    state: { params: allParams(s), frame: s.frame, frames: s.frames, playing: s.play, muscles: host.muscles() },
  };
}

function toEntries(params: unknown): [string, string][] | string {
  if (typeof params !== 'object' || params === null || Array.isArray(params)) return '`params` must be an object';
  const entries: [string, string][] = [];
  for (const [name, value] of Object.entries(params)) {
    if (typeof value === 'string') entries.push([name, value]);
    else if (typeof value === 'number' && Number.isFinite(value)) entries.push([name, String(value)]);
    else return `params.${name} must be a string or a finite number`;
  }
  return entries;
}

export class EmbedApi {
  readonly #host: ApiHost;
  readonly #peers: Peer[] = [];
  #ready = false;

  constructor(host: ApiHost) {
    this.#host = host;
    window.addEventListener('message', (event) => this.#receive(event));
  }

  /** Tells the embedding page the viewer has drawn its first frame. */
  announceReady(): void {
    if (this.#ready) return;
    this.#ready = true;
    if (window.parent !== window) send({ window: window.parent, origin: '*' }, { type: 'ready' });
  }

  /** Tells every page that has spoken to the viewer which frame is now shown. */
  announceFrame(frame: number): void {
    for (const peer of this.#peers) send(peer, { type: 'frame', frame, frames: this.#host.store.state.frames });
  }

  #receive(event: MessageEvent): void {
    const data: unknown = event.data;
    if (typeof data !== 'object' || data === null || (data as { myomorph?: unknown }).myomorph !== PROTOCOL) return;
    if (!event.source) return;
    const peer: Peer = { window: event.source, origin: event.origin };
    if (!this.#peers.some((p) => p.window === peer.window)) this.#peers.push(peer);
    const message = data as { type?: unknown; id?: unknown; params?: unknown; frame?: unknown };
    const id = typeof message.id === 'string' || typeof message.id === 'number' ? { id: message.id } : {};
    const reply = (r: Reply) => send(peer, { ...r, ...id });
    const fail = (why: string) => reply({ type: 'error', message: why, command: String(message.type ?? '') });
    const replyStateAfterDraw = () => this.#host.afterDraw(() => reply(stateMessage(this.#host)));
    const store = this.#host.store;

    switch (message.type) {
      case 'getState':
        replyStateAfterDraw();
        return;
      case 'play':
        store.update({ play: true });
        replyStateAfterDraw();
        return;
      case 'pause':
        store.update({ play: false });
        replyStateAfterDraw();
        return;
      case 'seek': {
        const frame = message.frame;
        const frames = store.state.frames;
        if (typeof frame !== 'number' || !Number.isInteger(frame) || frame < 0 || frame >= frames) {
          fail(`seek needs an integer frame from 0 to ${frames - 1}, got ${JSON.stringify(frame)}`);
          return;
        }
        store.update({ frame, play: false });
        replyStateAfterDraw();
        return;
      }
      case 'set': {
        const entries = toEntries(message.params);
        if (typeof entries === 'string') {
          fail(entries);
          return;
        }
        const { state, notices } = applyParams(store.state, entries, this.#host.pageUrl());
        const refused = notices.filter((n) => n.action === 'ignored');
        if (refused.length) {
          fail(refused.map((n) => `${n.param}: ${n.detail}`).join('; '));
          return;
        }
        store.update(state as Partial<ViewState>);
        replyStateAfterDraw();
        return;
      }
      case 'snapshot':
        this.#host.afterDraw(() => {
          this.#host.snapshot().then(
            (dataUrl) => reply({ type: 'snapshot', dataUrl }),
            (error: unknown) => fail(error instanceof Error ? error.message : String(error)),
          );
        });
        return;
      default:
        fail(`unknown command ${JSON.stringify(message.type)}; expected set, play, pause, seek, getState or snapshot`);
    }
  }
}
