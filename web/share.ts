// Sharing and export: the link, an iframe snippet for course pages, a PNG of the frame and a
// video (WebM, or MP4 for slide software) of the whole contraction.

import { serializeLink } from './link';
import { PANELS, type Panel, type ViewState } from './state';
import type { Translate } from './i18n';
import { button, h } from './ui/dom';
import type { VideoCodec } from 'mediabunny';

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

export type VideoFormat = 'webm' | 'mp4';
export const VIDEO_FORMAT_NAMES: Record<VideoFormat, string> = { webm: 'WebM', mp4: 'MP4' };

/** Thrown by `recordVideo` where the browser has no encoder (WebCodecs) for the format's codecs. */
export class VideoUnsupportedError extends Error {
  constructor(format: VideoFormat) {
    super(`this browser cannot encode ${VIDEO_FORMAT_NAMES[format]} video`);
    this.name = 'VideoUnsupportedError';
  }
}

/** Thrown by `recordVideo` when its signal asks it to stop. */
export class VideoStoppedError extends Error {
  constructor() {
    super('the recording was stopped');
    this.name = 'VideoStoppedError';
  }
}

/** Each format's video codecs, best first: WebM's open ones; H.264 first in MP4, which every
 * slide program plays. */
const CODECS: Record<VideoFormat, VideoCodec[]> = {
  webm: ['vp9', 'vp8', 'av1'],
  mp4: ['avc', 'hevc', 'av1'],
};

/**
 * Records every frame of the contraction as WebM or MP4. `renderFrame` returns each frame as a
 * bitmap; each is encoded by WebCodecs with its own timestamp (frame / fps) and muxed by
 * Mediabunny, so the video has every frame, each lasting 1 / fps, however fast the machine
 * renders and encodes. (A MediaRecorder on a canvas capture stream encodes in real time and
 * drops frames when the machine is busy.) `stop` ends it between frames, with nothing saved.
 */
export async function recordVideo(
  format: VideoFormat,
  frames: number,
  fps: number,
  renderFrame: (frame: number) => Promise<ImageBitmap>,
  onProgress: (frame: number) => void,
  stop: AbortSignal,
): Promise<Blob> {
  if (typeof VideoEncoder === 'undefined' || typeof VideoFrame === 'undefined') throw new VideoUnsupportedError(format);
  // The muxer is loaded on the first export: it is most of the page's script otherwise.
  const { BufferTarget, getFirstEncodableVideoCodec, Mp4OutputFormat, Output, Quality, VideoSample, VideoSampleSource, WebMOutputFormat } =
    await import('mediabunny');
  let bitmap = await renderFrame(0);
  try {
    // H.264 and HEVC code whole 2×2 chroma blocks: an odd last row or column is cropped off.
    const even = format === 'mp4';
    const width = even ? bitmap.width & ~1 : bitmap.width;
    const height = even ? bitmap.height & ~1 : bitmap.height;
    // Thin tendons and sharp silhouettes on a flat background. A variable bitrate of 0.6 bits per
    // pixel (8 Mbit/s for a 650-pixel square view at 30 fps) keeps them; the encoders' own
    // quantizer setting for 'very high' quality left ghosts of the tendons in later frames. The
    // flat background costs little: sixty frames are a few hundred kilobytes.
    const bitrate = Math.min(50e6, Math.max(4e6, 0.6 * width * height * fps));
    const quality = new Quality({ bitrate, bitrateMode: 'variable' });
    const codec = await getFirstEncodableVideoCodec(CODECS[format], { width, height, quality });
    if (!codec) throw new VideoUnsupportedError(format);
    const target = new BufferTarget();
    // MP4's index goes before the frames, so players start without reading the whole file.
    const container = format === 'webm' ? new WebMOutputFormat() : new Mp4OutputFormat({ fastStart: 'in-memory' });
    const output = new Output({ format: container, target });
    // Cropping draws each frame through a canvas, so it is asked for only where it cuts.
    const cropped = width !== bitmap.width || height !== bitmap.height;
    const transform = cropped ? { crop: { left: 0, top: 0, width, height } } : {};
    const source = new VideoSampleSource({ codec, quality, transform });
    output.addVideoTrack(source, { frameRate: fps });
    await output.start();
    try {
      for (let frame = 0; frame < frames; frame++) {
        if (stop.aborted) throw new VideoStoppedError();
        if (frame > 0) {
          bitmap.close();
          bitmap = await renderFrame(frame);
        }
        const sample = new VideoSample(bitmap, { timestamp: frame / fps, duration: 1 / fps });
        try {
          // Resolves when the encoder can take the next frame (backpressure).
          await source.add(sample);
        } finally {
          sample.close();
        }
        onProgress(frame);
      }
      await output.finalize();
    } catch (error) {
      await output.cancel();
      throw error;
    }
    if (!target.buffer) throw new Error('the video encoder returned no data');
    return new Blob([target.buffer], { type: container.mimeType });
  } finally {
    bitmap.close();
  }
}
