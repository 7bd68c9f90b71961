// Boots the page: reads the link into the one Store, starts the Engine whose renderer draws it
// (in a worker where the browser allows), and wires the controls, the link, the embedding API
// and the exports to that Store.

import { attachCameraInput } from './camera-input';
import { EmbedApi, type MuscleState } from './embed-api';
import { Engine } from './engine';
import { FrameScheduler } from './frame-scheduler';
import { chooseLanguage, translator, type Translate } from './i18n';
import { canonical, parseLink, serializeLink, type Notice } from './link';
import { Player } from './player';
import { describeForcePlot, drawForcePlot, renderReadoutTable } from './readouts';
import type { ModelSummary, MuscleReadout } from './render-protocol';
import { blobDataUrl, copyText, currentLink, download, openEmbedDialog, recordVideo, VIDEO_FORMAT_NAMES, VideoStoppedError, VideoUnsupportedError, type VideoFormat } from './share';
import { PANELS, Store, defaultState, type MeshUnits, type ViewState } from './state';
import { button, h } from './ui/dom';
import { buildPanels, defaultView } from './ui/panels';

const MAX_DEVICE_PIXEL_RATIO = 2;
const MAX_FILE_BYTES = 50 * 1024 * 1024;
/** While changes keep coming this recently, slow antialiased frames are previewed without it. */
const PREVIEW_MS = 200;
/** A full frame slower than this is worth previewing while the user interacts. */
const SLOW_FRAME_MS = 12;
/** The status line's name of each unit a mesh can be read in. */
const UNIT_NAMES = { m: 'unitNameM', cm: 'unitNameCm', mm: 'unitNameMm' } as const;
const THUMB_WIDTH = 96;
const THUMB_HEIGHT = 60;
/** The filmstrip waits for a gap between frames, but never longer than this per thumbnail. */
const THUMB_WAIT_MS = 500;
/** Keys whose change alters the frames' shapes, so the filmstrip must be redrawn. */
const SHAPE_KEYS: readonly (keyof ViewState)[] = ['preset', 'model', 'type', 'degree', 'k', 'frames', 'mode', 'depth', 'shading', 'aa', 'striation', 'wire', 'cam', 'pos', 'rot', 'ambient', 'lights'];

function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const found = document.getElementById(id);
  if (!(found instanceof type)) throw new Error(`The page is missing its #${id} element.`);
  return found;
}

function errorText(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

class Messages {
  readonly #alert = element('alert', HTMLDivElement);
  readonly #status = element('status', HTMLDivElement);
  readonly #t: Translate;

  constructor(t: Translate) {
    this.#t = t;
    const dismiss = button('alert-dismiss', '×', () => this.clearAlert(), { 'aria-label': t('dismiss') });
    this.#alert.append(h('span', { id: 'alert-text' }), dismiss);
  }

  alert(message: string): void {
    (this.#alert.querySelector('#alert-text') as HTMLElement).textContent = message;
    this.#alert.hidden = false;
  }

  clearAlert(): void {
    this.#alert.hidden = true;
  }

  status(message: string): void {
    this.#status.textContent = message;
    this.#status.hidden = message === '';
  }

  notices(notices: readonly Notice[]): void {
    if (notices.length === 0) return;
    const list = notices.map((n) => `${n.param} (${n.action}: ${n.detail})`).join('; ');
    this.status(this.#t('noticeLink', { list }));
  }
}

function describe(state: Readonly<ViewState>, modelName: string, t: Translate): string {
  const degree = Math.round(state.degree * (state.frame / (state.frames - 1)) * 100);
  const contraction =
    degree === 0
      ? t('relaxed')
      : state.type === 'isotonic'
        ? t('contractedIsotonic', { degree })
        : t('contractedIsometric', { degree });
  return t('describe', { model: modelName, state: contraction, frame: state.frame + 1, frames: state.frames });
}

async function readFile(file: File, onProgress: (fraction: number) => void): Promise<Uint8Array> {
  return new Promise((resolve, reject) => {
    const reader = new FileReader();
    reader.onprogress = (event) => event.lengthComputable && onProgress(event.loaded / event.total);
    reader.onerror = () => reject(reader.error ?? new Error('the file could not be read'));
    reader.onload = () => resolve(new Uint8Array(reader.result as ArrayBuffer));
    reader.readAsArrayBuffer(file);
  });
}

/**
 * Fetches a model URL, reading the body as a stream so that one over the upload limit is
 * refused as soon as it passes the limit, with progress when the size is known.
 */
async function fetchModel(url: string, onProgress: (fraction: number) => void): Promise<Uint8Array> {
  const response = await fetch(url, { credentials: 'omit' });
  if (!response.ok) throw new Error(`HTTP ${response.status}`);
  const tooLarge = (bytes: number) => new Error(`${(bytes / 1e6).toFixed(1)} MB is over the 50 MB limit`);
  const declared = Number(response.headers.get('content-length') ?? 0);
  if (declared > MAX_FILE_BYTES) throw tooLarge(declared);
  if (!response.body) return new Uint8Array(await response.arrayBuffer());
  const reader = response.body.getReader();
  const chunks: Uint8Array[] = [];
  let received = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    received += value.byteLength;
    if (received > MAX_FILE_BYTES) {
      await reader.cancel();
      throw tooLarge(received);
    }
    chunks.push(value);
    if (declared > 0) onProgress(received / declared);
  }
  const body = new Uint8Array(received);
  let offset = 0;
  for (const chunk of chunks) {
    body.set(chunk, offset);
    offset += chunk.byteLength;
  }
  return body;
}

function fileName(url: string): string {
  return decodeURIComponent(new URL(url).pathname.split('/').pop() || url);
}

async function main(): Promise<void> {
  const { state: linked, notices } = parseLink(window.location.search, window.location.href);
  const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)').matches;
  if (reducedMotion) linked.play = false;
  const language = chooseLanguage(linked.lang, navigator.languages ?? [navigator.language]);
  const t = translator(language);
  document.documentElement.lang = language;
  document.title = `${t('title')} — ${t('tagline')}`;
  element('tagline', HTMLParagraphElement).textContent = t('tagline');

  const messages = new Messages(t);
  messages.notices(notices);
  const store = new Store(linked);
  const canvas = element('view', HTMLCanvasElement);
  const stage = element('stage', HTMLElement);
  const stats = element('stats', HTMLParagraphElement);
  stage.setAttribute('aria-label', t('view'));

  // The frame's size in pixels: the canvas's CSS size times the device pixel ratio.
  const frameSize = (): [number, number] => {
    const ratio = Math.min(window.devicePixelRatio || 1, MAX_DEVICE_PIXEL_RATIO);
    return [Math.max(1, Math.round(canvas.clientWidth * ratio)), Math.max(1, Math.round(canvas.clientHeight * ratio))];
  };
  let size = frameSize();
  const engine = await Engine.create(canvas, ...size, (error) => messages.alert(error.message));
  // Which wasm build renders, for the stats line and for tests.
  document.body.dataset.wasmBuild = engine.build;
  const buildName = t(engine.build === 'simd128' ? 'buildSimd128' : 'buildScalar');
  const player = new Player(store);
  let modelName = t('presetFusiform');

  // The model: a preset, a model URL from the link, or a file the user opens. The renderer
  // opens it (in the worker, off the main thread) while the status says so. `openedFile` names
  // the file the current model came from, for the status line when it is read in other units.
  let openedFile: string | null = null;
  const usePreset = async (id: string): Promise<void> => {
    const summary = await engine.usePreset(id);
    modelName = summary.name;
    openedFile = null;
    panels.setModelLabel(null);
  };
  const showOpened = (name: string, summary: ModelSummary): void => {
    modelName = summary.name;
    panels.setModelLabel(t('uploadedModel', { file: name }));
    messages.clearAlert();
    const counts = { file: name, muscles: summary.muscles, triangles: summary.triangles.toLocaleString() };
    messages.status(summary.units ? t('loadedMesh', { ...counts, units: t(UNIT_NAMES[summary.units]) }) : t('loaded', counts));
    // A new model is shown framed; the engine sends the state again after any model it opens.
    store.update(defaultView());
    invalidateFilmstrip();
    requestDraw();
  };
  const openBytes = async (name: string, bytes: Uint8Array, contracted = false): Promise<void> => {
    messages.status(t('opening', { file: name }));
    const summary = await engine.loadFile(name, bytes, contracted, store.state.units);
    if (!contracted) openedFile = name;
    showOpened(name, summary);
  };
  // Choosing other units reads the open mesh file again in them (the renderer kept its bytes).
  const rereadInUnits = async (units: MeshUnits): Promise<void> => {
    try {
      const summary = await engine.rereadIn(units);
      if (summary && openedFile) showOpened(openedFile, summary);
    } catch (error) {
      messages.alert(errorText(error));
    }
  };
  const openFile = async (file: File, contracted = false): Promise<void> => {
    if (file.size > MAX_FILE_BYTES) {
      messages.alert(t('fileTooLarge', { file: file.name, size: (file.size / 1e6).toFixed(1) }));
      return;
    }
    messages.status(t('loading', { file: file.name }));
    try {
      const bytes = await readFile(file, (f) => messages.status(`${t('loading', { file: file.name })} ${Math.round(f * 100)}%`));
      await openBytes(file.name, bytes, contracted);
    } catch (error) {
      messages.status('');
      messages.alert(t('fileFailed', { file: file.name, error: errorText(error) }));
    }
  };

  const panels = buildPanels(store, t, {
    onOpenFile: (file) => void openFile(file),
    onOpenContracted: (file) => void openFile(file, true),
    onTogglePlay: () => player.toggle(),
    onStep: (delta) => player.step(delta as 1 | -1),
    onResetView: () => store.update(defaultView()),
    onCopyLink: () => {
      copyText(currentLink(store.state, window.location)).then(
        () => messages.status(t('linkCopied')),
        (error: unknown) => messages.alert(errorText(error)),
      );
    },
    onEmbed: () => openEmbedDialog(store.state, t),
    onExportPng: () => {
      engine.snapshot().then(
        (blob) => download(blob, `myomorph-frame-${store.state.frame + 1}.png`),
        (error: unknown) => messages.alert(errorText(error)),
      );
    },
    onExportVideo: (format) => void exportVideo(format),
  });
  const panelHost = element('panel', HTMLElement);
  panelHost.setAttribute('aria-label', t('controls'));
  panelHost.append(panels.element);

  // Embedded: fill the frame, show only the minimal bar and the panels `ui` asks for.
  const miniPlay = button('mini-play', t('play'), () => player.toggle(), { 'aria-pressed': 'false' });
  const miniScrub = h('input', { id: 'mini-scrub', type: 'range', min: '0', step: '1', 'aria-label': t('frame') });
  miniScrub.addEventListener('input', () => store.update({ frame: Number(miniScrub.value), play: false }));
  const miniBar = h('div', { class: 'mini-bar', id: 'mini-bar' }, miniPlay, miniScrub, button('mini-reset', t('resetView'), () => store.update(defaultView())));
  stage.append(miniBar);
  // The width at which the style sheet puts the panels below the view.
  const narrow = window.matchMedia('(max-width: 720px)');
  narrow.addEventListener('change', () => layout(store.state));
  const layout = (state: Readonly<ViewState>): void => {
    document.body.classList.toggle('embedded', state.embed);
    // On a phone the panels lie below the view: the bar keeps play and the frame within reach.
    miniBar.hidden = !(state.embed || narrow.matches);
    document.body.classList.toggle('with-mini-bar', !miniBar.hidden);
    const shown = state.ui ?? (state.embed ? [] : PANELS);
    for (const section of panelHost.querySelectorAll<HTMLElement>('[data-panel]')) {
      section.hidden = !shown.includes(section.dataset.panel as (typeof PANELS)[number]);
    }
    panelHost.hidden = shown.length === 0;
  };

  // Drawing: one frame at a time, started on an animation frame, showing the latest state
  // however many changes arrived while the previous one rendered. While the user drags or
  // plays, a slow antialiased frame is previewed without antialiasing and refined once the
  // changes stop. Replies and snapshots follow the next frame shown, preview or not.
  let drawn = 0;
  let lastChange = 0;
  let lastFullMs = 0;
  let refine = 0;
  let shownFrame = -1;
  let readouts: MuscleReadout[] = [];
  const curve = await engine.forceCurve(121);
  const table = element('readouts', HTMLTableElement);
  const plot = element('force-plot', HTMLCanvasElement);
  const renderFrame = async (): Promise<void> => {
    const state = store.state;
    const busy = state.play || performance.now() - lastChange < PREVIEW_MS;
    const preview = state.aa && busy && lastFullMs > SLOW_FRAME_MS;
    const frame = await engine.draw(preview);
    stats.textContent = t('trianglesMs', { triangles: frame.triangles.toLocaleString(), ms: frame.ms.toFixed(1), build: buildName });
    canvas.setAttribute('aria-label', describe(state, modelName, t));
    readouts = frame.readouts;
    renderReadoutTable(table, readouts, t);
    drawForcePlot(plot, curve, readouts, t);
    plot.setAttribute('aria-label', `${t('forceLength', { muscle: modelName })}. ${describeForcePlot(readouts)}`);
    if (state.frame !== shownFrame) {
      shownFrame = state.frame;
      api.announceFrame(state.frame);
    }
    if (preview) {
      clearTimeout(refine);
      refine = window.setTimeout(requestDraw, PREVIEW_MS);
      return;
    }
    lastFullMs = frame.ms;
    drawn++;
    document.body.dataset.frames = String(drawn);
    api.announceReady();
  };
  const scheduler = new FrameScheduler(renderFrame, (error) => messages.alert(errorText(error)));
  const requestDraw = (): void => scheduler.request();

  const api = new EmbedApi({
    store,
    afterDraw: (callback) => scheduler.request(callback),
    muscles: (): MuscleState[] => readouts.map(({ name, length, volume, force }) => ({ name, length, volume, force })),
    snapshot: async () => blobDataUrl(await engine.snapshot()),
    pageUrl: () => window.location.href,
  });

  // The filmstrip: every frame as a thumbnail, rendered one at a time in the gaps between
  // frames, so that the main view waits for one small thumbnail at most.
  const filmstrip = element('filmstrip', HTMLDivElement);
  let filmstripJob = 0;
  const invalidateFilmstrip = (): void => {
    const job = ++filmstripJob;
    const { frames } = store.state;
    const items = Array.from({ length: frames }, (_, i) => {
      const thumb = h('canvas', { width: String(THUMB_WIDTH), height: String(THUMB_HEIGHT) });
      const item = h('button', { type: 'button', class: 'thumb', role: 'option', 'data-frame': String(i), 'aria-label': t('thumbnail', { frame: i + 1 }) }, thumb);
      item.addEventListener('click', () => store.update({ frame: i, play: false }));
      return { item, thumb };
    });
    filmstrip.replaceChildren(...items.map(({ item }) => item));
    markFilmstrip(store.state.frame);
    if (filmstrip.closest('[hidden]')) return;
    const fill = async (): Promise<void> => {
      for (const [frame, { thumb }] of items.entries()) {
        await scheduler.whenIdle(THUMB_WAIT_MS);
        if (job !== filmstripJob) return;
        const image = await engine.thumbnail(frame, THUMB_WIDTH, THUMB_HEIGHT);
        if (job !== filmstripJob) return;
        thumb.getContext('2d')?.putImageData(image, 0, 0);
      }
    };
    // A newer filmstrip makes this one's errors moot: its frames may no longer exist.
    fill().catch((error: unknown) => {
      if (job === filmstripJob) messages.alert(errorText(error));
    });
  };
  const markFilmstrip = (frame: number): void => {
    for (const item of filmstrip.children) {
      item.setAttribute('aria-selected', String(Number((item as HTMLElement).dataset.frame) === frame));
    }
  };

  // The link follows the state without adding history entries, 150 ms after the last change;
  // `data-link-pending` on the body says a write is due (tests wait for it to go).
  let linkTimer = 0;
  const updateLink = (): void => {
    clearTimeout(linkTimer);
    document.body.dataset.linkPending = '';
    linkTimer = window.setTimeout(() => {
      const link = serializeLink(store.state);
      if (link !== window.location.search) history.replaceState(history.state, '', link);
      delete document.body.dataset.linkPending;
    }, 150);
  };

  const sync = (state: Readonly<ViewState>): void => {
    for (const control of panels.controls) control.sync(state);
    miniScrub.max = String(state.frames - 1);
    miniScrub.value = String(state.frame);
    miniPlay.textContent = state.play ? t('pause') : t('play');
    miniPlay.setAttribute('aria-pressed', String(state.play));
    markFilmstrip(state.frame);
  };

  store.subscribe((state, changed) => {
    lastChange = performance.now();
    if (changed.has('preset') && !state.model) usePreset(state.preset).catch((error: unknown) => messages.alert(errorText(error)));
    if (changed.has('units')) void rereadInUnits(state.units);
    if (changed.has('embed') || changed.has('ui')) layout(state);
    engine.setState(state);
    sync(state);
    if (SHAPE_KEYS.some((key) => changed.has(key))) invalidateFilmstrip();
    updateLink();
    // While a video is recorded, its captures draw each frame (once) on the view.
    if (!recording) requestDraw();
  });

  // Video export: every frame of the contraction, in order, at the playback speed. One video at
  // a time: while one is recorded, `recording` can stop it, its button does so, and the other
  // button waits.
  let recording: AbortController | null = null;
  const videoButtons = { webm: element('export-video', HTMLButtonElement), mp4: element('export-mp4', HTMLButtonElement) };
  const exportVideo = async (format: VideoFormat): Promise<void> => {
    if (recording) {
      recording.abort();
      return;
    }
    const stop = new AbortController();
    recording = stop;
    const button = videoButtons[format];
    const label = button.textContent;
    button.textContent = t('stopRecording');
    for (const other of Object.values(videoButtons)) other.disabled = other !== button;
    const before = store.state;
    store.update({ play: false });
    try {
      const blob = await recordVideo(
        format,
        before.frames,
        Math.min(60, 30 * before.speed),
        (frame) => {
          // The store hands the frame to the engine; capturing renders it at full quality
          // for the recorder instead of waiting for the next animation frame.
          store.update({ frame });
          return engine.capture();
        },
        (frame) => messages.status(t('exporting', { frame: frame + 1, frames: before.frames })),
        stop.signal,
      );
      download(blob, `myomorph-contraction.${format}`);
      messages.status('');
    } catch (error) {
      if (error instanceof VideoStoppedError) {
        messages.status(t('recordingStopped'));
      } else {
        messages.status('');
        const unsupported = error instanceof VideoUnsupportedError;
        messages.alert(unsupported ? t('videoUnsupported', { format: VIDEO_FORMAT_NAMES[format] }) : errorText(error));
      }
    } finally {
      recording = null;
      button.textContent = label;
      for (const other of Object.values(videoButtons)) other.disabled = false;
      store.update({ frame: before.frame });
    }
  };

  // Dropping a file anywhere on the page opens it.
  const dropHint = element('drop-hint', HTMLDivElement);
  dropHint.textContent = t('dropHere');
  document.addEventListener('dragover', (event) => {
    if (!event.dataTransfer?.types.includes('Files')) return;
    event.preventDefault();
    dropHint.hidden = false;
  });
  document.addEventListener('dragleave', (event) => {
    if (event.relatedTarget === null) dropHint.hidden = true;
  });
  document.addEventListener('drop', (event) => {
    event.preventDefault();
    dropHint.hidden = true;
    const file = event.dataTransfer?.files[0];
    if (file) void openFile(file);
  });

  attachCameraInput({
    store,
    camera: () => engine.camera(store.state),
    canvas,
    view: () => engine.view,
    onSelectLight: (index) => panels.selectLight(index),
  });

  // The renderer sizes the canvas's bitmap (the page may no longer own it); this only says when.
  const fitCanvas = (): void => {
    const next = frameSize();
    if (next[0] !== size[0] || next[1] !== size[1]) {
      size = next;
      engine.resize(...size);
      requestDraw();
    }
  };

  // The first model: the link's URL if it has one (falling back to the preset), else the preset.
  await usePreset(store.state.preset);
  const modelUrl = store.state.model;
  if (modelUrl) {
    try {
      const name = fileName(modelUrl);
      messages.status(t('loading', { file: name }));
      const bytes = await fetchModel(modelUrl, (f) => messages.status(`${t('loading', { file: name })} ${Math.round(f * 100)}%`));
      await openBytes(name, bytes);
    } catch (error) {
      messages.status('');
      messages.alert(t('modelUrlFailed', { url: modelUrl, error: errorText(error) }));
      store.update({ model: null, preset: defaultState().preset });
      await usePreset(defaultState().preset);
    }
  }
  layout(store.state);
  store.update(canonical(store.state, window.location.href));
  engine.setState(store.state);
  sync(store.state);
  // Observed only now, so that no frame is asked for before the renderer has a state to show.
  new ResizeObserver(fitCanvas).observe(canvas);
  requestDraw();
  // After the first frame is asked for, so that the filmstrip waits for it.
  invalidateFilmstrip();
}

main().catch((error: unknown) => {
  const alert = document.getElementById('alert');
  if (alert) {
    alert.textContent = translator(chooseLanguage(null, navigator.languages ?? [])).call(null, 'startFailed', { error: errorText(error) });
    alert.hidden = false;
  }
});
