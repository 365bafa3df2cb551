//! The live monitor's controls of a real run: which of Pause, Resume, Stop and Reload may be
//! pressed, from the run's phase (its own events), its connection and the request in flight.
import type { LiveCommand } from '../api/types';
import type { RunPhase } from './state';

/**
 * The followed run's connection: `open` while its socket is, `lost` once the socket closed
 * without its end and the server cannot be reached (`flexteam run` is gone), `closed` when
 * the socket is down otherwise (connecting, reconnecting).
 */
export type Connection = 'open' | 'closed' | 'lost';

export interface ControlInput {
  /** The server takes commands for this run (`LiveRunInfo.controls`). */
  controllable: boolean;
  /** Its `run_end` has come. */
  ended: boolean;
  connection: Connection;
  phase: RunPhase;
  /** The command being sent, until the server answers. */
  pending: LiveCommand | null;
  /** For reload: a model is chosen (or the run's own task file is read again). */
  reloadReady: boolean;
}

/** Whether each button is enabled. */
export type ControlButtons = Record<LiveCommand, boolean>;

export function controlButtons(c: ControlInput): ControlButtons {
  // A command sent without the socket could not be seen obeyed, and with the process gone
  // it would only fail.
  const open = c.controllable && !c.ended && c.connection === 'open' && c.pending === null && c.phase !== 'stopped';
  return {
    pause: open && c.phase === 'running',
    resume: open && c.phase === 'paused',
    stop: open,
    reload: open && c.reloadReady,
  };
}

/** The phase in words, for the controls bar. */
export function phaseText(c: ControlInput): string {
  if (c.ended) return 'finished';
  if (c.connection === 'lost') return 'connection lost';
  if (c.connection === 'closed') return 'not connected';
  if (c.pending) return `sending ${c.pending}…`;
  if (c.phase === 'stopped') return 'stopping';
  return c.phase;
}
