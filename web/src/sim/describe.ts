//! One trace event in words, for the replay's and the live monitor's event lists.
import type { TraceEvent } from '../api/types';

export function describeEvent(e: TraceEvent): string {
  switch (e.kind) {
    case 'start':
      return `start (${e.strategy}, seed ${e.seed})`;
    case 'sense':
      return `${e.agent} looks: ${e.seen.map((s) => `${s.position} ${s.saw}${s.stamped ? ' stamped' : ''}`).join(', ') || 'nothing asked'}`;
    case 'dispatch':
      return `${e.agent} starts ${e.op}`;
    case 'pick':
      return `${e.agent} picks ${e.object} at ${e.position}`;
    case 'place':
      return `${e.agent} places ${e.object} at ${e.position}`;
    case 'stamp':
      return `${e.agent} stamps at ${e.position}`;
    case 'complete':
      return `${e.agent} ${e.how === 'executed' ? 'finished' : 'saw done'} ${e.op}`;
    case 'fail':
      return `${e.agent} failed ${e.op}: ${e.reason}`;
    case 'join':
      return `${e.agent} joins`;
    case 'leave':
      return `${e.agent} leaves`;
    case 'break_start':
      return `${e.agent} takes a break`;
    case 'break_end':
      return `${e.agent} is back`;
    case 'end':
      return e.completed ? 'end: completed' : e.stalled ? 'end: stalled' : 'end: not completed';
  }
}

/** "16.1 s"; a long run also in hours or days: "295215.7 s (3 d 10 h)". */
export function seconds(s: number): string {
  const plain = `${s.toFixed(1)} s`;
  if (!(s >= 3600) || !Number.isFinite(s)) return plain;
  const minutes = Math.floor(s / 60);
  const hours = Math.floor(minutes / 60);
  const long = hours >= 24 ? `${Math.floor(hours / 24)} d ${hours % 24} h` : `${hours} h ${minutes % 60} min`;
  return `${plain} (${long})`;
}
