// Boots the page: reads the link into the one Store, starts the Engine whose renderer draws it
// (in a worker where the browser allows), and builds the page from its parts (web/page/), each
// from what was built before it: what the page says (Status), the model's parts, what it draws
// (Drawing), the labels, selecting parts, the embedding API, the filmstrip, opening models, video
// export, the panels, the layout, the link, drag-and-drop and camera input. Only then does it
// show the first model and draw; the renderer opens that model while the page is being built.

import { EmbedApi, jointState, muscleState } from './api/embed-api';
import { attachCameraInput } from './camera-input';
import { Engine, workerCount } from './engine';
import { errorMessage } from './errors';
import { chooseLanguage, translator, type Translate } from './i18n';
import { canonical, parseLink, WORKERS_PARAM } from './link';
import { canvasFrameSize, Drawing } from './page/drawing';
import { openDroppedFiles } from './page/drop';
import { Layout } from './page/layout';
import { Filmstrip } from './page/filmstrip';
import { Labels } from './page/labels';
import { syncLink } from './page/link-sync';
import { Models } from './page/models';
import { ModelParts } from './page/parts';
import { Selection } from './page/selection';
import { Status } from './page/status';
import { VideoExport } from './page/video';
import { Player, stillPlayback } from './player';
import { blobDataUrl, copyText, currentLink, download, openEmbedDialog } from './share';
import { Store, defaultView, type Language } from './state';
import { element } from './ui/dom';
import { buildPanels } from './ui/panels';

/** The page's language (the link's, else the browser's) and its translator, with the page's own words set in it. */
function translatePage(lang: Language | null): { language: Language; t: Translate } {
  const language = chooseLanguage(lang, navigator.languages ?? [navigator.language]);
  const t = translator(language);
  document.documentElement.lang = language;
  document.title = `${t('title')} — ${t('tagline')}`;
  element('tagline', HTMLParagraphElement).textContent = t('tagline');
  element('stage', HTMLElement).setAttribute('aria-label', t('view'));
  element('panel', HTMLElement).setAttribute('aria-label', t('controls'));
  return { language, t };
}

async function main(): Promise<void> {
  const { state: linked, notices } = parseLink(window.location.search, window.location.href);
  if (window.matchMedia('(prefers-reduced-motion: reduce)').matches) linked.play = false;
  const { language, t } = translatePage(linked.lang);
  const status = new Status(t);
  status.notices(notices);
  const alert = (error: unknown): void => status.alert(errorMessage(error));
  const store = new Store(linked);
  const parts = new ModelParts(store, status, language);
  const canvas = element('view', HTMLCanvasElement);
  const stage = element('stage', HTMLElement);
  const size = canvasFrameSize(canvas);
  const workers = workerCount(new URLSearchParams(window.location.search).get(WORKERS_PARAM), navigator.hardwareConcurrency);
  if (workers.refused) status.notices([{ param: WORKERS_PARAM, action: 'ignored', detail: workers.refused }]);
  const engine = await Engine.create(canvas, ...size, workers.count, { shading: store.state.shading, striation: store.state.striation }, alert);
  // Which wasm build renders, for tests.
  document.body.dataset.wasmBuild = engine.build;
  const player = new Player(store);
  // Playing with nothing to play says so, and what to raise.
  store.subscribe((state, changed) => {
    const control = stillPlayback(state, changed);
    if (control) status.show(t('nothingToPlay', { control: t(control) }));
  });
  const stats = element('stats', HTMLParagraphElement);
  const drawingReady = Drawing.create({ engine, store, t, canvas, stats, size, parts, onError: alert });
  // The renderer opens the first model and poses it at the link's settings while the page is
  // built, after the force curve the drawing waits for. The model opens before the state is
  // sent, so it is built once.
  const opening = engine.usePreset(store.state.preset);
  opening.catch(() => undefined);
  engine.setState(store.state);
  // The first frame too, a preview, drawn as soon as the model is posed; the drawing shows it
  // once the page is built, and asks for the full frame then.
  const firstFrame = engine.draw(true);
  firstFrame.catch(() => undefined);
  const drawing = await drawingReady;
  new Labels({ store, parts, drawing, canvas, stage });
  const selection = new Selection({ store, engine, parts, t, canvas, stage });
  new EmbedApi({
    store,
    afterDraw: (callback) => drawing.request(callback),
    onDraw: (listener) => drawing.onDraw(listener),
    muscles: () => drawing.readouts.muscles.map(muscleState),
    joints: () => drawing.readouts.joints.map(jointState),
    parts: () => parts.list,
    onUserSelect: (listener) => selection.onUserSelect(listener),
    snapshot: async () => blobDataUrl(await engine.snapshot()),
    pageUrl: () => window.location.href,
  });
  const filmstrip = new Filmstrip({ store, engine, drawing, t, onError: alert });
  const models = new Models({ engine, store, status, t, drawing, filmstrip, parts });
  const video = new VideoExport({ store, engine, drawing, status, t });
  const hooks = {
    onOpenFile: (file: File) => void models.openFile(file),
    onOpenContracted: (file: File) => void models.openFile(file, true),
    onTogglePlay: () => player.toggle(),
    onStep: (delta: 1 | -1) => player.step(delta),
    onResetView: () => store.update(defaultView()),
    onCopyLink: () => void copyText(currentLink(store.state, window.location)).then(() => status.show(t('linkCopied')), alert),
    onEmbed: () => void openEmbedDialog(store.state, t),
    onExportPng: () => void engine.snapshot().then((blob) => download(blob, `myomorph-frame-${store.state.frame + 1}.png`), alert),
  };
  const placed = {
    modelLabel: models.label,
    filmstrip: filmstrip.element,
    readouts: drawing.readouts.elements,
    videoButtons: Object.values(video.buttons),
    parts,
  };
  const panels = buildPanels(store, t, hooks, placed);
  const panelHost = element('panel', HTMLElement);
  panelHost.append(panels.element);
  new Layout({ store, t, player, stage, panelHost });
  syncLink(store);
  openDroppedFiles(t, (file) => void models.openFile(file));
  attachCameraInput({
    store,
    camera: () => engine.camera(store.state),
    canvas,
    view: () => engine.view,
    onSelectLight: (index) => panels.selectLight(index),
    onTap: (x, y) => void selection.pickAt(x, y).catch(alert),
    onSettle: () => drawing.settle(),
  });

  await models.openFirst(opening);
  store.update(canonical(store.state, window.location.href));
  drawing.start(firstFrame);
  // After the first frame is asked for, so that the filmstrip waits for it.
  filmstrip.invalidate();
}

main().catch((error: unknown) => {
  const alert = document.getElementById('alert');
  if (alert) {
    alert.textContent = translator(chooseLanguage(null, navigator.languages ?? [])).call(null, 'startFailed', { error: errorMessage(error) });
    alert.hidden = false;
  }
});
