//! The rim drawn round a whole stack that has a problem: the position's own outline lies under the stack, and a tower's upper objects, stepped up and to the right, covered it.
import type { Severity } from '../api/types';
import { pieceBox, toSvg, type PieceSpot, type Pt } from './geometry';
import type { Box } from './labels';

export interface Rim {
  position: string;
  severity: Severity;
  /** SVG units, the stack and the position's square with a margin all round. */
  box: Box;
}

/**
 * A rim for each position with a problem, and for each stack holding an object with a
 * problem under another one (its own outline is hidden by the one on top): round the
 * position's square and every object lying on it, `pad` outside them.
 */
export function problemRims(
  positions: readonly { id: string; x: number; y: number }[],
  pieces: readonly (PieceSpot & { id: string; position: string | null; ghost?: boolean })[],
  positionSeverity: ReadonlyMap<string, Severity> | undefined,
  pieceSeverity: ReadonlyMap<string, Severity> | undefined,
  half: number,
  pad: number,
): Rim[] {
  const stacks = new Map<string, typeof pieces>();
  for (const p of pieces) {
    if (p.ghost || p.heldBy || !p.position) continue;
    stacks.set(p.position, [...(stacks.get(p.position) ?? []), p]);
  }
  const out: Rim[] = [];
  for (const pos of positions) {
    const stack = stacks.get(pos.id) ?? [];
    const top = Math.max(-1, ...stack.map((p) => p.level));
    const hidden = stack.filter((p) => p.level < top).map((p) => pieceSeverity?.get(p.id));
    const severities = [positionSeverity?.get(pos.id), ...hidden].filter((s): s is Severity => s !== undefined);
    if (severities.length === 0) continue;
    const c: Pt = toSvg(pos);
    let x0 = c.x - half;
    let y0 = c.y - half;
    let x1 = c.x + half;
    let y1 = c.y + half;
    for (const p of stack) {
      const b = pieceBox(p);
      x0 = Math.min(x0, b.x);
      y0 = Math.min(y0, b.y);
      x1 = Math.max(x1, b.x + b.side);
      y1 = Math.max(y1, b.y + b.side);
    }
    out.push({
      position: pos.id,
      severity: severities.includes('error') ? 'error' : 'warning',
      box: { x: x0 - pad, y: y0 - pad, width: x1 - x0 + 2 * pad, height: y1 - y0 + 2 * pad },
    });
  }
  return out;
}
