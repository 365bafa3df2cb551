//! Tests of the goal-state bookkeeping.
import { describe, expect, it } from 'vitest';
import { palletizing } from '../test/fixtures';
import { blockedMoves, dropInGoal, initialStacks, liftRefusal, liftRefusals, locate, moveObject, movesBetween, sameStacks, stacksFromGoal, toGoal, type Stacks } from './goal';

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

describe('drops in the goal-state mode', () => {
  // The derivation's own test table (crates/flexteam-model/tests/derive.rs): y lies on x at p, z at q.
  const table: Stacks = new Map([
    ['p', ['x', 'y']],
    ['q', ['z']],
  ]);
  const stacks = (entries: [string, string[]][]): Stacks => new Map(entries);

  it('finds the goals the derivation refuses, and only those', () => {
    // Reachable: y onto z elsewhere, x to q once z has left (derive.rs' first case).
    expect(blockedMoves(table, stacks([['q', ['x']], ['s', ['z', 'y']]]))).toBeNull();
    expect(blockedMoves(table, table)).toBeNull();
    // x and z trade places.
    expect(blockedMoves(table, stacks([['p', ['z']], ['q', ['x']], ['r', ['y']]]))?.stuck.sort()).toEqual(['x', 'z']);
    // The stack at p turned upside down.
    expect(blockedMoves(table, stacks([['p', ['y', 'x']], ['q', ['z']]]))?.stuck.sort()).toEqual(['x', 'y']);
    // x taken from under y, which stays at p: y would be lifted off and put back.
    expect(blockedMoves(table, stacks([['p', ['y']], ['q', ['z']], ['r', ['x']]]))?.lifted).toEqual([{ object: 'y', position: 'p' }]);
  });

  it('refuses to take an object from under one that stays, and says what to move first', () => {
    const d = dropInGoal(table, table, 'x', 'r');
    expect(d.stacks).toBe(table);
    expect(d.refusal).toContain('x cannot be taken from under y');
    expect(d.refusal).toContain('Drag y to where it must end up first');
  });

  it('tells which objects cannot be lifted at all before they are dragged', () => {
    expect(liftRefusal(table, table, 'x')).toContain('x cannot be taken from under y');
    expect(liftRefusal(table, table, 'y')).toBeNull();
    expect(liftRefusal(table, table, 'z')).toBeNull();
    expect([...liftRefusals(table, table).keys()]).toEqual(['x']);
    // Once y is dragged away, x is free.
    const g = dropInGoal(table, table, 'y', 'r').stacks;
    expect(liftRefusals(table, g).size).toBe(0);
  });

  it('takes an object from under one the goal itself put there', () => {
    // z goes onto x first; then x leaves from under it, and z lands on the table at p.
    const base: Stacks = stacks([['p', ['x']], ['q', ['z']]]);
    const onX = dropInGoal(base, base, 'z', 'p');
    expect(onX.refusal).toBeNull();
    const d = dropInGoal(base, onX.stacks, 'x', 'r');
    expect(d.refusal).toBeNull();
    expect(toGoal(d.stacks)).toEqual([
      { position: 'p', stack: ['z'] },
      { position: 'r', stack: ['x'] },
    ]);
  });

  it('refuses an object back at its start on other objects', () => {
    // y off x, x away, y back to p: y would have to leave p and come back.
    let g = dropInGoal(table, table, 'y', 'r').stacks;
    g = dropInGoal(table, g, 'x', 's').stacks;
    const d = dropInGoal(table, g, 'y', 'p');
    expect(d.stacks).toBe(g);
    expect(d.refusal).toContain('y would be back at p, where it was, but on other objects');
  });

  it('refuses a swap, naming the objects', () => {
    const g = dropInGoal(table, table, 'y', 'r').stacks;
    const xToQ = dropInGoal(table, g, 'x', 'q');
    expect(xToQ.refusal).toBeNull();
    const d = dropInGoal(table, xToQ.stacks, 'z', 'p');
    expect(d.refusal).toContain('Moving z from q to p makes');
    expect(d.refusal).toContain('wait for each other');
  });

  it('changes nothing when an object is dropped where it lies', () => {
    const d = dropInGoal(table, table, 'x', 'p');
    expect(d).toEqual({ stacks: table, refusal: null });
  });
});
