import { describe, expect, it } from 'vitest';
import { orbit, pan, viewAxes, zoom } from './camera-input';
import { parseLink, serializeLink } from './link';
import { defaultState } from './state';

describe('camera input', () => {
  it('keeps the camera exactly as a link reopens it, even from an f32 starting point', () => {
    const start: [number, number, number, number, number, number] = [0, 0, 0.21000000834465027, 1e-9, 0, 0];
    for (const cam of [orbit(start, -94.4, 16), zoom(start, 1.1), pan(start, 13, -7, 700)]) {
      const state = { ...defaultState(), cam };
      expect(parseLink(serializeLink(state)).state.cam).toEqual(cam);
    }
  });

  it('stops pitch short of the poles and wraps yaw', () => {
    expect(orbit([170, 80, 1, 0, 0, 0], 20, 30).slice(0, 2)).toEqual([-170, 89]);
  });

  it('pans in the view plane: right is +x and up is +y in the default view', () => {
    expect(viewAxes([0, 0, 1, 0, 0, 0])).toEqual({ right: [1, 0, -0], up: [0, 1, 0] });
    const moved = pan([0, 0, 1, 0, 0, 0], -100, 0, 1000);
    expect(moved[3]).toBeGreaterThan(0);
    expect(moved[4]).toBe(0);
  });
});
