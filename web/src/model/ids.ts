//! Readable fresh ids for new elements, so that a domain expert never has to type one.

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
