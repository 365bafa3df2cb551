//! Goal-state bookkeeping: the stacks the user wants at the end, edited by dragging objects.
import type { GoalStack, ModelView } from '../api/types';

/** Position id -> object ids, bottom first. Positions without objects have no entry. */
export type Stacks = ReadonlyMap<string, readonly string[]>;

/** The stacks of the model's start state: objects at one position, in the order listed. */
export function initialStacks(model: Pick<ModelView, 'objects'>): Stacks {
  const stacks = new Map<string, string[]>();
  for (const o of model.objects) {
    const s = stacks.get(o.at);
    if (s) s.push(o.id);
    else stacks.set(o.at, [o.id]);
  }
  return stacks;
}

export function stacksFromGoal(goal: readonly GoalStack[]): Stacks {
  const stacks = new Map<string, string[]>();
  for (const g of goal) if (g.stack.length > 0) stacks.set(g.position, [...g.stack]);
  return stacks;
}

/** Where an object lies in some stacks: its position and its level (0 = on the table). */
export function locate(stacks: Stacks, object: string): { position: string; level: number } | null {
  for (const [position, stack] of stacks) {
    const level = stack.indexOf(object);
    if (level >= 0) return { position, level };
  }
  return null;
}

/**
 * The stacks after putting `object` on top at `position`. Objects that lay on it stay
 * where they were and close the gap: only the final arrangement matters for a goal, and
 * the derivation orders the moves.
 */
export function moveObject(stacks: Stacks, object: string, position: string): Stacks {
  const next = new Map<string, string[]>();
  for (const [p, s] of stacks) {
    const kept = s.filter((o) => o !== object);
    if (kept.length > 0) next.set(p, kept);
  }
  const target = next.get(position) ?? [];
  next.set(position, [...target, object]);
  return next;
}

/** The goal as the API wants it, positions in a stable order. */
export function toGoal(stacks: Stacks): GoalStack[] {
  return [...stacks.entries()]
    .filter(([, s]) => s.length > 0)
    .sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0))
    .map(([position, stack]) => ({ position, stack: [...stack] }));
}

/** One object whose goal place differs from its start place. */
export interface Move {
  object: string;
  from: { position: string; level: number };
  to: { position: string; level: number };
}

/** The objects the goal moves, in the order the goal lists them. */
export function movesBetween(initial: Stacks, goal: Stacks): Move[] {
  const moves: Move[] = [];
  for (const [position, stack] of goal) {
    stack.forEach((object, level) => {
      const from = locate(initial, object);
      if (!from) return;
      if (from.position !== position || from.level !== level) {
        moves.push({ object, from, to: { position, level } });
      }
    });
  }
  return moves;
}

export function sameStacks(a: Stacks, b: Stacks): boolean {
  const ga = toGoal(a);
  const gb = toGoal(b);
  return JSON.stringify(ga) === JSON.stringify(gb);
}
