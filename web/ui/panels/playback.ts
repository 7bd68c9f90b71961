// The playback panel: previous, play/pause and next, the frame slider, the frame count, how
// playback repeats, and its speed.

import type { Translate } from '../../i18n';
import { LIMITS, type Store } from '../../state';
import { button, h, icon, panel, range, select, setAttribute, setProperty, setText, type Control } from '../dom';

export interface PlaybackHooks {
  onTogglePlay(): void;
  onStep(delta: 1 | -1): void;
}

function frameSlider(store: Store, t: Translate, playButton: HTMLButtonElement): Control {
  const frameOutput = h('output', { id: 'frame-number', for: 'scrub', 'aria-live': 'off' });
  const scrub = h('input', { id: 'scrub', type: 'range', min: '0', step: '1' });
  scrub.addEventListener('input', () => store.update({ frame: Number(scrub.value), play: false }));
  return {
    element: h('div', { class: 'field' }, h('label', { for: 'scrub' }, h('span', {}, t('frame')), frameOutput), scrub),
    sync(s) {
      setProperty(scrub, 'max', String(s.frames - 1));
      if (Number(scrub.value) !== s.frame) scrub.value = String(s.frame);
      setText(frameOutput, t('frameOf', { frame: s.frame + 1, frames: s.frames }));
      setText(playButton, s.play ? t('pause') : t('play'));
      setAttribute(playButton, 'aria-pressed', String(s.play));
    },
  };
}

export function playbackPanel(store: Store, t: Translate, hooks: PlaybackHooks): Control {
  const playButton = button('play', t('play'), hooks.onTogglePlay, { 'aria-pressed': 'false' });
  return panel(
    'playback',
    t('panelPlayback'),
    h(
      'div',
      { class: 'row' },
      button('prev-frame', icon('previous'), () => hooks.onStep(-1), { 'aria-label': t('previousFrame'), title: t('previousFrame') }),
      playButton,
      button('next-frame', icon('next'), () => hooks.onStep(1), { 'aria-label': t('nextFrame'), title: t('nextFrame') }),
    ),
    frameSlider(store, t, playButton),
    range(store, t, {
      id: 'frames',
      label: 'frames',
      min: LIMITS.frames.min,
      max: LIMITS.frames.max,
      step: 1,
      get: (s) => s.frames,
      set: (frames) => ({ frames, frame: Math.min(store.state.frame, frames - 1) }),
      format: String,
    }),
    select(store, t, {
      id: 'loop',
      label: 'loop',
      options: [
        ['loop', 'loopLoop'],
        ['pingpong', 'loopPingpong'],
        ['once', 'loopOnce'],
      ],
      get: (s) => s.loop,
      set: (loop) => ({ loop }),
    }),
    range(store, t, {
      id: 'speed',
      label: 'speed',
      min: LIMITS.speed.min,
      max: LIMITS.speed.max,
      step: 0.1,
      get: (s) => s.speed,
      set: (speed) => ({ speed }),
      format: (v) => `${v.toFixed(1)}×`,
    }),
  );
}
