//! Tests of which of overlapping positions a press grabs and a click selects.
import { describe, expect, it } from 'vitest';
import { clickSelects, drawOrder, grabbed, overlapping, positionsUnder } from './picking';

const HALF = 0.036;
// Three positions on one spot, one a little off it, and one far away.
const pile = [
  { id: 'a', x: 0.4, y: 0.1 },
  { id: 'b', x: 0.4, y: 0.1 },
  { id: 'c', x: 0.41, y: 0.1 },
  { id: 'far', x: 0.6, y: -0.2 },
];

describe('picking overlapping positions', () => {
  it('lists what is under the pointer, the last drawn first', () => {
    expect(positionsUnder(pile, { x: 0.4, y: 0.1 }, HALF)).toEqual(['c', 'b', 'a']);
    // Past the edge of a and b, still on c, which lies 1 cm further up.
    expect(positionsUnder(pile, { x: 0.44, y: 0.1 }, HALF)).toEqual(['c']);
    expect(positionsUnder(pile, { x: 0.5, y: 0 }, HALF)).toEqual([]);
  });

  it('grabs the selected position when it is under the pointer, else the top one', () => {
    const under = ['c', 'b', 'a'];
    expect(grabbed(under, null, 'c')).toBe('c');
    expect(grabbed(under, 'a', 'c')).toBe('a');
    expect(grabbed(under, 'far', 'c')).toBe('c');
    expect(grabbed([], null, 'c')).toBe('c');
  });

  it('goes down the pile one click after the other, and back to the top', () => {
    const at = { x: 0.4, y: 0.1 };
    let selected: string | null = null;
    const seen: string[] = [];
    for (let i = 0; i < 4; i++) {
      // The selected square drawn on top changes the drawing, not the pile's order.
      const order = drawOrder(pile, selected);
      selected = clickSelects(positionsUnder(pile, at, HALF), selected, order[order.length - 1].id);
      seen.push(selected);
    }
    expect(seen).toEqual(['c', 'b', 'a', 'c']);
  });

  it('selects the top one on a click where the selected one is not', () => {
    expect(clickSelects(['c', 'b', 'a'], 'far', 'c')).toBe('c');
    // A single square: clicking it again keeps it selected.
    expect(clickSelects(['far'], 'far', 'far')).toBe('far');
  });

  it('draws the selected position last', () => {
    expect(drawOrder(pile, 'a').map((p) => p.id)).toEqual(['b', 'c', 'far', 'a']);
    expect(drawOrder(pile, null).map((p) => p.id)).toEqual(['a', 'b', 'c', 'far']);
    expect(drawOrder(pile, 'gone').map((p) => p.id)).toEqual(['a', 'b', 'c', 'far']);
  });

  it('names the positions each square overlaps', () => {
    const o = overlapping(pile, HALF);
    expect(o.get('a')).toEqual(['b', 'c']);
    expect(o.get('c')).toEqual(['a', 'b']);
    expect(o.has('far')).toBe(false);
    // Side by side, 10 cm apart as the task format advises: no overlap.
    expect(overlapping([{ id: 'p', x: 0, y: 0 }, { id: 'q', x: 0.1, y: 0 }], HALF).size).toBe(0);
  });
});
