//! The live monitor's link to its server: what the status line says, whether to keep polling
//! and whether to reconnect, from the WebSocket's state and the last poll of the run list.
//! They are kept apart because a monitor of `flexteam run` is served by that very process:
//! once it is gone, a failed poll is the expected end of a finished run, not an error, and
//! the sign of a crash for one that had not finished.
import type { LiveRunInfo } from '../api/types';

/** The followed run's WebSocket; `closed` with the reason it gave (null: a normal close). */
export type SocketState = { kind: 'idle' } | { kind: 'connecting' } | { kind: 'open' } | { kind: 'closed'; reason: string | null };

/** The last poll of `GET /api/live`: not yet answered, answered, or failed with this error. */
export type ServerState = { kind: 'unknown' } | { kind: 'up' } | { kind: 'down'; error: string };

export interface LinkInput {
  following: string | null;
  socket: SocketState;
  server: ServerState;
  /** The runs the server last listed (kept from before when a poll fails). */
  runs: readonly LiveRunInfo[];
  /**
   * How the followed run ended, in a word (`completed`, `stopped`, `finished`), once its
   * end came over the socket (`run_end`, or a simulation's `end`); null before.
   */
  end: string | null;
  /** Whether the followed run's `hello` came: it was there once. */
  seen: boolean;
  /** The followed run is a real one (`flexteam run --monitor`). */
  real: boolean;
}

export type LinkKind =
  /** Nothing followed: the status line only speaks of a failed list. */
  | 'idle'
  | 'connecting'
  | 'live'
  /** Ended, and the server still answers. */
  | 'ended'
  /** Ended, and the server is gone with the process that ran it: all is said. */
  | 'closed'
  /** The socket closed before the end and the server cannot be reached. */
  | 'lost'
  /** The socket closed before the run's `hello` and the server cannot be reached. */
  | 'unreachable'
  /** The socket closed before the end but the server answers: a reconnect may follow. */
  | 'dropped'
  /** The server answers and does not list the followed run. */
  | 'missing';

export interface Link {
  kind: LinkKind;
  /** The status line; empty for none. */
  text: string;
  /** Whether the status line is an error (a failure the user should act on). */
  error: boolean;
  /** Whether to keep polling the run list: not once the monitor closed with its run. */
  poll: boolean;
  /** Whether to open the followed run's socket again (at most once per poll). */
  reconnect: boolean;
}

/** What a crash of `flexteam run` leaves, and what to do about it. */
export const LOST_REAL =
  'connection lost: `flexteam run` stopped or crashed; its agents (the virtual cell\'s people) may still be going: `flexteam run --resume` continues it';
const LOST_SIM = "connection lost: the monitor's server cannot be reached (its process stopped?)";

export function linkOf(i: LinkInput): Link {
  const down = i.server.kind === 'down' ? i.server.error : null;
  const at = (kind: LinkKind, text: string, more: Partial<Link> = {}): Link => ({ kind, text, error: false, poll: true, reconnect: false, ...more });
  if (i.following === null) {
    return down !== null ? at('idle', `The live runs cannot be listed: ${down}`, { error: true }) : at('idle', '');
  }
  if (i.end !== null) {
    return down !== null
      ? at('closed', `${i.end}; the monitor closed with the run (its process served this page)`, { poll: false })
      : at('ended', i.end);
  }
  const listed = i.runs.some((r) => r.id === i.following);
  if (i.socket.kind === 'closed') {
    if (down !== null) {
      // A run never seen was not lost: there is only a server that does not answer.
      if (!i.seen) return at('unreachable', `${i.following} cannot be followed: ${down}`, { error: true });
      return at('lost', i.real ? LOST_REAL : LOST_SIM, { error: true });
    }
    if (i.server.kind === 'up' && !listed) {
      return at('missing', missingText(i.following, i.runs, i.seen), { error: true });
    }
    const why = i.socket.reason ? `disconnected: ${i.socket.reason}` : 'disconnected';
    return at('dropped', `${why}; reconnecting…`, { reconnect: i.server.kind === 'up' });
  }
  if (i.socket.kind === 'open') return at('live', 'live');
  return at('connecting', 'connecting…');
}

/** What the page says of a run id the server does not serve, and what to do instead. */
export function missingText(id: string, runs: readonly LiveRunInfo[], seen: boolean): string {
  const head = seen ? `The live run ${id} is no longer served here` : `There is no live run ${id} here`;
  if (runs.length === 0) return `${head}, nor any other.`;
  return `${head}: choose ${runs.length === 1 ? 'the one there is' : `one of the ${runs.length} there are`}.`;
}

/**
 * A run's line in the follow list. The followed run's state is told by its own socket: the
 * list's last poll can still say `running` after its end, or after its process died.
 */
export function runOptionText(r: LiveRunInfo, strategyCounts: string, followed: Link | null): string {
  let state: string = r.state;
  if (followed?.kind === 'ended' || followed?.kind === 'closed') state = 'finished';
  else if (followed?.kind === 'lost') state = 'connection lost';
  return `${r.task} · ${r.id} · ${r.real ? 'real run' : 'simulation'} · ${strategyCounts} · ${state} (${r.real ? r.events : `${r.sent}/${r.events}`})`;
}
