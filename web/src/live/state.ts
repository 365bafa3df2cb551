//! The live monitor's state, folded from the WebSocket's messages.
import type { AgentView, LiveMessage, OpState, OpStateKind, RunReport, TraceEvent } from '../api/types';

/** The most log lines kept: a long run must not grow the page without bound. */
const LOG_LIMIT = 400;

export const STATE_LABEL: Record<OpStateKind, string> = {
  waiting: 'waiting',
  candidate: 'candidate (I1)',
  assumed_in_progress: 'assumed in progress (I2)',
  executing: 'executing',
  done: 'done',
};

export interface LiveState {
  task: string;
  agents: AgentView[];
  order: string[];
  ops: Map<string, OpState>;
  log: TraceEvent[];
  report: RunReport | null;
}

export function emptyLive(): LiveState {
  return { task: '', agents: [], order: [], ops: new Map(), log: [], report: null };
}

/** The monitor's state after one message. */
export function applyLive(s: LiveState, m: LiveMessage): LiveState {
  if (m.type === 'hello') {
    return {
      task: m.task,
      agents: m.agents,
      order: m.ops.map((o) => o.op),
      ops: new Map(m.ops.map((o) => [o.op, o] as const)),
      log: [],
      report: null,
    };
  }
  if (m.type === 'event') {
    const ops = new Map(s.ops);
    const order = [...s.order];
    for (const o of m.ops) {
      if (!ops.has(o.op)) order.push(o.op);
      ops.set(o.op, o);
    }
    const log = [...s.log, m.event];
    if (log.length > LOG_LIMIT) log.splice(0, log.length - LOG_LIMIT);
    return { ...s, ops, order, log };
  }
  return { ...s, report: m.report };
}
