//! The runs page's state: the past runs of `flexteam run` as listed rows, the chosen run and
//! its detail, and whether that detail can be replayed from a trace.
import type { RunDetail, RunInfo, RunOpState } from '../api/types';
import type { Replayable } from '../sim/SimulationView';

/** One row of the runs table, every cell as shown. */
export interface RunRow {
  id: number;
  task: string;
  cell: string;
  robots: string;
  status: RunInfo['status'];
  start: string;
  duration: string;
  ops: string;
  resumes: number;
}

export interface RunsState {
  runs: RunInfo[];
  /** The run chosen, by id. */
  selected: number | null;
  /** The chosen run's detail once it arrived. */
  detail: RunDetail | null;
  loading: boolean;
  error: string | null;
}

export type RunsAction =
  | { type: 'listed'; runs: RunInfo[] }
  | { type: 'select'; id: number | null }
  | { type: 'loaded'; detail: RunDetail }
  | { type: 'failed'; message: string };

export function emptyRuns(): RunsState {
  return { runs: [], selected: null, detail: null, loading: false, error: null };
}

export function runsReducer(s: RunsState, a: RunsAction): RunsState {
  switch (a.type) {
    case 'listed': {
      // A chosen run that is no longer in the journal is let go (the journal was replaced).
      const still = s.selected !== null && a.runs.some((r) => r.id === s.selected);
      return still ? { ...s, runs: a.runs, error: null } : { ...s, runs: a.runs, selected: null, detail: null, loading: false, error: null };
    }
    case 'select':
      if (a.id === s.selected) return s;
      return { ...s, selected: a.id, detail: null, loading: a.id !== null, error: null };
    case 'loaded':
      // A late answer for a run no longer chosen is dropped.
      if (a.detail.run.id !== s.selected) return s;
      return { ...s, detail: a.detail, loading: false, error: null };
    case 'failed':
      return { ...s, loading: false, error: a.message };
  }
}

/** `1 h 02 min`, `3 min 05 s`, `12 s`. */
export function formatDuration(ms: number): string {
  const total = Math.max(0, Math.round(ms / 1000));
  const h = Math.floor(total / 3600);
  const m = Math.floor((total % 3600) / 60);
  const sec = total % 60;
  const pad = (n: number) => String(n).padStart(2, '0');
  if (h > 0) return `${h} h ${pad(m)} min`;
  if (m > 0) return `${m} min ${pad(sec)} s`;
  return `${sec} s`;
}

/** A run as its table row; `now` (ms since the epoch) times a run that has not ended. */
export function runRow(r: RunInfo, now: number): RunRow {
  const duration =
    r.ended_unix_ms !== null
      ? formatDuration(r.ended_unix_ms - r.started_unix_ms)
      : r.status === 'running'
        ? `${formatDuration(now - r.started_unix_ms)} so far`
        : '—';
  return {
    id: r.id,
    task: r.task,
    cell: r.cell,
    robots: r.robots.join(', '),
    status: r.status,
    start: new Date(r.started_unix_ms).toLocaleString(),
    duration,
    ops: `${r.ops_done}/${r.ops_total}`,
    resumes: r.resumes,
  };
}

/** What the replay viewer draws of a run: only a virtual cell's run has a trace and a cell. */
export function replayOf(d: RunDetail): Replayable | null {
  if (d.trace.length === 0 || d.cell === null) return null;
  return { trace: d.trace, cell: d.cell, agents: d.agents, gantt: d.gantt, faults: d.faults, report: null };
}

export const OP_STATE_LABEL: Record<RunOpState, string> = {
  waiting: 'waiting',
  candidate: 'candidate',
  in_progress: 'in progress',
  executing: 'executing',
  done: 'done',
};

/** How many operations are in each state, in the order of the states. */
export function opCounts(d: RunDetail): [RunOpState, number][] {
  const order: RunOpState[] = ['done', 'executing', 'in_progress', 'candidate', 'waiting'];
  return order.map((k) => [k, d.ops.filter((o) => o.state === k).length] as [RunOpState, number]).filter(([, n]) => n > 0);
}
