import { describe, expect, it } from 'vitest';
import {
  cyclePart,
  effectiveHidden,
  hideParts,
  isolatePart,
  keepKnownParts,
  partText,
  showAllParts,
  showParts,
  unknownParts,
  visibleParts,
  type PartInfo,
  type PartState,
} from './parts';

/** The arm, cut down: two muscles on the humerus and radius, one on the humerus and ulna. */
const ARM: PartInfo[] = [
  { name: 'BIClong', kind: 'muscle', attached: [3, 5], notes: { en: { name: 'Biceps brachii, long head', origin: 'Supraglenoid tubercle', action: 'Flexes the elbow' }, ru: { name: 'Двуглавая мышца плеча, длинная головка' } } },
  { name: 'BRA', kind: 'muscle', attached: [3, 4], notes: {} },
  { name: 'TRIlong', kind: 'muscle', attached: [3, 4], notes: {} },
  { name: 'humerus', kind: 'bone', attached: [0, 1, 2], notes: { en: { name: 'Humerus', about: 'The bone of the upper arm' } } },
  { name: 'ulna', kind: 'bone', attached: [1, 2], notes: {} },
  { name: 'radius', kind: 'bone', attached: [0], notes: {} },
];

function parts(state: Partial<PartState> = {}): PartState {
  return { select: null, hide: [], isolate: null, ...state };
}

describe('part notes', () => {
  it('are read in the page language, each field falling back to English, the name to the raw name', () => {
    expect(partText(ARM[0]!, 'ru')).toEqual({ name: 'Двуглавая мышца плеча, длинная головка', origin: 'Supraglenoid tubercle', action: 'Flexes the elbow' });
    expect(partText(ARM[0]!, 'en').name).toBe('Biceps brachii, long head');
    expect(partText(ARM[3]!, 'ru')).toEqual({ name: 'Humerus', about: 'The bone of the upper arm' });
    expect(partText(ARM[1]!, 'ru'), 'no notes at all').toEqual({ name: 'BRA' });
  });
});

describe('hiding parts', () => {
  it('hides the parts named, and with isolation every part but the isolated one and what it attaches to', () => {
    expect(effectiveHidden(parts({ hide: ['ulna'] }), ARM)).toEqual(['ulna']);
    expect(effectiveHidden(parts({ isolate: 'BIClong' }), ARM)).toEqual(['BRA', 'TRIlong', 'ulna']);
    expect(effectiveHidden(parts({ isolate: 'humerus', hide: ['BRA'] }), ARM)).toEqual(['BRA', 'ulna', 'radius']);
    expect(effectiveHidden(parts({ isolate: 'missing' }), ARM), 'an isolated part the model lacks isolates nothing').toEqual([]);
  });

  it('cycles through the visible parts, muscles first, then bones, wrapping round', () => {
    const visible = visibleParts(parts({ hide: ['BRA', 'ulna'] }), ARM);
    expect(visible.map((p) => p.name)).toEqual(['BIClong', 'TRIlong', 'humerus', 'radius']);
    expect(cyclePart(visible, null, 1)?.name).toBe('BIClong');
    expect(cyclePart(visible, null, -1)?.name).toBe('radius');
    expect(cyclePart(visible, 'TRIlong', 1)?.name).toBe('humerus');
    expect(cyclePart(visible, 'radius', 1)?.name).toBe('BIClong');
    expect(cyclePart(visible, 'BIClong', -1)?.name).toBe('radius');
    expect(cyclePart([], null, 1)).toBeNull();
  });

  it('drops the selection of a part it hides', () => {
    expect(hideParts(parts({ select: 'BRA', hide: ['ulna'] }), ['BRA', 'ulna'])).toEqual({ hide: ['ulna', 'BRA'], select: null });
    expect(hideParts(parts({ select: 'BIClong' }), ['BRA'])).toEqual({ hide: ['BRA'] });
  });

  it('shows parts again, turning an isolation into the hidden list it meant', () => {
    expect(showParts(parts({ hide: ['BRA', 'ulna'] }), ARM, ['ulna'])).toEqual({ hide: ['BRA'], isolate: null });
    expect(showParts(parts({ isolate: 'BIClong' }), ARM, ['ulna'])).toEqual({ hide: ['BRA', 'TRIlong'], isolate: null });
  });

  it('isolates one part alone with what it attaches to, and shows all again', () => {
    expect(isolatePart('BIClong')).toEqual({ isolate: 'BIClong', hide: [] });
    expect(showAllParts()).toEqual({ hide: [], isolate: null });
  });
});

describe('part names from a link', () => {
  it('keep those the model has and name each one dropped', () => {
    const { patch, dropped } = keepKnownParts(parts({ select: 'FDS', hide: ['ulna', 'tibia', 'fibula'], isolate: 'BIClong' }), ARM);
    expect(patch).toEqual({ select: null, hide: ['ulna'] });
    expect(dropped).toEqual([['select', 'FDS'], ['hide', 'tibia'], ['hide', 'fibula']]);
    expect(keepKnownParts(parts({ select: 'BRA', isolate: 'humerus' }), ARM)).toEqual({ patch: {}, dropped: [] });
    expect(unknownParts(['BRA', 'x'], ARM)).toEqual(['x']);
  });
});
