//! The goal-state mode's proposals: in words, and the subset the user kept.
import type { Edit } from '../api/types';

/** What one proposed edit says, in words. */
export function describeEdit(e: Edit): string {
  switch (e.kind) {
    case 'add_operation': {
      const p = new Map(e.params);
      if (e.template === 'pick-and-place') return `${e.id}: move ${p.get('object')} from ${p.get('from')} to ${p.get('to')}`;
      return `${e.id}: ${e.template} ${e.params.map(([k, v]) => `${k}=${v}`).join(' ')}`;
    }
    case 'add_edge':
      return `${e.from} before ${e.to}`;
    default:
      return e.kind.replace(/_/g, ' ');
  }
}

/** The proposals the user kept: unticked operations take their edges with them. */
export function keptEdits(edits: readonly Edit[], dropped: ReadonlySet<number>): Edit[] {
  const orphaned = droppedWith(edits, dropped);
  return edits.filter((_, i) => !dropped.has(i) && !orphaned.has(i));
}

/** The edges (by index) that go with an operation whose proposal is dropped. */
export function droppedWith(edits: readonly Edit[], dropped: ReadonlySet<number>): Set<number> {
  const droppedOps = new Set<string>();
  edits.forEach((e, i) => {
    if (dropped.has(i) && e.kind === 'add_operation') droppedOps.add(e.id);
  });
  const out = new Set<number>();
  edits.forEach((e, i) => {
    if (e.kind === 'add_edge' && (droppedOps.has(e.from) || droppedOps.has(e.to))) out.add(i);
  });
  return out;
}
