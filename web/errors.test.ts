import { describe, expect, it } from 'vitest';
import { errorMessage } from './errors';

describe('errorMessage', () => {
  it('reads the message of an Error, as the wasm viewer throws them (JsError)', () => {
    expect(errorMessage(new Error('bad.obj: line 3: face index 0'))).toBe('bad.obj: line 3: face index 0');
    expect(errorMessage(new TypeError('not a function'))).toBe('not a function');
  });

  it('takes a thrown string as it is, and anything else as its text', () => {
    expect(errorMessage('shading: unknown value')).toBe('shading: unknown value');
    expect(errorMessage(42)).toBe('42');
    expect(errorMessage(null)).toBe('null');
  });
});
