//! What names an element, asked before it is deleted.
import { describe, expect, it } from 'vitest';
import { palletizing } from '../test/fixtures';
import { deletionLeaves, listed, operationsNaming } from './uses';

const templates = [
  {
    name: 'pick-and-place',
    description: '',
    params: [
      { name: 'object', kind: 'object' as const, help: '' },
      { name: 'from', kind: 'position' as const, help: '' },
      { name: 'to', kind: 'position' as const, help: '' },
    ],
  },
];

describe('uses', () => {
  it('finds the operations whose parameters of that kind name the element', () => {
    expect(operationsNaming(palletizing, templates, 'position', 'pallet-1')).toEqual(['bottle-1', 'lid-1']);
    expect(operationsNaming(palletizing, templates, 'object', 'lid-1')).toEqual(['lid-1']);
    // An object id is not a position parameter, even where the two ids are the same text.
    expect(operationsNaming(palletizing, templates, 'position', 'lid-1')).toEqual([]);
  });
  it('says what a deletion would leave naming the element', () => {
    expect(deletionLeaves(palletizing, templates, 'position', 'bottle-in-1')).toBe('operation bottle-1 uses it, and bottle-1 lies there');
    expect(deletionLeaves(palletizing, templates, 'object_type', 'lid')).toBe('lid-1, lid-2 and 2 more are of this type');
    expect(deletionLeaves({ ...palletizing, operations: [] }, templates, 'object', 'lid-1')).toBe(null);
  });
  it('lists a few ids and counts the rest', () => {
    expect([listed([]), listed(['a']), listed(['a', 'b']), listed(['a', 'b', 'c']), listed(['a', 'b', 'c', 'd'])]).toEqual([
      '',
      'a',
      'a and b',
      'a, b and c',
      'a, b and 2 more',
    ]);
  });
});
