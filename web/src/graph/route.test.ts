//! Tests of the route a backward edge of the precedence graph takes round the boxes.
import { describe, expect, it } from 'vitest';
import { backLane, backPoints, CLEARANCE, roundedPath, runsBack, STUB, type Rect } from './route';

const box = (x: number, y: number): Rect => ({ x, y, width: 200, height: 100 });
/** The handles of a box: in on its left, out on its right, halfway down. */
const out = (b: Rect) => ({ x: b.x + b.width, y: b.y + b.height / 2 });
const into = (b: Rect) => ({ x: b.x, y: b.y + b.height / 2 });

describe('backward edges', () => {
  it('turns back only when the target lies left of the source', () => {
    const a = box(0, 0);
    const b = box(300, 0);
    expect(runsBack(out(a), into(b))).toBe(false);
    expect(runsBack(out(b), into(a))).toBe(true);
    // A box's edge to itself goes round it too.
    expect(runsBack(out(a), into(a))).toBe(true);
  });

  it('runs past the boxes between its ends on the shorter side', () => {
    // A row of three, the last one back to the first, with a box below the middle one.
    const row = [box(0, 0), box(300, 0), box(600, 0)];
    const below = box(300, 150);
    const lane = backLane(out(row[2]), into(row[0]), [...row, below]);
    expect(lane).toBe(0 - CLEARANCE);
    // With nothing below, both sides are as long: it goes below the row.
    expect(backLane(out(row[2]), into(row[0]), row)).toBe(100 + CLEARANCE);
  });

  it('ignores boxes outside the columns it crosses', () => {
    const a = box(0, 0);
    const b = box(300, 0);
    const far = box(900, -400);
    expect(backLane(out(b), into(a), [a, b, far])).toBe(100 + CLEARANCE);
    // A box overlapping the stub out of the source is in the way.
    const nearby = box(500 + STUB - 1, 120);
    expect(backLane(out(b), into(a), [a, b, nearby])).toBe(0 - CLEARANCE);
  });

  it('leaves and enters its boxes from the side of their handles', () => {
    const s = { x: 500, y: 50 };
    const t = { x: 0, y: 50 };
    const pts = backPoints(s, t, 130);
    expect(pts[0]).toEqual(s);
    expect(pts[1]).toEqual({ x: 500 + STUB, y: 50 });
    expect(pts.slice(2, 4).every((p) => p.y === 130)).toBe(true);
    expect(pts[4]).toEqual({ x: -STUB, y: 50 });
    expect(pts[5]).toEqual(t);
  });

  it('draws straight runs with rounded corners', () => {
    const d = roundedPath(
      [
        { x: 0, y: 0 },
        { x: 100, y: 0 },
        { x: 100, y: 100 },
      ],
      10,
    );
    expect(d).toBe('M 0 0 L 90 0 Q 100 0 100 10 L 100 100');
    // A corner is never wider than half its shorter side.
    expect(roundedPath([{ x: 0, y: 0 }, { x: 8, y: 0 }, { x: 8, y: 50 }], 10)).toBe('M 0 0 L 4 0 Q 8 0 8 4 L 8 50');
  });
});
