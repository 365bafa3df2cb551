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

/**
 * Why the derivation would refuse a goal, found as it finds it (crates/flexteam-model/src/
 * derive.rs): each object is moved at most once, straight to its goal place, and the moves
 * must be orderable. `lifted` are the objects that would stay at their position but on
 * other objects, so would have to be lifted off and put back; `stuck` every object of the
 * moves that wait for each other. Null when the goal can be reached.
 */
export interface Blocked {
  lifted: { object: string; position: string }[];
  stuck: string[];
}

export function blockedMoves(base: Stacks, goal: Stacks): Blocked | null {
  const target = new Map<string, { position: string; level: number }>();
  for (const [position, stack] of goal) stack.forEach((o, level) => target.set(o, { position, level }));
  const now = new Map<string, { position: string; level: number }>();
  for (const [position, stack] of base) stack.forEach((o, level) => now.set(o, { position, level }));

  // What stays put: the bottom of each stack that the goal keeps as it is.
  const kept = new Map<string, number>();
  const staying = new Set<string>();
  for (const [position, stack] of base) {
    const wanted = goal.get(position) ?? [];
    let keep = 0;
    while (keep < stack.length && keep < wanted.length && stack[keep] === wanted[keep]) keep++;
    kept.set(position, keep);
    for (const o of stack.slice(0, keep)) staying.add(o);
  }

  const moves: string[] = [];
  for (const o of target.keys()) if (!staying.has(o) && now.has(o)) moves.push(o);
  const isMove = new Set(moves);
  const edges = new Map<string, Set<string>>(moves.map((m) => [m, new Set<string>()]));
  const edge = (a: string | undefined, b: string | undefined) => {
    if (a !== undefined && b !== undefined && isMove.has(a) && isMove.has(b)) edges.get(a)?.add(b);
  };
  for (const o of moves) {
    const from = now.get(o);
    const to = target.get(o);
    if (!from || !to) continue;
    // What lies on it leaves first; what it goes onto arrives first.
    edge(base.get(from.position)?.[from.level + 1], o);
    if (to.level > 0) edge(goal.get(to.position)?.[to.level - 1], o);
  }
  // A position is vacated before anything new is put there.
  for (const [position, wanted] of goal) {
    const keep = kept.get(position) ?? 0;
    edge(base.get(position)?.[keep], wanted[keep]);
  }

  const indegree = new Map<string, number>(moves.map((m) => [m, 0]));
  for (const succ of edges.values()) for (const b of succ) indegree.set(b, (indegree.get(b) ?? 0) + 1);
  const ready = moves.filter((m) => indegree.get(m) === 0);
  while (ready.length > 0) {
    const v = ready.pop() as string;
    for (const b of edges.get(v) ?? []) {
      const d = (indegree.get(b) ?? 0) - 1;
      indegree.set(b, d);
      if (d === 0) ready.push(b);
    }
  }
  const stuck = moves.filter((m) => (indegree.get(m) ?? 0) > 0);
  if (stuck.length === 0) return null;
  const lifted = stuck
    .filter((o) => now.get(o)?.position === target.get(o)?.position)
    .map((o) => ({ object: o, position: target.get(o)?.position ?? '' }));
  return { lifted, stuck };
}

/** The outcome of dropping an object in the goal-state mode. */
export interface Drop {
  /** The stacks after the drop: the same map when the drop changes nothing or is refused. */
  stacks: Stacks;
  /** Why the drop is refused, in words for the user; null when it is taken. */
  refusal: string | null;
}

/**
 * Drops `object` on `position` in the goal `stacks` (which start from `base`), refused when
 * the goal could then not be reached by moving each object once: the refusal the user
 * would otherwise only get from "Propose operations", told while dragging. Dropping an
 * object back where it lies changes nothing (it would not go on top of its own stack).
 */
export function dropInGoal(base: Stacks, stacks: Stacks, object: string, position: string): Drop {
  const here = locate(stacks, object);
  if (!here || here.position === position) return { stacks, refusal: null };
  const next = moveObject(stacks, object, position);
  const blocked = blockedMoves(base, next);
  if (!blocked) return { stacks: next, refusal: null };
  return { stacks, refusal: refusalText(object, here.position, position, blocked) };
}

/** Stands for "anywhere else" when lifting is checked: no position of a model has this id. */
const ELSEWHERE = '\u0000elsewhere';

/**
 * Why `object` cannot leave its stack in the goal `stacks` at all, wherever it is dropped:
 * an object lying on it would stay at that position, so it would have to be lifted off and
 * put back. Null for an object with nothing on it, or with only moving objects on it.
 */
export function liftRefusal(base: Stacks, stacks: Stacks, object: string): string | null {
  const here = locate(stacks, object);
  if (!here || here.level === (stacks.get(here.position)?.length ?? 0) - 1) return null;
  const blocked = blockedMoves(base, moveObject(stacks, object, ELSEWHERE));
  const other = blocked?.lifted.find((l) => l.object !== object && l.position === here.position);
  return other ? underText(object, other) : null;
}

/** The objects of `stacks` that cannot be lifted off their stack, with the reason. */
export function liftRefusals(base: Stacks, stacks: Stacks): Map<string, string> {
  const out = new Map<string, string>();
  for (const stack of stacks.values()) {
    // Only an object with something on it can be held down.
    for (const o of stack.slice(0, -1)) {
      const why = liftRefusal(base, stacks, o);
      if (why) out.set(o, why);
    }
  }
  return out;
}

function underText(object: string, other: { object: string; position: string }): string {
  return (
    `${object} cannot be taken from under ${other.object}: ${other.object} would stay at ${other.position}, so it would have to be ` +
    `lifted off and put back, and each object is moved once at most. Drag ${other.object} to where it must end up first.`
  );
}

function refusalText(object: string, from: string, to: string, b: Blocked): string {
  const other = b.lifted.find((l) => l.object !== object && l.position === from);
  if (other) return underText(object, other);
  if (b.lifted.some((l) => l.object === object)) {
    return (
      `${object} would be back at ${to}, where it was, but on other objects: it would have to be lifted off and put back, ` +
      `and each object is moved once at most. Put back what lay under it first, or choose another position.`
    );
  }
  const names = b.stuck.join(', ');
  return (
    `Moving ${object} from ${from} to ${to} makes ${names} wait for each other: each must leave a place another goes to first, ` +
    `and each object is moved once at most. Put one of them on a free position instead.`
  );
}
