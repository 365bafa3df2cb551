//! Tests of the replay engine on a recorded palletizing run.
import { describe, expect, it } from 'vitest';
import type { TraceEvent } from '../api/types';
import { palletizingCell, palletizingTrace } from '../test/fixtures';
import { buildReplay, CHECKPOINT_EVERY, eventsUpTo, frameAt, objectPlaces, reachedGoal, trackAt } from './replay';

const agents = [
  { id: 'robot-1', kind: 'robot' as const },
  { id: 'human-1', kind: 'human' as const },
];

describe('replay of a recorded run', () => {
  const replay = buildReplay({ trace: palletizingTrace(), cell: palletizingCell, agents });

  it('starts from the initial stacks', () => {
    const f = frameAt(replay, 0);
    expect(f.stacks.get('bottle-in-1')).toEqual(['bottle-1']);
    expect(f.stacks.has('pallet-1')).toBe(false);
    expect(reachedGoal(f, palletizingCell.goal)).toBe(false);
    expect(f.ended).toBe(false);
  });

  it('has the object in the hand between pick and place', () => {
    // human-1 picks bottle-3 at 0.9 s and places it on pallet-3 at 2.669 s.
    const f = frameAt(replay, 1.5);
    const human = f.agents.find((a) => a.id === 'human-1')!;
    expect(human.holding).toBe('bottle-3');
    expect(human.op).toBe('bottle-3');
    expect(objectPlaces(f).has('bottle-3')).toBe(false);
    const after = frameAt(replay, 2.669);
    expect(after.stacks.get('pallet-3')).toEqual(['bottle-3']);
    expect(after.agents.find((a) => a.id === 'human-1')!.holding).toBeNull();
    expect(after.done.has('bottle-3')).toBe(true);
  });

  it('moves the robot gripper to where it picks', () => {
    // robot-1 picks bottle-2 at bottle-in-2 (0.40, -0.40) at 6.667 s.
    const robot = frameAt(replay, 6.667).agents.find((a) => a.id === 'robot-1')!;
    expect(robot.pos.x).toBeCloseTo(0.4, 6);
    expect(robot.pos.y).toBeCloseTo(-0.4, 6);
    expect(robot.holding).toBe('bottle-2');
    expect(robot.op).toBe('bottle-2');
  });

  it("keeps each robot's latest picture and the classification of each position", () => {
    const first = replay.events.find((e) => e.kind === 'sense')!;
    expect(frameAt(replay, first.t - 0.001).cameras).toEqual([]);
    const f = frameAt(replay, first.t);
    expect(f.cameras).toHaveLength(1);
    expect(f.cameras[0].at).toEqual((first as Extract<TraceEvent, { kind: 'sense' }>).camera);
    const s = (first as Extract<TraceEvent, { kind: 'sense' }>).seen[0];
    expect(f.seen.get(s.position)?.saw).toBe(s.saw);
  });

  it('ends with every object at its goal', () => {
    const f = frameAt(replay, replay.duration);
    expect(f.ended).toBe(true);
    expect(reachedGoal(f, palletizingCell.goal)).toBe(true);
    expect(f.stacks.get('pallet-4')).toEqual(['bottle-4', 'lid-4']);
    expect(f.done.size).toBe(8);
    expect(f.eventCount).toBe(replay.events.length);
  });

  it('marks the top object stamped and records failures', () => {
    const trace: TraceEvent[] = [
      { t: 0, kind: 'start', task: 't', strategy: 'memory', seed: 1 },
      { t: 1, kind: 'dispatch', agent: 'robot-1', op: 's' },
      { t: 3, kind: 'stamp', agent: 'robot-1', op: 's', position: 'pallet-1' },
      { t: 3, kind: 'complete', agent: 'robot-1', op: 's', how: 'executed' },
      { t: 4, kind: 'fail', agent: 'robot-1', op: 'x', reason: 'nothing to grasp' },
      { t: 5, kind: 'end', completed: false, stalled: true },
    ];
    const cell = { ...palletizingCell, initial: [{ position: 'pallet-1', stack: ['bottle-1', 'lid-1'] }] };
    const r = buildReplay({ trace, cell, agents: [agents[0]] });
    expect(frameAt(r, 2).agents[0].op).toBe('s');
    const f = frameAt(r, 5);
    expect([...f.stamped]).toEqual(['lid-1']);
    expect(f.failed.has('x')).toBe(true);
    expect(f.agents[0].op).toBeNull();
  });

  it('shows people only while they are in the cell, and on breaks', () => {
    const trace: TraceEvent[] = [
      { t: 0, kind: 'start', task: 't', strategy: 'memory', seed: 1 },
      { t: 2, kind: 'join', agent: 'ben' },
      { t: 3, kind: 'break_start', agent: 'ben' },
      { t: 4, kind: 'break_end', agent: 'ben' },
      { t: 6, kind: 'leave', agent: 'ben' },
    ];
    const r = buildReplay({ trace, cell: palletizingCell, agents: [{ id: 'ben', kind: 'human' }] });
    const ben = (t: number) => frameAt(r, t).agents[0];
    expect(ben(1).present).toBe(false);
    expect(ben(2.5).present).toBe(true);
    expect(ben(3.5).onBreak).toBe(true);
    expect(ben(5).onBreak).toBe(false);
    expect(ben(7).present).toBe(false);
    expect(ben(5).atRest).toBe(true);
  });

  it('adds agents the trace names but the server did not list', () => {
    const r = buildReplay({ trace: palletizingTrace(), cell: palletizingCell, agents: [] });
    expect(r.agents.map((a) => [a.id, a.kind])).toEqual([
      ['human-1', 'human'],
      ['robot-1', 'robot'],
    ]);
  });
});

describe('tracks and event lookup', () => {
  const track = [
    { t: 0, x: 0, y: 0 },
    { t: 2, x: 1, y: 2 },
    { t: 2, x: 3, y: 3 },
    { t: 4, x: 3, y: 3 },
  ];
  it('interpolates between keyframes and holds at the ends', () => {
    expect(trackAt(track, -1)).toEqual({ x: 0, y: 0 });
    expect(trackAt(track, 1)).toEqual({ x: 0.5, y: 1 });
    expect(trackAt(track, 3)).toEqual({ x: 3, y: 3 });
    expect(trackAt(track, 9)).toEqual({ x: 3, y: 3 });
    expect(trackAt([], 1)).toEqual({ x: 0, y: 0 });
  });
  it('counts the events at or before t', () => {
    const ev = [{ t: 0 }, { t: 1 }, { t: 1 }, { t: 2 }] as TraceEvent[];
    expect(eventsUpTo(ev, -1)).toBe(0);
    expect(eventsUpTo(ev, 1)).toBe(3);
    expect(eventsUpTo(ev, 5)).toBe(4);
  });
});

describe('checkpoints', () => {
  const replay = buildReplay({ trace: palletizingTrace(), cell: palletizingCell, agents });
  const times = [...new Set(replay.events.flatMap((e) => [e.t - 0.01, e.t, e.t + 0.01])), replay.duration + 1, -1];

  it('give every frame that replaying from the first event gives', () => {
    const all = Number.MAX_SAFE_INTEGER;
    for (const every of [1, 2, 3, 7, CHECKPOINT_EVERY]) {
      for (const t of times) expect(frameAt(replay, t, every)).toEqual(frameAt(replay, t, all));
    }
  });
  it('are not changed by the frames made from them', () => {
    const end = frameAt(replay, replay.duration, 4);
    end.stacks.clear();
    end.done.clear();
    expect(frameAt(replay, replay.duration, 4)).toEqual(frameAt(replay, replay.duration, Number.MAX_SAFE_INTEGER));
  });
});
