//! Tests of the live monitor's state.
import { describe, expect, it } from 'vitest';
import type { RunReport } from '../api/types';
import { applyLive, emptyLive } from './state';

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
    expect(s.log).toHaveLength(1);
    const report = { completed: true, makespan_s: 3 } as RunReport;
    s = applyLive(s, { type: 'end', report });
    expect(s.report).toBe(report);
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
