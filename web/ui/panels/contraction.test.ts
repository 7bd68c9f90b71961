import { describe, expect, it } from 'vitest';
import { translator } from '../../i18n';
import { formatDuration } from './contraction';

describe('the duration control', () => {
  it('shows seconds, and quasi-static for zero, in English and Russian', () => {
    const [en, ru] = [translator('en'), translator('ru')];
    expect([formatDuration(1, en), formatDuration(2.5, en), formatDuration(0.125, en), formatDuration(0, en)]).toEqual(['1 s', '2.5 s', '0.13 s', 'quasi-static']);
    expect([formatDuration(1, ru), formatDuration(0, ru)]).toEqual(['1 с', 'квазистатически']);
  });
});
