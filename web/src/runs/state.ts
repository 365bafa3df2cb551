//! The runs page's state: the past runs of `flexteam run` as listed rows, the chosen run and
//! its detail, and whether that detail can be replayed from a trace.
import type { CellView, RobotView, RunDetail, RunInfo, RunOpState, RunStatus } from '../api/types';
import type { Replayable } from '../sim/SimulationView';

/** One row of the runs table, every cell as shown. */
export interface RunRow {
  id: number;
  task: string;
  cell: string;
  robots: string;
  status: RunInfo['status'];
  /** The status in words: an abandoned run says so, and which run began instead. */
  statusText: string;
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
  /** Whether a list has arrived: until then a run cannot be known to be missing. */
  listed: boolean;
  /**
   * A run asked for (by the address) that the journal does not hold: there is nothing to
   * load or reload, only other runs to pick.
   */
  missing: number | null;
}

export type RunsAction =
  | { type: 'listed'; runs: RunInfo[] }
  | { type: 'select'; id: number | null }
  | { type: 'loaded'; detail: RunDetail }
  | { type: 'failed'; message: string }
  /** The server has no such run (404), though it may have been listed a moment ago. */
  | { type: 'missing'; id: number };

export function emptyRuns(): RunsState {
  return { runs: [], selected: null, detail: null, loading: false, error: null, listed: false, missing: null };
}

export function runsReducer(s: RunsState, a: RunsAction): RunsState {
  switch (a.type) {
    case 'listed': {
      const listed = { ...s, runs: a.runs, error: null, listed: true };
      // A missing run that has since been recorded (ids are never reused, so it is the one
      // asked for) is chosen after all.
      if (s.missing !== null && a.runs.some((r) => r.id === s.missing)) {
        return { ...listed, selected: s.missing, detail: null, loading: true, missing: null };
      }
      // A chosen run that is no longer in the journal is let go (the journal was replaced).
      const still = s.selected !== null && a.runs.some((r) => r.id === s.selected);
      return still ? listed : { ...listed, selected: null, detail: null, loading: false };
    }
    case 'select':
      if (a.id === s.selected) return s;
      if (a.id !== null && s.listed && !s.runs.some((r) => r.id === a.id)) {
        return { ...s, selected: null, detail: null, loading: false, error: null, missing: a.id };
      }
      return { ...s, selected: a.id, detail: null, loading: a.id !== null, error: null, missing: null };
    case 'loaded':
      // A late answer for a run no longer chosen is dropped.
      if (a.detail.run.id !== s.selected) return s;
      return { ...s, detail: a.detail, loading: false, error: null };
    case 'failed':
      return { ...s, loading: false, error: a.message };
    case 'missing':
      if (a.id !== s.selected) return s;
      return { ...s, selected: null, detail: null, loading: false, error: null, missing: a.id };
  }
}

/**
 * Whether the chosen run's detail is to be loaded again after a list came: while the run is
 * running (its events grow though the list's counts may lag), or once the list says it
 * changed since the detail was loaded (it ended, got events, was resumed or reloaded). The
 * list is polled, the detail only loaded on a choice: without this the detail of a run that
 * has since completed still said `running`.
 */
export function detailStale(s: RunsState): boolean {
  if (s.selected === null || s.detail === null || s.detail.run.id !== s.selected) return false;
  const row = s.runs.find((r) => r.id === s.selected);
  if (!row) return false;
  const d = s.detail.run;
  return (
    row.status === 'running' ||
    row.status !== d.status ||
    row.events !== d.events ||
    row.ops_done !== d.ops_done ||
    row.ended_unix_ms !== d.ended_unix_ms ||
    row.resumes !== d.resumes ||
    row.task_digest !== d.task_digest
  );
}

/** What the page says of a run the journal does not hold, and what to do instead. */
export function missingText(id: number, runs: readonly RunInfo[]): string {
  if (runs.length === 0) return `There is no run ${id} in this journal: it holds no runs yet.`;
  const which = runs.length === 1 ? `run ${runs[0].id}, its only one,` : `one of its ${runs.length} runs`;
  return `There is no run ${id} in this journal: pick ${which} from the list.`;
}

/**
 * Where to scroll a list (`view`: its scroll offset and height) so that a row is wholly in
 * view below a header that stays on top; `null` when it is already.
 */
export function scrollToShow(row: { top: number; height: number }, view: { top: number; height: number }, header = 0): number | null {
  if (row.top - header < view.top) return Math.max(0, row.top - header);
  if (row.top + row.height > view.top + view.height) return row.top + row.height - view.height;
  return null;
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

/** How a run stands, in words: `failed` for an abandoned run said as what happened to it. */
export function statusText(r: RunInfo): string {
  // `== null` also takes a server from before `abandoned_by`, which leaves it out, as none.
  return r.abandoned_by != null ? `abandoned (run ${r.abandoned_by} began afresh)` : r.status;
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
    statusText: statusText(r),
    start: new Date(r.started_unix_ms).toLocaleString(),
    duration,
    ops: `${r.ops_done}/${r.ops_total}`,
    resumes: r.resumes,
  };
}

/**
 * The robots to draw, under the names the run gave them (the cell file's `r1`, as its
 * events and Gantt chart say), not the task model's (`robot-1`). `flexteam run` gives a
 * robot named like one of the model's robots that one's base and reach, and any other the
 * model's first robot's (docs/run.md), so that is where each is drawn.
 */
export function runRobots(names: readonly string[], model: readonly RobotView[]): RobotView[] {
  const first = model[0];
  if (!first) return [];
  return names.map((id) => {
    const r = model.find((m) => m.id === id) ?? first;
    return { id, x: r.x, y: r.y, reach: r.reach };
  });
}

/** What the replay viewer draws of a run: only a virtual cell's run has a trace and a cell. */
export function replayOf(d: RunDetail): Replayable | null {
  if (d.trace.length === 0 || d.cell === null) return null;
  // A run journaled without its robots' names keeps the model's.
  const cell: CellView = d.run.robots.length > 0 ? { ...d.cell, robots: runRobots(d.run.robots, d.cell.robots) } : d.cell;
  return { trace: d.trace, cell, agents: d.agents, gantt: d.gantt, faults: d.faults, report: null };
}

export const OP_STATE_LABEL: Record<RunOpState, string> = {
  waiting: 'waiting',
  candidate: 'candidate',
  in_progress: 'in progress',
  executing: 'executing',
  done: 'done',
};

/**
 * An operation's last state as the Runs page says it. A run that has ended executes nothing:
 * an operation it still lists as executing (or in progress) was when the run was stopped or
 * failed, and whether the robot finished it is not known.
 */
export function opLabel(state: RunOpState, status: RunStatus): string {
  if (status !== 'running' && (state === 'executing' || state === 'in_progress')) return `${OP_STATE_LABEL[state]} when the run ended`;
  return OP_STATE_LABEL[state];
}

/** How many operations are in each state, in the order of the states. */
export function opCounts(d: RunDetail): [RunOpState, number][] {
  const order: RunOpState[] = ['done', 'executing', 'in_progress', 'candidate', 'waiting'];
  return order.map((k) => [k, d.ops.filter((o) => o.state === k).length] as [RunOpState, number]).filter(([, n]) => n > 0);
}
