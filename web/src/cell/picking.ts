//! Which position a press on the workcell drawing grabs and which one a click selects, when
//! positions lie on (or partly on) each other: a click again on the same spot goes down the pile.

/** A position as the drawing places it: its centre in table metres. */
export interface Placed {
  id: string;
  x: number;
  y: number;
}

/**
 * The positions whose square (of half side `half`, metres) holds `at`, the one drawn on top
 * first. The order is the model's, not the drawing's: the selected square is lifted to the
 * top, and an order that followed it would send a click back and forth between the two
 * upper squares of a pile of three.
 */
export function positionsUnder(positions: readonly Placed[], at: { x: number; y: number }, half: number): string[] {
  const out: string[] = [];
  // A hair of slack: a press on the very edge of a square counts as on it, as the browser's own hit test does.
  const reach = half + 1e-9;
  for (const p of positions) if (Math.abs(p.x - at.x) <= reach && Math.abs(p.y - at.y) <= reach) out.push(p.id);
  return out.reverse();
}

/**
 * The position a press grabs, to be dragged: the selected one when it is under the pointer
 * (it is drawn on top), else the top one; `fallback` (what the browser says was hit) when
 * nothing is under the pointer by this reckoning.
 */
export function grabbed(under: readonly string[], selected: string | null, fallback: string): string {
  if (selected !== null && under.includes(selected)) return selected;
  return under[0] ?? fallback;
}

/**
 * What a click (a press let go without moving) selects: where the selected position is under
 * the pointer, the next one down the pile (back to the top after the last); else the one the
 * press grabbed.
 */
export function clickSelects(under: readonly string[], selected: string | null, fallback: string): string {
  const i = selected === null ? -1 : under.indexOf(selected);
  if (i < 0) return grabbed(under, selected, fallback);
  return under[(i + 1) % under.length];
}

/** The positions in the order they are drawn: the model's, with the selected one last, on top, where it can be grabbed. */
export function drawOrder<T extends { id: string }>(positions: readonly T[], selected: string | null | undefined): T[] {
  const top = positions.find((p) => p.id === selected);
  if (!top) return [...positions];
  return [...positions.filter((p) => p !== top), top];
}

/**
 * For each position, the others its square overlaps (half side `half`, metres), in the
 * model's order: the tooltip and the panel name them, since the one drawn above hides them.
 */
export function overlapping(positions: readonly Placed[], half: number): Map<string, string[]> {
  const out = new Map<string, string[]>();
  const side = 2 * half;
  for (const p of positions) {
    const others = positions.filter((q) => q !== p && Math.abs(q.x - p.x) < side && Math.abs(q.y - p.y) < side).map((q) => q.id);
    if (others.length > 0) out.set(p.id, others);
  }
  return out;
}
