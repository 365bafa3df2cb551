//! Where an edge of the precedence graph runs when it points backwards (the edge that closes a cycle): round the boxes in its way, not through them.
import type { XY } from './layout';

/** A box of the graph, in flow coordinates. */
export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** How far an edge leaves its handle straight before it turns: clear of the box's own rim. */
export const STUB = 24;
/** How far a detour keeps off the boxes it passes: enough to tell it from their borders. */
export const CLEARANCE = 22;
const CORNER = 12;

/**
 * Whether an edge from a source handle on a box's right to a target handle on a box's left
 * has to turn back: a curve would then run straight across both boxes, and behind them,
 * where the edge closing a cycle could not be seen.
 */
export function runsBack(source: XY, target: XY): boolean {
  return target.x < source.x + 2 * STUB;
}

/**
 * The height of the lane a backward edge runs along: above or below every box standing in
 * the columns between its ends (its own two included), on the side that is the shorter way
 * round; below on a tie, so that the detours along one row keep to one side of it.
 */
export function backLane(source: XY, target: XY, boxes: Iterable<Rect>): number {
  const left = Math.min(source.x, target.x) - STUB;
  const right = Math.max(source.x, target.x) + STUB;
  let top = Math.min(source.y, target.y);
  let bottom = Math.max(source.y, target.y);
  for (const b of boxes) {
    if (b.x >= right || b.x + b.width <= left) continue;
    top = Math.min(top, b.y);
    bottom = Math.max(bottom, b.y + b.height);
  }
  const above = top - CLEARANCE;
  const below = bottom + CLEARANCE;
  const up = source.y - above + (target.y - above);
  const down = below - source.y + (below - target.y);
  return up < down ? above : below;
}

/** The corners of a backward edge: out of the source to the right, along the lane, into the target from the left. */
export function backPoints(source: XY, target: XY, lane: number): XY[] {
  return [
    source,
    { x: source.x + STUB, y: source.y },
    { x: source.x + STUB, y: lane },
    { x: target.x - STUB, y: lane },
    { x: target.x - STUB, y: target.y },
    target,
  ];
}

/** An SVG path through `points` with straight runs and rounded corners, no corner wider than half its shorter side. */
export function roundedPath(points: readonly XY[], radius = CORNER): string {
  if (points.length === 0) return '';
  const parts = [`M ${points[0].x} ${points[0].y}`];
  for (let i = 1; i < points.length - 1; i++) {
    const [a, p, b] = [points[i - 1], points[i], points[i + 1]];
    const inLen = Math.hypot(p.x - a.x, p.y - a.y);
    const outLen = Math.hypot(b.x - p.x, b.y - p.y);
    const r = Math.min(radius, inLen / 2, outLen / 2);
    if (r <= 0) {
      parts.push(`L ${p.x} ${p.y}`);
      continue;
    }
    const from = { x: p.x + ((a.x - p.x) * r) / inLen, y: p.y + ((a.y - p.y) * r) / inLen };
    const to = { x: p.x + ((b.x - p.x) * r) / outLen, y: p.y + ((b.y - p.y) * r) / outLen };
    parts.push(`L ${from.x} ${from.y}`, `Q ${p.x} ${p.y} ${to.x} ${to.y}`);
  }
  const last = points[points.length - 1];
  if (points.length > 1) parts.push(`L ${last.x} ${last.y}`);
  return parts.join(' ');
}
