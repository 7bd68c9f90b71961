// A band worker: a wasm viewer kept equal to the render worker's, which draws the rows of the
// image it is asked for (band-protocol.ts). The page starts it and hands it one end of a
// MessageChannel whose other end goes to the render worker (once this module has loaded and said
// `booted`); from then on it hears only the render worker.

import type { Viewer } from './pkg-simd128/myomorph_simd128.js';
import { errorMessage } from './errors';
import { bandBuffer, MODEL_CHANGES, takeChanged, type FromBand, type ToBand } from './band-protocol';
import type { FromWorker } from './render-protocol';
import { loadWasm, type LoadedWasm } from './wasm-build';
import { everyLookFrom, warmUp } from './warm-up';
import { IdleWork, SETTLE_GROUPS } from './idle-work';

interface WorkerScope {
  postMessage(message: FromWorker): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<MessagePort>) => void, options?: { once: boolean }): void;
}

class Band {
  readonly #wasm: LoadedWasm;
  readonly #viewer: Viewer;
  readonly #port: MessagePort;

  constructor(wasm: LoadedWasm, viewer: Viewer, port: MessagePort) {
    this.#wasm = wasm;
    this.#viewer = viewer;
    this.#port = port;
  }

  handle(message: ToBand): void {
    const viewer = this.#viewer;
    switch (message.op) {
      case 'create':
        return;
      case 'resize':
        return viewer.resize(message.width, message.height);
      case 'params':
        // Sent before the render worker tried them: a refusal there is what the page hears, and
        // here, as there, the viewer keeps the parameters it had.
        try {
          viewer.setParams(message.json);
        } catch {
          // The same refusal as the render worker's.
        }
        return;
      case 'preset':
        viewer.usePreset(message.preset);
        return;
      case 'file':
        viewer.loadFile(message.name, message.bytes, message.units);
        return;
      case 'contracted':
        viewer.loadContracted(message.name, message.bytes);
        return;
      case 'poseAhead':
        viewer.poseAhead(message.frame);
        return;
      case 'draw':
        return this.#draw(message);
      case 'pick':
        return this.#post({ op: 'picked', id: message.id, part: viewer.pick(message.x, message.y) });
    }
  }

  #draw({ id, preview, first, rows, whole, pixels }: Extract<ToBand, { op: 'draw' }>): void {
    const viewer = this.#viewer;
    if (viewer.bandFirst() !== first || viewer.bandRows() !== rows) viewer.setBand(first, rows);
    const started = performance.now();
    if (preview) viewer.renderPreview();
    else viewer.render();
    const ms = performance.now() - started;
    const changed = takeChanged(viewer, whole);
    const width = viewer.width();
    const frame = new Uint8Array(this.#wasm.memory.buffer, viewer.framePtr(), viewer.frameLen());
    const out = bandBuffer(pixels, frame.length, width * viewer.height() * 4);
    // The changed rows only: outside them the canvas keeps what it shows.
    const [from, to] = [changed[1] * width * 4, (changed[1] + changed[3]) * width * 4];
    if (changed[2] > 0) new Uint8Array(out, from, to - from).set(frame.subarray(from, to));
    this.#post({ op: 'drawn', id, first: viewer.bandFirst(), rows: viewer.bandRows(), pixels: out, changed, ms }, [out]);
  }

  #post(message: FromBand, transfer: Transferable[] = []): void {
    this.#port.postMessage(message, transfer);
  }
}

const scope = self as unknown as WorkerScope;
scope.addEventListener(
  'message',
  ({ data: port }) => {
    let band: Promise<Band> | null = null;
    let settle = (): boolean => false;
    const idle = new IdleWork(() => settle());
    let begin = (): void => {};
    const begun = new Promise<void>((resolve) => (begin = resolve));
    const post = (message: FromBand): void => port.postMessage(message);
    port.addEventListener('message', ({ data }: MessageEvent<ToBand>) => {
      if (data.op === 'begin') {
        begin();
        return;
      }
      if (data.op === 'create') {
        // Nothing until the render worker has drawn its first frame (`begin`): the cores are its
        // and the page's until then. Then the warm-up, as soon as the module is instantiated; the
        // changes the render worker sent meanwhile are handled after it, in order, and this worker
        // joins the drawing once it says it is ready.
        band = begun.then(() => loadWasm(data.build, data.module)).then((wasm) => {
          // Every look, the first frames' first: the render worker has compiled only the code
          // of the look it drew.
          warmUp(wasm, everyLookFrom(data.look));
          const viewer = new wasm.glue.Viewer(data.width, data.height);
          // The render worker reports the readouts; here measuring volumes would only cost.
          viewer.setVolumes(false);
          settle = () => viewer.settle(SETTLE_GROUPS);
          return new Band(wasm, viewer, port);
        });
        band.then(
          () => post({ op: 'ready' }),
          (error: unknown) => post({ op: 'failed', error: errorMessage(error) }),
        );
        return;
      }
      // Messages are handled in the order they came, each once the viewer exists; between them
      // the viewer clears ahead what its next frame would (as the render worker's does).
      idle.begin();
      band = (band ?? Promise.reject(new Error('a band worker was used before it was created'))).then((b) => {
        try {
          b.handle(data);
        } catch (error) {
          post({ op: 'error', id: 'id' in data ? data.id : null, error: errorMessage(error) });
        }
        if (MODEL_CHANGES.has(data.op)) post({ op: 'opened' });
        return b;
      });
      band.then(
        () => idle.end(),
        () => idle.end(),
      );
    });
    port.start();
  },
  { once: true },
);

// The page waits for this before it hands over the port.
scope.postMessage({ type: 'booted' });
