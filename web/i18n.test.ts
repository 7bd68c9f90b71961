import { describe, expect, it } from 'vitest';
import { translator } from './i18n';

describe('messages', () => {
  it('fill in their values and pick the plural form for a count', () => {
    const t = translator('en');
    const opened = (muscles: number) => t('loaded', { file: 'a.obj', muscles, triangles: '12' });
    expect(opened(1)).toBe('Opened a.obj: 1 muscle, 12 triangles.');
    expect(opened(3)).toBe('Opened a.obj: 3 muscles, 12 triangles.');
    expect(opened(0)).toBe('Opened a.obj: 0 muscles, 12 triangles.');
    expect(t('frameOf', { frame: 2, frames: 30 })).toBe('2 of 30');
    // A value left out stays visible rather than vanishing.
    expect(t('frameOf', { frame: 2 })).toBe('2 of {frames}');
  });

  it('speak Russian without English left in', () => {
    expect(translator('ru')('loaded', { file: 'a.obj', muscles: 1, triangles: '12' })).toBe('Открыт a.obj: мышц — 1, треугольников — 12.');
  });
});
