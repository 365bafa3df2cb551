//! Where Tab goes in the precedence graph: through the operations' boxes first, then the edges.

export type StopKind = 'node' | 'edge' | 'other';

/**
 * The graph's tab stops in the order Tab visits them: the document's order, except that the
 * edges come right after the last box. React Flow draws the edges' layer before the boxes'
 * one, so the browser's own order went through every edge before the first box.
 */
export function tabSequence<T>(stops: readonly T[], kind: (t: T) => StopKind): T[] {
  const edges = stops.filter((t) => kind(t) === 'edge');
  const rest = stops.filter((t) => kind(t) !== 'edge');
  let lastNode = -1;
  rest.forEach((t, i) => {
    if (kind(t) === 'node') lastNode = i;
  });
  // No box drawn (all out of view on a large graph): the edges stay where they were.
  if (lastNode < 0) return [...stops];
  return [...rest.slice(0, lastNode + 1), ...edges, ...rest.slice(lastNode + 1)];
}

/**
 * The stop Tab (Shift+Tab when `back`) moves to from `current` in `seq`, or null where the
 * move leaves the graph and is the browser's to make. A `current` that is no stop is the
 * graph's background, focused by a click on it: Tab goes from there to the first box,
 * Shift+Tab to the stop before it, as if the focus stood just before the boxes.
 */
export function tabTarget<T>(seq: readonly T[], current: T | null, kind: (t: T) => StopKind, back: boolean): T | null {
  const at = current === null ? -1 : seq.indexOf(current);
  if (at >= 0) return seq[at + (back ? -1 : 1)] ?? null;
  const firstNode = seq.findIndex((t) => kind(t) === 'node');
  if (firstNode < 0) return null;
  return back ? (seq[firstNode - 1] ?? null) : seq[firstNode];
}
