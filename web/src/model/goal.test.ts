//! Tests of the goal-state bookkeeping.
import { describe, expect, it } from 'vitest';
import { palletizing } from '../test/fixtures';
import { initialStacks, locate, moveObject, movesBetween, sameStacks, stacksFromGoal, toGoal } from './goal';

describe('goal state', () => {
  const initial = initialStacks({
    objects: [
      { id: 'plate-1', type: 'plate', at: 'magazine' },
      { id: 'plate-2', type: 'plate', at: 'magazine' },
      { id: 'cup', type: 'cup', at: 'tray' },
    ],
  });

  it('stacks objects at one position in the order listed', () => {
    expect(initial.get('magazine')).toEqual(['plate-1', 'plate-2']);
    expect(locate(initial, 'plate-2')).toEqual({ position: 'magazine', level: 1 });
    expect(locate(initial, 'nothing')).toBeNull();
  });

  it('puts a moved object on top and closes the gap it leaves', () => {
    let g = moveObject(initial, 'plate-1', 'fixture');
    expect(g.get('magazine')).toEqual(['plate-2']);
    expect(g.get('fixture')).toEqual(['plate-1']);
    g = moveObject(g, 'cup', 'fixture');
    expect(g.get('fixture')).toEqual(['plate-1', 'cup']);
    expect(g.has('tray')).toBe(false);
    // The original is untouched: undoing a drag is just keeping the old map.
    expect(initial.get('magazine')).toEqual(['plate-1', 'plate-2']);
  });

  it('lists the moves and produces the API goal', () => {
    const g = moveObject(moveObject(initial, 'plate-1', 'fixture'), 'cup', 'fixture');
    expect(movesBetween(initial, g)).toEqual([
      { object: 'plate-2', from: { position: 'magazine', level: 1 }, to: { position: 'magazine', level: 0 } },
      { object: 'plate-1', from: { position: 'magazine', level: 0 }, to: { position: 'fixture', level: 0 } },
      { object: 'cup', from: { position: 'tray', level: 0 }, to: { position: 'fixture', level: 1 } },
    ]);
    expect(toGoal(g)).toEqual([
      { position: 'fixture', stack: ['plate-1', 'cup'] },
      { position: 'magazine', stack: ['plate-2'] },
    ]);
  });

  it('round-trips through the API goal and sees no moves when nothing moved', () => {
    expect(sameStacks(stacksFromGoal(toGoal(initial)), initial)).toBe(true);
    expect(movesBetween(initial, initial)).toEqual([]);
  });

  it("builds the palletizing goal from the model's objects", () => {
    let g = initialStacks(palletizing);
    for (const i of [1, 2, 3, 4]) {
      g = moveObject(g, `bottle-${i}`, `pallet-${i}`);
      g = moveObject(g, `lid-${i}`, `pallet-${i}`);
    }
    expect(toGoal(g)).toEqual(palletizing.goal);
    expect(movesBetween(initialStacks(palletizing), g)).toHaveLength(8);
  });
});
