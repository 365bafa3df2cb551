//! Tests of where the replay's labels go.
import { describe, expect, it } from 'vitest';
import { layoutLabels, nameSpots, overlapArea, placeLabels, placeOrLeaveOut, textBox, textWidth, HIDDEN_NAME_SHARE, NAME_EM, HAND_EM, type Box, type LabelScene } from './labels';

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

describe("a crowd's hands", () => {
  const font = 25;
  // Twenty people, their hands 30 units apart round a 2 x 2 pallet: as in a replay of a big team.
  const pallet = [
    { id: 'pallet-1', at: { x: 50, y: -550 } },
    { id: 'pallet-2', at: { x: -50, y: -550 } },
    { id: 'pallet-3', at: { x: 50, y: -650 } },
    { id: 'pallet-4', at: { x: -50, y: -650 } },
  ];
  const crowd = Array.from({ length: 20 }, (_, i) => ({
    id: `human-${i + 1}`,
    at: { x: -150 + (i % 5) * 30, y: -700 + Math.floor(i / 5) * 30 },
    label: `human-${i + 1}: bottle-${i + 1}`,
    active: i % 3 === 0,
  }));
  const scene: LabelScene = {
    positions: pallet,
    names: true,
    placeHalf: 36,
    nameBaseline: 54,
    robots: [],
    seen: [{ position: 'pallet-1', at: pallet[0].at, label: 'empty' }],
    hands: crowd,
    handRadius: 50,
    font,
    view,
  };
  const size = font * HAND_EM;
  const handBox = (layout: ReturnType<typeof layoutLabels>, id: string): Box => {
    const h = crowd.find((c) => c.id === id)!;
    const spot = layout.hands.get(id)!;
    return textBox(spot.x, spot.y, textWidth(h.label.length, size), size, spot.anchor);
  };

  it('leaves out the labels that have no room, and the ones drawn touch no other text', () => {
    const layout = layoutLabels(scene);
    const shown = [...layout.hands.keys()];
    expect(shown.length).toBeGreaterThan(0);
    expect(shown.length).toBeLessThan(20);
    const boxes = shown.map((id) => handBox(layout, id));
    const names = [...layout.names].map(([id, spot]) => textBox(spot.x, spot.y, textWidth(id.length, font * NAME_EM), font * NAME_EM, spot.anchor));
    boxes.forEach((a, i) => {
      boxes.forEach((b, j) => {
        if (i !== j) expect(overlapArea(a, b)).toBe(0);
      });
      for (const n of names) expect(overlapArea(a, n)).toBe(0);
    });
  });

  it('shows the same labels for the same frame, those at work first', () => {
    const a = layoutLabels(scene);
    const b = layoutLabels({ ...scene, hands: [...crowd] });
    expect([...b.hands]).toEqual([...a.hands]);
    // The first person at work keeps a label even though idle people come before them in the list.
    const idleFirst = [...crowd.filter((c) => !c.active), ...crowd.filter((c) => c.active)];
    expect(layoutLabels({ ...scene, hands: idleFirst }).hands.has('human-1')).toBe(true);
  });

  it('keeps every label of a few people apart from each other', () => {
    const few = { ...scene, hands: crowd.filter((_, i) => i % 7 === 0) };
    expect(layoutLabels(few).hands.size).toBe(few.hands.length);
  });
});

describe("a hand's label beside a name", () => {
  // A frame of the palletizing replay with one person (1400 x 900): the hand just right of
  // pallet-4, whose name had moved to the left of its square. The label went left of the
  // hand, its line right under the name's: "pallet-4" over "human-1" read as one label.
  const at = (x: number, y: number) => ({ x: -y * 1000, y: -x * 1000 });
  const places: [string, number, number][] = [
    ['bottle-in-1', 0.3, -0.4], ['bottle-in-2', 0.4, -0.4], ['bottle-in-3', 0.5, -0.4], ['bottle-in-4', 0.6, -0.4],
    ['lid-in-1', 0.3, 0.4], ['lid-in-2', 0.4, 0.4], ['lid-in-3', 0.5, 0.4], ['lid-in-4', 0.6, 0.4],
    ['pallet-1', 0.55, -0.05], ['pallet-2', 0.55, 0.05], ['pallet-3', 0.65, -0.05], ['pallet-4', 0.65, 0.05],
  ];
  const font = 25.5914;
  const scene: LabelScene = {
    positions: places.map(([id, x, y]) => ({ id, at: at(x, y) })),
    names: true,
    placeHalf: 36,
    nameBaseline: 54,
    robots: [{ id: 'robot-1', at: at(0, 0) }],
    seen: [],
    hands: [{ id: 'human-1', at: { x: -37.65, y: -629.04 }, label: 'human-1' }],
    handRadius: 50,
    font,
    view: { x: -1072.6, y: -1030, width: 2145.2, height: 1190 },
  };

  it('keeps a line of room between them', () => {
    const layout = layoutLabels(scene);
    const spot = layout.hands.get('human-1');
    expect(spot).toBeDefined();
    const size = font * HAND_EM;
    const label = textBox(spot!.x, spot!.y, textWidth('human-1'.length, size), size, spot!.anchor);
    const gap = size * 0.15;
    const near = { x: label.x - gap, y: label.y - gap, width: label.width + 2 * gap, height: label.height + 2 * gap };
    for (const [id, name] of layout.names) {
      const box = textBox(name.x, name.y, textWidth(id.length, font * NAME_EM), font * NAME_EM, name.anchor);
      expect(overlapArea(near, box), `human-1's label and ${id}'s name`).toBe(0);
    }
  });
});

describe('placing or leaving out', () => {
  const a = { x: 0, y: 0, width: 10, height: 10 };
  const b = { x: 50, y: 0, width: 10, height: 10 };
  it('leaves out a label that runs into text wherever it goes, and lets the next one have its room', () => {
    expect(placeOrLeaveOut([[a], [a, b]], [], [], view)).toEqual([0, 1]);
    expect(placeOrLeaveOut([[a], [a]], [], [], view)).toEqual([0, null]);
    expect(placeOrLeaveOut([[a], [a, b]], [], [{ box: a, weight: 1 }], view)).toEqual([null, 1]);
    // Taken in another order, the second label gets the place first.
    expect(placeOrLeaveOut([[a], [a]], [], [], view, [1, 0])).toEqual([null, 0]);
    // Covering a square is no reason to leave a label out.
    expect(placeOrLeaveOut([[a]], [{ box: a, weight: 0.25 }], [], view)).toEqual([0]);
  });
});
