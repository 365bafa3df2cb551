//! Tests of new model file names.
import { describe, expect, it } from 'vitest';
import { modelPath } from './paths';

describe('model paths', () => {
  it('adds .xml and trims', () => {
    expect(modelPath(' my-task ')).toBe('my-task.xml');
    expect(modelPath('a.XML')).toBe('a.XML');
    expect(modelPath('sub\\b')).toBe('sub/b.xml');
    expect(modelPath('/abs')).toBe('abs.xml');
    expect(modelPath('  ')).toBe('');
  });
});
