//! Tests of the live monitor's control buttons: what the run's events and a request in flight allow.
import { describe, expect, it } from 'vitest';
import { controlButtons, phaseText, type ControlInput } from './controls';
import { applyLive, emptyLive, type LiveState } from './state';

const base: ControlInput = { controllable: true, ended: false, connection: 'open', phase: 'running', pending: null, reloadReady: true };

function event(s: LiveState, kind: string, seq: number): LiveState {
  return applyLive(s, { type: 'run_event', event: { seq, t: seq, robot: 'robot-1', kind, op: null, text: kind }, ops: [] });
}

describe('live controls', () => {
  it('offers pause while running and resume while paused, stop and reload in both', () => {
    expect(controlButtons(base)).toEqual({ pause: true, resume: false, stop: true, reload: true });
    expect(controlButtons({ ...base, phase: 'paused' })).toEqual({ pause: false, resume: true, stop: true, reload: true });
    expect(controlButtons({ ...base, reloadReady: false }).reload).toBe(false);
  });

  it('disables everything while a request is in flight, after a stop, at the end, and for a simulation', () => {
    const none = { pause: false, resume: false, stop: false, reload: false };
    expect(controlButtons({ ...base, pending: 'pause' })).toEqual(none);
    expect(controlButtons({ ...base, phase: 'stopped' })).toEqual(none);
    expect(controlButtons({ ...base, ended: true, phase: 'paused' })).toEqual(none);
    expect(controlButtons({ ...base, controllable: false })).toEqual(none);
    expect(phaseText({ ...base, pending: 'stop' })).toBe('sending stop…');
    expect(phaseText({ ...base, ended: true })).toBe('finished');
  });

  it('disables everything once the connection is down, and says a lost one is lost', () => {
    const none = { pause: false, resume: false, stop: false, reload: false };
    expect(controlButtons({ ...base, connection: 'lost' })).toEqual(none);
    expect(controlButtons({ ...base, connection: 'closed', phase: 'paused' })).toEqual(none);
    expect(phaseText({ ...base, connection: 'lost' })).toBe('connection lost');
    expect(phaseText({ ...base, connection: 'closed' })).toBe('not connected');
    // How a run ended outlasts its process.
    expect(phaseText({ ...base, connection: 'lost', ended: true })).toBe('finished');
    // Back again: the controls follow the run's phase.
    expect(controlButtons({ ...base, connection: 'open' }).pause).toBe(true);
  });

  it('takes the phase from the run events: paused, resumed, then a stop that stays', () => {
    let s = applyLive(emptyLive(), { type: 'hello', task: 't', agents: [], ops: [] });
    expect(s.phase).toBe('running');
    s = event(s, 'dispatched', 1);
    expect(s.phase).toBe('running');
    s = event(s, 'paused', 2);
    expect(s.phase).toBe('paused');
    expect(controlButtons({ ...base, phase: s.phase }).resume).toBe(true);
    s = event(s, 'reloaded', 3);
    expect(s.phase).toBe('paused');
    s = event(s, 'resumed', 4);
    expect(s.phase).toBe('running');
    s = event(s, 'stopped', 5);
    s = event(s, 'resumed', 6);
    expect(s.phase).toBe('stopped');
    expect(phaseText({ ...base, phase: s.phase })).toBe('stopping');
    // A reconnect's hello starts over.
    expect(applyLive(s, { type: 'hello', task: 't', agents: [], ops: [] }).phase).toBe('running');
  });
});
