//! Tests of where the replay's labels go.
import { describe, expect, it } from 'vitest';
import { layoutLabels, nameSpots, overlapArea, placeLabels, textBox, textWidth, HIDDEN_NAME_SHARE, NAME_EM, HAND_EM, type Box, type LabelScene } from './labels';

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

  // The palletizing example's 2 x 2 pallet, 100 units apart, drawn as the table's SVG has it.
  const pallet = [
    { id: 'pallet-1', at: { x: 50, y: -550 } },
    { id: 'pallet-2', at: { x: -50, y: -550 } },
    { id: 'pallet-3', at: { x: 50, y: -650 } },
    { id: 'pallet-4', at: { x: -50, y: -650 } },
  ];
  const named = (positions: LabelScene['positions'], f: number): LabelScene => ({
    ...scene({ x: 0, y: 300 }),
    positions,
    hands: [],
    font: f,
  });
  const nameBoxes = (s: LabelScene): Box[] => {
    const layout = layoutLabels(s);
    const size = s.font * NAME_EM;
    return s.positions.map((p) => {
      const spot = layout.names.get(p.id)!;
      return textBox(spot.x, spot.y, textWidth(p.id.length, size), size, spot.anchor);
    });
  };
  const square = (at: { x: number; y: number }): Box => ({ x: at.x - 36, y: at.y - 36, width: 72, height: 72 });

  it('offers a name its place under the square first, then beside and above it', () => {
    const spots = nameSpots({ x: 0, y: 0 }, 36, 54, 20);
    expect(spots[0]).toEqual({ x: 0, y: 54, anchor: 'middle' });
    expect(spots.slice(1).map((s) => s.anchor)).toEqual(['start', 'end', 'middle']);
    // None of them on the square itself.
    for (const s of spots) expect(overlapArea(textBox(s.x, s.y, 60, 20, s.anchor), square({ x: 0, y: 0 }))).toBe(0);
  });

  it('keeps every name under its square when they do not run into each other', () => {
    const s = named(pallet, 20);
    const layout = layoutLabels(s);
    for (const p of pallet) expect(layout.names.get(p.id)).toEqual({ x: p.at.x, y: p.at.y + 54, anchor: 'middle' });
  });

  it("moves a pallet's names apart when drawn too small for them to sit side by side", () => {
    // At this scale "pallet-4" is wider than the 100 units between the pallet's places.
    const s = named(pallet, 32);
    expect(textWidth('pallet-4'.length, 32 * NAME_EM)).toBeGreaterThan(100);
    const boxes = nameBoxes(s);
    boxes.forEach((a, i) =>
      boxes.forEach((b, j) => {
        if (i !== j) expect(overlapArea(a, b)).toBe(0);
      }),
    );
    // A name that left its usual place covers no other position's square.
    const layout = layoutLabels(s);
    const moved = pallet.filter((p) => layout.names.get(p.id)!.y !== p.at.y + 54);
    expect(moved.length).toBeGreaterThan(0);
    for (const p of moved) {
      const i = pallet.indexOf(p);
      for (const q of pallet) if (q !== p) expect(overlapArea(boxes[i], square(q.at))).toBe(0);
    }
  });

  it('alternates the names of a crowded row under and above it, the last one beside it', () => {
    const row = [0, 1, 2, 3].map((i) => ({ id: `feeder-${i + 1}`, at: { x: i * 100, y: 0 } }));
    const layout = layoutLabels(named(row, 32));
    const side = (p: (typeof row)[number]) => {
      const spot = layout.names.get(p.id)!;
      return spot.anchor !== 'middle' ? 'beside' : spot.y > p.at.y ? 'under' : 'above';
    };
    // Between two squares of the row a name would read as either one's: only the end is free.
    expect(row.map(side)).toEqual(['under', 'above', 'under', 'beside']);
  });
});

describe('crowded names', () => {
  const scene = (font: number): LabelScene => ({
    positions: [0, 1, 2].flatMap((r) => [0, 1, 2, 3].map((c) => ({ id: `fixture-${r * 4 + c + 1}`, at: { x: c * 60, y: r * 60 } }))),
    names: true,
    placeHalf: 22,
    nameBaseline: 34,
    robots: [],
    seen: [],
    hands: [],
    handRadius: 50,
    font,
    view: { x: -400, y: -400, width: 1200, height: 1200 },
  });
  const boxesOf = (s: LabelScene) => {
    const layout = layoutLabels(s);
    const size = s.font * NAME_EM;
    return [...layout.names].map(([id, spot]) => textBox(spot.x, spot.y, textWidth(id.length, size), size, spot.anchor));
  };

  it('leave out a name that would run into another wherever it went, and draw the rest apart', () => {
    // A 4 x 3 grid 60 units apart, with names wider than that: as in an imported graph's cell.
    const s = scene(40);
    const boxes = boxesOf(s);
    expect(boxes.length).toBeGreaterThan(0);
    expect(boxes.length).toBeLessThan(12);
    boxes.forEach((a, i) =>
      boxes.forEach((b, j) => {
        if (i !== j) expect(overlapArea(a, b)).toBeLessThanOrEqual(HIDDEN_NAME_SHARE * a.width * a.height);
      }),
    );
  });
  it('draw every name where there is room', () => {
    expect(layoutLabels(scene(6)).names.size).toBe(12);
  });
});
