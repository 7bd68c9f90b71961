// The render worker: owns the wasm viewer and draws on the page's canvas through an
// OffscreenCanvas, so neither rendering nor parsing an opened file ever runs on the main thread.
// It says `booted` as soon as this module has loaded; the page then hands it the canvas (`open`)
// and sends calls, each answered by exactly one reply carrying the call's id.

import { CallQueue, RenderCore } from './render-core';
import { errorMessage } from './errors';
import { transferables, type Args, type FromWorker, type Method, type ToWorker } from './render-protocol';

/** The parts of a dedicated worker's global scope used here (the DOM typings describe a window). */
interface WorkerScope {
  postMessage(message: FromWorker, options?: StructuredSerializeOptions): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<ToWorker>) => void): void;
}

const scope = self as unknown as WorkerScope;
let queue: Promise<CallQueue> | null = null;

scope.addEventListener('message', ({ data }) => {
  if (data.type === 'open') {
    queue = RenderCore.create(data.canvas, data.width, data.height, data.build, data.bands, data.look).then((core) => {
      scope.postMessage({ type: 'opened' });
      // While the page builds itself and sends the first calls, which wait for this.
      core.warmUp();
      return new CallQueue(core, () => core.settle());
    });
    queue.catch((error: unknown) => scope.postMessage({ type: 'failed', error: errorMessage(error) }));
    return;
  }
  const { id, method, args } = data;
  if (!queue) {
    scope.postMessage({ type: 'reply', id, ok: false, error: 'the renderer was called before it was opened' });
    return;
  }
  queue
    // The page built `args` for `method` with the same typed signature (`Engine.#call`).
    .then((calls) => calls.run(method, args as Args<Method>))
    .then(
      (value) => scope.postMessage({ type: 'reply', id, ok: true, value }, { transfer: transferables(value) }),
      (error: unknown) => scope.postMessage({ type: 'reply', id, ok: false, error: errorMessage(error) }),
    );
});

scope.postMessage({ type: 'booted' });
