//! The live monitor's state, folded from the WebSocket's messages: a simulated run's trace
//! events or a real run's events (`flexteam run --monitor`), told alike in its log.
import type { AgentView, LiveMessage, OpState, OpStateKind, RunReport, RunStatus } from '../api/types';
import { describeEvent } from '../sim/describe';

/** The most log lines kept: a long run must not grow the page without bound. */
const LOG_LIMIT = 400;

export const STATE_LABEL: Record<OpStateKind, string> = {
  waiting: 'waiting',
  candidate: 'candidate (I1)',
  assumed_in_progress: 'assumed in progress (I2)',
  executing: 'executing',
  done: 'done',
};

/**
 * Who an operation's card names: who executes or did it; for a candidate, the robots that
 * may take it; for one assumed in progress, the robots that think someone else is at it
 * ("by robot-1" there read as the robot doing it, the opposite).
 */
export function whoText(o: { state: OpStateKind; by: string | null; i1: readonly string[]; i2: readonly string[] }): string {
  if (o.state === 'candidate' && o.i1.length) return `candidate for ${o.i1.join(', ')}`;
  if (o.state === 'assumed_in_progress' && o.i2.length) {
    return `${o.i2.join(', ')} ${o.i2.length === 1 ? 'assumes' : 'assume'} someone is at it`;
  }
  return o.by ? `by ${o.by}` : '';
}

/** One line of the monitor's event log. */
export interface LogLine {
  t: number;
  /** The event's kind (`dispatch`, `pick`, … for a simulation; `dispatched`, … for a real run). */
  kind: string;
  text: string;
}

/** How a real run ended; `status` null when its process stopped before its robots finished. */
export interface RunEnd {
  status: RunStatus | null;
  message: string;
}

/** Where a real run stands as its robots last said: `paused`, `resumed` (running) or `stopped`. */
export type RunPhase = 'running' | 'paused' | 'stopped';

export interface LiveState {
  task: string;
  agents: AgentView[];
  order: string[];
  ops: Map<string, OpState>;
  log: LogLine[];
  /** The end of a simulated run. */
  report: RunReport | null;
  /** The end of a real run. */
  runEnd: RunEnd | null;
  /** A real run's phase, from its `paused`, `resumed` and `stopped` events. */
  phase: RunPhase;
  /** A simulated run's strategy, from its trace's `start`; a real run's events do not give it. */
  strategy: string | null;
}

export function emptyLive(): LiveState {
  return { task: '', agents: [], order: [], ops: new Map(), log: [], report: null, runEnd: null, phase: 'running', strategy: null };
}

function withEvent(s: LiveState, changed: readonly OpState[], line: LogLine): LiveState {
  const ops = new Map(s.ops);
  const order = [...s.order];
  for (const o of changed) {
    if (!ops.has(o.op)) order.push(o.op);
    ops.set(o.op, o);
  }
  const log = [...s.log, line];
  if (log.length > LOG_LIMIT) log.splice(0, log.length - LOG_LIMIT);
  return { ...s, ops, order, log };
}

/** The monitor's state after one message. */
export function applyLive(s: LiveState, m: LiveMessage): LiveState {
  switch (m.type) {
    case 'hello':
      return {
        ...emptyLive(),
        task: m.task,
        agents: m.agents,
        order: m.ops.map((o) => o.op),
        ops: new Map(m.ops.map((o) => [o.op, o] as const)),
      };
    case 'event': {
      const next = withEvent(s, m.ops, { t: m.event.t, kind: m.event.kind, text: describeEvent(m.event) });
      return m.event.kind === 'start' ? { ...next, strategy: m.event.strategy } : next;
    }
    case 'run_event': {
      const e = m.event;
      const next = withEvent(s, m.ops, { t: e.t, kind: e.kind, text: e.robot ? `${e.robot} ${e.text}` : e.text });
      return { ...next, phase: phaseAfter(s.phase, e.kind) };
    }
    case 'end':
      return { ...s, report: m.report };
    case 'run_end':
      return { ...s, runEnd: { status: m.status, message: m.message } };
  }
}

/** A stop is final; otherwise the last robot to pause or resume says the phase. */
function phaseAfter(phase: RunPhase, kind: string): RunPhase {
  if (phase === 'stopped') return phase;
  if (kind === 'stopped') return 'stopped';
  if (kind === 'paused') return 'paused';
  if (kind === 'resumed') return 'running';
  return phase;
}

/**
 * The followed run's team and strategy, as far as its messages tell: `hello` names the
 * robots (and a simulation's people), a simulation's first event its strategy.
 */
export function teamText(agents: readonly AgentView[], strategy: string | null): string {
  const robots = agents.filter((a) => a.kind === 'robot').map((a) => a.id);
  const people = agents.filter((a) => a.kind === 'human').map((a) => a.id);
  const parts: string[] = [];
  if (robots.length) parts.push(`${robots.length === 1 ? 'robot' : 'robots'} ${robots.join(', ')}`);
  if (people.length) parts.push(`${people.length === 1 ? 'person' : 'people'} ${people.join(', ')}`);
  if (strategy) parts.push(`${strategy} strategy`);
  return parts.join(' · ');
}

/** A run's team in the list of live runs, in counts: `1 robot, 2 people, memory`. */
export function teamCounts(agents: readonly AgentView[], strategy: string | null | undefined): string {
  const n = (kind: AgentView['kind']) => agents.filter((a) => a.kind === kind).length;
  const [robots, people] = [n('robot'), n('human')];
  const parts = [`${robots} ${robots === 1 ? 'robot' : 'robots'}`];
  if (people > 0) parts.push(`${people} ${people === 1 ? 'person' : 'people'}`);
  if (strategy) parts.push(strategy);
  return parts.join(', ');
}
