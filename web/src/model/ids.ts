//! Readable fresh ids for new elements, so that a domain expert never has to type one, and
//! following an element through a rename.
import type { ModelView, TargetKind } from '../api/types';

/** The id the server gives an edge in a problem's target, and the studio in a selection. */
export function edgeTargetId(from: string, to: string): string {
  return `${from}->${to}`;
}

/** The two ends of an edge's target id. */
export function edgeEnds(id: string): [string, string] {
  const at = id.indexOf('->');
  return at < 0 ? [id, ''] : [id.slice(0, at), id.slice(at + 2)];
}

/** `prefix-N` with the smallest N >= 1 that no id in `taken` uses. */
export function freshId(taken: Iterable<string>, prefix: string): string {
  const used = new Set(taken);
  const base = sanitize(prefix) || 'item';
  for (let n = 1; ; n++) {
    const id = `${base}-${n}`;
    if (!used.has(id)) return id;
  }
}

/** Several fresh ids at once, none equal to another. */
export function freshIds(taken: Iterable<string>, prefix: string, count: number): string[] {
  const used = new Set(taken);
  const out: string[] = [];
  for (let i = 0; i < count; i++) {
    const id = freshId(used, prefix);
    used.add(id);
    out.push(id);
  }
  return out;
}

/**
 * Letters, digits and hyphens, as the task format recommends for ids; letters of any
 * language (`bouteille-é` stays as typed: the format and `flexteam check` accept it).
 */
export function sanitize(s: string): string {
  return s
    .trim()
    .toLowerCase()
    .replace(/[^\p{L}\p{N}-]+/gu, '-')
    .replace(/-+/g, '-')
    .replace(/^-|-$/g, '');
}

/**
 * The ids that were renamed between two lists of operation ids, new id to old: a rename
 * keeps the operation where it is in the file, so it is the one id at its index that is
 * in neither list's other. A renamed operation keeps its place in the drawing and the selection follows a rename by this.
 */
export function renamed(before: readonly string[], after: readonly string[]): Map<string, string> {
  const out = new Map<string, string>();
  if (before.length !== after.length) return out;
  const had = new Set(before);
  const has = new Set(after);
  after.forEach((id, i) => {
    const old = before[i];
    if (old !== id && !has.has(old) && !had.has(id)) out.set(id, old);
  });
  return out;
}

/** The ids of one kind of element of a model, in file order. */
function idsOf(model: ModelView, kind: TargetKind): string[] | null {
  switch (kind) {
    case 'operation':
      return model.operations.map((o) => o.id);
    case 'object':
      return model.objects.map((o) => o.id);
    case 'object_type':
      return model.object_types.map((t) => t.id);
    case 'position':
      return model.positions.map((p) => p.id);
    case 'robot':
      return model.robots.map((r) => r.id);
    default:
      return null;
  }
}

/**
 * The selection after the model changed from `before` to `after`: the same element under
 * its new id when it was renamed (also by an undo of a rename), none when it is gone, so
 * that a form never shows an element the model no longer has.
 */
export function followSelection<S extends { kind: TargetKind; id: string }>(
  sel: S | null,
  before: ModelView | null,
  after: ModelView | null,
): S | null {
  if (!sel || !after || sel.kind === 'task') return sel;
  const follow = (kind: TargetKind, id: string): string | null => {
    const now = idsOf(after, kind) ?? [];
    if (now.includes(id)) return id;
    const was = before ? (idsOf(before, kind) ?? []) : [];
    for (const [to, from] of renamed(was, now)) if (from === id) return to;
    return null;
  };
  if (sel.kind === 'edge') {
    const [from, to] = edgeEnds(sel.id);
    const f = follow('operation', from);
    const t = follow('operation', to);
    const id = f && t ? edgeTargetId(f, t) : null;
    if (!id || !after.edges.some((e) => edgeTargetId(e.from, e.to) === id)) return null;
    return id === sel.id ? sel : { ...sel, id };
  }
  const id = follow(sel.kind, sel.id);
  if (id === null) return null;
  return id === sel.id ? sel : { ...sel, id };
}
