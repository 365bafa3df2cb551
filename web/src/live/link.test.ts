//! Tests of the live monitor's link: a run's end, a crashed `flexteam run`, its return and an unknown run id.
import { describe, expect, it } from 'vitest';
import type { LiveRunInfo } from '../api/types';
import { linkOf, LOST_REAL, missingText, runOptionText, type LinkInput } from './link';

const run = (id: string, state: LiveRunInfo['state'] = 'running'): LiveRunInfo => ({
  id,
  task: 'palletizing',
  speed: 1,
  state,
  sent: 16,
  events: 16,
  real: true,
  controls: true,
  agents: [{ id: 'r1', kind: 'robot' }],
  strategy: null,
});

const base: LinkInput = {
  following: 'run-1',
  socket: { kind: 'open' },
  server: { kind: 'up' },
  runs: [run('run-1')],
  end: null,
  seen: true,
  real: true,
};
const gone = { kind: 'down', error: 'the studio server cannot be reached: TypeError: Failed to fetch' } as const;
const dropped = { kind: 'closed', reason: 'closed (1006)' } as const;

describe('live link', () => {
  it('is live while the socket is open, and connecting before', () => {
    expect(linkOf(base)).toMatchObject({ kind: 'live', text: 'live', error: false, poll: true, reconnect: false });
    expect(linkOf({ ...base, socket: { kind: 'connecting' } }).kind).toBe('connecting');
  });

  it('keeps saying how a run ended once its process (the server) is gone, and stops polling', () => {
    expect(linkOf({ ...base, end: 'completed' })).toMatchObject({ kind: 'ended', text: 'completed', poll: true });
    const closed = linkOf({ ...base, end: 'completed', socket: dropped, server: gone });
    expect(closed).toMatchObject({ kind: 'closed', error: false, poll: false, reconnect: false });
    expect(closed.text).toBe('completed; the monitor closed with the run (its process served this page)');
    expect(closed.text).not.toContain('Failed to fetch');
  });

  it('says a run whose socket closed before its end with the server gone is lost, and keeps polling for its return', () => {
    const lost = linkOf({ ...base, socket: dropped, server: gone });
    expect(lost).toMatchObject({ kind: 'lost', text: LOST_REAL, error: true, poll: true, reconnect: false });
    expect(lost.text).toContain('flexteam run --resume');
    expect(linkOf({ ...base, real: false, socket: dropped, server: gone }).text).toContain("monitor's server cannot be reached");
    // Never seen, it was not lost: the server just does not answer.
    expect(linkOf({ ...base, seen: false, socket: dropped, server: gone })).toMatchObject({ kind: 'unreachable', text: `run-1 cannot be followed: ${gone.error}` });
  });

  it('reconnects once the server answers again and still lists the run', () => {
    expect(linkOf({ ...base, socket: dropped })).toMatchObject({ kind: 'dropped', reconnect: true, text: 'disconnected: closed (1006); reconnecting…' });
    // Before any poll has answered there is nothing to go by yet.
    expect(linkOf({ ...base, socket: dropped, server: { kind: 'unknown' } }).reconnect).toBe(false);
    expect(linkOf({ ...base, socket: { kind: 'closed', reason: null } }).text).toBe('disconnected; reconnecting…');
  });

  it('says a run id the server does not serve is not there, and which are', () => {
    const none = linkOf({ ...base, following: 'run-7', seen: false, socket: dropped });
    expect(none).toMatchObject({ kind: 'missing', reconnect: false, poll: true });
    expect(none.text).toBe('There is no live run run-7 here: choose the one there is.');
    expect(missingText('run-7', [run('run-1'), run('run-2')], false)).toBe('There is no live run run-7 here: choose one of the 2 there are.');
    expect(missingText('run-7', [], false)).toBe('There is no live run run-7 here, nor any other.');
    expect(missingText('run-1', [], true)).toBe('The live run run-1 is no longer served here, nor any other.');
    // A run just started is not listed until the next poll, but its socket is open.
    expect(linkOf({ ...base, following: 'run-2', seen: false, socket: { kind: 'open' } }).kind).toBe('live');
  });

  it('speaks of a failed list only when nothing is followed', () => {
    expect(linkOf({ ...base, following: null, server: gone })).toMatchObject({ kind: 'idle', error: true, text: `The live runs cannot be listed: ${gone.error}` });
    expect(linkOf({ ...base, following: null }).text).toBe('');
  });

  it("names the followed run's state as its socket tells, not the list's last poll", () => {
    const r = run('run-1');
    expect(runOptionText(r, '1 robot', null)).toBe('palletizing · run-1 · real run · 1 robot · running (16)');
    expect(runOptionText(r, '1 robot', linkOf({ ...base, end: 'completed', socket: dropped, server: gone }))).toContain('· finished (16)');
    expect(runOptionText(r, '1 robot', linkOf({ ...base, socket: dropped, server: gone }))).toContain('· connection lost (16)');
    expect(runOptionText({ ...r, real: false, sent: 3 }, '1 robot', linkOf(base))).toBe('palletizing · run-1 · simulation · 1 robot · running (3/16)');
  });
});
