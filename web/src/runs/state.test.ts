//! Tests of the runs page's state: rows, selection, late answers, what can be replayed.
import { describe, expect, it } from 'vitest';
import type { RunDetail, RunInfo } from '../api/types';
import { emptyRuns, formatDuration, opCounts, replayOf, runRow, runsReducer } from './state';
import { palletizingCell, palletizingTrace } from '../test/fixtures';

const info = (id: number, over: Partial<RunInfo> = {}): RunInfo => ({
  id,
  task: 'palletizing',
  task_digest: '0123456789abcdef',
  cell: 'bench',
  robots: ['robot-1', 'robot-2'],
  strategy: 'memory',
  status: 'completed',
  started_unix_ms: 1_000_000,
  ended_unix_ms: 1_000_000 + 185_000,
  events: 40,
  ops_done: 8,
  ops_total: 8,
  resumes: 0,
  ...over,
});

const detail = (id: number, over: Partial<RunDetail> = {}): RunDetail => ({
  run: info(id),
  task_xml: '<task/>',
  ops: [
    { op: 'a', state: 'done', by: 'robot-1', t_s: 3 },
    { op: 'b', state: 'executing', by: 'robot-2', t_s: 4 },
    { op: 'c', state: 'waiting', by: null, t_s: 0 },
    { op: 'd', state: 'waiting', by: null, t_s: 0 },
  ],
  events: [],
  trace: [],
  cell: null,
  agents: [],
  gantt: [],
  faults: [],
  problems: [],
  ...over,
});

describe('runs state', () => {
  it('shows each run as a row: robots, duration, operations done, resumes', () => {
    const row = runRow(info(3, { resumes: 2, ops_done: 5 }), 0);
    expect(row).toMatchObject({ id: 3, task: 'palletizing', cell: 'bench', robots: 'robot-1, robot-2', status: 'completed', duration: '3 min 05 s', ops: '5/8', resumes: 2 });
    expect(row.start).toBe(new Date(1_000_000).toLocaleString());
    // A run still going is timed up to now; one that crashed without an end has no duration.
    expect(runRow(info(4, { status: 'running', ended_unix_ms: null }), 1_000_000 + 12_000).duration).toBe('12 s so far');
    expect(runRow(info(5, { status: 'failed', ended_unix_ms: null }), 5e12).duration).toBe('—');
  });

  it('formats durations', () => {
    expect(formatDuration(0)).toBe('0 s');
    expect(formatDuration(59_400)).toBe('59 s');
    expect(formatDuration(3_600_000 + 2 * 60_000)).toBe('1 h 02 min');
    expect(formatDuration(-5)).toBe('0 s');
  });

  it('loads the chosen run and drops a late answer for another', () => {
    let s = runsReducer(emptyRuns(), { type: 'listed', runs: [info(2), info(1)] });
    expect(s.runs.map((r) => r.id)).toEqual([2, 1]);
    s = runsReducer(s, { type: 'select', id: 1 });
    expect(s).toMatchObject({ selected: 1, loading: true, detail: null });
    s = runsReducer(s, { type: 'select', id: 2 });
    s = runsReducer(s, { type: 'loaded', detail: detail(1) });
    expect(s.detail).toBeNull();
    s = runsReducer(s, { type: 'loaded', detail: detail(2) });
    expect(s).toMatchObject({ selected: 2, loading: false });
    expect(s.detail?.run.id).toBe(2);
    // Refreshing the list keeps the choice while the run is still listed...
    s = runsReducer(s, { type: 'listed', runs: [info(3), info(2), info(1)] });
    expect(s.detail?.run.id).toBe(2);
    // ...and lets it go when it is not.
    s = runsReducer(s, { type: 'listed', runs: [info(7)] });
    expect(s).toMatchObject({ selected: null, detail: null });
  });

  it('keeps an error until the next answer', () => {
    let s = runsReducer(emptyRuns(), { type: 'select', id: 9 });
    s = runsReducer(s, { type: 'failed', message: 'the run journal has no run 9' });
    expect(s).toMatchObject({ loading: false, error: 'the run journal has no run 9' });
    s = runsReducer(s, { type: 'listed', runs: [] });
    expect(s.error).toBeNull();
  });

  it('replays a run only when it has a trace and a cell to draw it in', () => {
    expect(replayOf(detail(1))).toBeNull();
    const trace = palletizingTrace();
    expect(replayOf(detail(1, { trace, cell: null }))).toBeNull();
    const agents = [{ id: 'robot-1', kind: 'robot' as const }];
    const r = replayOf(detail(1, { trace, cell: palletizingCell, agents }));
    expect(r?.report).toBeNull();
    expect(r?.trace).toHaveLength(trace.length);
    expect(r?.cell).toBe(palletizingCell);
    expect(r?.agents).toBe(agents);
  });

  it('counts the operations by state', () => {
    expect(opCounts(detail(1))).toEqual([
      ['done', 1],
      ['executing', 1],
      ['waiting', 2],
    ]);
  });
});
