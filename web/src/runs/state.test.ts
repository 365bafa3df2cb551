//! Tests of the runs page's state: rows, selection, late answers, what can be replayed.
import { describe, expect, it } from 'vitest';
import type { RunDetail, RunInfo } from '../api/types';
import { detailStale, emptyRuns, formatDuration, missingText, opCounts, opLabel, replayOf, runRobots, runRow, runsReducer, scrollToShow } from './state';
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
  abandoned_by: null,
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
    expect(row).toMatchObject({ id: 3, task: 'palletizing', cell: 'bench', robots: 'robot-1, robot-2', status: 'completed', statusText: 'completed', duration: '3 min 05 s', ops: '5/8', resumes: 2 });
    // A run given up when another began afresh is not just "failed".
    expect(runRow(info(4, { status: 'failed', abandoned_by: 9 }), 0)).toMatchObject({ status: 'failed', statusText: 'abandoned (run 9 began afresh)' });
    // A server from before the field leaves it out: the run was not abandoned.
    const { abandoned_by: _, ...older } = info(4);
    expect(runRow(older as RunInfo, 0).statusText).toBe('completed');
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
    const r = replayOf(detail(1, { run: info(1, { robots: ['robot-1'] }), trace, cell: palletizingCell, agents }));
    expect(r?.report).toBeNull();
    expect(r?.trace).toHaveLength(trace.length);
    expect(r?.cell.positions).toBe(palletizingCell.positions);
    expect(r?.cell.robots).toEqual(palletizingCell.robots);
    expect(r?.agents).toBe(agents);
  });

  it("draws a run's robots under the cell file's names, at the model robot's base", () => {
    // The model has robot-1 at the origin; the cell file's robots are r1 and r2.
    const model = [{ id: 'robot-1', x: 0, y: 0, reach: 0.85 }];
    expect(runRobots(['r1', 'r2'], model)).toEqual([
      { id: 'r1', x: 0, y: 0, reach: 0.85 },
      { id: 'r2', x: 0, y: 0, reach: 0.85 },
    ]);
    // A robot named like one of the model's takes that one's base and reach.
    const two = [...model, { id: 'r2', x: 0.4, y: 0.9, reach: null }];
    expect(runRobots(['r1', 'r2'], two)).toEqual([
      { id: 'r1', x: 0, y: 0, reach: 0.85 },
      { id: 'r2', x: 0.4, y: 0.9, reach: null },
    ]);
    // A model without a robot has no base to draw.
    expect(runRobots(['r1'], [])).toEqual([]);
    const r = replayOf(detail(1, { run: info(1, { robots: ['r1', 'r2'] }), trace: palletizingTrace(), cell: palletizingCell }));
    expect(r?.cell.robots.map((x) => x.id)).toEqual(['r1', 'r2']);
    // Without the run's names the model's stay.
    const bare = replayOf(detail(1, { run: info(1, { robots: [] }), trace: palletizingTrace(), cell: palletizingCell }));
    expect(bare?.cell.robots).toBe(palletizingCell.robots);
  });

  it('says plainly that an asked-for run is not in the journal, with nothing to load', () => {
    let s = runsReducer(emptyRuns(), { type: 'listed', runs: [info(3), info(2), info(1)] });
    s = runsReducer(s, { type: 'select', id: 5 });
    // Nothing is chosen, so there is nothing to load or reload.
    expect(s).toMatchObject({ selected: null, loading: false, missing: 5, error: null });
    expect(missingText(5, s.runs)).toBe('There is no run 5 in this journal: pick one of its 3 runs from the list.');
    expect(missingText(5, [info(1)])).toBe('There is no run 5 in this journal: pick run 1, its only one, from the list.');
    expect(missingText(5, [])).toBe('There is no run 5 in this journal: it holds no runs yet.');
    // Picking a run that is there ends it.
    s = runsReducer(s, { type: 'select', id: 2 });
    expect(s).toMatchObject({ selected: 2, loading: true, missing: null });
  });

  it('takes a run the server does not have (404) as missing', () => {
    // Before any list arrives the run is asked for; the server's 404 settles it.
    let s = runsReducer(emptyRuns(), { type: 'select', id: 5 });
    expect(s).toMatchObject({ selected: 5, loading: true, missing: null });
    s = runsReducer(s, { type: 'missing', id: 5 });
    expect(s).toMatchObject({ selected: null, loading: false, missing: 5 });
    // A late 404 for a run no longer chosen changes nothing.
    s = runsReducer(s, { type: 'select', id: 6 });
    expect(runsReducer(s, { type: 'missing', id: 5 })).toBe(s);
  });

  it('chooses a missing run once the journal records it', () => {
    let s = runsReducer(emptyRuns(), { type: 'listed', runs: [info(4)] });
    s = runsReducer(s, { type: 'select', id: 5 });
    s = runsReducer(s, { type: 'listed', runs: [info(4)] });
    expect(s.missing).toBe(5);
    s = runsReducer(s, { type: 'listed', runs: [info(5), info(4)] });
    expect(s).toMatchObject({ selected: 5, loading: true, missing: null });
  });

  it('scrolls a list only as far as needed to show a row below its header', () => {
    const view = { top: 0, height: 100 };
    expect(scrollToShow({ top: 30, height: 24 }, view, 24)).toBeNull();
    // Below the view: scrolled up to show its bottom edge.
    expect(scrollToShow({ top: 200, height: 24 }, view, 24)).toBe(124);
    // Above it (or under the header): scrolled down to just below the header.
    expect(scrollToShow({ top: 40, height: 24 }, { top: 30, height: 100 }, 24)).toBe(16);
    expect(scrollToShow({ top: 10, height: 24 }, { top: 5, height: 100 }, 24)).toBe(0);
  });

  it('says an operation a stopped or failed run left executing was executing when the run ended', () => {
    expect(opLabel('executing', 'running')).toBe('executing');
    expect(opLabel('executing', 'stopped')).toBe('executing when the run ended');
    expect(opLabel('in_progress', 'failed')).toBe('in progress when the run ended');
    expect(opLabel('done', 'stopped')).toBe('done');
    expect(opLabel('waiting', 'completed')).toBe('waiting');
  });

  it('counts the operations by state', () => {
    expect(opCounts(detail(1))).toEqual([
      ['done', 1],
      ['executing', 1],
      ['waiting', 2],
    ]);
  });

  it("reloads the chosen run's detail while it runs or once the list says it changed, not otherwise", () => {
    const chosen = (row: RunInfo, shown: RunInfo) => {
      let st = runsReducer(emptyRuns(), { type: 'listed', runs: [row, info(2)] });
      st = runsReducer(st, { type: 'select', id: row.id });
      return runsReducer(st, { type: 'loaded', detail: detail(row.id, { run: shown }) });
    };
    const running = info(1, { status: 'running', ended_unix_ms: null, events: 15, ops_done: 7 });
    // The list and the detail agree on a completed run: nothing to fetch every 5 s.
    expect(detailStale(chosen(info(1), info(1)))).toBe(false);
    // Running: its events grow whatever the list's counts say.
    expect(detailStale(chosen(running, running))).toBe(true);
    // The detail says running, the list completed 8/8: the run ended since.
    expect(detailStale(chosen(info(1), running))).toBe(true);
    expect(detailStale(chosen(info(1, { events: 41 }), info(1)))).toBe(true);
    expect(detailStale(chosen(info(1, { resumes: 1 }), info(1)))).toBe(true);
    // No detail yet (its load is in flight) or nothing chosen: nothing more to ask for.
    const loading = runsReducer(runsReducer(emptyRuns(), { type: 'listed', runs: [running] }), { type: 'select', id: 1 });
    expect(detailStale(loading)).toBe(false);
    expect(detailStale(runsReducer(emptyRuns(), { type: 'listed', runs: [running] }))).toBe(false);
  });

  it('keeps the selection when a reloaded detail of the same run replaces the shown one', () => {
    let st = runsReducer(emptyRuns(), { type: 'listed', runs: [info(1, { status: 'running' })] });
    st = runsReducer(st, { type: 'select', id: 1 });
    st = runsReducer(st, { type: 'loaded', detail: detail(1, { run: info(1, { status: 'running', events: 15 }) }) });
    st = runsReducer(st, { type: 'loaded', detail: detail(1, { run: info(1, { events: 27 }) }) });
    expect(st.selected).toBe(1);
    expect(st.loading).toBe(false);
    expect(st.detail?.run.events).toBe(27);
  });
});
