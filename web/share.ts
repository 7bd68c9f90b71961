// Sharing and export: the link, an iframe snippet for course pages, a PNG of the frame and a
// WebM of the whole contraction.

import { serializeLink } from './link';
import { PANELS, type Panel, type ViewState } from './state';
import type { Translate } from './i18n';
import { button, h } from './ui/dom';

export function currentLink(state: Readonly<ViewState>, location: Location): string {
  return `${location.origin}${location.pathname}${serializeLink(state)}`;
}

export async function copyText(text: string): Promise<void> {
  if (navigator.clipboard?.writeText) {
    await navigator.clipboard.writeText(text);
    return;
  }
  const area = h('textarea', { class: 'visually-hidden' });
  area.value = text;
  document.body.append(area);
  area.select();
  const copied = document.execCommand('copy');
  area.remove();
  if (!copied) throw new Error('the clipboard is not available');
}

export const EMBED_SIZES = [
  [640, 400],
  [800, 500],
  [1024, 640],
] as const;

/** The `<iframe>` a course page pastes to show this view with the chosen controls. */
export function embedSnippet(state: Readonly<ViewState>, location: Location, width: number, height: number, ui: readonly Panel[]): string {
  const embedded: ViewState = { ...state, embed: true, ui: [...ui], play: state.play };
  const src = currentLink(embedded, location).replace(/&/g, '&amp;');
  return (
    `<iframe src="${src}" width="${width}" height="${height}" title="Myomorph muscle contraction viewer" ` +
    `style="border:0" loading="lazy" allow="clipboard-write" sandbox="allow-scripts allow-same-origin allow-downloads"></iframe>`
  );
}

export function openEmbedDialog(state: Readonly<ViewState>, t: Translate): HTMLDialogElement {
  const dialog = h('dialog', { id: 'embed-dialog', 'aria-labelledby': 'embed-title' });
  const size = h('select', { id: 'embed-size' });
  for (const [w, ht] of EMBED_SIZES) size.append(h('option', { value: `${w}x${ht}` }, `${w} × ${ht}`));
  const code = h('textarea', { id: 'embed-code', readonly: '', rows: '5' });
  const boxes = PANELS.map((panel) => {
    const input = h('input', { type: 'checkbox', id: `embed-ui-${panel}`, value: panel });
    input.checked = panel === 'playback';
    return { panel, input, element: h('div', { class: 'check' }, input, h('label', { for: `embed-ui-${panel}` }, panel)) };
  });
  const refresh = (): void => {
    const [w, ht] = size.value.split('x').map(Number) as [number, number];
    code.value = embedSnippet(state, window.location, w, ht, boxes.filter((b) => b.input.checked).map((b) => b.panel));
  };
  size.addEventListener('change', refresh);
  for (const b of boxes) b.input.addEventListener('change', refresh);
  dialog.append(
    h('h2', { id: 'embed-title' }, t('embedTitle')),
    h('div', { class: 'field' }, h('label', { for: 'embed-size' }, t('embedSize')), size),
    h('fieldset', {}, h('legend', {}, t('embedControls')), ...boxes.map((b) => b.element)),
    h('div', { class: 'field' }, h('label', { for: 'embed-code' }, t('embedCode')), code),
    h(
      'div',
      { class: 'row' },
      button('embed-copy', t('copyLink'), () => void copyText(code.value)),
      button('embed-close', t('close'), () => dialog.close()),
    ),
  );
  dialog.addEventListener('close', () => dialog.remove());
  document.body.append(dialog);
  refresh();
  dialog.showModal();
  return dialog;
}

export function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  const link = h('a', { href: url, download: name });
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

export function blobDataUrl(blob: Blob): Promise<string> {
  return new Promise((resolve, reject) => {
    const reader = new FileReader();
    reader.onerror = () => reject(reader.error ?? new Error('the image could not be read'));
    reader.onload = () => resolve(reader.result as string);
    reader.readAsDataURL(blob);
  });
}

export function videoType(): string | null {
  if (typeof MediaRecorder === 'undefined') return null;
  return ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'].find((type) => MediaRecorder.isTypeSupported(type)) ?? null;
}

/**
 * Records every frame of the contraction as WebM. `renderFrame` returns each frame as a bitmap,
 * which is drawn on a recording canvas of this page's own and pushed to its capture stream by
 * hand, so the video has every frame whatever the machine's speed. (The view's canvas can be
 * captured too once a worker draws on it, but it updates when the worker's frame reaches the
 * screen, so a capture could not be tied to one frame.)
 */
export async function recordVideo(
  frames: number,
  fps: number,
  renderFrame: (frame: number) => Promise<ImageBitmap>,
  onProgress: (frame: number) => void,
): Promise<Blob> {
  const type = videoType();
  if (!type) throw new Error('WebM recording is not supported');
  const first = await renderFrame(0);
  const canvas = h('canvas', { width: String(first.width), height: String(first.height) });
  const context = canvas.getContext('2d', { alpha: false });
  const stream = canvas.captureStream(0);
  const track = stream.getVideoTracks()[0] as CanvasCaptureMediaStreamTrack | undefined;
  if (!context || !track) throw new Error('the video cannot be recorded');
  const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8_000_000 });
  const chunks: Blob[] = [];
  recorder.addEventListener('dataavailable', (event) => chunks.push(event.data));
  const stopped = new Promise<void>((resolve) => recorder.addEventListener('stop', () => resolve()));
  recorder.start();
  let bitmap = first;
  for (let frame = 0; frame < frames; frame++) {
    if (frame > 0) bitmap = await renderFrame(frame);
    context.drawImage(bitmap, 0, 0);
    bitmap.close();
    track.requestFrame();
    onProgress(frame);
    await new Promise((resolve) => setTimeout(resolve, 1000 / fps));
  }
  recorder.stop();
  await stopped;
  track.stop();
  return new Blob(chunks, { type: 'video/webm' });
}
