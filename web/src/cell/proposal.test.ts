//! Tests of the goal-state proposals as shown and as kept.
import { describe, expect, it } from 'vitest';
import type { Edit } from '../api/types';
import { describeEdit, droppedWith, keptEdits } from './proposal';

const edits: Edit[] = [
  { kind: 'add_operation', id: 'place-a', template: 'pick-and-place', params: [['object', 'a'], ['from', 'p'], ['to', 'q']] },
  { kind: 'add_operation', id: 'place-b', template: 'pick-and-place', params: [['object', 'b'], ['from', 'r'], ['to', 'q']] },
  { kind: 'add_edge', from: 'place-a', to: 'place-b' },
];

describe('proposals', () => {
  it('says what each edit does', () => {
    expect(describeEdit(edits[0])).toBe('place-a: move a from p to q');
    expect(describeEdit(edits[2])).toBe('place-a before place-b');
  });
  it('keeps everything by default', () => {
    expect(keptEdits(edits, new Set())).toEqual(edits);
  });
  it('drops the edges of an unticked operation', () => {
    expect(keptEdits(edits, new Set([0]))).toEqual([edits[1]]);
    expect(keptEdits(edits, new Set([2]))).toEqual([edits[0], edits[1]]);
  });
  it('shows which edges go with an unticked operation', () => {
    expect([...droppedWith(edits, new Set([1]))]).toEqual([2]);
    expect([...droppedWith(edits, new Set([2]))]).toEqual([]);
  });
});
