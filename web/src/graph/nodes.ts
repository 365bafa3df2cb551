//! The precedence graph as React Flow nodes and edges, rebuilt per edit but reusing every
//! node and edge object whose content did not change, so React redraws only what changed.
import type { Edge, Node } from '@xyflow/react';
import type { DiagnosticView, Fault, ModelView, OpConditions, OperationView, Severity } from '../api/types';
import { diagnosticsOf, onLinesOf, reachWarnings, worst, type DiagnosticIndex } from '../model/diagnostics';
import { edgeTargetId } from '../model/ids';
import { cycleOf } from './cycles';
import { GOAL_ID, START_ID, terminalPositions, type XY } from './layout';

/** The checker's code for a cycle of the precedence graph. */
const CYCLE = 'E201';

/**
 * The operations on a cycle, when the checker found one: it underlines only the edge that
 * closes the cycle, and the boxes and edges of the whole cycle are marked with it.
 */
function cycles(model: ModelView, index: DiagnosticIndex): { on: Map<string, number>; problem: DiagnosticView | null } {
  const problem = index.all.find((d) => d.code === CYCLE) ?? null;
  if (!problem) return { on: new Map(), problem };
  return { on: cycleOf(model.operations.map((o) => o.id), model.edges), problem };
}

export interface OpParam {
  name: string;
  value: string;
  /** The value names nothing of the model (a typo, or an id since removed). */
  unknown: boolean;
}

export interface OpData extends Record<string, unknown> {
  id: string;
  /** For the second and later operations of one id (E101): which one, counting from 1. */
  copy: number | null;
  template: string;
  /** The object the operation handles, drawn as a block in its type's colour. */
  object: { id: string; type: string | null; color: string | null } | null;
  params: OpParam[];
  conditions: OpConditions | null;
  severity: Severity | null;
  problems: string[];
  faults: string[];
  hints: string[];
}

export interface TerminalData extends Record<string, unknown> {
  label: string;
  role: 'start' | 'goal';
}

export type OpNode = Node<OpData, 'op'>;
export type TerminalNode = Node<TerminalData, 'terminal'>;
export type GraphNode = OpNode | TerminalNode;

/** Lookups shared by all operations of one document. */
export interface ModelLookups {
  objectType: Map<string, string>;
  typeColor: Map<string, string>;
  positions: Set<string>;
}

export function lookups(model: ModelView): ModelLookups {
  return {
    objectType: new Map(model.objects.map((o) => [o.id, o.type] as const)),
    typeColor: new Map(model.object_types.map((t) => [t.id, t.color] as const)),
    positions: new Set(model.positions.map((p) => p.id)),
  };
}

function shortProblem(d: DiagnosticView): string {
  return `${d.code} ${d.message}`;
}

export function opData(
  op: OperationView,
  l: ModelLookups,
  conditions: OpConditions | undefined,
  diagnostics: readonly DiagnosticView[],
  faults: readonly Fault[] | undefined,
  copy: number | null = null,
): OpData {
  const objectId = op.params.find(([n]) => n === 'object')?.[1] ?? null;
  const type = objectId ? (l.objectType.get(objectId) ?? null) : null;
  const hints: string[] = [];
  if (op.robot_duration_s !== null) hints.push(`robot ${op.robot_duration_s} s`);
  if (op.human_duration_s !== null) hints.push(`human ${op.human_duration_s} s`);
  if (op.capability !== null) hints.push(op.capability);
  return {
    id: op.id,
    copy,
    template: op.template,
    object: objectId ? { id: objectId, type, color: type ? (l.typeColor.get(type) ?? null) : null } : null,
    params: op.params
      .filter(([n]) => n !== 'object')
      .map(([name, value]) => ({ name, value, unknown: !l.positions.has(value) && !l.objectType.has(value) })),
    conditions: conditions ?? null,
    severity: worst(diagnostics),
    problems: diagnostics.map(shortProblem),
    faults: (faults ?? []).map((f) => `${f.kind.replace(/_/g, ' ')} at ${f.t_s.toFixed(1)} s: ${f.message}`),
    hints,
  };
}

/** Node data by node id with a content signature, kept between edits. */
export type DataCache = Map<string, { sig: string; data: OpData }>;

/** The data object of a node: the cached one when its content is the same. */
export function cachedData(cache: DataCache, key: string, data: OpData): OpData {
  const sig = JSON.stringify(data);
  const hit = cache.get(key);
  if (hit && hit.sig === sig) return hit.data;
  cache.set(key, { sig, data });
  return data;
}

/**
 * The node id of the `k`-th operation (from 0) with the id `id`. Every operation is drawn,
 * also one whose id another took first (E101): drawn once, the second one could not be
 * seen, and its problems showed on the first. A NUL cannot be in an XML id, so these node
 * ids are never an operation's.
 */
export function opNodeId(id: string, k: number): string {
  return k === 0 ? id : `${id}\u0000${k + 1}`;
}

/** The operation id and copy (from 2) of a node id made by opNodeId; copy null for the first. */
export function parseOpNodeId(nodeId: string): { id: string; copy: number | null } {
  const at = nodeId.indexOf('\u0000');
  if (at < 0) return { id: nodeId, copy: null };
  return { id: nodeId.slice(0, at), copy: Number(nodeId.slice(at + 1)) };
}

/**
 * The diagnostics of one of several operations that share an id, told apart by the lines
 * they stand on; one within no operation's lines (an edge naming the id) goes to the first,
 * which is the one edits and edges reach.
 */
function ofCopy(all: readonly DiagnosticView[], copies: readonly OperationView[], k: number): DiagnosticView[] {
  return all.filter((d) => {
    const owner = copies.findIndex((o) => onLinesOf(d, o));
    return owner === k || (owner < 0 && k === 0);
  });
}

/**
 * The nodes of a document. A node keeps its object (selection, measured size and all)
 * when its data and position are unchanged; operations without a position go to `fallback`.
 */
export function reconcileNodes(
  prev: readonly GraphNode[],
  model: ModelView,
  index: DiagnosticIndex,
  conditions: Readonly<Record<string, OpConditions>>,
  faultsByOp: ReadonlyMap<string, Fault[]>,
  positions: ReadonlyMap<string, XY>,
  cache: DataCache,
  fallback: XY,
): GraphNode[] {
  const l = lookups(model);
  const cyc = cycles(model, index);
  const before = new Map(prev.map((n) => [n.id, n] as const));
  const place = (id: string): XY => positions.get(id) ?? before.get(id)?.position ?? fallback;
  const ops: GraphNode[] = [];
  const seen = new Set<string>();
  const copiesOf = new Map<string, OperationView[]>();
  for (const op of model.operations) {
    const list = copiesOf.get(op.id);
    if (list) list.push(op);
    else copiesOf.set(op.id, [op]);
  }
  for (const op of model.operations) {
    const copies = copiesOf.get(op.id) ?? [op];
    const k = copies.indexOf(op);
    const nodeId = opNodeId(op.id, k);
    seen.add(nodeId);
    const mine = diagnosticsOf(index, 'operation', op.id);
    let own = [...(copies.length > 1 ? ofCopy(mine, copies, k) : mine), ...reachWarnings(index, op)];
    if (k === 0 && cyc.problem && cyc.on.has(op.id) && !own.some((d) => d.code === CYCLE)) {
      own = [...own, { ...cyc.problem, message: `on a cycle of the precedence graph: ${cyc.problem.message}` }];
    }
    const faults = k === 0 ? faultsByOp.get(op.id) : undefined;
    const data = cachedData(cache, nodeId, opData(op, l, conditions[op.id], own, faults, k === 0 ? null : k + 1));
    const p = place(nodeId);
    const old = before.get(nodeId) as OpNode | undefined;
    if (old && old.data === data && old.position.x === p.x && old.position.y === p.y) {
      ops.push(old);
    } else {
      ops.push({ ...(old ?? {}), id: nodeId, type: 'op', position: p, data } as OpNode);
    }
  }
  for (const id of cache.keys()) if (!seen.has(id)) cache.delete(id);
  // Start and goal are never placed by hand: they stay left and right of the operations.
  const ends = terminalPositions(ops.map((n) => n.position));
  const terminal = (id: string, role: 'start' | 'goal', p: XY): TerminalNode => {
    const old = before.get(id) as TerminalNode | undefined;
    if (old && old.position.x === p.x && old.position.y === p.y) return old;
    return {
      ...(old ?? {}),
      id,
      type: 'terminal',
      position: p,
      data: { label: role, role },
      deletable: false,
      draggable: false,
      // Nothing to do with them from the keyboard: Tab stopped on both on its way.
      focusable: false,
    } as TerminalNode;
  };
  return [terminal(START_ID, 'start', ends.start), ...ops, terminal(GOAL_ID, 'goal', ends.goal)];
}

export function edgeId(from: string, to: string): string {
  return `edge:${from}->${to}`;
}

export interface EdgeData extends Record<string, unknown> {
  from: string;
  to: string;
  implicit: boolean;
  severity: Severity | null;
  /** On a cycle (E201): drawn round the boxes when it points backwards. */
  onCycle?: boolean;
}

export type GraphEdge = Edge<EdgeData>;

/**
 * Above this many operations the implicit start and goal edges are not drawn: hundreds of
 * dashed lines into two nodes say nothing, and each drawn edge costs time on every edit.
 */
export const IMPLICIT_EDGES_UP_TO = 150;

/**
 * The model's edges, then the implicit start and goal edges; unchanged edges are reused,
 * and an unchanged list is the previous array itself, so React Flow has nothing to do.
 */
export function reconcileEdges(prev: readonly GraphEdge[], model: ModelView, index: DiagnosticIndex): GraphEdge[] {
  const next = buildEdges(prev, model, index);
  if (next.length === prev.length && next.every((e, i) => e === prev[i])) return prev as GraphEdge[];
  return next;
}

function buildEdges(prev: readonly GraphEdge[], model: ModelView, index: DiagnosticIndex): GraphEdge[] {
  const before = new Map(prev.map((e) => [e.id, e] as const));
  const ops = new Set(model.operations.map((o) => o.id));
  const cyc = cycles(model, index);
  const hasPred = new Set<string>();
  const hasSucc = new Set<string>();
  const out: GraphEdge[] = [];
  const ids = new Set<string>();
  const keep = (e: GraphEdge): GraphEdge => {
    const old = before.get(e.id);
    if (
      old &&
      old.source === e.source &&
      old.target === e.target &&
      old.data?.severity === e.data?.severity &&
      old.data?.implicit === e.data?.implicit
    ) {
      return old;
    }
    return old ? { ...old, ...e } : e;
  };
  for (const e of model.edges) {
    if (!ops.has(e.from) || !ops.has(e.to)) continue;
    hasSucc.add(e.from);
    hasPred.add(e.to);
    const id = edgeId(e.from, e.to);
    // A duplicate edge (W206) is one arrow: its warning still marks it.
    if (ids.has(id)) continue;
    ids.add(id);
    const onCycle = cyc.on.has(e.from) && cyc.on.get(e.from) === cyc.on.get(e.to);
    const severity = onCycle ? 'error' : worst(diagnosticsOf(index, 'edge', edgeTargetId(e.from, e.to)));
    out.push(
      keep({
        id,
        source: e.from,
        target: e.to,
        // Drawn by ModelEdge: round the boxes when it closes a cycle by pointing backwards.
        type: 'model',
        className: severity ? `model-edge ${severity}` : 'model-edge',
        data: { from: e.from, to: e.to, implicit: false, severity, onCycle },
      }),
    );
  }
  if (model.operations.length > IMPLICIT_EDGES_UP_TO) return out;
  for (const op of model.operations) {
    if (!hasPred.has(op.id) && !ids.has(`s:${op.id}`)) {
      ids.add(`s:${op.id}`);
      out.push(
        keep({
          id: `s:${op.id}`,
          source: START_ID,
          target: op.id,
          className: 'implicit-edge',
          selectable: false,
          deletable: false,
          focusable: false,
          data: { from: START_ID, to: op.id, implicit: true, severity: null },
        }),
      );
    }
    if (!hasSucc.has(op.id) && !ids.has(`g:${op.id}`)) {
      ids.add(`g:${op.id}`);
      out.push(
        keep({
          id: `g:${op.id}`,
          source: op.id,
          target: GOAL_ID,
          className: 'implicit-edge',
          selectable: false,
          deletable: false,
          focusable: false,
          data: { from: op.id, to: GOAL_ID, implicit: true, severity: null },
        }),
      );
    }
  }
  return out;
}
