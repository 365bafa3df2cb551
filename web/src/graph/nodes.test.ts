//! Tests that the graph's nodes and edges are rebuilt per edit with unchanged objects reused.
import { describe, expect, it } from 'vitest';
import type { DiagnosticView, ModelView } from '../api/types';
import { indexDiagnostics } from '../model/diagnostics';
import { palletizing } from '../test/fixtures';
import { GOAL_ID, START_ID } from './layout';
import { IMPLICIT_EDGES_UP_TO, opNodeId, parseOpNodeId, reconcileEdges, reconcileNodes, type DataCache, type GraphEdge, type GraphNode, type OpNode } from './nodes';

const none = indexDiagnostics([]);
const at = { x: 0, y: 0 };

function build(model: ModelView, prev: GraphNode[], cache: DataCache, diags = none, positions = new Map()) {
  return reconcileNodes(prev, model, diags, {}, new Map(), positions, cache, at);
}

/** The palletizing model with lid-1 moved to another pallet place, as an edit would return it. */
function edited(): ModelView {
  const m: ModelView = JSON.parse(JSON.stringify(palletizing));
  m.operations.find((o) => o.id === 'lid-1')!.params[2][1] = 'pallet-2';
  return m;
}

describe('node reconciliation', () => {
  it('has start, every operation, and goal', () => {
    const nodes = build(palletizing, [], new Map());
    expect(nodes.map((n) => n.id)).toEqual([START_ID, ...palletizing.operations.map((o) => o.id), GOAL_ID]);
    const lid = nodes.find((n) => n.id === 'lid-1') as OpNode;
    expect(lid.data.object).toEqual({ id: 'lid-1', type: 'lid', color: '#f0f0f0' });
    expect(lid.data.params.map((p) => p.value)).toEqual(['lid-in-1', 'pallet-1']);
  });

  it('reuses every node object except the edited one', () => {
    const cache: DataCache = new Map();
    const first = build(JSON.parse(JSON.stringify(palletizing)), [], cache);
    const second = build(edited(), first, cache);
    const changed = second.filter((n, i) => n !== first[i]).map((n) => n.id);
    expect(changed).toEqual(['lid-1']);
  });

  it('rebuilds a node whose diagnostics changed and keeps its selection', () => {
    const cache: DataCache = new Map();
    const first = build(palletizing, [], cache).map((n) => (n.id === 'bottle-1' ? { ...n, selected: true } : n));
    const d: DiagnosticView = {
      severity: 'warning',
      code: 'W301',
      message: 'out of reach',
      help: null,
      line: 1,
      column: 1,
      path: '',
      target: { kind: 'operation', id: 'bottle-1', field: 'to' },
      related: [],
    };
    const second = build(palletizing, first, cache, indexDiagnostics([d]));
    const node = second.find((n) => n.id === 'bottle-1') as OpNode;
    expect(node).not.toBe(first.find((n) => n.id === 'bottle-1'));
    expect(node.selected).toBe(true);
    expect(node.data.severity).toBe('warning');
    expect(second.filter((n, i) => n !== first[i]).map((n) => n.id)).toEqual(['bottle-1']);
  });

  it('moves nodes to their recorded positions and forgets removed operations', () => {
    const cache: DataCache = new Map();
    const first = build(palletizing, [], cache);
    const positions = new Map([['lid-2', { x: 500, y: 40 }]]);
    const smaller = { ...palletizing, operations: palletizing.operations.filter((o) => o.id !== 'lid-4') };
    const second = build(smaller, first, cache, none, positions);
    expect(second.find((n) => n.id === 'lid-2')!.position).toEqual({ x: 500, y: 40 });
    expect(second.some((n) => n.id === 'lid-4')).toBe(false);
    expect(cache.has('lid-4')).toBe(false);
  });
});

describe('edge reconciliation', () => {
  it('draws model edges and the implicit start and goal edges', () => {
    const edges = reconcileEdges([], palletizing, none);
    const model = edges.filter((e) => !e.data!.implicit).map((e) => `${e.source}>${e.target}`);
    expect(model).toEqual(['bottle-1>lid-1', 'bottle-2>lid-2', 'bottle-3>lid-3', 'bottle-4>lid-4']);
    const implicit = edges.filter((e) => e.data!.implicit);
    expect(implicit.filter((e) => e.source === START_ID).map((e) => e.target)).toEqual([
      'bottle-1',
      'bottle-2',
      'bottle-3',
      'bottle-4',
    ]);
    expect(implicit.every((e) => e.selectable === false && e.deletable === false)).toBe(true);
  });

  it('reuses unchanged edges, draws a duplicate once and skips edges to unknown operations', () => {
    const first = reconcileEdges([], palletizing, none);
    const again = reconcileEdges(first, palletizing, none);
    expect(again).toBe(first);
    const odd = { ...palletizing, edges: [...palletizing.edges, palletizing.edges[0], { from: 'nope', to: 'lid-1' }] };
    const drawn: GraphEdge[] = reconcileEdges([], odd, none);
    expect(drawn.filter((e) => e.id === 'edge:bottle-1->lid-1')).toHaveLength(1);
    expect(drawn.some((e) => e.source === 'nope')).toBe(false);
  });
});

describe('large graphs', () => {
  it('draws no implicit edges above the limit', () => {
    const ops = Array.from({ length: IMPLICIT_EDGES_UP_TO + 1 }, (_, i) => ({
      ...palletizing.operations[0],
      id: `op-${i}`,
    }));
    const big = { ...palletizing, operations: ops, edges: [{ from: 'op-0', to: 'op-1' }] };
    const edges = reconcileEdges([], big, none);
    expect(edges.map((e) => e.id)).toEqual(['edge:op-0->op-1']);
  });
});

describe('a cycle', () => {
  it('marks every box and edge on it, not only the edge the checker underlines', () => {
    // palletizing has bottle-1 -> lid-1; the edge back closes a cycle.
    const m: ModelView = JSON.parse(JSON.stringify(palletizing));
    m.edges.push({ from: 'lid-1', to: 'bottle-1' });
    const d: DiagnosticView = {
      severity: 'error',
      code: 'E201',
      message: 'the precedence graph has a cycle: `bottle-1` -> `lid-1` -> `bottle-1`',
      help: null,
      line: 1,
      column: 1,
      path: "/task/precedence/edge[@from='lid-1'][@to='bottle-1']",
      target: { kind: 'edge', id: 'lid-1->bottle-1', field: null },
      related: [],
    };
    const index = indexDiagnostics([d]);
    const nodes = build(m, [], new Map(), index);
    const severity = (id: string) => (nodes.find((n) => n.id === id) as OpNode).data.severity;
    expect(severity('bottle-1')).toBe('error');
    expect(severity('lid-1')).toBe('error');
    expect(severity('bottle-2')).toBe(null);
    const edges = reconcileEdges([], m, index);
    const edge = (from: string, to: string) => edges.find((e) => e.id === `edge:${from}->${to}`)?.data?.severity;
    expect(edge('bottle-1', 'lid-1')).toBe('error');
    expect(edge('lid-1', 'bottle-1')).toBe('error');
    expect(edge('bottle-2', 'lid-2')).toBe(null);
    // Only the cycle's edges may be drawn round the boxes (ModelEdge).
    const onCycle = (from: string, to: string) => edges.find((e) => e.id === `edge:${from}->${to}`)?.data?.onCycle;
    expect([onCycle('bottle-1', 'lid-1'), onCycle('lid-1', 'bottle-1'), onCycle('bottle-2', 'lid-2')]).toEqual([true, true, false]);
  });
});

describe('operations that share an id (E101)', () => {
  /** palletizing with lid-1 written twice, the second at another place, on lines 10 and 20. */
  function twice(): ModelView {
    const m: ModelView = JSON.parse(JSON.stringify(palletizing));
    const first = m.operations.find((o) => o.id === 'lid-1')!;
    Object.assign(first, { line: 10, end_line: 10 });
    m.operations.push({ ...first, params: [['object', 'lid-2'], ['from', 'lid-in-2'], ['to', 'pos-9']], line: 20, end_line: 21 });
    return m;
  }
  const diag = (line: number, code: string, field: string | null): DiagnosticView => ({
    severity: 'error', code, message: code, help: null, line, column: 1, path: '',
    target: { kind: 'operation', id: 'lid-1', field }, related: [],
  });

  it('draws each one, the later ones under their own node ids', () => {
    const nodes = build(twice(), [], new Map());
    const lids = nodes.filter((n) => n.type === 'op' && n.data.id === 'lid-1') as OpNode[];
    expect(lids.map((n) => n.id)).toEqual(['lid-1', opNodeId('lid-1', 1)]);
    expect(lids.map((n) => n.data.copy)).toEqual([null, 2]);
    expect(lids[1].data.params.map((p) => p.value)).toEqual(['lid-in-2', 'pos-9']);
    expect(parseOpNodeId(lids[1].id)).toEqual({ id: 'lid-1', copy: 2 });
    expect(parseOpNodeId('lid-1')).toEqual({ id: 'lid-1', copy: null });
  });

  it("puts each problem on the operation whose lines it stands on, the rest on the first", () => {
    const diags = indexDiagnostics([diag(20, 'E101', 'id'), diag(21, 'E105', 'to'), diag(40, 'E203', null)]);
    const nodes = build(twice(), [], new Map(), diags);
    const [first, second] = nodes.filter((n) => n.type === 'op' && n.data.id === 'lid-1') as OpNode[];
    expect(second.data.problems).toEqual(['E101 E101', 'E105 E105']);
    expect(first.data.problems).toEqual(['E203 E203']);
  });
});

