import { describe, expect, it } from 'vitest';
import { translator } from '../i18n';
import { aboutLine } from './selection';

describe('the line about a part', () => {
  it('gives a muscle its origin, insertion and action, as far as the notes say them', () => {
    const t = translator('en');
    expect(aboutLine({ name: 'Biceps', origin: 'Scapula', insertion: 'Radial tuberosity', action: 'Flexes the elbow' }, t)).toBe(
      'Origin: Scapula. Insertion: Radial tuberosity. Action: Flexes the elbow.',
    );
    expect(aboutLine({ name: 'Biceps', action: 'Flexes the elbow.', about: 'unused' }, t)).toBe('Action: Flexes the elbow.');
  });

  it('gives a bone what its notes say of it, and a part without notes nothing', () => {
    expect(aboutLine({ name: 'Humerus', about: 'The bone of the upper arm' }, translator('ru'))).toBe('The bone of the upper arm');
    expect(aboutLine({ name: 'mesh' }, translator('en'))).toBe('');
    expect(aboutLine({ name: 'Плечевая', origin: 'Лопатка' }, translator('ru'))).toBe('Начало: Лопатка.');
  });
});
