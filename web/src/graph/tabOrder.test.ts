//! Tests of the precedence graph's Tab order: boxes, then edges; on a large graph every operation.
import { describe, expect, it } from 'vitest';
import { tabSequence, tabTarget, virtualSequence, virtualTarget, type StopKind, type VirtualStop } from './tabOrder';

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

describe('tab order of a graph that draws only the boxes in view', () => {
  // Boxes are named by their operation, edges 'e1'.., the toolbar 'fit', the zoom buttons 'zoom-*'.
  const ops = ['a', 'b', 'c', 'd'];
  const opOf = (s: string) => (kind(s) === 'node' ? s : undefined);
  const after = (s: string) => s.startsWith('zoom');
  const seqOf = (stops: string[]) => virtualSequence(stops, kind, opOf, after, ops);
  const show = (seq: readonly VirtualStop<string>[]) => seq.map((s) => s.stop ?? `(${s.op})`);

  it('goes through every operation in the model order, drawn or not, then the edges drawn', () => {
    expect(show(seqOf(['fit', 'e1', 'b', 'c', 'zoom-in', 'zoom-out']))).toEqual(['fit', '(a)', 'b', 'c', '(d)', 'e1', 'zoom-in', 'zoom-out']);
  });

  it('is the small graph order when every box is drawn', () => {
    const small = tabSequence(doc, kind);
    expect(show(virtualSequence(doc, kind, opOf, after, ['a', 'b', 'c']))).toEqual(small);
  });

  it('puts the operations between the toolbar and the edges with no box drawn, or no edge either', () => {
    expect(show(seqOf(['fit', 'e1', 'zoom-in']))).toEqual(['fit', '(a)', '(b)', '(c)', '(d)', 'e1', 'zoom-in']);
    expect(show(seqOf(['fit', 'zoom-in']))).toEqual(['fit', '(a)', '(b)', '(c)', '(d)', 'zoom-in']);
  });

  it('lists a duplicate operation once, and keeps a drawn box the model no longer has', () => {
    const seq = virtualSequence(['fit', 'a', 'x', 'zoom-in'], kind, opOf, after, ['a', 'b', 'a']);
    expect(show(seq)).toEqual(['fit', 'a', '(b)', 'x', 'zoom-in']);
  });

  it('moves to an operation not drawn and on from it, both ways', () => {
    const seq = seqOf(['fit', 'e1', 'b', 'c', 'zoom-in']);
    expect(virtualTarget(seq, { stop: 'fit' }, kind, false)).toEqual({ op: 'a' });
    expect(virtualTarget(seq, { stop: 'c' }, kind, false)).toEqual({ op: 'd' });
    expect(virtualTarget(seq, { op: 'd' }, kind, false)).toEqual({ stop: 'e1' });
    expect(virtualTarget(seq, { op: 'a' }, kind, false)).toEqual({ stop: 'b', op: 'b' });
    expect(virtualTarget(seq, { stop: 'e1' }, kind, true)).toEqual({ op: 'd' });
    expect(virtualTarget(seq, { stop: 'b' }, kind, true)).toEqual({ op: 'a' });
    expect(virtualTarget(seq, { op: 'a' }, kind, true)).toEqual({ stop: 'fit' });
  });

  it('goes from the background to the first operation, leaves the ends to the browser', () => {
    const seq = seqOf(['fit', 'e1', 'c', 'zoom-in']);
    expect(virtualTarget(seq, null, kind, false)).toEqual({ op: 'a' });
    expect(virtualTarget(seq, null, kind, true)).toEqual({ stop: 'fit' });
    expect(virtualTarget(seq, { stop: 'zoom-in' }, kind, false)).toBeNull();
    expect(virtualTarget(seq, { stop: 'fit' }, kind, true)).toBeNull();
    // Focus on something that is no stop of the graph counts as the background.
    expect(virtualTarget(seq, { stop: 'elsewhere' }, kind, false)).toEqual({ op: 'a' });
  });
});
