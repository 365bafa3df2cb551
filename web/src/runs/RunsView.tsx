//! The runs page: the past runs of `flexteam run` from its journal, and the chosen one
//! replayed from its trace (a virtual cell) or shown as its event log and operation states.
import { useCallback, useEffect, useMemo, useReducer, useRef, useState } from 'react';
import { api, ApiError } from '../api/client';
import type { RunDetail } from '../api/types';
import { Player } from '../sim/SimulationView';
import { detailStale, emptyRuns, missingText, opCounts, opLabel, replayOf, runRow, runsReducer, scrollToShow, statusText } from './state';

function message(e: unknown): string {
  return e instanceof ApiError ? e.message : String(e);
}

/** The run named in the address (`#/runs?run=3`), if any. */
function runFromHash(): number | null {
  const v = new URLSearchParams(window.location.hash.split('?')[1] ?? '').get('run');
  // `run=` is no run, not run 0.
  const n = v === null || v.trim() === '' ? NaN : Number(v);
  return Number.isInteger(n) ? n : null;
}

function Detail({ d }: { d: RunDetail }) {
  // Built once per detail: a new replay would rebuild the player's tracks on every refresh.
  const replay = useMemo(() => replayOf(d), [d]);
  return (
    <div className="run-detail" data-testid="run-detail" data-run={d.run.id} data-replay={String(replay !== null)}>
      <h3>
        Run {d.run.id} · {d.run.task} · {statusText(d.run)}{' '}
        <span className="muted">
          {d.run.strategy} · task version {d.run.task_digest.slice(0, 8)}
        </span>
      </h3>
      {d.problems.length > 0 && (
        <ul className="run-problems" data-testid="run-problems">
          {d.problems.map((p, i) => (
            <li key={i}>{p}</li>
          ))}
        </ul>
      )}
      {replay ? (
        <Player result={replay} />
      ) : (
        <p className="muted" data-testid="run-no-trace">
          The journal holds no physical trace of this run to replay (a real cell has none; a virtual cell's run records it): here are its events and the
          operations' last states.
        </p>
      )}
      <div className="live-body">
        <section className="live-ops">
          <h4>
            Operations <span className="muted">{opCounts(d).map(([k, n]) => `${n} ${opLabel(k, d.run.status)}`).join(' · ')}</span>
          </h4>
          <ul className="op-states" data-testid="run-ops">
            {d.ops.map((o) => (
              <li key={o.op} className={`op-state ${o.state}`} data-testid="run-op" data-op={o.op} data-state={o.state}>
                <span className="op-id">{o.op}</span>
                <span className="state">{opLabel(o.state, d.run.status)}</span>
                <span className="by">
                  {o.by ? `by ${o.by}` : ''} {o.state !== 'waiting' ? `at ${o.t_s.toFixed(1)} s` : ''}
                </span>
              </li>
            ))}
          </ul>
        </section>
        <section className="live-log">
          <h4>Events ({d.events.length})</h4>
          <ol data-testid="run-events">
            {d.events.map((e) => (
              <li key={e.seq} className={`ev ${e.kind}`}>
                <span className="muted">{e.t.toFixed(2)} s</span> {e.robot ? `${e.robot} ` : ''}
                {e.text}
              </li>
            ))}
          </ol>
        </section>
      </div>
    </div>
  );
}

export function RunsView() {
  const [s, dispatch] = useReducer(runsReducer, undefined, emptyRuns);
  const [now, setNow] = useState(() => Date.now());

  // One list and one detail request at a time: a slow server must not pile up a request
  // per tick of the timer.
  const listing = useRef(false);
  const loadingDetail = useRef(false);

  const refresh = useCallback(async () => {
    if (listing.current) return;
    listing.current = true;
    try {
      dispatch({ type: 'listed', runs: await api.runs() });
      setNow(Date.now());
    } catch (e) {
      dispatch({ type: 'failed', message: `The runs cannot be listed: ${message(e)}` });
    } finally {
      listing.current = false;
    }
  }, []);

  useEffect(() => {
    void refresh().then(() => {
      const id = runFromHash();
      if (id !== null) dispatch({ type: 'select', id });
    });
    const timer = window.setInterval(() => void refresh(), 5000);
    // The address can name another run while the page is open (typed, Back, a link).
    const onHash = () => dispatch({ type: 'select', id: runFromHash() });
    window.addEventListener('hashchange', onHash);
    return () => {
      window.clearInterval(timer);
      window.removeEventListener('hashchange', onHash);
    };
  }, [refresh]);

  const load = useCallback(async (id: number) => {
    loadingDetail.current = true;
    try {
      dispatch({ type: 'loaded', detail: await api.run(id) });
    } catch (e) {
      if (e instanceof ApiError && e.status === 404) dispatch({ type: 'missing', id });
      else dispatch({ type: 'failed', message: `Run ${id} cannot be shown: ${message(e)}` });
    } finally {
      loadingDetail.current = false;
    }
  }, []);

  useEffect(() => {
    if (s.selected !== null) void load(s.selected);
  }, [s.selected, load]);

  // Each list that says the chosen run is running or has changed brings its detail up to
  // date too. The detail keeps its component (keyed by run), so the replay's position and
  // speed stay where the user left them.
  const stale = detailStale(s);
  useEffect(() => {
    if (stale && s.selected !== null && !loadingDetail.current) void load(s.selected);
    // Once per list: `s.runs` is a new array each time one arrives.
  }, [s.runs]);

  // A run chosen from the address may be far down a long list, which scrolls on its own.
  // Only the list is scrolled: scrollIntoView would also pull the page back up to it.
  const listRef = useRef<HTMLDivElement>(null);
  useEffect(() => {
    const list = listRef.current;
    const row = list?.querySelector<HTMLElement>('tr.chosen');
    if (!list || !row) return;
    const header = list.querySelector('thead')?.offsetHeight ?? 0;
    const top = scrollToShow({ top: row.offsetTop, height: row.offsetHeight }, { top: list.scrollTop, height: list.clientHeight }, header);
    if (top !== null) list.scrollTop = top;
  }, [s.selected]);

  const choose = (id: number) => {
    window.history.replaceState(null, '', `#/runs?run=${id}`);
    dispatch({ type: 'select', id });
  };

  return (
    <div className="runs" data-testid="runs">
      <div className="live-bar">
        <h2>Runs</h2>
        <button onClick={() => void refresh()} data-testid="runs-refresh">
          ↻ Refresh
        </button>
        {s.selected !== null && (
          <button onClick={() => void load(s.selected!)} data-testid="run-reload">
            ↻ Reload run {s.selected}
          </button>
        )}
        {s.loading && <span className="muted">loading…</span>}
        {s.error && (
          <span className="goal-bad" role="alert" data-testid="runs-error">
            {s.error}
          </span>
        )}
      </div>
      {s.missing !== null && (
        <p className="run-missing" role="status" data-testid="run-missing" data-run={s.missing}>
          {missingText(s.missing, s.runs)}
        </p>
      )}
      {s.runs.length === 0 ? (
        <p className="muted pad" data-testid="runs-empty">
          No runs yet. <code>flexteam run TASK.xml</code> records every run in its journal, and they are listed here.
        </p>
      ) : (
        // With a run shown the list keeps to a few rows, so that its replay fits below it.
        <div ref={listRef} className={`runs-list${s.selected !== null ? ' compact' : ''}`}>
          <table className="runs-table" data-testid="runs-table">
            <thead>
              <tr>
                <th>#</th>
                <th>task</th>
                <th>cell</th>
                <th>robots</th>
                <th>status</th>
                <th>start</th>
                <th>duration</th>
                <th>ops done</th>
                <th>resumes</th>
              </tr>
            </thead>
            <tbody>
              {s.runs.map((r) => {
                const row = runRow(r, now);
                return (
                  <tr
                    key={row.id}
                    className={`${row.status}${row.id === s.selected ? ' chosen' : ''}`}
                    data-testid="run-row"
                    data-run={row.id}
                    tabIndex={0}
                    onClick={() => choose(row.id)}
                    onKeyDown={(e) => {
                      if (e.key === 'Enter' || e.key === ' ') choose(row.id);
                    }}
                  >
                    <td>{row.id}</td>
                    <td>{row.task}</td>
                    <td>{row.cell}</td>
                    <td>{row.robots}</td>
                    <td className="status">{row.statusText}</td>
                    <td>{row.start}</td>
                    <td>{row.duration}</td>
                    <td>{row.ops}</td>
                    <td>{row.resumes}</td>
                  </tr>
                );
              })}
            </tbody>
          </table>
        </div>
      )}
      {s.detail && <Detail key={s.detail.run.id} d={s.detail} />}
    </div>
  );
}
