//! Tests of the graph layout and new-node placement.
import ELK from 'elkjs/lib/elk.bundled.js';
import { describe, expect, it } from 'vitest';
import { elkGraph, GOAL_ID, layoutGraph, OP_HEIGHT, OP_WIDTH, PACK_ABOVE, PLACE_GAP_X, PLACE_GAP_Y, placeNear, quickLayout, START_ID, terminalPositions } from './layout';

describe('layout', () => {
  it('adds start and goal edges to the operations without predecessors or successors', () => {
    const g = elkGraph({ ops: [{ id: 'a' }, { id: 'b' }, { id: 'c' }], edges: [{ from: 'a', to: 'b' }] });
    const pairs = (g.edges ?? []).map((e) => `${e.sources[0]}>${e.targets[0]}`);
    expect(pairs.sort()).toEqual(
      ['a>b', `${START_ID}>a`, `${START_ID}>c`, `b>${GOAL_ID}`, `c>${GOAL_ID}`].sort(),
    );
  });

  it('ignores edges naming unknown operations or loops', () => {
    const g = elkGraph({ ops: [{ id: 'a' }], edges: [{ from: 'a', to: 'zz' }, { from: 'a', to: 'a' }] });
    expect((g.edges ?? []).length).toBe(2);
  });

  it('lays out left to right in precedence order, cycles included', async () => {
    const elk = new ELK();
    const pos = await layoutGraph(elk, {
      ops: [{ id: 'a' }, { id: 'b' }, { id: 'c' }],
      edges: [
        { from: 'a', to: 'b' },
        { from: 'b', to: 'c' },
      ],
    });
    expect(pos.get(START_ID)!.x).toBeLessThan(pos.get('a')!.x);
    expect(pos.get('a')!.x).toBeLessThan(pos.get('b')!.x);
    expect(pos.get('b')!.x).toBeLessThan(pos.get('c')!.x);
    expect(pos.get('c')!.x).toBeLessThan(pos.get(GOAL_ID)!.x);
    const cyclic = await layoutGraph(elk, {
      ops: [{ id: 'a' }, { id: 'b' }],
      edges: [
        { from: 'a', to: 'b' },
        { from: 'b', to: 'a' },
      ],
    });
    expect(cyclic.size).toBe(4);
  });

  it('places a new node on a free spot near the centre', () => {
    expect(placeNear({ x: 500, y: 300 }, [])).toEqual({ x: 500 - OP_WIDTH / 2, y: 300 - OP_HEIGHT / 2 });
    const taken = [{ x: 500 - OP_WIDTH / 2, y: 300 - OP_HEIGHT / 2 }];
    const p = placeNear({ x: 500, y: 300 }, taken);
    expect(Math.abs(p.x - taken[0].x) >= OP_WIDTH || Math.abs(p.y - taken[0].y) >= OP_HEIGHT).toBe(true);
  });

  it('fills the view from the first box rightwards and down, with room for the dots between', () => {
    const placed: { x: number; y: number }[] = [];
    for (let i = 0; i < 5; i++) placed.push(placeNear({ x: 500, y: 300 }, placed));
    const [first] = placed;
    const cells = placed.map((p) => [(p.x - first!.x) / (OP_WIDTH + PLACE_GAP_X), (p.y - first!.y) / (OP_HEIGHT + PLACE_GAP_Y)]);
    expect(cells).toEqual([
      [0, 0],
      [1, 0],
      [0, 1],
      [-1, 0],
      [0, -1],
    ]);
    expect(PLACE_GAP_X).toBeGreaterThanOrEqual(40);
  });

  it('puts a box not joined to the one placed before it under that one, when asked', () => {
    const first = placeNear({ x: 500, y: 300 }, []);
    expect(placeNear({ x: 500, y: 300 }, [first], undefined, true)).toEqual({ x: first.x, y: first.y + OP_HEIGHT + PLACE_GAP_Y });
    expect(placeNear({ x: 500, y: 300 }, [first])).toEqual({ x: first.x + OP_WIDTH + PLACE_GAP_X, y: first.y });
  });

  it('keeps a new box in view while there is room there', () => {
    // A view one box wide and three high, centred on the first box.
    const view = { x: 500 - 370, y: 300 - 280, width: 740, height: 560 };
    const placed: { x: number; y: number }[] = [];
    for (let i = 0; i < 3; i++) placed.push(placeNear({ x: 500, y: 300 }, placed, view));
    for (const p of placed) {
      expect(p.x).toBeGreaterThanOrEqual(view.x);
      expect(p.x + OP_WIDTH).toBeLessThanOrEqual(view.x + view.width);
      expect(p.y).toBeGreaterThanOrEqual(view.y);
      expect(p.y + OP_HEIGHT).toBeLessThanOrEqual(view.y + view.height);
    }
    // The box in the middle, then below and above it: beside it there is no room in view.
    expect(placed.map((p) => p.y - placed[0]!.y)).toEqual([0, OP_HEIGHT + PLACE_GAP_Y, -(OP_HEIGHT + PLACE_GAP_Y)]);
    // Once the view is full, the nearest free spot outside it: on the right.
    expect(placeNear({ x: 500, y: 300 }, placed, view)).toEqual({ x: placed[0]!.x + OP_WIDTH + PLACE_GAP_X, y: placed[0]!.y });
    const many: { x: number; y: number }[] = [];
    for (let i = 0; i < 12; i++) many.push(placeNear({ x: 500, y: 300 }, many, view));
    expect(new Set(many.map((p) => `${p.x},${p.y}`)).size).toBe(12);
  });
});

describe('quick layout', () => {
  it('puts each operation a column after its latest predecessor', () => {
    const pos = quickLayout({
      ops: [{ id: 'a' }, { id: 'b' }, { id: 'c' }, { id: 'd' }],
      edges: [
        { from: 'a', to: 'b' },
        { from: 'b', to: 'c' },
        { from: 'a', to: 'c' },
      ],
    });
    expect(pos.get('a')!.x).toBe(pos.get('d')!.x);
    expect(pos.get('a')!.y).not.toBe(pos.get('d')!.y);
    expect(pos.get('b')!.x).toBeGreaterThan(pos.get('a')!.x);
    expect(pos.get('c')!.x).toBeGreaterThan(pos.get('b')!.x);
    expect(pos.get(GOAL_ID)!.x).toBeGreaterThan(pos.get('c')!.x);
    expect(pos.get(START_ID)!.x).toBeLessThan(pos.get('a')!.x);
  });

  it('still places operations on a cycle', () => {
    const pos = quickLayout({
      ops: [{ id: 'a' }, { id: 'b' }],
      edges: [
        { from: 'a', to: 'b' },
        { from: 'b', to: 'a' },
      ],
    });
    expect(pos.size).toBe(4);
  });
});

describe('large graphs and the end nodes', () => {
  it('packs a large graph without start and goal', async () => {
    const ops = Array.from({ length: PACK_ABOVE + 1 }, (_, i) => ({ id: `op-${i}` }));
    const g = elkGraph({ ops, edges: [{ from: 'op-0', to: 'op-1' }] });
    expect(g.children!.some((c) => c.id === START_ID || c.id === GOAL_ID)).toBe(false);
    expect(g.edges).toHaveLength(1);
    const pos = await layoutGraph(new ELK(), { ops, edges: [] });
    const xs = new Set([...pos.values()].map((p) => p.x));
    // Packed into a rectangle: many columns, not one endless one.
    expect(xs.size).toBeGreaterThan(3);
    const ends = terminalPositions(pos.values());
    for (const p of pos.values()) {
      expect(ends.start.x).toBeLessThan(p.x);
      expect(ends.goal.x).toBeGreaterThan(p.x);
    }
  });

  it('puts start and goal side by side when there are no operations', () => {
    const ends = terminalPositions([]);
    expect(ends.goal.x).toBeGreaterThan(ends.start.x);
    expect(ends.goal.y).toBe(ends.start.y);
  });
});
