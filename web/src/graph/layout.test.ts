//! Tests of the graph layout and new-node placement.
import ELK from 'elkjs/lib/elk.bundled.js';
import { describe, expect, it } from 'vitest';
import { elkGraph, GOAL_ID, layoutGraph, OP_HEIGHT, OP_WIDTH, PACK_ABOVE, placeNear, quickLayout, START_ID, terminalPositions } from './layout';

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
