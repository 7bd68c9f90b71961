import { describe, expect, it } from 'vitest';
import { translator } from '../i18n';
import type { ModelSummary } from '../render-protocol';
import { openedMessage, smallLength } from './opened-message';

const summary = (over: Partial<ModelSummary>): ModelSummary => ({
  name: 'grain',
  muscles: 1,
  surfaces: 0,
  triangles: 12,
  view: [0, 0, 0.003, 0, 0, 0],
  units: 'm',
  small: null,
  parts: [],
  ...over,
});

describe('the message for an opened model', () => {
  const t = translator('en');

  it('names the file, its muscles, its triangles and the unit a mesh was read in', () => {
    expect(openedMessage('arm.obj', summary({ muscles: 3, triangles: 1234, units: 'cm' }), t)).toBe(
      `Opened arm.obj: 3 muscles, ${(1234).toLocaleString()} triangles, read in centimetres.`,
    );
    expect(openedMessage('arm.json', summary({ units: null }), t)).toBe('Opened arm.json: 1 muscle, 12 triangles.');
  });

  it('says how small a model too small to fill the view is, and which unit its mesh was read in', () => {
    expect(openedMessage('grain.obj', summary({ small: 1.732e-4 }), t)).toBe(
      `Opened grain.obj: 1 muscle, 12 triangles, read in metres. It is only ${(0.17).toLocaleString()} mm across, too small to fill the view: if its coordinates are not in metres, choose their unit under “Mesh units”.`,
    );
    // A Myomorph model says its own units: only the size.
    expect(openedMessage('grain.json', summary({ units: null, small: 5e-4 }), t)).toBe(
      `Opened grain.json: 1 muscle, 12 triangles. It is only ${(0.5).toLocaleString()} mm across, too small to fill the view.`,
    );
  });

  it('gives small lengths in millimetres down to a tenth of one, then in micrometres', () => {
    expect(smallLength(1.9e-3, t)).toBe(`${(1.9).toLocaleString()} mm`);
    expect(smallLength(1e-4, t)).toBe(`${(0.1).toLocaleString()} mm`);
    expect(smallLength(4.2e-5, t)).toBe('42 µm');
    expect(smallLength(3e-7, t)).toBe(`${(0.3).toLocaleString()} µm`);
  });

  it('speaks Russian without English left in', () => {
    const ru = translator('ru');
    const said = openedMessage('grain.obj', summary({ small: 4.2e-5 }), ru);
    expect(said).toBe('Открыт grain.obj: мышц — 1, треугольников — 12, единицы — метры. Модель всего 42 мкм в поперечнике, слишком мала, чтобы заполнить вид: если её координаты не в единицах «метры», выберите их единицы в поле «Единицы сетки».');
  });
});
