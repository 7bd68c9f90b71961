import { describe, expect, it } from 'vitest';
import limits from './limits.json';
import { canonical, parseLink, serializeLink } from './link';
import { defaultState, type ViewState } from './state';

function everyParameterSet(): ViewState {
  return {
    ...defaultState(),
    preset: 'biceps',
    model: 'https://example.org/models/arm.json',
    units: 'mm',
    type: 'isometric',
    degree: 0.75,
    k: 2.25,
    duration: 2.5,
    frames: 48,
    frame: 17,
    mode: 'morph',
    play: true,
    loop: 'once',
    speed: 1.5,
    shading: 'phong',
    depth: 6,
    detail: 'fixed',
    aa: false,
    striation: true,
    wire: true,
    cam: [35.5, -20, 0.42, 0.01, -0.02, 0.003],
    pos: [0.01, 0.02, -0.03],
    rot: [10, -45, 90],
    ambient: 0.3,
    lights: [
      { x: 0.1, y: 0.2, z: 0.3, intensity: 1.2, colour: 'ff8800' },
      { x: -0.2, y: 0, z: 0.1, intensity: 0.5, colour: '00aaff' },
    ],
    select: 'BIClong',
    hide: ['humerus', 'head, short', 'мышца'],
    isolate: 'TRIlong',
    labels: true,
    lang: 'ru',
    embed: true,
    ui: ['playback', 'lights'],
  };
}

describe('links', () => {
  it('start with v=1 and reopen a state with every parameter set exactly', () => {
    const state = everyParameterSet();
    const link = serializeLink(state);
    expect(link.startsWith('?v=1&')).toBe(true);
    const { state: reopened, notices } = parseLink(link);
    expect(notices).toEqual([]);
    expect(reopened).toEqual(state);
  });

  it('of the default view are just the version', () => {
    expect(serializeLink(defaultState())).toBe('?v=1');
    expect(parseLink('?v=1').state).toEqual(defaultState());
  });

  it('keep the frame when only the frame count differs from the defaults', () => {
    const state = { ...defaultState(), frames: 60, frame: 29 };
    expect(parseLink(serializeLink(state)).state.frame).toBe(29);
    expect(parseLink('?v=1&frames=60').state.frame).toBe(59);
  });

  it('clamp out-of-range numbers and say so', () => {
    const { state, notices } = parseLink('?v=1&degree=7&frames=1000&frame=-4&depth=12&cam=0,120,50000,0,0,0');
    expect(state.degree).toBe(limits.degree.max);
    expect(state.frames).toBe(limits.frames.max);
    expect(state.frame).toBe(0);
    expect(state.depth).toBe(limits.depth.max);
    expect(state.cam).toEqual([0, limits.pitch.max, limits.distance.max, 0, 0, 0]);
    expect(notices.map((n) => `${n.param}:${n.action}`)).toEqual([
      'degree:clamped', 'frames:clamped', 'depth:clamped', 'cam:clamped', 'cam:clamped', 'frame:clamped',
    ]);
  });

  it('ignore malformed values and unknown names, keeping the defaults', () => {
    const { state, notices } = parseLink('?v=2&shading=glossy&degree=abc&lights=1,2,3&pos=1,2&evil=1&aa=yes&ui=lights,bogus');
    const defaults = defaultState();
    expect(state.shading).toBe(defaults.shading);
    expect(state.degree).toBe(defaults.degree);
    expect(state.lights).toEqual([]);
    expect(state.pos).toEqual(defaults.pos);
    expect(state.aa).toBe(defaults.aa);
    expect(state.ui).toEqual(['lights']);
    expect(notices.map((n) => n.param)).toEqual(['v', 'shading', 'degree', 'lights', 'pos', 'evil', 'aa', 'ui']);
  });

  it('write each name of a part list percent-encoded, so a comma within a name survives', () => {
    const state = { ...defaultState(), hide: ['head, short', 'ulna', 'two words', 'мышца'] };
    const link = serializeLink(state);
    expect(link).toBe('?v=1&hide=head%2C%20short,ulna,two%20words,%D0%BC%D1%8B%D1%88%D1%86%D0%B0');
    expect(parseLink(link).state.hide).toEqual(state.hide);
    expect(parseLink('?v=1&hide=two+words,ulna,ulna').state.hide, 'a plus is a space; a name once').toEqual(['two words', 'ulna']);
  });

  it('leave the page\'s own parameters to the page: how many workers draw is no unknown name, and no part of the state', () => {
    const { state, notices } = parseLink('?v=1&workers=3&preset=arm');
    expect(notices).toEqual([]);
    expect(state).toEqual({ ...defaultState(), preset: 'arm', frame: state.frames - 1 });
    expect(serializeLink(state)).toBe('?v=1&preset=arm');
  });

  it('name the selection and the isolated part, and say whether labels show', () => {
    const { state, notices } = parseLink('?v=1&select=BIClong&isolate=head,%20short&labels=1');
    expect(notices).toEqual([]);
    expect([state.select, state.isolate, state.labels]).toEqual(['BIClong', 'head, short', true]);
    expect(parseLink(serializeLink(state)).state).toEqual(state);
    expect(parseLink('?v=1&select=').state.select, 'an empty name names none').toBeNull();
  });

  it('ignore a malformed name in a part list, keeping the others', () => {
    const { state, notices } = parseLink('?v=1&hide=%E0%A4%A,ulna&labels=2');
    expect(state.hide).toEqual(['ulna']);
    expect(state.labels).toBe(false);
    expect(notices).toEqual([
      { param: 'hide', action: 'ignored', detail: 'malformed names: %E0%A4%A' },
      { param: 'labels', action: 'ignored', detail: '"2" must be 0 or 1' },
    ]);
  });

  it('carry the unit of a mesh file, and ignore one they do not know', () => {
    expect(parseLink('?v=1&units=cm').state.units).toBe('cm');
    const { state, notices } = parseLink('?v=1&units=inch');
    expect(state.units).toBe('auto');
    expect(notices).toEqual([{ param: 'units', action: 'ignored', detail: '"inch" is not one of auto, m, cm, mm' }]);
  });

  it('carry whether detail follows the screen (by default it does), and ignore what is neither', () => {
    expect(parseLink('?v=1').state.detail).toBe('auto');
    expect(parseLink('?v=1&detail=fixed').state.detail).toBe('fixed');
    const { state, notices } = parseLink('?v=1&detail=high');
    expect(state.detail).toBe('auto');
    expect(notices).toEqual([{ param: 'detail', action: 'ignored', detail: '"high" is not one of auto, fixed' }]);
  });

  it('refuse model URLs that are neither https nor same-origin', () => {
    const page = 'http://127.0.0.1:8000/app/';
    expect(parseLink('?model=javascript:alert(1)', page).state.model).toBeNull();
    expect(parseLink('?model=http://elsewhere.example/m.obj', page).state.model).toBeNull();
    expect(parseLink('?model=models/arm.obj', page).state.model).toBe('http://127.0.0.1:8000/app/models/arm.obj');
    expect(parseLink('?model=https://cdn.example/m.glb', page).state.model).toBe('https://cdn.example/m.glb');
  });

  it('keep no more lights than limits.json allows, and wrap angles', () => {
    const lights = Array.from({ length: limits.lights.max + 2 }, () => '0,0,1,1,ffffff').join(';');
    const { state } = parseLink(`?lights=${lights}&rot=370,-190,0&cam=540,0,1,0,0,0`);
    expect(state.lights).toHaveLength(limits.lights.max);
    expect(state.rot).toEqual([10, 170, 0]);
    expect(state.cam?.[0]).toBe(-180);
  });

  it('clamp every number into the range limits.json gives it', () => {
    const below = parseLink('?v=1&degree=-1&k=0&duration=-1&frames=1&depth=-1&speed=0&ambient=-1&lights=0,0,-1e9,-5,ffffff&cam=0,-120,0,-1e9,0,0&pos=-1e9,0,0').state;
    const above = parseLink('?v=1&degree=2&k=99&duration=99&frames=999&depth=99&speed=99&ambient=9&lights=0,0,1e9,99,ffffff&cam=0,120,1e9,1e9,0,0&pos=1e9,0,0').state;
    const ranges = {
      degree: [below.degree, above.degree],
      k: [below.k, above.k],
      duration: [below.duration, above.duration],
      frames: [below.frames, above.frames],
      depth: [below.depth, above.depth],
      speed: [below.speed, above.speed],
      ambient: [below.ambient, above.ambient],
      intensity: [below.lights[0]!.intensity, above.lights[0]!.intensity],
      position: [below.lights[0]!.z, above.lights[0]!.z, below.cam![3], above.cam![3], below.pos[0], above.pos[0]],
      pitch: [below.cam![1], above.cam![1]],
      distance: [below.cam![2], above.cam![2]],
    };
    const p = limits.position;
    expect(ranges).toEqual({
      degree: [limits.degree.min, limits.degree.max],
      k: [limits.k.min, limits.k.max],
      duration: [limits.duration.min, limits.duration.max],
      frames: [limits.frames.min, limits.frames.max],
      depth: [limits.depth.min, limits.depth.max],
      speed: [limits.speed.min, limits.speed.max],
      ambient: [limits.ambient.min, limits.ambient.max],
      intensity: [limits.intensity.min, limits.intensity.max],
      position: [p.min, p.max, p.min, p.max, p.min, p.max],
      pitch: [limits.pitch.min, limits.pitch.max],
      distance: [limits.distance.min, limits.distance.max],
    });
  });

  it('carry the duration, quasi-static (0) included, and open links from before it with the default', () => {
    const quasiStatic = { ...defaultState(), duration: 0 };
    expect(serializeLink(quasiStatic)).toBe('?v=1&duration=0');
    expect(parseLink('?v=1&duration=0').state).toEqual(quasiStatic);
    const made = parseLink('?v=1&preset=arm&degree=1');
    expect(made.notices).toEqual([]);
    expect(made.state.duration).toBe(limits.duration.default);
    expect(serializeLink(made.state), 'the default is left out').toBe('?v=1&preset=arm&degree=1');
  });

  it('clamp a duration out of range and say so, and ignore one that is not a number', () => {
    const long = parseLink('?v=1&duration=60');
    expect(long.state.duration).toBe(limits.duration.max);
    expect(long.notices).toEqual([{ param: 'duration', action: 'clamped', detail: `60 is outside ${limits.duration.min}..${limits.duration.max}; using ${limits.duration.max}` }]);
    const bad = parseLink('?v=1&duration=slow');
    expect(bad.state.duration).toBe(limits.duration.default);
    expect(bad.notices.map((n) => `${n.param}:${n.action}`)).toEqual(['duration:ignored']);
  });

  it('canonical() rounds a state to what its link carries', () => {
    const state = { ...defaultState(), degree: 0.123456789, cam: [1 / 3, 0, 0.3, 0, 0, 0] as ViewState['cam'] };
    const c = canonical(state);
    expect(c.degree).toBe(0.123457);
    expect(c.cam?.[0]).toBe(0.333333);
    expect(canonical(c)).toEqual(c);
  });
});
