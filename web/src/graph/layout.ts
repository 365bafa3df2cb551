//! Automatic layout of the precedence graph with elk, and placing new nodes without a layout run.
import type { ElkNode } from 'elkjs/lib/elk-api';

export const START_ID = '__start__';
export const GOAL_ID = '__goal__';

export const OP_WIDTH = 230;
export const OP_HEIGHT = 118;
/** The least room between a new box and the boxes around it. */
export const PLACE_GAP_X = 70;
export const PLACE_GAP_Y = 40;
export const END_SIZE = 64;

export interface XY {
  x: number;
  y: number;
}

export interface LayoutInput {
  ops: readonly { id: string; height?: number }[];
  edges: readonly { from: string; to: string }[];
}

/** Above this many operations the layout packs the graph's parts side by side instead of
 * threading them all between start and goal, which would make one endless column. */
export const PACK_ABOVE = 60;

/**
 * The elk graph. Small graphs include start, goal and the implicit edges, so elk lines
 * them up as the task reads; large ones are laid out without them, each connected part
 * on its own, and the parts packed into a rectangle.
 */
export function elkGraph(input: LayoutInput): ElkNode {
  const ids = new Set(input.ops.map((o) => o.id));
  const withEnds = input.ops.length <= PACK_ABOVE;
  const hasPred = new Set<string>();
  const hasSucc = new Set<string>();
  const edges: { id: string; sources: string[]; targets: string[] }[] = [];
  input.edges.forEach((e, i) => {
    if (!ids.has(e.from) || !ids.has(e.to) || e.from === e.to) return;
    hasSucc.add(e.from);
    hasPred.add(e.to);
    edges.push({ id: `e${i}`, sources: [e.from], targets: [e.to] });
  });
  if (withEnds) {
    for (const o of input.ops) {
      if (!hasPred.has(o.id)) edges.push({ id: `s:${o.id}`, sources: [START_ID], targets: [o.id] });
      if (!hasSucc.has(o.id)) edges.push({ id: `g:${o.id}`, sources: [o.id], targets: [GOAL_ID] });
    }
    if (input.ops.length === 0) edges.push({ id: 'sg', sources: [START_ID], targets: [GOAL_ID] });
  }
  const ops = input.ops.map((o) => ({ id: o.id, width: OP_WIDTH, height: o.height ?? OP_HEIGHT }));
  return {
    id: 'root',
    layoutOptions: {
      'elk.algorithm': 'layered',
      'elk.direction': 'RIGHT',
      'elk.layered.spacing.nodeNodeBetweenLayers': '70',
      'elk.spacing.nodeNode': '24',
      'elk.spacing.componentComponent': '40',
      'elk.separateConnectedComponents': 'true',
      'elk.aspectRatio': '1.6',
      'elk.layered.nodePlacement.strategy': 'BRANDES_KOEPF',
      // Keep the file's order of operations where the graph allows: bottle-1 above bottle-2.
      'elk.layered.considerModelOrder.strategy': 'NODES_AND_EDGES',
      // Cycles are errors the user is fixing; elk must still lay the graph out.
      'elk.layered.cycleBreaking.strategy': 'GREEDY',
    },
    children: withEnds
      ? [{ id: START_ID, width: END_SIZE, height: END_SIZE }, ...ops, { id: GOAL_ID, width: END_SIZE, height: END_SIZE }]
      : ops,
    edges,
  };
}

/** Start left of every operation and goal right of them, both at the middle height. */
export function terminalPositions(ops: Iterable<XY>): { start: XY; goal: XY } {
  let minX = Infinity;
  let maxX = -Infinity;
  let minY = Infinity;
  let maxY = -Infinity;
  for (const p of ops) {
    minX = Math.min(minX, p.x);
    maxX = Math.max(maxX, p.x);
    minY = Math.min(minY, p.y);
    maxY = Math.max(maxY, p.y);
  }
  if (!Number.isFinite(minX)) return { start: { x: 0, y: 0 }, goal: { x: END_SIZE + 140, y: 0 } };
  const y = Math.round((minY + maxY + OP_HEIGHT) / 2 - END_SIZE / 2);
  return { start: { x: minX - END_SIZE - 70, y }, goal: { x: maxX + OP_WIDTH + 70, y } };
}

/** The minimal part of elk's API used here, so tests can pass the bundled build. */
export interface ElkLike {
  layout(graph: ElkNode): Promise<ElkNode>;
}

export async function layoutGraph(elk: ElkLike, input: LayoutInput): Promise<Map<string, XY>> {
  const out = await elk.layout(elkGraph(input));
  const positions = new Map<string, XY>();
  for (const c of out.children ?? []) positions.set(c.id, { x: c.x ?? 0, y: c.y ?? 0 });
  return positions;
}

/** A rectangle in flow coordinates. */
export interface Area {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** Whether a box of `w` by `h` at `p` lies wholly inside `area`. */
export function inArea(p: XY, area: Area, w = OP_WIDTH, h = OP_HEIGHT): boolean {
  return p.x >= area.x && p.y >= area.y && p.x + w <= area.x + area.width && p.y + h <= area.y + area.height;
}

/**
 * A free spot for a new node near `center`: the nearest cell of a grid the node's size
 * that no existing node overlaps, searched ring by ring; with `view`, the nearest that is
 * wholly in view when there is one (else the view moved to each new box in turn, and boxes
 * added one after another marched off to the right). `down` prefers the cell below to the
 * one on the right.
 */
export function placeNear(center: XY, occupied: Iterable<XY>, view?: Area, down = false): XY {
  const w = OP_WIDTH;
  const h = OP_HEIGHT;
  const taken = [...occupied];
  // Room between boxes for their connection dots and an edge's arrow: 20 units left the
  // dots of neighbours touching, as if they were already joined.
  const free = (p: XY) =>
    taken.every((q) => Math.abs(q.x - p.x) >= w + PLACE_GAP_X || Math.abs(q.y - p.y) >= h + PLACE_GAP_Y);
  const shown = (p: XY) => !view || inArea(p, view, w, h);
  const origin = { x: Math.round(center.x - w / 2), y: Math.round(center.y - h / 2) };
  if (free(origin)) return origin;
  const stepX = w + PLACE_GAP_X;
  const stepY = h + PLACE_GAP_Y;
  // Past this ring no cell is in view any more.
  const inViewUpTo = view ? Math.ceil(Math.max(view.width / stepX, view.height / stepY)) : 0;
  let nearest: XY | null = null;
  for (let ring = 1; ring < 60; ring++) {
    if (nearest && ring > inViewUpTo) return nearest;
    const onRing: { dx: number; dy: number }[] = [];
    for (let dy = -ring; dy <= ring; dy++) {
      for (let dx = -ring; dx <= ring; dx++) {
        if (Math.max(Math.abs(dx), Math.abs(dy)) === ring) onRing.push({ dx, dy });
      }
    }
    // The nearest cells of the grid first; between equals right, below, left, above (then
    // below before above, right before left): boxes added one after another fill the
    // view from the first one rightwards and down, as text is read.
    // `down`: below before right, for a box not joined to the one placed just before.
    const rank = ({ dx, dy }: { dx: number; dy: number }) => {
      if (dy === 0) return (dx > 0 ? 0 : 2) + (down ? 1 : 0);
      if (dx === 0) return (dy > 0 ? 1 : 3) - (down ? 1 : 0);
      return (dy > 0 ? 4 : 6) + (dx > 0 ? 0 : 1);
    };
    onRing.sort((a, b) => Math.hypot(a.dx, a.dy) - Math.hypot(b.dx, b.dy) || rank(a) - rank(b));
    for (const { dx, dy } of onRing) {
      const p = { x: origin.x + dx * stepX, y: origin.y + dy * stepY };
      if (!free(p)) continue;
      if (shown(p)) return p;
      nearest ??= p;
    }
  }
  return nearest ?? origin;
}

/**
 * An instant layout by longest-path layers, used until elk has answered (and if it fails):
 * each operation one column after its latest predecessor, columns filled top to bottom.
 */
export function quickLayout(input: LayoutInput): Map<string, XY> {
  const ids = input.ops.map((o) => o.id);
  const known = new Set(ids);
  const preds = new Map<string, string[]>(ids.map((id) => [id, []]));
  const succs = new Map<string, string[]>(ids.map((id) => [id, []]));
  for (const e of input.edges) {
    if (!known.has(e.from) || !known.has(e.to) || e.from === e.to) continue;
    succs.get(e.from)!.push(e.to);
    preds.get(e.to)!.push(e.from);
  }
  // Kahn's order; operations on a cycle keep layer 0 and are appended at the end.
  const indeg = new Map(ids.map((id) => [id, preds.get(id)!.length]));
  const layer = new Map<string, number>(ids.map((id) => [id, 0]));
  const queue = ids.filter((id) => indeg.get(id) === 0);
  for (let i = 0; i < queue.length; i++) {
    const id = queue[i];
    for (const s of succs.get(id)!) {
      layer.set(s, Math.max(layer.get(s)!, layer.get(id)! + 1));
      indeg.set(s, indeg.get(s)! - 1);
      if (indeg.get(s) === 0) queue.push(s);
    }
  }
  const columns = new Map<number, number>();
  const out = new Map<string, XY>();
  const colX = (l: number) => END_SIZE + 70 + l * (OP_WIDTH + 70);
  let maxLayer = 0;
  for (const id of ids) {
    const l = layer.get(id)!;
    maxLayer = Math.max(maxLayer, l);
    const row = columns.get(l) ?? 0;
    columns.set(l, row + 1);
    out.set(id, { x: colX(l), y: row * (OP_HEIGHT + 24) });
  }
  const rows = Math.max(1, ...columns.values());
  const midY = ((rows - 1) * (OP_HEIGHT + 24)) / 2 + OP_HEIGHT / 2 - END_SIZE / 2;
  out.set(START_ID, { x: 0, y: midY });
  out.set(GOAL_ID, { x: colX(ids.length > 0 ? maxLayer + 1 : 0), y: midY });
  return out;
}
