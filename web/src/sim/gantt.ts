//! The Gantt chart of a run as rows and bars in seconds, ready to be drawn at any width.
import type { AgentView, Fault, GanttBar, TraceEvent } from '../api/types';

export interface GanttRow {
  agent: string;
  kind: 'robot' | 'human';
}

export interface Bar {
  row: number;
  agent: string;
  op: string;
  start: number;
  end: number;
  /** This attempt failed (the agent did not do the operation then). */
  failed: boolean;
  /** The attempt failed, or a fault of the run concerns its operation. */
  fault: boolean;
}

export interface Mark {
  row: number;
  t: number;
}

export interface GanttModel {
  rows: GanttRow[];
  bars: Bar[];
  /** The robots' pictures. */
  senses: Mark[];
  /** Faults of the run, on the row of the agent concerned when the trace says who. */
  faults: { t: number; row: number | null; kind: string; op: string | null; message: string }[];
  span: number;
  ticks: number[];
}

/** Round tick steps (1, 2, 5 times a power of ten) with at most `max` ticks over the span. */
export function niceTicks(span: number, max = 8): number[] {
  if (!(span > 0) || max < 1) return [0];
  const raw = span / max;
  const pow = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * pow).find((s) => s >= raw) ?? 10 * pow;
  const ticks: number[] = [];
  for (let t = 0; t <= span + step * 1e-9; t += step) ticks.push(Number(t.toFixed(6)));
  return ticks;
}

export function ganttModel(input: {
  gantt: readonly GanttBar[];
  agents: readonly AgentView[];
  trace: readonly TraceEvent[];
  faults: readonly Fault[];
}): GanttModel {
  const rows: GanttRow[] = input.agents.map((a) => ({ agent: a.id, kind: a.kind }));
  const rowOf = new Map(rows.map((r, i) => [r.agent, i] as const));
  const ensure = (agent: string, kind: 'robot' | 'human'): number => {
    let i = rowOf.get(agent);
    if (i === undefined) {
      i = rows.length;
      rows.push({ agent, kind });
      rowOf.set(agent, i);
    }
    return i;
  };
  const faultOps = new Set(input.faults.map((f) => f.op).filter((o): o is string => o !== null));

  const bars: Bar[] = input.gantt.map((g) => ({
    row: ensure(g.agent, 'human'),
    agent: g.agent,
    op: g.op,
    start: Math.min(g.start_s, g.end_s),
    end: Math.max(g.start_s, g.end_s),
    failed: g.failed,
    fault: g.failed || faultOps.has(g.op),
  }));
  const senses: Mark[] = [];
  let last = 0;
  for (const e of input.trace) {
    last = Math.max(last, e.t);
    if (e.kind === 'sense') senses.push({ row: ensure(e.agent, 'robot'), t: e.t });
  }
  // Who a fault concerns: the last agent that failed or was dispatched on its operation before it.
  const faults = input.faults.map((f) => {
    let row: number | null = null;
    if (f.op) {
      for (const e of input.trace) {
        if (e.t > f.t_s + 1e-9) break;
        if ((e.kind === 'fail' || e.kind === 'dispatch') && e.op === f.op) row = rowOf.get(e.agent) ?? null;
      }
    }
    return { t: f.t_s, row, kind: f.kind, op: f.op, message: f.message };
  });
  const span = Math.max(last, ...bars.map((b) => b.end), ...faults.map((f) => f.t), 0);
  return { rows, bars, senses, faults, span, ticks: niceTicks(span) };
}

/**
 * The pictures of each row as one SVG path of short vertical strokes, one a drawn column
 * (`x` rounded to a quarter unit): a run of 200,000 pictures was 200,000 elements, and the
 * chart took seconds for each frame of the replay.
 */
export function senseTickPaths(senses: readonly Mark[], x: (t: number) => number, top: (row: number) => number, length: number): { row: number; d: string }[] {
  const columns = new Map<number, Set<number>>();
  for (const m of senses) {
    let row = columns.get(m.row);
    if (!row) columns.set(m.row, (row = new Set()));
    row.add(Math.round(x(m.t) * 4) / 4);
  }
  return [...columns]
    .sort(([a], [b]) => a - b)
    .map(([row, xs]) => {
      const y = top(row);
      return { row, d: [...xs].sort((a, b) => a - b).map((v) => `M${v} ${y}v${length}`).join('') };
    });
}
