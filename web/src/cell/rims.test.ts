//! Tests of the rim drawn round a stack with a problem.
import { describe, expect, it } from 'vitest';
import { LEVEL_OFFSET, pieceBox, toSvg } from './geometry';
import { problemRims } from './rims';

const at = { x: 0.5, y: 0 };
const positions = [
  { id: 'fixture', ...at },
  { id: 'other', x: 0.5, y: 0.2 },
];
/** A tower of three on `fixture`: plate, spacer, cap. */
const tower = ['plate', 'spacer', 'cap'].map((id, level) => ({ id, at, size: 0.06, level, heldBy: null, position: 'fixture' }));

describe('problem rims', () => {
  it('goes round the whole tower on a position with a problem', () => {
    const rims = problemRims(positions, tower, new Map([['fixture', 'error']]), undefined, 36, 6);
    expect(rims).toHaveLength(1);
    const { box, severity, position } = rims[0];
    expect([position, severity]).toEqual(['fixture', 'error']);
    const c = toSvg(at);
    const cap = pieceBox(tower[2]);
    // The cap, two levels up, reaches past the square's top right corner: the rim takes it in.
    expect(cap.x + cap.side).toBeGreaterThan(c.x + 36);
    expect(box.x + box.width).toBe(cap.x + cap.side + 6);
    expect(box.y).toBe(cap.y - 6);
    // And the square's bottom left corner.
    expect(box.x).toBe(c.x - 36 - 6);
    expect(box.y + box.height).toBe(c.y + 36 + 6);
    expect(cap.y).toBe(c.y - 30 - 2 * LEVEL_OFFSET);
  });

  it('marks a stack whose object with a problem lies under another', () => {
    const rims = problemRims(positions, tower, undefined, new Map([['spacer', 'warning']]), 36, 6);
    expect(rims.map((r) => [r.position, r.severity])).toEqual([['fixture', 'warning']]);
    // The object on top shows its own outline: no rim for it.
    expect(problemRims(positions, tower, undefined, new Map([['cap', 'error']]), 36, 6)).toEqual([]);
  });

  it('takes the worse severity, and leaves out held objects and ghosts', () => {
    const rims = problemRims(positions, tower, new Map([['fixture', 'warning']]), new Map([['plate', 'error']]), 36, 6);
    expect(rims[0].severity).toBe('error');
    const lifted = [tower[0], { ...tower[1], heldBy: 'robot-1' }, { ...tower[2], ghost: true }];
    const only = problemRims(positions, lifted, new Map([['fixture', 'error']]), undefined, 36, 6);
    expect(only[0].box.width).toBe(72 + 12);
  });

  it('draws a rim round an empty position with a problem', () => {
    const rims = problemRims(positions, [], new Map([['other', 'error']]), undefined, 36, 6);
    const c = toSvg(positions[1]);
    expect(rims).toEqual([{ position: 'other', severity: 'error', box: { x: c.x - 42, y: c.y - 42, width: 84, height: 84 } }]);
  });
});
