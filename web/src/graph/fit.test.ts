//! Tests of fitting the view to the graph at a zoom its boxes can be read at.
import { getViewportForBounds } from '@xyflow/react';
import { describe, expect, it } from 'vitest';
import { boundsOf, readableFit } from './fit';

const O = { padding: 0.08, maxZoom: 1, readableZoom: 0.7 };
// The editor's view at a 1280×720 window, between the palette and the inspector.
const W = 740;
const H = 562;

describe('readableFit', () => {
  it('frames a graph that fits readably as React Flow’s fitView did', () => {
    const b = { x: -134, y: 0, width: 900, height: 600 };
    const mine = readableFit(b, W, H, O);
    const theirs = getViewportForBounds(b, W, H, 0, O.maxZoom, O.padding);
    expect(mine.zoom).toBeCloseTo(theirs.zoom, 6);
    // React Flow rounds the padding it checks down to whole pixels, which moves it by one.
    expect(Math.abs(mine.x - theirs.x)).toBeLessThanOrEqual(1);
    expect(Math.abs(mine.y - theirs.y)).toBeLessThanOrEqual(1);
    expect(mine.zoom).toBeGreaterThanOrEqual(O.readableZoom);
  });

  it('never zooms a small graph in past maxZoom', () => {
    const v = readableFit({ x: 0, y: 0, width: 230, height: 118 }, W, H, O);
    expect(v.zoom).toBe(1);
    expect(v.x).toBeCloseTo(W / 2 - 115);
  });

  it('shows a long chain from its start at the readable zoom, centred top to bottom', () => {
    // 40 boxes in a row, start node first: fitted whole this was zoom 0.056.
    const b = { x: 0, y: 0, width: 40 * 300 + 134, height: 118 };
    const v = readableFit(b, W, H, O);
    expect(v.zoom).toBe(O.readableZoom);
    const pad = Math.floor((W - W / 1.08) / 2);
    expect(v.x).toBe(pad);
    expect(v.y).toBeCloseTo(H / 2 - 59 * O.readableZoom);
  });

  it('shows a tall and wide graph from its top left corner', () => {
    const v = readableFit({ x: 100, y: 50, width: 5000, height: 5000 }, W, H, O);
    expect(v.zoom).toBe(O.readableZoom);
    // The graph's corner lands just inside the view's padding.
    expect(v.x + 100 * v.zoom).toBe(Math.floor((W - W / 1.08) / 2));
    expect(v.y + 50 * v.zoom).toBe(Math.floor((H - H / 1.08) / 2));
  });

  it('keeps the first operation in view when the corner does not hold it', () => {
    const b = { x: 0, y: 0, width: 5000, height: 5000 };
    const first = { x: 0, y: 2000, width: 230, height: 118 };
    const v = readableFit(b, W, H, O, first);
    const top = first.y * v.zoom + v.y;
    expect(top).toBeGreaterThan(0);
    expect(top + first.height * v.zoom).toBeLessThan(H);
    // Across it was in view from the left edge already: that stays.
    expect(v.x).toBe(Math.floor((W - W / 1.08) / 2));
  });

  it('does not scroll past the graph’s far end to centre the first operation', () => {
    const b = { x: 0, y: 0, width: 5000, height: 2118 };
    const first = { x: 0, y: 2000, width: 230, height: 118 };
    const v = readableFit(b, W, H, O, first);
    const pad = Math.floor((H - H / 1.08) / 2);
    expect(v.y + (b.y + b.height) * v.zoom).toBeCloseTo(H - pad);
  });
});

describe('boundsOf', () => {
  it('is the box round all boxes, or null for none', () => {
    expect(boundsOf([])).toBeNull();
    expect(
      boundsOf([
        { x: 10, y: 5, width: 20, height: 10 },
        { x: -4, y: 30, width: 6, height: 6 },
      ]),
    ).toEqual({ x: -4, y: 5, width: 34, height: 31 });
  });
});
