//! The Gantt chart of a run: one row per agent, operations as bars, pictures as ticks,
//! faults as markers, and the replay's time as a cursor that can be dragged.
import { useMemo, useRef, type PointerEvent as ReactPointerEvent } from 'react';
import { ganttModel, senseTickPaths, type GanttModel } from './gantt';

const ROW_H = 30;
const LABEL_W = 110;
const AXIS_H = 22;

export function Gantt({ result, t, onSeek }: { result: Parameters<typeof ganttModel>[0]; t: number; onSeek: (t: number) => void }) {
  const model = useMemo(() => ganttModel(result), [result]);
  const svg = useRef<SVGSVGElement>(null);
  const width = 1000;
  const plotW = width - LABEL_W - 10;
  const span = model.span > 0 ? model.span : 1;
  const x = (s: number) => LABEL_W + (s / span) * plotW;
  const height = AXIS_H + model.rows.length * ROW_H + 24;

  // The same element while the run is the same: React then skips it on every frame.
  const chart = useMemo(() => <Chart model={model} x={x} width={width} height={height} />, [model]);

  const seek = (e: ReactPointerEvent<SVGSVGElement>) => {
    const el = svg.current;
    if (!el) return;
    const ctm = el.getScreenCTM();
    if (!ctm) return;
    const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(ctm.inverse());
    onSeek(((p.x - LABEL_W) / plotW) * span);
  };

  return (
    <div className="gantt-wrap">
      <h4>Who did what, when</h4>
      <svg
        ref={svg}
        className="gantt"
        data-testid="gantt"
        viewBox={`0 0 ${width} ${height}`}
        preserveAspectRatio="xMinYMin meet"
        onPointerDown={(e) => {
          (e.currentTarget as SVGSVGElement).setPointerCapture(e.pointerId);
          seek(e);
        }}
        onPointerMove={(e) => {
          if (e.buttons & 1) seek(e);
        }}
      >
        {chart}
        <line className="cursor" data-testid="gantt-cursor" x1={x(t)} x2={x(t)} y1={AXIS_H - 4} y2={height - 20} />
      </svg>
    </div>
  );
}

/** Everything of the chart but the cursor, made once a run: the replay redraws only that. */
function Chart({ model, x, width, height }: { model: GanttModel; x: (s: number) => number; width: number; height: number }) {
  const senses = senseTickPaths(model.senses, x, (row) => AXIS_H + row * ROW_H + 3, 6);
  return (
    <>
      {model.ticks.map((s) => (
        <g key={s} className="tick">
          <line x1={x(s)} y1={AXIS_H - 4} x2={x(s)} y2={height - 20} />
          <text x={x(s)} y={AXIS_H - 8} textAnchor="middle">
            {s} s
          </text>
        </g>
      ))}
      {model.rows.map((r, i) => (
        <g key={r.agent} className={`gantt-row ${r.kind}`}>
          <rect x={0} y={AXIS_H + i * ROW_H} width={width} height={ROW_H} className={i % 2 ? 'odd' : 'even'} />
          <text x={6} y={AXIS_H + i * ROW_H + ROW_H / 2 + 5}>
            {r.agent}
          </text>
        </g>
      ))}
      {senses.map((p) => (
        <path key={p.row} className="sense-tick" data-testid="gantt-senses" d={p.d} />
      ))}
      {model.bars.map((b, i) => {
        const x0 = x(b.start);
        const w = Math.max(2, x(b.end) - x0);
        const kind = model.rows[b.row]?.kind ?? 'human';
        return (
          <g
            key={i}
            className={`bar ${kind}${b.failed ? ' failed' : ''}${b.fault ? ' fault' : ''}`}
            data-testid="gantt-bar"
            data-agent={b.agent}
            data-op={b.op}
          >
            <rect x={x0} y={AXIS_H + b.row * ROW_H + 10} width={w} height={ROW_H - 14} rx={3} />
            {w > 40 && (
              <text x={x0 + 4} y={AXIS_H + b.row * ROW_H + ROW_H - 8}>
                {b.op}
              </text>
            )}
            <title>
              {b.agent}: {b.op} {b.start.toFixed(2)}–{b.end.toFixed(2)} s{b.failed ? ' (failed)' : ''}
            </title>
          </g>
        );
      })}
      {model.faults.map((f, i) => (
        <g key={`f${i}`} className="fault-mark" data-testid="gantt-fault">
          <text x={x(f.t)} y={AXIS_H + (f.row ?? 0) * ROW_H + 12} textAnchor="middle">
            ×
          </text>
          <title>
            {f.kind} {f.op ?? ''} at {f.t.toFixed(1)} s: {f.message}
          </title>
        </g>
      ))}
    </>
  );
}
