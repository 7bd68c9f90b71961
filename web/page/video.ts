// Video export: every frame of the contraction, in order, at the playback speed (share.ts records
// and encodes). One video at a time: while one is recorded its button reads "Stop recording" and
// stops it, the other button waits, and the view draws nothing but the recorder's captures.

import type { Engine } from '../engine';
import { errorMessage } from '../errors';
import type { Translate } from '../i18n';
import { download, recordVideo, VIDEO_FORMAT_NAMES, VideoStoppedError, VideoUnsupportedError, type VideoFormat } from '../share';
import type { Store } from '../state';
import { button } from '../ui/dom';
import type { Drawing } from './drawing';
import type { Status } from './status';

export interface VideoOptions {
  store: Store;
  engine: Engine;
  drawing: Drawing;
  status: Status;
  t: Translate;
}

export class VideoExport {
  /** The buttons that record each format, for the share panel. */
  readonly buttons: Readonly<Record<VideoFormat, HTMLButtonElement>>;
  readonly #o: VideoOptions;
  /** Stops the recording under way; null while none is. */
  #recording: AbortController | null = null;

  constructor(o: VideoOptions) {
    this.#o = o;
    this.buttons = {
      webm: button('export-video', o.t('exportVideo'), () => void this.toggle('webm')),
      mp4: button('export-mp4', o.t('exportMp4'), () => void this.toggle('mp4')),
    };
  }

  /** Records the contraction as `format` and saves it, or stops the recording under way. */
  async toggle(format: VideoFormat): Promise<void> {
    if (this.#recording) {
      this.#recording.abort();
      return;
    }
    const { drawing, status, store, t } = this.#o;
    const stop = new AbortController();
    this.#recording = stop;
    const button = this.buttons[format];
    const label = button.textContent;
    button.textContent = t('stopRecording');
    for (const other of Object.values(this.buttons)) other.disabled = other !== button;
    const before = store.state;
    drawing.suspend();
    store.update({ play: false });
    try {
      download(await this.#record(format, before.frames, before.speed, stop.signal), `myomorph-contraction.${format}`);
      status.show('');
    } catch (error) {
      this.#failed(format, error);
    } finally {
      this.#recording = null;
      drawing.resume();
      button.textContent = label;
      for (const other of Object.values(this.buttons)) other.disabled = false;
      store.update({ frame: before.frame });
    }
  }

  #record(format: VideoFormat, frames: number, speed: number, stop: AbortSignal): Promise<Blob> {
    const { engine, status, store, t } = this.#o;
    return recordVideo(
      format,
      frames,
      Math.min(60, 30 * speed),
      (frame) => {
        // The store hands the frame to the engine; capturing renders it at full quality for the
        // recorder instead of waiting for the next animation frame.
        store.update({ frame });
        return engine.capture();
      },
      (frame) => status.show(t('exporting', { frame: frame + 1, frames })),
      stop,
    );
  }

  #failed(format: VideoFormat, error: unknown): void {
    const { status, t } = this.#o;
    if (error instanceof VideoStoppedError) {
      status.show(t('recordingStopped'));
      return;
    }
    status.show('');
    const unsupported = error instanceof VideoUnsupportedError;
    status.alert(unsupported ? t('videoUnsupported', { format: VIDEO_FORMAT_NAMES[format] }) : errorMessage(error));
  }
}
