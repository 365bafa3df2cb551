//! The replay engine: the state of the simulated cell at any time t, from the run's trace alone.
import type { AgentView, CellView, TraceEvent, SeenView } from '../api/types';

export interface Pt {
  x: number;
  y: number;
}

/** Where an agent's hand (a person) or gripper (a robot) is at a moment. */
interface Keyframe {
  t: number;
  x: number;
  y: number;
}

// Nominal durations from docs/simulation.md; the trace has only the end of each step, so
// the motion before it is drawn with these (clamped to the time since the previous event).
const CAPTURE_S = 0.5;
const GRASP_S = 1.0;
const RELEASE_S = 1.0;
const ROBOT_STAMP_S = 2.0;
const HUMAN_REACH_S = 0.8;
const HUMAN_STAMP_S = 2.0;
const HUMAN_RETURN_S = 0.5;
/** A person's hand is over the goal for the last 40 % of carrying. */
const HUMAN_PLACE_SHARE = 0.4;

export interface AgentFrame {
  id: string;
  kind: 'robot' | 'human';
  /** In the cell (a person before joining or after leaving is not). */
  present: boolean;
  onBreak: boolean;
  /** Gripper or hand position; for a person at rest, their place across the table. */
  pos: Pt;
  /** The hand or gripper is at the person's or robot's resting place. */
  atRest: boolean;
  holding: string | null;
  /** The operation in hand: dispatched by a robot, or being done by a person. */
  op: string | null;
}

export interface CameraFrame {
  agent: string;
  at: Pt;
  /** When the picture was taken. */
  t: number;
  seen: readonly SeenView[];
}

export interface SeenAt {
  saw: string;
  stamped: boolean;
  t: number;
  agent: string;
}

export interface Frame {
  t: number;
  /** Position -> object ids, bottom first, objects on the table only. */
  stacks: Map<string, string[]>;
  stamped: Set<string>;
  agents: AgentFrame[];
  /** Each robot's latest picture at or before t. */
  cameras: CameraFrame[];
  /** The latest classification of each position. */
  seen: Map<string, SeenAt>;
  /** Operations finished (carried out, or seen done by a robot). */
  done: Set<string>;
  /** Operations that failed at least once up to t. */
  failed: Set<string>;
  ended: boolean;
  /** How many events have happened (the index of the next one). */
  eventCount: number;
}

export interface Replay {
  cell: CellView;
  agents: AgentView[];
  events: TraceEvent[];
  duration: number;
  positions: Map<string, Pt>;
  rest: Map<string, Pt>;
  tracks: Map<string, Keyframe[]>;
  initial: Map<string, string[]>;
}

function agentOf(e: TraceEvent): string | null {
  return 'agent' in e ? e.agent : null;
}

/** The agents of a run: the ones the server lists, then any others the trace names. */
function allAgents(agents: readonly AgentView[], trace: readonly TraceEvent[]): AgentView[] {
  const out = [...agents];
  const known = new Set(agents.map((a) => a.id));
  for (const e of trace) {
    const a = agentOf(e);
    if (a && !known.has(a)) {
      known.add(a);
      // Only robots sense and dispatch; anyone else seen in a trace is a person.
      out.push({ id: a, kind: e.kind === 'sense' || e.kind === 'dispatch' ? 'robot' : 'human' });
    }
  }
  return out;
}

/** Resting places: robots over their base, people across the table, side by side. */
function restingPlaces(cell: CellView, agents: readonly AgentView[]): Map<string, Pt> {
  const rest = new Map<string, Pt>();
  const xs = cell.positions.map((p) => p.x);
  const ys = cell.positions.map((p) => p.y);
  const far = (xs.length ? Math.max(...xs) : 0.5) + 0.22;
  const minY = ys.length ? Math.min(...ys) : -0.3;
  const maxY = ys.length ? Math.max(...ys) : 0.3;
  const humans = agents.filter((a) => a.kind === 'human');
  humans.forEach((h, i) => {
    const y = humans.length === 1 ? (minY + maxY) / 2 : maxY - ((maxY - minY) * i) / (humans.length - 1);
    rest.set(h.id, { x: far, y });
  });
  const firstRobot = cell.robots[0];
  for (const a of agents) {
    if (a.kind !== 'robot') continue;
    const r = cell.robots.find((rb) => rb.id === a.id) ?? firstRobot;
    rest.set(a.id, r ? { x: r.x, y: r.y } : { x: 0, y: 0 });
  }
  return rest;
}

/** Appends a keyframe, never earlier than the last one, so that tracks stay sorted. */
function addKey(track: Keyframe[], t: number, p: Pt) {
  const last = track[track.length - 1];
  const at = last ? Math.max(t, last.t) : t;
  track.push({ t: at, x: p.x, y: p.y });
}

function buildTracks(
  agents: readonly AgentView[],
  trace: readonly TraceEvent[],
  positions: Map<string, Pt>,
  rest: Map<string, Pt>,
): Map<string, Keyframe[]> {
  const tracks = new Map<string, Keyframe[]>();
  const kinds = new Map(agents.map((a) => [a.id, a.kind] as const));
  for (const a of agents) tracks.set(a.id, [{ t: 0, ...(rest.get(a.id) ?? { x: 0, y: 0 }) }]);
  const lastPick = new Map<string, number>();
  for (const e of trace) {
    const agent = agentOf(e);
    if (!agent) continue;
    const track = tracks.get(agent);
    if (!track) continue;
    const home = rest.get(agent) ?? { x: 0, y: 0 };
    const hold = (p: Pt, before: number) => {
      addKey(track, e.t - before, p);
      addKey(track, e.t, p);
    };
    if (kinds.get(agent) === 'robot') {
      if (e.kind === 'sense') hold(e.camera, CAPTURE_S);
      else if (e.kind === 'pick' || e.kind === 'place' || e.kind === 'stamp') {
        const p = positions.get(e.position);
        const dwell = e.kind === 'pick' ? GRASP_S : e.kind === 'place' ? RELEASE_S : ROBOT_STAMP_S;
        if (p) hold(p, dwell);
      }
      continue;
    }
    const p = 'position' in e ? positions.get(e.position) : undefined;
    if (e.kind === 'pick' && p) {
      addKey(track, e.t - HUMAN_REACH_S, home);
      hold(p, HUMAN_REACH_S / 2);
      lastPick.set(agent, e.t);
    } else if (e.kind === 'place' && p) {
      const from = lastPick.get(agent) ?? e.t;
      addKey(track, e.t - HUMAN_PLACE_SHARE * (e.t - from), p);
      addKey(track, e.t, p);
      addKey(track, e.t + HUMAN_RETURN_S, home);
    } else if (e.kind === 'stamp' && p) {
      addKey(track, e.t - HUMAN_STAMP_S, home);
      hold(p, HUMAN_STAMP_S * 0.8);
      addKey(track, e.t + HUMAN_RETURN_S, home);
    }
  }
  return tracks;
}

export function buildReplay(result: {
  trace: readonly TraceEvent[];
  cell: CellView;
  agents: readonly AgentView[];
}): Replay {
  const events = [...result.trace];
  const agents = allAgents(result.agents, events);
  const positions = new Map(result.cell.positions.map((p) => [p.id, { x: p.x, y: p.y }] as const));
  const rest = restingPlaces(result.cell, agents);
  const initial = new Map<string, string[]>();
  for (const g of result.cell.initial) initial.set(g.position, [...g.stack]);
  const last = events[events.length - 1];
  return {
    cell: result.cell,
    agents,
    events,
    duration: last ? last.t : 0,
    positions,
    rest,
    tracks: buildTracks(agents, events, positions, rest),
    initial,
  };
}

/** Where a track is at t: linear between its keyframes, held before the first and after the last. */
export function trackAt(track: readonly Keyframe[], t: number): Pt {
  if (track.length === 0) return { x: 0, y: 0 };
  if (t <= track[0].t) return { x: track[0].x, y: track[0].y };
  let lo = 0;
  let hi = track.length - 1;
  if (t >= track[hi].t) return { x: track[hi].x, y: track[hi].y };
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (track[mid].t <= t) lo = mid;
    else hi = mid;
  }
  const a = track[lo];
  const b = track[hi];
  const span = b.t - a.t;
  const f = span > 0 ? (t - a.t) / span : 1;
  return { x: a.x + (b.x - a.x) * f, y: a.y + (b.y - a.y) * f };
}

/** The number of events at or before t (events are in time order). */
export function eventsUpTo(events: readonly TraceEvent[], t: number): number {
  let lo = 0;
  let hi = events.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (events[mid].t <= t) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

function near(a: Pt, b: Pt): boolean {
  return Math.abs(a.x - b.x) < 1e-6 && Math.abs(a.y - b.y) < 1e-6;
}

/** What the events up to some point have made of the cell. */
interface CellState {
  stacks: Map<string, string[]>;
  stamped: Set<string>;
  holding: Map<string, string>;
  ops: Map<string, string>;
  present: Map<string, boolean>;
  onBreak: Set<string>;
  cameras: Map<string, CameraFrame>;
  seen: Map<string, SeenAt>;
  done: Set<string>;
  failed: Set<string>;
  ended: boolean;
}

function startState(replay: Replay): CellState {
  const stacks = new Map<string, string[]>();
  for (const [p, s] of replay.initial) stacks.set(p, [...s]);
  // People present from the start join at 0; robots are there from the start.
  const present = new Map<string, boolean>();
  for (const a of replay.agents) present.set(a.id, a.kind === 'robot');
  const hasJoin = new Set(replay.events.filter((e) => e.kind === 'join').map((e) => agentOf(e)));
  for (const a of replay.agents) if (a.kind === 'human' && !hasJoin.has(a.id)) present.set(a.id, true);
  return {
    stacks,
    stamped: new Set(),
    holding: new Map(),
    ops: new Map(),
    present,
    onBreak: new Set(),
    cameras: new Map(),
    seen: new Map(),
    done: new Set(),
    failed: new Set(),
    ended: false,
  };
}

function copyState(s: CellState): CellState {
  const stacks = new Map<string, string[]>();
  for (const [p, st] of s.stacks) stacks.set(p, [...st]);
  return {
    stacks,
    stamped: new Set(s.stamped),
    holding: new Map(s.holding),
    ops: new Map(s.ops),
    present: new Map(s.present),
    onBreak: new Set(s.onBreak),
    cameras: new Map(s.cameras),
    seen: new Map(s.seen),
    done: new Set(s.done),
    failed: new Set(s.failed),
    ended: s.ended,
  };
}

function apply(replay: Replay, st: CellState, e: TraceEvent) {
  const { stacks, stamped, holding, ops, present, onBreak, cameras, seen, done, failed } = st;
  switch (e.kind) {
    case 'join':
      present.set(e.agent, true);
      break;
    case 'leave':
      present.set(e.agent, false);
      break;
    case 'break_start':
      onBreak.add(e.agent);
      break;
    case 'break_end':
      onBreak.delete(e.agent);
      break;
    case 'sense':
      cameras.set(e.agent, { agent: e.agent, at: e.camera, t: e.t, seen: e.seen });
      for (const s of e.seen) {
        seen.set(s.position, { saw: s.saw, stamped: s.stamped ?? false, t: e.t, agent: e.agent });
      }
      break;
    case 'dispatch':
      ops.set(e.agent, e.op);
      break;
    case 'pick': {
      const s = stacks.get(e.position);
      if (s) {
        const at = s.lastIndexOf(e.object);
        if (at >= 0) s.splice(at, 1);
        if (s.length === 0) stacks.delete(e.position);
      }
      holding.set(e.agent, e.object);
      ops.set(e.agent, e.op);
      break;
    }
    case 'place': {
      if (holding.get(e.agent) === e.object) holding.delete(e.agent);
      const s = stacks.get(e.position);
      if (s) s.push(e.object);
      else stacks.set(e.position, [e.object]);
      if (!isRobot(replay, e.agent)) ops.delete(e.agent);
      break;
    }
    case 'stamp': {
      const s = stacks.get(e.position);
      if (s && s.length > 0) stamped.add(s[s.length - 1]);
      if (!isRobot(replay, e.agent)) ops.delete(e.agent);
      break;
    }
    case 'complete':
      done.add(e.op);
      if (ops.get(e.agent) === e.op) ops.delete(e.agent);
      break;
    case 'fail':
      failed.add(e.op);
      if (ops.get(e.agent) === e.op) ops.delete(e.agent);
      break;
    case 'end':
      st.ended = true;
      break;
    case 'start':
      break;
  }
}

/** A copy of the state after the first `n` events. */
interface Checkpoint {
  n: number;
  state: CellState;
}

/**
 * Events between two checkpoints: a frame replays at most this many. Replaying from the
 * first event on every frame made a run of 200,000 pictures (an imported graph timed in
 * hours) play at a few frames a second.
 */
export const CHECKPOINT_EVERY = 512;

const checkpointsOf = new WeakMap<Replay, Map<number, Checkpoint[]>>();

/** The checkpoints of a replay (worked out on its first frame), the start state first. */
function checkpoints(replay: Replay, every: number): Checkpoint[] {
  let byEvery = checkpointsOf.get(replay);
  if (!byEvery) checkpointsOf.set(replay, (byEvery = new Map()));
  const known = byEvery.get(every);
  if (known) return known;
  const st = startState(replay);
  const out: Checkpoint[] = [{ n: 0, state: copyState(st) }];
  for (let i = 0; i < replay.events.length; i++) {
    apply(replay, st, replay.events[i]);
    if ((i + 1) % every === 0) out.push({ n: i + 1, state: copyState(st) });
  }
  byEvery.set(every, out);
  return out;
}

/**
 * The cell at time t. `every` is the spacing of the checkpoints it starts from (tests
 * compare spacings; a spacing past the trace's length replays from the start).
 */
export function frameAt(replay: Replay, t: number, every = CHECKPOINT_EVERY): Frame {
  const n = eventsUpTo(replay.events, t);
  const cps = checkpoints(replay, every);
  const from = cps[Math.min(cps.length - 1, Math.floor(n / every))];
  const st = copyState(from.state);
  for (let i = from.n; i < n; i++) apply(replay, st, replay.events[i]);

  const agents: AgentFrame[] = replay.agents.map((a) => {
    const track = replay.tracks.get(a.id) ?? [];
    const pos = trackAt(track, t);
    const home = replay.rest.get(a.id) ?? { x: 0, y: 0 };
    return {
      id: a.id,
      kind: a.kind,
      present: st.present.get(a.id) ?? false,
      onBreak: st.onBreak.has(a.id),
      pos,
      atRest: near(pos, home),
      holding: st.holding.get(a.id) ?? null,
      op: st.ops.get(a.id) ?? null,
    };
  });

  return {
    t,
    stacks: st.stacks,
    stamped: st.stamped,
    agents,
    cameras: [...st.cameras.values()],
    seen: st.seen,
    done: st.done,
    failed: st.failed,
    ended: st.ended,
    eventCount: n,
  };
}

function isRobot(replay: Replay, agent: string): boolean {
  return replay.agents.some((a) => a.id === agent && a.kind === 'robot');
}

/** Each object the frame has on the table, with its position and level. */
export function objectPlaces(frame: Frame): Map<string, { position: string; level: number }> {
  const out = new Map<string, { position: string; level: number }>();
  for (const [position, stack] of frame.stacks) {
    stack.forEach((o, level) => out.set(o, { position, level }));
  }
  return out;
}

/** Whether every stack of the goal is exactly what the frame shows. */
export function reachedGoal(frame: Frame, goal: readonly { position: string; stack: readonly string[] }[]): boolean {
  const places = objectPlaces(frame);
  for (const g of goal) {
    for (let level = 0; level < g.stack.length; level++) {
      const p = places.get(g.stack[level]);
      if (!p || p.position !== g.position || p.level !== level) return false;
    }
  }
  return true;
}
