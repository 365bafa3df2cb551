//! Where Tab goes in the precedence graph: through the operations' boxes first, then the edges;
//! on a graph too large to draw whole, through every operation, drawn or not.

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

/**
 * A stop of a large graph's Tab order: an element drawn (a box's also names its operation),
 * or an operation whose box is not drawn because it is out of view.
 */
export type VirtualStop<T> = { stop: T; op?: string } | { stop?: undefined; op: string };

/**
 * The Tab order of a graph that draws only the boxes in view: every operation in the model's
 * order, the drawn ones as their boxes, in place of the boxes drawn (before the edges, as in
 * tabSequence). Tab through the drawn boxes alone left a keyboard user no way to the rest.
 * `opOf` names a box's operation; `afterBoxes` tells a stop that is neither box nor edge
 * standing after the graph's layers (its zoom buttons) from one before them (the toolbar):
 * with no box drawn, nothing else says where the operations go.
 */
export function virtualSequence<T>(
  stops: readonly T[],
  kind: (t: T) => StopKind,
  opOf: (t: T) => string | undefined,
  afterBoxes: (t: T) => boolean,
  ops: readonly string[],
): VirtualStop<T>[] {
  const drawn = new Map<string, T>();
  for (const t of stops) {
    const op = kind(t) === 'node' ? opOf(t) : undefined;
    if (op !== undefined && !drawn.has(op)) drawn.set(op, t);
  }
  const boxes: VirtualStop<T>[] = [];
  const listed = new Set<string>();
  for (const op of ops) {
    // A duplicate id (E101) is one box, drawn for the first of them.
    if (listed.has(op)) continue;
    listed.add(op);
    const t = drawn.get(op);
    boxes.push(t === undefined ? { op } : { stop: t, op });
  }
  // A box the model no longer has (drawn a moment after a removal) stays reachable.
  for (const t of stops) {
    const op = kind(t) === 'node' ? opOf(t) : undefined;
    if (kind(t) === 'node' && (op === undefined || !listed.has(op))) boxes.push({ stop: t, op });
  }
  const others = stops.filter((t) => kind(t) === 'other');
  return [
    ...others.filter((t) => !afterBoxes(t)).map((t) => ({ stop: t })),
    ...boxes,
    ...stops.filter((t) => kind(t) === 'edge').map((t) => ({ stop: t })),
    ...others.filter(afterBoxes).map((t) => ({ stop: t })),
  ];
}

/**
 * tabTarget in a virtualSequence. `current` is the element focused, or the operation Tab
 * moved to last while its box is not drawn yet (so a second Tab pressed before it is drawn
 * goes on from there, not from the graph's background); null is the background.
 */
export function virtualTarget<T>(
  seq: readonly VirtualStop<T>[],
  current: { stop: T } | { op: string } | null,
  kind: (t: T) => StopKind,
  back: boolean,
): VirtualStop<T> | null {
  const at =
    current === null
      ? undefined
      : 'op' in current
        ? seq.find((s) => s.op === current.op)
        : seq.find((s) => s.stop === current.stop);
  const kindOf = (s: VirtualStop<T>): StopKind => (s.op !== undefined ? 'node' : kind(s.stop as T));
  return tabTarget(seq, at ?? null, kindOf, back);
}
