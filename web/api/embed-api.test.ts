import { describe, expect, it } from 'vitest';
import { readCommand } from './embed-api';

describe('reading commands', () => {
  it('takes every command the API declares, with its fields', () => {
    for (const type of ['getState', 'play', 'pause', 'snapshot'] as const) expect(readCommand({ myomorph: 1, type }, 30)).toEqual({ type });
    expect(readCommand({ myomorph: 1, type: 'seek', frame: 29 }, 30)).toEqual({ type: 'seek', frame: 29 });
    expect(readCommand({ myomorph: 1, id: 7, type: 'set', params: { degree: 1, shading: 'phong' } }, 30)).toEqual({
      type: 'set',
      params: { degree: 1, shading: 'phong' },
    });
  });

  it('says why a message is not a command it can carry out', () => {
    expect(readCommand({ myomorph: 1, type: 'seek', frame: 30 }, 30)).toBe('seek needs an integer frame from 0 to 29, got 30');
    expect(readCommand({ myomorph: 1, type: 'seek', frame: 1.5 }, 30)).toBe('seek needs an integer frame from 0 to 29, got 1.5');
    expect(readCommand({ myomorph: 1, type: 'set', params: 'degree=1' }, 30)).toBe('`params` must be an object');
    expect(readCommand({ myomorph: 1, type: 'set', params: { degree: Infinity } }, 30)).toBe('params.degree must be a string or a finite number');
    expect(readCommand({ myomorph: 1, type: 'explode' }, 30)).toBe('unknown command "explode"; expected set, play, pause, seek, getState or snapshot');
  });
});
