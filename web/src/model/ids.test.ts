//! Tests of fresh id generation and of following an element through a rename.
import { describe, expect, it } from 'vitest';
import { palletizing } from '../test/fixtures';
import { edgeEnds, edgeTargetId, followSelection, freshId, freshIds, renamed, sanitize } from './ids';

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

describe('renamed', () => {
  it('pairs the one id that changed at its index', () => {
    expect(renamed(['a', 'b', 'c'], ['a', 'bee', 'c'])).toEqual(new Map([['bee', 'b']]));
  });
  it('finds nothing when an operation was added, removed or the ids swapped places', () => {
    expect(renamed(['a', 'b'], ['a', 'b', 'c']).size).toBe(0);
    expect(renamed(['a', 'b', 'c'], ['a', 'c']).size).toBe(0);
    expect(renamed(['a', 'b'], ['b', 'a']).size).toBe(0);
  });
  it('does not take a new id that was already there for a rename', () => {
    expect(renamed(['a', 'b'], ['a', 'a']).size).toBe(0);
  });
});

describe('followSelection', () => {
  const renamedOp = () => {
    const m = JSON.parse(JSON.stringify(palletizing)) as typeof palletizing;
    m.operations.find((o) => o.id === 'bottle-2')!.id = 'second-bottle';
    for (const e of m.edges) if (e.from === 'bottle-2') e.from = 'second-bottle';
    return m;
  };
  it('follows an operation and its edges through a rename, and back through its undo', () => {
    const after = renamedOp();
    expect(followSelection({ kind: 'operation', id: 'bottle-2' }, palletizing, after)).toEqual({ kind: 'operation', id: 'second-bottle' });
    expect(followSelection({ kind: 'edge', id: 'bottle-2->lid-2' }, palletizing, after)).toEqual({ kind: 'edge', id: 'second-bottle->lid-2' });
    expect(followSelection({ kind: 'operation', id: 'second-bottle' }, after, palletizing)).toEqual({ kind: 'operation', id: 'bottle-2' });
  });
  it('keeps a selection whose element is still there, and drops one whose element is gone', () => {
    const sel = { kind: 'object' as const, id: 'lid-1' };
    expect(followSelection(sel, palletizing, renamedOp())).toBe(sel);
    const without = JSON.parse(JSON.stringify(palletizing)) as typeof palletizing;
    without.positions = without.positions.filter((p) => p.id !== 'pallet-1');
    expect(followSelection({ kind: 'position', id: 'pallet-1' }, palletizing, without)).toBeNull();
  });
});

describe('edge target ids', () => {
  it('split back into the ends they were made of, a hyphen in an id included', () => {
    for (const [from, to] of [
      ['a', 'b'],
      ['place-1', 'stamp-2'],
      ['x-', '-y'],
    ] as const) {
      expect(edgeEnds(edgeTargetId(from, to))).toEqual([from, to]);
    }
  });
  it('give an empty second end for an id without an arrow', () => {
    expect(edgeEnds('a')).toEqual(['a', '']);
  });
});
