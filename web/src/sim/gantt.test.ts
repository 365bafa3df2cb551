//! Tests of the Gantt chart model.
import { describe, expect, it } from 'vitest';
import type { TraceEvent } from '../api/types';
import { ganttModel, niceTicks, senseTickPaths } from './gantt';

describe('gantt bars', () => {
  const trace: TraceEvent[] = [
    { t: 0, kind: 'start', task: 't', strategy: 'memory', seed: 1 },
    { t: 1.6, kind: 'sense', agent: 'robot-1', camera: { x: 0.5, y: 0 }, seen: [] },
    { t: 2, kind: 'dispatch', agent: 'robot-1', op: 'a' },
    { t: 5, kind: 'fail', agent: 'robot-1', op: 'a', reason: 'nothing to grasp' },
    { t: 9.5, kind: 'end', completed: true, stalled: false },
  ];
  const model = ganttModel({
    agents: [
      { id: 'robot-1', kind: 'robot' },
      { id: 'human-1', kind: 'human' },
    ],
    gantt: [
      { agent: 'human-1', op: 'b', start_s: 0.1, end_s: 2.9, failed: false },
      { agent: 'robot-1', op: 'a', start_s: 2, end_s: 5, failed: true },
      { agent: 'anna', op: 'c', start_s: 4, end_s: 3, failed: false },
    ],
    trace,
    faults: [{ op: 'a', kind: 'failed_dispatch', t_s: 5, message: 'nothing to grasp' }],
  });

  it('has a row per agent, listed ones first', () => {
    expect(model.rows.map((r) => r.agent)).toEqual(['robot-1', 'human-1', 'anna']);
  });

  it('puts each bar on its agent row, start before end', () => {
    expect(model.bars.map((b) => [b.row, b.op, b.start, b.end])).toEqual([
      [1, 'b', 0.1, 2.9],
      [0, 'a', 2, 5],
      [2, 'c', 3, 4],
    ]);
  });

  it('marks failed bars and places faults on the agent that failed', () => {
    expect(model.bars.find((b) => b.op === 'a')!.failed).toBe(true);
    expect(model.bars.find((b) => b.op === 'a')!.fault).toBe(true);
    expect(model.bars.find((b) => b.op === 'c')!.fault).toBe(false);
    expect(model.bars.find((b) => b.op === 'b')!.fault).toBe(false);
    expect(model.faults).toEqual([{ t: 5, row: 0, kind: 'failed_dispatch', op: 'a', message: 'nothing to grasp' }]);
  });

  it('spans the whole trace and ticks at round seconds', () => {
    expect(model.span).toBe(9.5);
    expect(model.senses).toEqual([{ row: 0, t: 1.6 }]);
    expect(model.ticks).toEqual([0, 2, 4, 6, 8]);
  });
});

describe('ticks', () => {
  it('uses 1-2-5 steps', () => {
    expect(niceTicks(10, 5)).toEqual([0, 2, 4, 6, 8, 10]);
    expect(niceTicks(137.8, 8)).toEqual([0, 20, 40, 60, 80, 100, 120]);
    expect(niceTicks(0.3, 3)).toEqual([0, 0.1, 0.2, 0.3]);
    expect(niceTicks(0)).toEqual([0]);
  });
});

describe('senseTickPaths', () => {
  it('draws the pictures of each row as one path, one stroke a column', () => {
    const senses = [
      { row: 1, t: 2 },
      { row: 0, t: 1 },
      { row: 0, t: 1.03 },
      { row: 0, t: 3 },
    ];
    const paths = senseTickPaths(senses, (t) => t * 10, (row) => 100 + row * 30, 6);
    expect(paths).toEqual([
      { row: 0, d: 'M10 100v6M10.25 100v6M30 100v6' },
      { row: 1, d: 'M20 130v6' },
    ]);
  });
  it('keeps 200,000 pictures to the columns they fall in', () => {
    const senses = Array.from({ length: 200_000 }, (_, i) => ({ row: 0, t: i * 1.5 }));
    const [p] = senseTickPaths(senses, (t) => 110 + (t / 300_000) * 880, () => 25, 6);
    expect(p!.d.split('M').length - 1).toBeLessThanOrEqual(880 * 4 + 1);
  });
});
