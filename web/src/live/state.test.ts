//! Tests of the live monitor's state.
import { describe, expect, it } from 'vitest';
import type { RunReport } from '../api/types';
import { applyLive, emptyLive, teamCounts, teamText, whoText } from './state';

const op = (id: string, state: 'waiting' | 'candidate' | 'executing' | 'done', by: string | null = null) => ({
  op: id,
  state,
  by,
  i1: [],
  i2: [],
});

describe('live state', () => {
  it('starts from hello and applies the changed operations of each event', () => {
    let s = applyLive(emptyLive(), {
      type: 'hello',
      task: 'palletizing',
      agents: [{ id: 'robot-1', kind: 'robot' }],
      ops: [op('a', 'candidate'), op('b', 'waiting')],
    });
    expect(s.order).toEqual(['a', 'b']);
    s = applyLive(s, {
      type: 'event',
      event: { t: 1, kind: 'dispatch', agent: 'robot-1', op: 'a' },
      ops: [op('a', 'executing', 'robot-1')],
    });
    expect(s.ops.get('a')).toEqual(op('a', 'executing', 'robot-1'));
    expect(s.ops.get('b')!.state).toBe('waiting');
    expect(s.log).toEqual([{ t: 1, kind: 'dispatch', text: 'robot-1 starts a' }]);
    const report = { completed: true, makespan_s: 3 } as RunReport;
    s = applyLive(s, { type: 'end', report });
    expect(s.report).toBe(report);
  });

  it('follows a real run: its events in words with the robot, then how it ended', () => {
    let s = applyLive(emptyLive(), { type: 'hello', task: 't', agents: [], ops: [op('a', 'candidate')] });
    s = applyLive(s, {
      type: 'run_event',
      event: { seq: 1, t: 2.5, robot: 'robot-2', kind: 'dispatched', op: 'a', text: 'dispatched a' },
      ops: [op('a', 'executing', 'robot-2')],
    });
    expect(s.ops.get('a')!.by).toBe('robot-2');
    expect(s.log).toEqual([{ t: 2.5, kind: 'dispatched', text: 'robot-2 dispatched a' }]);
    expect(s.runEnd).toBeNull();
    s = applyLive(s, { type: 'run_end', status: null, message: 'the process stopped' });
    expect(s.runEnd).toEqual({ status: null, message: 'the process stopped' });
    // A new hello (a reconnect) starts over.
    s = applyLive(s, { type: 'hello', task: 't', agents: [], ops: [] });
    expect(s.runEnd).toBeNull();
    expect(s.log).toEqual([]);
  });

  it('keeps the log bounded', () => {
    let s = applyLive(emptyLive(), { type: 'hello', task: 't', agents: [], ops: [] });
    for (let i = 0; i < 1000; i++) {
      s = applyLive(s, { type: 'event', event: { t: i, kind: 'join', agent: 'x' }, ops: [] });
    }
    expect(s.log.length).toBe(400);
    expect(s.log[s.log.length - 1].t).toBe(999);
  });
});

describe('who a card names', () => {
  it('says who may take a candidate and who assumes someone is at it, and who does or did it', () => {
    expect(whoText({ state: 'candidate', by: 'r1', i1: ['r1'], i2: [] })).toBe('candidate for r1');
    expect(whoText({ state: 'assumed_in_progress', by: 'r1', i1: [], i2: ['r1'] })).toBe('r1 assumes someone is at it');
    expect(whoText({ state: 'assumed_in_progress', by: 'r1', i1: [], i2: ['r1', 'r2'] })).toBe('r1, r2 assume someone is at it');
    expect(whoText({ state: 'executing', by: 'human-1', i1: [], i2: [] })).toBe('by human-1');
    expect(whoText({ state: 'waiting', by: null, i1: [], i2: [] })).toBe('');
  });
  it("tells the followed run's team, and a simulation's strategy from its start", () => {
    let s = applyLive(emptyLive(), {
      type: 'hello',
      task: 'palletizing',
      agents: [
        { id: 'robot-1', kind: 'robot' },
        { id: 'robot-2', kind: 'robot' },
        { id: 'human-1', kind: 'human' },
      ],
      ops: [],
    });
    expect(teamText(s.agents, s.strategy)).toBe('robots robot-1, robot-2 · person human-1');
    s = applyLive(s, { type: 'event', event: { t: 0, kind: 'start', task: 'palletizing', strategy: 'paper', seed: 1 }, ops: [] });
    expect(teamText(s.agents, s.strategy)).toBe('robots robot-1, robot-2 · person human-1 · paper strategy');
    // A real run's hello names its robots only, and no event gives its strategy.
    expect(teamText([{ id: 'r1', kind: 'robot' }], null)).toBe('robot r1');
    expect(teamText([], null)).toBe('');
  });
});

describe('teamCounts', () => {
  it('counts a simulation\'s robots and people and names its strategy, for the list of runs', () => {
    const agents = [
      { id: 'robot-1', kind: 'robot' as const },
      { id: 'human-1', kind: 'human' as const },
      { id: 'human-2', kind: 'human' as const },
    ];
    expect(teamCounts(agents, 'memory')).toBe('1 robot, 2 people, memory');
  });
  it('says only the robots of a real run, which has no one strategy', () => {
    expect(teamCounts([{ id: 'r1', kind: 'robot' }, { id: 'r2', kind: 'robot' }], null)).toBe('2 robots');
  });
});
