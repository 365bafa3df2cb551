//! Which operations lie on a cycle of the precedence graph, so that the whole cycle is marked, not only the edge the checker underlines.

/**
 * Each operation on a cycle, with the number of its cycle (its strongly connected
 * component, Tarjan's algorithm without recursion: a long chain must not overflow the
 * stack). An operation that is its own predecessor is on a cycle of its own.
 */
export function cycleOf(ops: readonly string[], edges: readonly { from: string; to: string }[]): Map<string, number> {
  const succ = new Map<string, string[]>(ops.map((id) => [id, []]));
  const selfLoop = new Set<string>();
  for (const e of edges) {
    if (!succ.has(e.from) || !succ.has(e.to)) continue;
    if (e.from === e.to) selfLoop.add(e.from);
    succ.get(e.from)!.push(e.to);
  }
  const index = new Map<string, number>();
  const low = new Map<string, number>();
  const onStack = new Set<string>();
  const stack: string[] = [];
  const out = new Map<string, number>();
  let next = 0;
  let components = 0;
  for (const root of ops) {
    if (index.has(root)) continue;
    // Each frame: the operation and how many of its successors were visited.
    const frames: [string, number][] = [[root, 0]];
    index.set(root, next);
    low.set(root, next++);
    stack.push(root);
    onStack.add(root);
    while (frames.length > 0) {
      const frame = frames[frames.length - 1];
      const [v, i] = frame;
      const succs = succ.get(v)!;
      if (i < succs.length) {
        frame[1] = i + 1;
        const w = succs[i];
        if (!index.has(w)) {
          index.set(w, next);
          low.set(w, next++);
          stack.push(w);
          onStack.add(w);
          frames.push([w, 0]);
        } else if (onStack.has(w)) {
          low.set(v, Math.min(low.get(v)!, index.get(w)!));
        }
        continue;
      }
      frames.pop();
      if (frames.length > 0) {
        const parent = frames[frames.length - 1][0];
        low.set(parent, Math.min(low.get(parent)!, low.get(v)!));
      }
      if (low.get(v) === index.get(v)) {
        const members: string[] = [];
        let w: string;
        do {
          w = stack.pop()!;
          onStack.delete(w);
          members.push(w);
        } while (w !== v);
        if (members.length > 1 || selfLoop.has(v)) {
          for (const m of members) out.set(m, components);
          components++;
        }
      }
    }
  }
  return out;
}
