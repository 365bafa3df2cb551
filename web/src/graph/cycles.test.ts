//! Tests of finding the operations on cycles of the precedence graph.
import { describe, expect, it } from 'vitest';
import { cycleOf } from './cycles';

const edges = (...pairs: [string, string][]) => pairs.map(([from, to]) => ({ from, to }));

describe('cycleOf', () => {
  it('marks every operation of a cycle, and none before or after it', () => {
    const c = cycleOf(['in', 'a', 'b', 'c', 'out'], edges(['in', 'a'], ['a', 'b'], ['b', 'c'], ['c', 'a'], ['c', 'out']));
    expect([...c.keys()].sort()).toEqual(['a', 'b', 'c']);
    expect(new Set(c.values()).size).toBe(1);
  });
  it('tells two cycles apart and counts an operation that is its own predecessor', () => {
    const c = cycleOf(['a', 'b', 'x', 'y', 's'], edges(['a', 'b'], ['b', 'a'], ['x', 'y'], ['y', 'x'], ['s', 's']));
    expect(c.get('a')).toBe(c.get('b'));
    expect(c.get('x')).toBe(c.get('y'));
    expect(c.get('a')).not.toBe(c.get('x'));
    expect(c.has('s')).toBe(true);
  });
  it('finds nothing in a graph without cycles, and ignores edges to operations not in it', () => {
    expect(cycleOf(['a', 'b', 'c'], edges(['a', 'b'], ['a', 'c'], ['b', 'c'], ['c', 'gone'])).size).toBe(0);
  });
  it('walks a chain of 100,000 operations without overflowing the stack', () => {
    const ids = Array.from({ length: 100_000 }, (_, i) => `op-${i}`);
    const chain = ids.slice(1).map((id, i) => ({ from: ids[i], to: id }));
    expect(cycleOf(ids, chain).size).toBe(0);
    expect(cycleOf(ids, [...chain, { from: ids[ids.length - 1], to: ids[0] }]).size).toBe(ids.length);
  });
});
