//! The simulation view: run form, animated replay of the trace, Gantt chart, metrics, faults.
//! The player also replays past runs of a virtual cell (the runs page).
import { useEffect, useMemo, useRef, useState } from 'react';
import { api, ApiError } from '../api/client';
import type { RunReport, SimResult } from '../api/types';
import { CellDrawing, stackPieces, type AgentMark, type CameraMark, type Piece, type SeenMark } from '../cell/CellDrawing';
import { viewBoxFor, type Pt } from '../cell/geometry';
import { useStudio } from '../studio';
import { CountField } from '../ui/fields';
import { describeEvent, seconds } from './describe';
import { summary } from '../model/diagnostics';
import { Gantt } from './Gantt';
import { buildReplay, frameAt, reachedGoal, type Frame, type Replay } from './replay';
import { firstSpeed, speedLabel, speedsFor } from './speeds';

/** Seconds of simulated time over which a picture's footprint fades. */
const CAMERA_FADE_S = 2.5;

function piecesOf(replay: Replay, frame: Frame): Piece[] {
  const cell = replay.cell;
  const objectType = new Map(cell.objects.map((o) => [o.id, o.type] as const));
  const types = new Map(cell.object_types.map((t) => [t.id, t] as const));
  const pieces = stackPieces(frame.stacks, replay.positions, objectType, types, frame.stamped);
  for (const a of frame.agents) {
    if (!a.holding) continue;
    const t = types.get(objectType.get(a.holding) ?? '');
    pieces.push({
      id: a.holding,
      type: objectType.get(a.holding) ?? '',
      color: t?.color ?? '#888',
      size: t?.size ?? 0.05,
      at: a.pos,
      position: null,
      level: 0,
      stamped: frame.stamped.has(a.holding),
      heldBy: a.id,
    });
  }
  return pieces;
}

function overlays(replay: Replay, frame: Frame): { agents: AgentMark[]; cameras: CameraMark[]; seen: SeenMark[] } {
  const agents: AgentMark[] = frame.agents
    .filter((a) => a.present || a.kind === 'robot')
    .map((a) => {
      const base = a.kind === 'robot' ? (replay.rest.get(a.id) ?? null) : null;
      return {
        id: a.id,
        kind: a.kind,
        at: a.pos,
        base,
        label: a.onBreak ? `${a.id} (break)` : a.op ? `${a.id}: ${a.op}` : a.id,
        active: a.op !== null,
        onBreak: a.onBreak,
      };
    });
  const cameras: CameraMark[] = [];
  const seen: SeenMark[] = [];
  for (const c of frame.cameras) {
    const freshness = Math.max(0, 1 - (frame.t - c.t) / CAMERA_FADE_S);
    if (freshness <= 0) continue;
    cameras.push({ agent: c.agent, at: c.at, widthM: replay.cell.camera.width_m, heightM: replay.cell.camera.height_m, freshness });
    for (const s of c.seen) {
      const at = replay.positions.get(s.position);
      if (!at) continue;
      const kind = s.saw === 'empty' ? 'empty' : s.saw === 'unknown' ? 'unknown' : 'object';
      const label = kind === 'unknown' ? '?' : kind === 'empty' ? 'empty' : `${s.saw}${s.stamped ? ' ✓' : ''}`;
      seen.push({ position: s.position, at, label, kind, freshness });
    }
  }
  return { agents, cameras, seen };
}

/** What the player replays: a simulation's result, or a past run's trace (which has no RUN report). */
export type Replayable = Omit<SimResult, 'report'> & { report: RunReport | null };

function Metrics({ report: r }: { report: RunReport }) {
  const rows: [string, string][] = [
    ['outcome', `${r.completed ? 'completed in' : r.stalled ? 'stalled at' : 'not completed at'} ${seconds(r.makespan_s)}`],
    ['team', `${r.robots} robot${r.robots === 1 ? '' : 's'}, ${r.humans} human${r.humans === 1 ? '' : 's'} · ${r.strategy} · seed ${r.seed}`],
    ['who did what', Object.entries(r.done_by).map(([a, n]) => `${a} ${n}`).join(', ')],
    ['sensor operations', `${r.sensor_ops} (${r.images} images)`],
    ['camera travel', `${r.camera_travel_m.toFixed(2)} m`],
    ['robot time', `executing ${r.robot_time_s.executing.toFixed(1)} s, sensing ${r.robot_time_s.sensing.toFixed(1)} s, idle ${r.robot_time_s.idle.toFixed(1)} s`],
    ['failed dispatches', String(r.failed_dispatches)],
    ['invalid dispatches', String(r.invalid_dispatches)],
    ['time near people', `${r.near_human_s.toFixed(1)} s`],
  ];
  return (
    <table className="metrics" data-testid="metrics">
      <tbody>
        {rows.map(([k, v]) => (
          <tr key={k} className={k === 'invalid dispatches' && r.invalid_dispatches > 0 ? 'bad' : k === 'outcome' ? (r.completed ? 'good' : 'bad') : ''}>
            <th>{k}</th>
            <td data-testid={`metric-${k.replace(/ /g, '-')}`}>{v}</td>
          </tr>
        ))}
      </tbody>
    </table>
  );
}

export function Player({ result, onShowOp }: { result: Replayable; onShowOp?: (op: string) => void }) {
  const replay = useMemo(() => buildReplay(result), [result]);
  const [t, setT] = useState(0);
  const [playing, setPlaying] = useState(false);
  const speeds = useMemo(() => speedsFor(replay.duration), [replay]);
  // The speed follows the run's length until one is picked; a picked one is kept for the
  // next run, as far as that run offers it.
  const [picked, setPicked] = useState<number | null>(null);
  const speed = picked === null ? firstSpeed(speeds, replay.duration) : Math.min(picked, speeds[speeds.length - 1]!);
  const tRef = useRef(0);
  tRef.current = t;

  useEffect(() => {
    if (!playing) return;
    let last = performance.now();
    let id = 0;
    const step = (now: number) => {
      const dt = (now - last) / 1000;
      last = now;
      const next = Math.min(replay.duration, tRef.current + dt * speed);
      setT(next);
      if (next >= replay.duration) {
        setPlaying(false);
        return;
      }
      id = requestAnimationFrame(step);
    };
    id = requestAnimationFrame(step);
    return () => cancelAnimationFrame(id);
  }, [playing, speed, replay]);

  const frame = useMemo(() => frameAt(replay, t), [replay, t]);
  const pieces = useMemo(() => piecesOf(replay, frame), [replay, frame]);
  const marks = useMemo(() => overlays(replay, frame), [replay, frame]);
  const viewBox = useMemo(() => {
    const pts: Pt[] = [...result.cell.positions, ...result.cell.robots, ...replay.rest.values()];
    return viewBoxFor(pts, 0.16, 0.9);
  }, [result, replay]);
  const atEnd = t >= replay.duration;
  const atGoal = reachedGoal(frame, result.cell.goal);
  const recent = replay.events.slice(Math.max(0, frame.eventCount - 6), frame.eventCount).reverse();

  return (
    <div className="player" data-testid="player">
      <div className="replay-area">
        <CellDrawing
          testid="replay-svg"
          viewBox={viewBox}
          positions={result.cell.positions}
          robots={result.cell.robots}
          pieces={pieces}
          agents={marks.agents}
          cameras={marks.cameras}
          seen={marks.seen}
        />
        <div className="replay-controls" data-testid="replay-controls">
          <button
            className="primary"
            data-testid="replay-play"
            onClick={() => {
              if (atEnd) setT(0);
              setPlaying(!playing);
            }}
          >
            {playing ? '❚❚ Pause' : '▶ Play'}
          </button>
          <button data-testid="replay-end" onClick={() => { setPlaying(false); setT(replay.duration); }} title="Jump to the end">
            ⇥ End
          </button>
          <label>
            speed
            <select data-testid="replay-speed" value={speed} onChange={(e) => setPicked(Number(e.target.value))}>
              {speeds.map((v) => (
                <option key={v} value={v}>
                  {speedLabel(v)}
                </option>
              ))}
            </select>
          </label>
          <input
            className="timeline"
            type="range"
            data-testid="replay-timeline"
            min={0}
            max={replay.duration}
            step={0.01}
            value={t}
            onChange={(e) => setT(Number(e.target.value))}
            onKeyDown={(e) => {
              // The arrows step a hundredth of the run (PageUp/PageDown a tenth), not the
              // slider's 0.01 s: 13,000 presses crossed a 131 s run.
              const big = e.key === 'PageUp' || e.key === 'PageDown';
              const dir = { ArrowRight: 1, ArrowUp: 1, PageUp: 1, ArrowLeft: -1, ArrowDown: -1, PageDown: -1 }[e.key];
              if (dir === undefined) return;
              e.preventDefault();
              const stepS = replay.duration / (big ? 10 : 100);
              setT(Math.max(0, Math.min(replay.duration, t + dir * stepS)));
            }}
            aria-label="time"
          />
          <span className="time" data-testid="replay-time" data-t={t.toFixed(3)} data-end={String(atEnd)}>
            {t.toFixed(1)} / {replay.duration.toFixed(1)} s
          </span>
          {atEnd && (
            <span className={atGoal ? 'goal-ok' : 'goal-bad'} data-testid="replay-goal" data-reached={String(atGoal)}>
              {atGoal ? '✓ every object at its goal' : '✗ goal not reached'}
            </span>
          )}
        </div>
        <ol className="recent" data-testid="replay-events">
          {recent.map((e, i) => (
            <li key={`${frame.eventCount}-${i}`}>
              <span className="muted">{e.t.toFixed(2)} s</span> {describeEvent(e)}
            </li>
          ))}
        </ol>
      </div>
      <div className="sim-side">
        {result.report && <Metrics report={result.report} />}
        {result.faults.length > 0 && (
          <div className="faults" data-testid="faults">
            <h4>Faults</h4>
            <ul>
              {result.faults.map((f, i) => (
                <li key={i} data-testid="fault" data-op={f.op ?? ''} data-kind={f.kind}>
                  <b>{f.kind.replace(/_/g, ' ')}</b> at {f.t_s.toFixed(1)} s{' '}
                  {f.op && onShowOp && (
                    <button className="link" onClick={() => onShowOp(f.op!)}>
                      {f.op}
                    </button>
                  )}
                  {f.op && !onShowOp && <b>{f.op}</b>}
                  : {f.message}
                </li>
              ))}
            </ul>
          </div>
        )}
      </div>
      <Gantt result={result} t={t} onSeek={(v) => setT(Math.max(0, Math.min(replay.duration, v)))} />
    </div>
  );
}

/**
 * The team last chosen, kept while the page is open: the form is made anew each time the
 * view is shown, and it went back to 1 human beside the figures of a run with 2. (Not the
 * scenario: its file may be gone by the time the view is shown again.)
 */
const chosen = { humans: 1, robots: 1, strategy: 'memory', seed: 1 };

export function SimulationView({ onShowOp }: { onShowOp: () => void }) {
  const s = useStudio();
  const [humans, setHumans] = useState(chosen.humans);
  const [robots, setRobots] = useState(chosen.robots);
  const [strategy, setStrategy] = useState(chosen.strategy);
  const [seed, setSeed] = useState(chosen.seed);
  const [scenario, setScenario] = useState('');
  useEffect(() => {
    Object.assign(chosen, { humans, robots, strategy, seed });
  }, [humans, robots, strategy, seed]);
  const [running, setRunning] = useState(false);
  const [runId, setRunId] = useState(0);
  const scenarios = (s.workspace?.files ?? []).filter((f) => f.kind === 'scenario');
  const strategies = s.workspace?.strategies.length ? s.workspace.strategies : ['memory', 'paper', 'oracle'];

  const run = async () => {
    if (!s.doc) return;
    setRunning(true);
    try {
      const scenarioText = scenario ? (await api.open(scenario)).text : null;
      const text = s.doc.text;
      const result = await api.simulate({ text, humans, robots, strategy, seed, scenario: scenarioText });
      s.setSim(result, text);
      setRunId((n) => n + 1);
      s.notify(null);
    } catch (e) {
      s.notify({ kind: 'error', text: `The simulation did not run: ${e instanceof ApiError ? e.message : String(e)}` });
    } finally {
      setRunning(false);
    }
  };

  return (
    <div className="simulation" data-testid="simulation">
      <form
        className="sim-form"
        onSubmit={(e) => {
          e.preventDefault();
          void run();
        }}
      >
        <CountField label="humans" testid="sim-humans" max={20} value={humans} disabled={!!scenario} onChange={setHumans} />
        <CountField label="robots" testid="sim-robots" max={10} value={robots} disabled={!!scenario} onChange={setRobots} />
        <label>
          or scenario
          <select data-testid="sim-scenario" value={scenario} onChange={(e) => setScenario(e.target.value)}>
            <option value="">—</option>
            {scenarios.map((f) => (
              <option key={f.path} value={f.path}>
                {f.path}
              </option>
            ))}
          </select>
        </label>
        <label>
          strategy
          <select
            data-testid="sim-strategy"
            value={strategy}
            title={s.workspace?.strategy_about?.[strategy]}
            onChange={(e) => setStrategy(e.target.value)}
          >
            {strategies.map((v) => (
              <option key={v} value={v} title={s.workspace?.strategy_about?.[v]}>
                {v}
              </option>
            ))}
          </select>
        </label>
        <CountField label="seed" testid="sim-seed" value={seed} onChange={setSeed} />
        <button className="primary" type="submit" data-testid="sim-run" disabled={running || !s.doc?.valid}>
          {running ? 'Running…' : '▶ Run simulation'}
        </button>
        {s.doc && !s.doc.valid && (
          <span className="muted">
            The model has {summary(s.doc.diagnostics)}:{' '}
            <button type="button" className="link" data-testid="sim-fix-errors" onClick={onShowOp}>
              fix them in the task editor
            </button>{' '}
            to simulate it.
          </span>
        )}
      </form>
      {s.sim && s.doc && s.simText !== null && s.simText !== s.doc.text && (
        <p className="stale-run" data-testid="sim-stale" role="status">
          The model has changed since this run: it shows the model as it was.{' '}
          {s.doc.valid ? '▶ Run simulation to see the model as it is now.' : 'Once its errors are fixed, ▶ Run simulation shows the model as it is now.'}
        </p>
      )}
      {s.sim ? (
        <Player
          key={runId}
          result={s.sim}
          onShowOp={(op) => {
            s.select({ kind: 'operation', id: op });
            onShowOp();
          }}
        />
      ) : (
        <p className="muted pad">Choose the team and run: the replay, the Gantt chart and the figures of the run appear here.</p>
      )}
    </div>
  );
}
