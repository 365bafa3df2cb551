//! Tests of fresh id generation.
import { describe, expect, it } from 'vitest';
import { freshId, freshIds, sanitize } from './ids';

describe('fresh ids', () => {
  it('takes the first free number', () => {
    expect(freshId([], 'pos')).toBe('pos-1');
    expect(freshId(['pos-1', 'pos-3'], 'pos')).toBe('pos-2');
  });
  it('gives distinct ids in one batch', () => {
    expect(freshIds(['op-2'], 'op', 3)).toEqual(['op-1', 'op-3', 'op-4']);
  });
  it('turns names into id-friendly prefixes', () => {
    expect(sanitize(' Pick and Place ')).toBe('pick-and-place');
    expect(sanitize('Bouteille-É')).toBe('bouteille-é');
    expect(sanitize('日本 ok')).toBe('日本-ok');
    expect(freshId([], '!!!')).toBe('item-1');
  });
});
