//! The top-down drawing convention: table metres (robot base frame) to SVG user units.
// Seen from behind the robot, as in the examples' comments: x (away from the robot) points
// up the screen and y (the robot's left) points left, so the drawing matches the table.

export interface Pt {
  x: number;
  y: number;
}

/** SVG user units are millimetres: whole numbers in the DOM, and strokes of sensible width. */
export const UNITS_PER_M = 1000;

export function toSvg(p: Pt): Pt {
  return { x: -p.y * UNITS_PER_M, y: -p.x * UNITS_PER_M };
}

export function fromSvg(p: Pt): Pt {
  return { x: -p.y / UNITS_PER_M, y: -p.x / UNITS_PER_M };
}

export interface ViewBox {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** A view box (SVG units) showing every point with a margin, at least `minSize` metres across. */
export function viewBoxFor(points: readonly Pt[], marginM = 0.15, minSize = 0.6): ViewBox {
  const all = points.length > 0 ? points : [{ x: 0, y: 0 }];
  const s = all.map(toSvg);
  let x0 = Math.min(...s.map((p) => p.x));
  let x1 = Math.max(...s.map((p) => p.x));
  let y0 = Math.min(...s.map((p) => p.y));
  let y1 = Math.max(...s.map((p) => p.y));
  const m = marginM * UNITS_PER_M;
  const min = minSize * UNITS_PER_M;
  const grow = (a: number, b: number): [number, number] => {
    const w = b - a + 2 * m;
    if (w >= min) return [a - m, b + m];
    const c = (a + b) / 2;
    return [c - min / 2, c + min / 2];
  };
  [x0, x1] = grow(x0, x1);
  [y0, y1] = grow(y0, y1);
  return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
}

/** Whether every point lies inside `box`, at least `marginM` from its edges. */
export function contains(box: ViewBox, points: readonly Pt[], marginM = 0.05): boolean {
  const m = marginM * UNITS_PER_M;
  return points.every((p) => {
    const q = toSvg(p);
    return q.x >= box.x + m && q.x <= box.x + box.width - m && q.y >= box.y + m && q.y <= box.y + box.height - m;
  });
}

/** Half the side of a position's square, in SVG units. */
export const PLACE_HALF = 36;

/** Each level of a stack is drawn a little up and to the right, so stacks read as stacks. */
export const LEVEL_OFFSET = 7;

/** What fixes where an object's square is drawn. */
export interface PieceSpot {
  at: Pt;
  /** Side of the square, metres. */
  size: number;
  level: number;
  heldBy: string | null;
}

/** Where a piece's square is drawn (SVG units): a stack's levels step up and to the right. */
export function pieceBox(p: PieceSpot): { x: number; y: number; side: number } {
  const c = toSvg(p.at);
  const side = p.size * UNITS_PER_M;
  const dx = p.heldBy ? 0 : p.level * LEVEL_OFFSET;
  return { x: c.x - side / 2 + dx, y: c.y - side / 2 - dx, side };
}

/** Coordinates rounded to 5 mm, which is finer than any real fixture and keeps files tidy. */
export function snap(p: Pt, step = 0.005): Pt {
  const r = (v: number) => Number((Math.round(v / step) * step).toFixed(3));
  return { x: r(p.x), y: r(p.y) };
}

export function distance(a: Pt, b: Pt): number {
  return Math.hypot(a.x - b.x, a.y - b.y);
}

/** The position nearest to a point, if one lies within `radius` metres. */
export function nearestPosition<T extends Pt & { id: string }>(
  positions: readonly T[],
  p: Pt,
  radius: number,
): T | null {
  let best: T | null = null;
  let bestD = radius;
  for (const q of positions) {
    const d = distance(q, p);
    if (d <= bestD) {
      best = q;
      bestD = d;
    }
  }
  return best;
}

/** Robots sharing a base, drawn as one base under all their names. */
export interface RobotBase {
  ids: string[];
  x: number;
  y: number;
  reach: number | null;
}

/**
 * The robots' bases, robots at the same spot with the same reach together: a run's robots
 * all take the model's only robot's base, and their names drawn one over the other could
 * not be read.
 */
export function robotBases(robots: readonly { id: string; x: number; y: number; reach: number | null }[]): RobotBase[] {
  const out: RobotBase[] = [];
  for (const r of robots) {
    const same = out.find((b) => b.reach === r.reach && distance(b, r) < 1e-6);
    if (same) same.ids.push(r.id);
    else out.push({ ids: [r.id], x: r.x, y: r.y, reach: r.reach });
  }
  return out;
}
