//! Tests of the precedence graph's Tab order: boxes, then edges.
import { describe, expect, it } from 'vitest';
import { tabSequence, tabTarget, type StopKind } from './tabOrder';

// As React Flow lays the graph out in the document: toolbar, edges, boxes, its controls.
const doc = ['fit', 'e1', 'e2', 'a', 'b', 'c', 'zoom-in', 'zoom-out'];
const kind = (s: string): StopKind => (s.startsWith('e') && s.length === 2 ? 'edge' : s.length === 1 ? 'node' : 'other');

describe('tab order', () => {
  it('puts the edges right after the last box', () => {
    expect(tabSequence(doc, kind)).toEqual(['fit', 'a', 'b', 'c', 'e1', 'e2', 'zoom-in', 'zoom-out']);
  });

  it('leaves the order as it is without boxes', () => {
    expect(tabSequence(['fit', 'e1', 'zoom-in'], kind)).toEqual(['fit', 'e1', 'zoom-in']);
  });

  it('goes from the toolbar to the first box, from the last box to the first edge, and back', () => {
    const seq = tabSequence(doc, kind);
    expect(tabTarget(seq, 'fit', kind, false)).toBe('a');
    expect(tabTarget(seq, 'c', kind, false)).toBe('e1');
    expect(tabTarget(seq, 'e2', kind, false)).toBe('zoom-in');
    expect(tabTarget(seq, 'zoom-in', kind, true)).toBe('e2');
    expect(tabTarget(seq, 'e1', kind, true)).toBe('c');
    expect(tabTarget(seq, 'a', kind, true)).toBe('fit');
  });

  it('leaves the ends to the browser', () => {
    const seq = tabSequence(doc, kind);
    expect(tabTarget(seq, 'zoom-out', kind, false)).toBeNull();
    expect(tabTarget(seq, 'fit', kind, true)).toBeNull();
  });

  it('goes from the focused background to the first box, or back to the stop before it', () => {
    const seq = tabSequence(doc, kind);
    expect(tabTarget(seq, null, kind, false)).toBe('a');
    expect(tabTarget(seq, null, kind, true)).toBe('fit');
    expect(tabTarget(['fit'], null, kind, false)).toBeNull();
  });
});
