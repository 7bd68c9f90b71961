// Opening models: a preset, a file the user opens or drops, the model URL a link names (fetched
// as a stream, within the file size limit, with progress), and the open mesh file read again in
// other units. The renderer opens each (in the worker, off the main thread) while the status says
// so; what the page says of the opened model (the status line and the model's label) is written
// when the first frame of it is drawn, with its readouts. The parts of each model opened go to
// the page's list of parts as soon as it opens, which keeps the state's part names it has.

import type { Engine } from '../engine';
import { errorMessage } from '../errors';
import type { Translate } from '../i18n';
import type { OpenedModel } from '../render-protocol';
import { LIMITS, defaultState, defaultView, type MeshUnits, type Store } from '../state';
import { h } from '../ui/dom';
import type { Drawing } from './drawing';
import type { Filmstrip } from './filmstrip';
import { openedMessage } from './opened-message';
import type { ModelParts } from './parts';
import type { Status } from './status';

/** The largest file a user may open, in the megabytes (MiB) messages name. */
const LIMIT_MB = Number((LIMITS.fileBytes.max / 2 ** 20).toFixed(1));

function readFile(file: File, onProgress: (fraction: number) => void): Promise<Uint8Array> {
  return new Promise((resolve, reject) => {
    const reader = new FileReader();
    reader.onprogress = (event) => event.lengthComputable && onProgress(event.loaded / event.total);
    reader.onerror = () => reject(reader.error ?? new Error('the file could not be read'));
    reader.onload = () => resolve(new Uint8Array(reader.result as ArrayBuffer));
    reader.readAsArrayBuffer(file);
  });
}

function concat(chunks: readonly Uint8Array[], length: number): Uint8Array {
  const body = new Uint8Array(length);
  let offset = 0;
  for (const chunk of chunks) {
    body.set(chunk, offset);
    offset += chunk.byteLength;
  }
  return body;
}

/**
 * Fetches a model URL, reading the body as a stream so that one over the file size limit is
 * refused as soon as it passes the limit, with progress when the size is known.
 */
async function fetchModel(url: string, onProgress: (fraction: number) => void): Promise<Uint8Array> {
  const response = await fetch(url, { credentials: 'omit' });
  if (!response.ok) throw new Error(`HTTP ${response.status}`);
  const tooLarge = (bytes: number) => new Error(`${(bytes / 1e6).toFixed(1)} MB is over the ${LIMIT_MB} MB limit`);
  const declared = Number(response.headers.get('content-length') ?? 0);
  if (declared > LIMITS.fileBytes.max) throw tooLarge(declared);
  if (!response.body) return new Uint8Array(await response.arrayBuffer());
  const reader = response.body.getReader();
  const chunks: Uint8Array[] = [];
  let received = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    received += value.byteLength;
    if (received > LIMITS.fileBytes.max) {
      await reader.cancel();
      throw tooLarge(received);
    }
    chunks.push(value);
    if (declared > 0) onProgress(received / declared);
  }
  return concat(chunks, received);
}

function fileName(url: string): string {
  return decodeURIComponent(new URL(url).pathname.split('/').pop() || url);
}

export interface ModelsOptions {
  engine: Engine;
  store: Store;
  status: Status;
  t: Translate;
  drawing: Drawing;
  filmstrip: Filmstrip;
  parts: ModelParts;
}

export class Models {
  /** The line naming the uploaded file the model came from, for the model panel. */
  readonly label: HTMLParagraphElement;
  readonly #o: ModelsOptions;
  /** The file the current model came from, named in the status when it is read in other units. */
  #openedFile: string | null = null;

  constructor(o: ModelsOptions) {
    this.#o = o;
    this.label = h('p', { class: 'hint', id: 'model-label' });
    o.store.subscribe((state, changed) => {
      if (changed.has('preset') && !state.model) this.usePreset(state.preset).catch((error: unknown) => o.status.alert(errorMessage(error)));
      if (changed.has('units')) void this.#rereadIn(state.units);
    });
  }

  /**
   * The first model: the link's URL if it has one (falling back to the preset), else the preset.
   * The preset shown while the URL loads does not judge the part names the link gave.
   */
  async openFirst(opening?: Promise<OpenedModel>): Promise<void> {
    const { store } = this.#o;
    const url = store.state.model;
    await this.usePreset(store.state.preset, url === null, opening);
    if (url) await this.openUrl(url);
  }

  /**
   * Shows preset `id`; with `ownParts` false its parts do not replace the page's list of parts.
   * `opening` is the engine already opening it, when the page asked before it was built.
   */
  async usePreset(id: string, ownParts = true, opening = this.#o.engine.usePreset(id)): Promise<void> {
    const opened = await opening;
    this.#openedFile = null;
    if (ownParts) this.#o.parts.opened(opened);
    this.#o.drawing.showModel(opened, () => this.#setLabel(null));
  }

  /** Opens a file the user chose or dropped, or with `contracted` the contracted shape of the open mesh. */
  async openFile(file: File, contracted = false): Promise<void> {
    const { status, t } = this.#o;
    if (file.size > LIMITS.fileBytes.max) {
      status.alert(t('fileTooLarge', { file: file.name, size: (file.size / 1e6).toFixed(1), limit: LIMIT_MB }));
      return;
    }
    const loading = t('loading', { file: file.name });
    status.show(loading);
    try {
      const bytes = await readFile(file, (f) => status.show(`${loading} ${Math.round(f * 100)}%`));
      await this.#openBytes(file.name, bytes, contracted);
    } catch (error) {
      status.show('');
      status.alert(t('fileFailed', { file: file.name, error: errorMessage(error) }));
    }
  }

  /** Opens the model file at `url`; when that fails, says why and shows the default preset. */
  async openUrl(url: string): Promise<void> {
    const { status, store, t } = this.#o;
    try {
      const name = fileName(url);
      const loading = t('loading', { file: name });
      status.show(loading);
      const bytes = await fetchModel(url, (f) => status.show(`${loading} ${Math.round(f * 100)}%`));
      await this.#openBytes(name, bytes);
    } catch (error) {
      status.show('');
      status.alert(t('modelUrlFailed', { url, error: errorMessage(error) }));
      store.update({ model: null, preset: defaultState().preset });
      await this.usePreset(defaultState().preset);
    }
  }

  async #openBytes(name: string, bytes: Uint8Array, contracted = false): Promise<void> {
    const { engine, status, store, t } = this.#o;
    status.show(t('opening', { file: name }));
    const opened = await engine.loadFile(name, bytes, contracted, store.state.units);
    if (!contracted) this.#openedFile = name;
    this.#opened(name, opened);
  }

  // Choosing other units reads the open mesh file again in them (the renderer kept its bytes).
  async #rereadIn(units: MeshUnits): Promise<void> {
    try {
      const opened = await this.#o.engine.rereadIn(units);
      if (opened && this.#openedFile) this.#opened(this.#openedFile, opened);
    } catch (error) {
      this.#o.status.alert(errorMessage(error));
    }
  }

  /** Shows a model opened from the file `name`, framed, and says so when it is drawn. */
  #opened(name: string, opened: OpenedModel): void {
    const { drawing, filmstrip, parts, status, store, t } = this.#o;
    const { summary } = opened;
    status.clearAlert();
    parts.opened(opened);
    const said = openedMessage(name, summary, t);
    drawing.showModel(opened, () => {
      status.show(said);
      this.#setLabel(t('uploadedModel', { file: name }));
    });
    // A new model is shown framed; the engine sends the state again after any model it opens.
    store.update(defaultView());
    filmstrip.invalidate(true);
    drawing.request();
  }

  #setLabel(text: string | null): void {
    this.label.textContent = text ?? '';
    this.label.hidden = text === null;
  }
}
