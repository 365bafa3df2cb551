//! Tests of the top-down drawing convention.
import { describe, expect, it } from 'vitest';
import { contains, fromSvg, nearestPosition, robotBases, snap, toSvg, viewBoxFor } from './geometry';

describe('cell geometry', () => {
  it('draws x up and y to the left, in millimetres', () => {
    expect(toSvg({ x: 0.5, y: 0.4 })).toEqual({ x: -400, y: -500 });
    const back = fromSvg(toSvg({ x: 0.35, y: -0.4 }));
    expect(back.x).toBeCloseTo(0.35, 9);
    expect(back.y).toBeCloseTo(-0.4, 9);
  });
  it('frames every point with a margin and a minimum size', () => {
    const vb = viewBoxFor([
      { x: 0, y: 0 },
      { x: 1, y: -0.5 },
    ]);
    expect(vb).toEqual({ x: -150, y: -1150, width: 800, height: 1300 });
    expect(viewBoxFor([]).width).toBe(600);
  });
  it('keeps a frame while what it shows stays clear of its edges', () => {
    const vb = viewBoxFor([{ x: 0, y: 0 }], 0.15, 0.9);
    expect(contains(vb, [{ x: 0.2, y: 0.1 }])).toBe(true);
    expect(contains(vb, [{ x: 0.44, y: 0 }])).toBe(false);
    expect(contains(vb, [{ x: 0.2, y: -0.6 }])).toBe(false);
  });
  it('snaps to 5 mm and finds the nearest position within a radius', () => {
    expect(snap({ x: 0.3512, y: -0.1979 })).toEqual({ x: 0.35, y: -0.2 });
    const ps = [
      { id: 'a', x: 0, y: 0 },
      { id: 'b', x: 0.1, y: 0 },
    ];
    expect(nearestPosition(ps, { x: 0.08, y: 0 }, 0.05)?.id).toBe('b');
    expect(nearestPosition(ps, { x: 0.5, y: 0 }, 0.05)).toBeNull();
  });
  it('draws robots sharing a base as one base under all their names', () => {
    const bases = robotBases([
      { id: 'r1', x: 0, y: 0, reach: 0.85 },
      { id: 'r2', x: 0, y: 0, reach: 0.85 },
      { id: 'r3', x: 0.5, y: 0, reach: 0.85 },
      { id: 'r4', x: 0, y: 0, reach: null },
    ]);
    expect(bases.map((b) => b.ids)).toEqual([['r1', 'r2'], ['r3'], ['r4']]);
    expect(bases[0]).toMatchObject({ x: 0, y: 0, reach: 0.85 });
  });
});
