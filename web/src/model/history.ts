//! The undo/redo stack of the open model: each entry is one analysed text.

/** Past, present and future states; `present` is what the editor shows. */
export interface History<T> {
  readonly past: readonly T[];
  readonly present: T;
  readonly future: readonly T[];
}

/** How many earlier states are kept; older ones are dropped so memory stays bounded. */
export const HISTORY_LIMIT = 200;

export function start<T>(present: T): History<T> {
  return { past: [], present, future: [] };
}

/** A new state after an edit: the old present becomes undoable, the redo branch is lost. */
export function push<T>(h: History<T>, next: T, limit: number = HISTORY_LIMIT): History<T> {
  const past = [...h.past, h.present];
  if (past.length > limit) past.splice(0, past.length - limit);
  return { past, present: next, future: [] };
}

/** Replaces the present without making an undo step (e.g. the same text re-analysed after a save). */
export function replace<T>(h: History<T>, present: T): History<T> {
  return { past: h.past, present, future: h.future };
}

export function canUndo<T>(h: History<T>): boolean {
  return h.past.length > 0;
}

export function canRedo<T>(h: History<T>): boolean {
  return h.future.length > 0;
}

export function undo<T>(h: History<T>): History<T> {
  if (h.past.length === 0) return h;
  const past = h.past.slice(0, -1);
  return { past, present: h.past[h.past.length - 1], future: [h.present, ...h.future] };
}

export function redo<T>(h: History<T>): History<T> {
  if (h.future.length === 0) return h;
  const [next, ...future] = h.future;
  return { past: [...h.past, h.present], present: next, future };
}
