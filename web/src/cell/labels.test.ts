//! Tests of where the replay's labels go.
import { describe, expect, it } from 'vitest';
import { layoutLabels, overlapArea, placeLabels, textBox, textWidth, NAME_EM, HAND_EM, type LabelScene } from './labels';

const view = { x: -1000, y: -1000, width: 2000, height: 2000 };

describe('label placement', () => {
  it('measures overlaps', () => {
    expect(overlapArea({ x: 0, y: 0, width: 10, height: 10 }, { x: 5, y: 5, width: 10, height: 10 })).toBe(25);
    expect(overlapArea({ x: 0, y: 0, width: 10, height: 10 }, { x: 10, y: 0, width: 10, height: 10 })).toBe(0);
  });

  it('keeps the first candidate unless something is in its way', () => {
    const a = { x: 0, y: 0, width: 10, height: 10 };
    const b = { x: 50, y: 0, width: 10, height: 10 };
    expect(placeLabels([[a, b]], [], view)).toEqual([0]);
    expect(placeLabels([[a, b]], [{ box: a, weight: 1 }], view)).toEqual([1]);
    // A label placed before is in the way of the next one.
    expect(placeLabels([[a], [a, b]], [], view)).toEqual([0, 1]);
    // Out of view costs more than covering a square.
    expect(placeLabels([[{ ...a, x: 1500 }, b]], [{ box: b, weight: 0.25 }], view)).toEqual([1]);
  });

  const font = 25;
  const scene = (hand: { x: number; y: number }): LabelScene => ({
    positions: [
      { id: 'pallet-1', at: { x: 50, y: -550 } },
      { id: 'pallet-3', at: { x: 50, y: -650 } },
      { id: 'bottle-in-4', at: { x: 400, y: -600 } },
    ],
    names: true,
    placeHalf: 36,
    nameBaseline: 54,
    robots: [],
    seen: [],
    hands: [{ id: 'human-1', at: hand, label: 'human-1: bottle-3' }],
    handRadius: 50,
    font,
    view,
  });

  it("moves a hand's label off a position name", () => {
    // A hand just left of bottle-in-4: to its right the label would cover that position's name.
    const s = scene({ x: 230, y: -600 + 54 - 4 });
    const spot = layoutLabels(s).hands.get('human-1');
    expect(spot).toBeDefined();
    const size = font * HAND_EM;
    const label = textBox(spot!.x, spot!.y, textWidth('human-1: bottle-3'.length, size), size, spot!.anchor);
    for (const p of s.positions) {
      const name = textBox(p.at.x, p.at.y + 54, textWidth(p.id.length, font * NAME_EM), font * NAME_EM, 'middle');
      expect(overlapArea(label, name)).toBe(0);
    }
    expect(spot!.anchor).not.toBe('start');
  });

  it("leaves a hand's label on the right when nothing is there", () => {
    expect(layoutLabels(scene({ x: 0, y: 300 })).hands.get('human-1')?.anchor).toBe('start');
  });

  it("keeps a seen tag in its square's corner, and moves it off a name", () => {
    const s: LabelScene = { ...scene({ x: 0, y: 300 }), seen: [{ position: 'pallet-1', at: { x: 50, y: -550 }, label: 'empty' }] };
    expect(layoutLabels(s).seen.get('pallet-1')).toEqual({ x: 50 - 34, y: -550 - 34 });
    // pallet-3's name sits 20 units lower, on pallet-1's top-left corner: the tag goes to another.
    const crowded: LabelScene = { ...s, positions: [s.positions[0], { id: 'pallet-3', at: { x: 30, y: -630 } }] };
    const at = layoutLabels(crowded).seen.get('pallet-1');
    expect(at).not.toEqual({ x: 50 - 34, y: -550 - 34 });
  });
});
