//! The live monitor: a run as it happens over a WebSocket (a paced simulation, or a real run
//! of `flexteam run --monitor`), each operation's state and who has it, and the event log.
import { useCallback, useEffect, useRef, useState } from 'react';
import { api, ApiError } from '../api/client';
import type { LiveCommand, LiveRunInfo, OpStateKind } from '../api/types';
import { applyLive, emptyLive, STATE_LABEL, teamCounts, teamText, whoText, type LiveState } from './state';
import { controlButtons, phaseText, type Connection, type ControlInput } from './controls';
import { linkOf, runOptionText, type ServerState, type SocketState } from './link';
import { useStudio } from '../studio';
import { CountField } from '../ui/fields';

export function LiveView() {
  const s = useStudio();
  const [runs, setRuns] = useState<LiveRunInfo[]>([]);
  const [following, setFollowing] = useState<string | null>(() => new URLSearchParams(window.location.hash.split('?')[1] ?? '').get('run'));
  const [live, setLive] = useState<LiveState>(emptyLive);
  // The socket and the list's poll are told apart: once `flexteam run` is gone, a failed poll
  // means the run's end (or its crash), which only both together can tell.
  const [socket, setSocket] = useState<SocketState>({ kind: 'idle' });
  const [server, setServer] = useState<ServerState>({ kind: 'unknown' });
  // Counts the polls answered or failed, so that a reconnect is tried at most once per poll.
  const [polls, setPolls] = useState(0);
  const reconnectedAt = useRef(-1);
  const [attempt, setAttempt] = useState(0);
  const [humans, setHumans] = useState(1);
  const [strategy, setStrategy] = useState('memory');
  const [speed, setSpeed] = useState(2);
  const logRef = useRef<HTMLOListElement>(null);
  const [pending, setPending] = useState<LiveCommand | null>(null);
  const [reloadFile, setReloadFile] = useState<string>('');

  // The address names the run followed, so that reloading the page follows it again.
  const follow = (id: string | null) => {
    window.history.replaceState(null, '', id ? `#/live?run=${encodeURIComponent(id)}` : '#/live');
    setFollowing(id);
  };

  const refresh = useCallback(async () => {
    try {
      const list = await api.liveRuns();
      setRuns(list);
      setServer({ kind: 'up' });
    } catch (e) {
      // The last list is kept: it still says what the followed run was.
      setServer({ kind: 'down', error: e instanceof ApiError ? e.message : String(e) });
    } finally {
      setPolls((n) => n + 1);
    }
  }, []);

  useEffect(() => {
    void refresh();
  }, [refresh]);

  useEffect(() => {
    // A monitor-only server has one run: follow it straight away.
    if (!following && s.workspace && !s.workspace.has_files) {
      const r = runs.find((x) => x.state === 'running') ?? runs[0];
      if (r) setFollowing(r.id);
    }
  }, [runs, following, s.workspace]);

  useEffect(() => {
    setLive(emptyLive());
  }, [following]);

  useEffect(() => {
    if (!following) {
      setSocket({ kind: 'idle' });
      return;
    }
    setSocket({ kind: 'connecting' });
    // A reconnect keeps what was shown until the server's `hello` starts it over.
    return api.follow(
      following,
      (m) => {
        setSocket({ kind: 'open' });
        setLive((cur) => applyLive(cur, m));
      },
      (reason) => {
        setSocket({ kind: 'closed', reason });
        // Whether the server is still there says whether this was the run's process ending.
        void refresh();
      },
    );
  }, [following, attempt, refresh]);

  useEffect(() => {
    const el = logRef.current;
    if (el) el.scrollTop = el.scrollHeight;
  }, [live.log.length]);

  const start = async () => {
    if (!s.doc) return;
    try {
      const { id } = await api.startLive({ text: s.doc.text, humans, robots: 1, strategy, seed: 1, scenario: null }, speed);
      setFollowing(id);
      void refresh();
    } catch (e) {
      s.notify({ kind: 'error', text: `The live run did not start: ${e instanceof ApiError ? e.message : String(e)}` });
    }
  };

  const info = runs.find((r) => r.id === following);
  const end = live.runEnd ? (live.runEnd.status ?? 'ended') : live.report ? 'finished' : null;
  const link = linkOf({
    following,
    socket,
    server,
    runs,
    end,
    seen: live.task !== '',
    real: info?.real ?? true,
  });

  useEffect(() => {
    if (!link.poll) return;
    const id = window.setInterval(() => void refresh(), 3000);
    return () => window.clearInterval(id);
  }, [link.poll, refresh]);

  useEffect(() => {
    if (!link.reconnect || reconnectedAt.current === polls) return;
    reconnectedAt.current = polls;
    setAttempt((n) => n + 1);
  }, [link.reconnect, polls]);

  const connection: Connection = link.kind === 'live' ? 'open' : link.kind === 'lost' ? 'lost' : 'closed';
  const hasFiles = s.workspace?.has_files !== false;
  const models = (s.workspace?.files ?? []).filter((f) => f.kind === 'model').map((f) => f.path);
  const chosen = reloadFile || (s.doc?.path && models.includes(s.doc.path) ? s.doc.path : models[0]) || '';
  const control: ControlInput = {
    controllable: !!info?.real && info.controls,
    ended: live.runEnd !== null,
    connection,
    phase: live.phase,
    pending,
    reloadReady: !hasFiles || chosen !== '',
  };
  const enabled = controlButtons(control);

  const send = async (command: LiveCommand) => {
    if (!following) return;
    setPending(command);
    try {
      const sent = await api.controlLive(following, command, command === 'reload' && hasFiles ? chosen : null);
      s.notify({ kind: 'info', text: sent.task ? `The run continues with ${sent.task} once its robots take it.` : `${command} sent; the run's events show when the robots obey.` });
    } catch (e) {
      s.notify({ kind: 'error', text: `${command} was not sent: ${e instanceof ApiError ? e.message : String(e)}` });
    } finally {
      setPending(null);
      void refresh();
    }
  };

  const team = teamText(live.agents, live.strategy);
  const counts = new Map<OpStateKind, number>();
  for (const o of live.ops.values()) counts.set(o.state, (counts.get(o.state) ?? 0) + 1);

  return (
    <div className="live" data-testid="live">
      <div className="live-bar">
        {s.doc && s.workspace?.has_files !== false && (
          <form
            className="sim-form"
            onSubmit={(e) => {
              e.preventDefault();
              void start();
            }}
          >
            <CountField label="humans" testid="live-humans" max={20} value={humans} onChange={setHumans} />
            <label>
              strategy
              <select data-testid="live-strategy" value={strategy} onChange={(e) => setStrategy(e.target.value)}>
                {(s.workspace?.strategies ?? ['memory', 'paper', 'oracle']).map((v) => (
                  <option key={v}>{v}</option>
                ))}
              </select>
            </label>
            <label>
              speed
              <select data-testid="live-speed" value={speed} onChange={(e) => setSpeed(Number(e.target.value))}>
                {[1, 2, 5, 10].map((v) => (
                  <option key={v} value={v}>
                    {v}×
                  </option>
                ))}
              </select>
            </label>
            <button className="primary" type="submit" data-testid="live-start" disabled={!s.doc.valid}>
              ▶ Run {s.doc.model?.name ?? ''} live
            </button>
          </form>
        )}
        <label>
          follow
          <select data-testid="live-runs" value={following ?? ''} onChange={(e) => follow(e.target.value || null)}>
            <option value="">— choose a run —</option>
            {following && !info && <option value={following}>{following} (not here)</option>}
            {runs.map((r) => (
              <option key={r.id} value={r.id}>
                {runOptionText(r, teamCounts(r.agents, r.strategy), r.id === following ? link : null)}
              </option>
            ))}
          </select>
        </label>
        <span className={link.error ? 'goal-bad live-status' : 'muted live-status'} data-testid="live-status" data-link={link.kind} role="status">
          {link.kind === 'missing' ? '' : link.text}
        </span>
      </div>
      {following && info?.real && link.kind !== 'missing' && (
        <div className="live-bar live-controls" data-testid="live-controls">
          <span className="muted" data-testid="live-phase">
            {info.controls || live.runEnd ? phaseText(control) : 'this run takes no commands'}
          </span>
          <button type="button" data-testid="live-pause" disabled={!enabled.pause} onClick={() => void send('pause')}>
            ❚❚ Pause
          </button>
          <button type="button" data-testid="live-resume" disabled={!enabled.resume} onClick={() => void send('resume')}>
            ▶ Resume
          </button>
          <button type="button" data-testid="live-stop" disabled={!enabled.stop} onClick={() => void send('stop')}>
            ■ Stop
          </button>
          {hasFiles && (
            <label>
              model
              <select data-testid="live-reload-file" value={chosen} onChange={(e) => setReloadFile(e.target.value)}>
                {models.map((m) => (
                  <option key={m}>{m}</option>
                ))}
              </select>
            </label>
          )}
          <button
            type="button"
            data-testid="live-reload"
            disabled={!enabled.reload}
            title={hasFiles ? 'The run continues with the chosen model; what is done stays done' : "The run's task file is read again from disk"}
            onClick={() => void send('reload')}
          >
            ↻ Continue with {hasFiles ? 'this model' : 'the edited task file'}
          </button>
        </div>
      )}
      {following && link.kind === 'missing' ? (
        <div className="live-missing pad" data-testid="live-missing" data-run={following}>
          <p>{link.text}</p>
          {runs.length > 0 && (
            <ul>
              {runs.map((r) => (
                <li key={r.id}>
                  <button type="button" className="link" data-testid="live-missing-run" data-run={r.id} onClick={() => follow(r.id)}>
                    {runOptionText(r, teamCounts(r.agents, r.strategy), null)}
                  </button>
                </li>
              ))}
            </ul>
          )}
        </div>
      ) : following ? (
        <div className="live-body">
          <section className="live-ops">
            <h3>
              {live.task || 'run'}{' '}
              <span className="muted">
                {[...counts.entries()].map(([k, n]) => `${n} ${STATE_LABEL[k]}`).join(' · ')}
              </span>
            </h3>
            {team && (
              <p className="muted live-team" data-testid="live-team">
                {team}
              </p>
            )}
            <ul className="op-states" data-testid="live-ops">
              {live.order.map((id) => {
                const o = live.ops.get(id);
                if (!o) return null;
                return (
                  <li key={id} className={`op-state ${o.state}`} data-testid="live-op" data-op={id} data-state={o.state}>
                    <span className="op-id">{id}</span>
                    <span className="state">{STATE_LABEL[o.state]}</span>
                    <span className="by">{whoText(o)}</span>
                  </li>
                );
              })}
            </ul>
            {live.report && (
              <p className={live.report.completed ? 'goal-ok' : 'goal-bad'} data-testid="live-end">
                {live.report.completed ? `Completed in ${live.report.makespan_s.toFixed(1)} s.` : `Ended at ${live.report.makespan_s.toFixed(1)} s without completing.`}
              </p>
            )}
            {live.runEnd && (
              <p className={live.runEnd.status === 'completed' ? 'goal-ok' : 'goal-bad'} data-testid="live-end" data-status={live.runEnd.status ?? 'unknown'}>
                {live.runEnd.status ? `${live.runEnd.status[0].toUpperCase()}${live.runEnd.status.slice(1)}: ` : ''}
                {live.runEnd.message}.
              </p>
            )}
          </section>
          <section className="live-log">
            <h3>Events</h3>
            <ol ref={logRef} data-testid="live-log">
              {live.log.map((e, i) => (
                <li key={i} className={`ev ${e.kind}`}>
                  <span className="muted">{e.t.toFixed(2)} s</span> {e.text}
                </li>
              ))}
            </ol>
          </section>
        </div>
      ) : (
        <p className="muted pad">Start a live run of the open model, or follow a running one.</p>
      )}
    </div>
  );
}
