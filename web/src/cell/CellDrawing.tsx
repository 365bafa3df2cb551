//! The top-down drawing of the workcell, to scale: table, robot and reach, positions, stacked
//! objects, and the replay's overlays (arm, hands, camera footprint, classifications).
import { forwardRef, useEffect, useState, type PointerEvent as ReactPointerEvent, type ReactNode } from 'react';
import type { PositionView, RobotView, Severity } from '../api/types';
import { pieceBox, PLACE_HALF, robotBases, toSvg, UNITS_PER_M, type Pt, type ViewBox } from './geometry';
import { layoutLabels, tagSize } from './labels';
import { drawOrder, overlapping } from './picking';
import { problemRims } from './rims';

/** One object as drawn: where, at which level of its stack, in which colour. */
export interface Piece {
  id: string;
  type: string;
  color: string;
  size: number;
  at: Pt;
  position: string | null;
  level: number;
  stamped: boolean;
  heldBy: string | null;
  /** Drawn faintly: where an object was at the start, in goal mode. */
  ghost?: boolean;
}

export function stackPieces(
  stacks: ReadonlyMap<string, readonly string[]>,
  positions: ReadonlyMap<string, Pt>,
  objectType: ReadonlyMap<string, string>,
  types: ReadonlyMap<string, { color: string; size: number }>,
  stamped: ReadonlySet<string> = new Set(),
): Piece[] {
  const out: Piece[] = [];
  for (const [position, stack] of stacks) {
    const at = positions.get(position);
    if (!at) continue;
    stack.forEach((id, level) => {
      const type = objectType.get(id) ?? '';
      const t = types.get(type);
      out.push({
        id,
        type,
        color: t?.color ?? '#888888',
        size: t?.size ?? 0.05,
        at,
        position,
        level,
        stamped: stamped.has(id),
        heldBy: null,
      });
    });
  }
  return out;
}

export interface AgentMark {
  id: string;
  kind: 'robot' | 'human';
  at: Pt;
  base: Pt | null;
  label: string;
  active: boolean;
  onBreak?: boolean;
}

export interface CameraMark {
  agent: string;
  at: Pt;
  widthM: number;
  heightM: number;
  /** 1 right after the picture, fading to 0. */
  freshness: number;
}

export interface SeenMark {
  position: string;
  at: Pt;
  label: string;
  kind: 'object' | 'empty' | 'unknown';
  freshness: number;
}

export interface CellDrawingProps {
  viewBox: ViewBox;
  positions: readonly PositionView[];
  robots: readonly RobotView[];
  pieces: readonly Piece[];
  agents?: readonly AgentMark[];
  cameras?: readonly CameraMark[];
  seen?: readonly SeenMark[];
  arrows?: readonly { from: Pt; to: Pt; id: string }[];
  selectedPosition?: string | null;
  positionSeverity?: ReadonlyMap<string, Severity>;
  /** Objects with a problem: outlined and badged in the colour of its severity. */
  pieceSeverity?: ReadonlyMap<string, Severity>;
  robotSeverity?: ReadonlyMap<string, Severity>;
  /** What the problems of an element say (`position:<id>`, `object:<id>`): its tooltip. */
  problemTitles?: ReadonlyMap<string, string>;
  /** Highlighted as a drop target while dragging. */
  dropTarget?: string | null;
  /** The drop target would refuse the object: drawn as refused, not as welcoming. */
  dropRefused?: boolean;
  /** Objects that cannot be dragged off their stack, with the reason (their tooltip). */
  stuckPieces?: ReadonlyMap<string, string>;
  showLabels?: boolean;
  testid?: string;
  onPointerDown?: (e: ReactPointerEvent<SVGSVGElement>) => void;
  onPointerMove?: (e: ReactPointerEvent<SVGSVGElement>) => void;
  onPointerUp?: (e: ReactPointerEvent<SVGSVGElement>) => void;
  onPositionPointerDown?: (id: string, e: ReactPointerEvent<SVGGElement>) => void;
  onPiecePointerDown?: (piece: Piece, e: ReactPointerEvent<SVGGElement>) => void;
  cursor?: string;
  children?: ReactNode;
}

function gridLines(vb: ViewBox): ReactNode[] {
  const lines: ReactNode[] = [];
  const step = 100;
  const x0 = Math.floor(vb.x / step) * step;
  const y0 = Math.floor(vb.y / step) * step;
  for (let x = x0; x <= vb.x + vb.width; x += step) {
    lines.push(<line key={`vx${x}`} x1={x} y1={vb.y} x2={x} y2={vb.y + vb.height} className={x === 0 ? 'axis' : 'grid'} />);
  }
  for (let y = y0; y <= vb.y + vb.height; y += step) {
    lines.push(<line key={`hy${y}`} x1={vb.x} y1={y} x2={vb.x + vb.width} y2={y} className={y === 0 ? 'axis' : 'grid'} />);
  }
  return lines;
}

interface Badge {
  key: string;
  x: number;
  y: number;
  severity: Severity;
  /** `position:<id>` or `object:<id>`. */
  of: string;
}

/**
 * A "!" at the corner of an element with a problem, drawn above every object (which hid an
 * outline). Presses go through it to the element, whose tooltip says what the problem is.
 */
function ProblemBadge({ b, r }: { b: Badge; r: number }) {
  return (
    <g className={`problem-badge ${b.severity}`} data-testid="problem-badge" data-of={b.of} transform={`translate(${b.x} ${b.y})`}>
      <circle r={r} />
      <text y={r * 0.42} textAnchor="middle" style={{ fontSize: r * 1.3 }}>
        !
      </text>
    </g>
  );
}

interface PieceViewProps {
  p: Piece;
  onPointerDown?: CellDrawingProps['onPiecePointerDown'];
  stuck?: string;
  severity?: Severity;
  problems?: string;
}

function PieceView({ p, onPointerDown, stuck, severity, problems }: PieceViewProps) {
  const { x, y, side } = pieceBox(p);
  return (
    <g
      className={`piece${p.ghost ? ' ghost' : ''}${p.heldBy ? ' held' : ''}${onPointerDown && !p.ghost ? (stuck ? ' stuck' : ' draggable') : ''}${severity ? ` ${severity}` : ''}`}
      data-testid={p.ghost ? 'cell-ghost' : 'cell-object'}
      data-object={p.id}
      data-type={p.type}
      data-position={p.position ?? ''}
      data-level={p.heldBy ? '' : String(p.level)}
      data-held-by={p.heldBy ?? ''}
      data-stamped={String(p.stamped)}
      data-stuck={stuck ? 'true' : undefined}
      data-severity={severity}
      onPointerDown={onPointerDown && !p.ghost ? (e) => onPointerDown(p, e) : undefined}
    >
      <rect x={x} y={y} width={side} height={side} rx={3} fill={p.color} />
      {p.stamped && <circle cx={x + side / 2} cy={y + side / 2} r={side * 0.22} className="stamp" />}
      <title>
        {p.id} ({p.type}){p.position ? ` at ${p.position}, level ${p.level}` : ''}
        {p.heldBy ? ` held by ${p.heldBy}` : ''}
        {p.stamped ? ', stamped' : ''}
        {stuck && !p.ghost ? `. ${stuck}` : ''}
        {problems ? `\n${problems}` : ''}
      </title>
    </g>
  );
}

/** How far below a position's centre the baseline of its name lies, when under its square. */
const NAME_BASELINE = 54;

/** Text stays this many screen pixels high whatever the drawing's scale. */
const TEXT_PX = 12;

/** The element's size on screen, kept up to date. */
function useSize(el: SVGSVGElement | null): { width: number; height: number } {
  const [size, setSize] = useState({ width: 0, height: 0 });
  useEffect(() => {
    if (!el || typeof ResizeObserver === 'undefined') return;
    const ro = new ResizeObserver(([entry]) => {
      const r = entry.contentRect;
      setSize((s) => (s.width === r.width && s.height === r.height ? s : { width: r.width, height: r.height }));
    });
    ro.observe(el);
    return () => ro.disconnect();
  }, [el]);
  return size;
}

export const CellDrawing = forwardRef<SVGSVGElement, CellDrawingProps>(function CellDrawing(props, ref) {
  const vb = props.viewBox;
  const [el, setEl] = useState<SVGSVGElement | null>(null);
  const setRef = (node: SVGSVGElement | null) => {
    if (node !== el) setEl(node);
    if (typeof ref === 'function') ref(node);
    else if (ref) ref.current = node;
  };
  const size = useSize(el);
  const scale = size.width > 0 ? Math.min(size.width / vb.width, size.height / vb.height) : 0;
  const labels = props.showLabels ?? props.positions.length <= 80;
  const onTable = props.pieces.filter((p) => !p.heldBy);
  const held = props.pieces.filter((p) => p.heldBy);
  const font = scale > 0 ? TEXT_PX / scale : Math.max(14, Math.min(vb.width, vb.height) / 45);
  // Big enough to see at any zoom, never bigger than a position's corner.
  const badgeR = Math.min(font * 0.6, 20);
  // What is on screen: the element's shape may show more than the view box on one side.
  const view =
    scale > 0
      ? {
          x: vb.x + vb.width / 2 - size.width / scale / 2,
          y: vb.y + vb.height / 2 - size.height / scale / 2,
          width: size.width / scale,
          height: size.height / scale,
        }
      : vb;
  const hands = (props.agents ?? []).filter((a) => a.kind === 'human');
  const layout =
    labels || hands.length > 0 || (props.seen?.length ?? 0) > 0
      ? layoutLabels({
          positions: props.positions.map((p) => ({ id: p.id, at: toSvg(p) })),
          names: labels,
          placeHalf: PLACE_HALF,
          nameBaseline: NAME_BASELINE,
          robots: props.robots.map((r) => ({ id: r.id, at: toSvg(r) })),
          seen: (props.seen ?? []).map((s) => ({ position: s.position, at: toSvg(s.at), label: s.label })),
          hands: hands.map((a) => ({ id: a.id, at: toSvg(a.at), label: a.label, active: a.active })),
          handRadius: 50,
          font,
          view,
        })
      : null;
  // Above the objects, as the badges are: under them the outline of a tower was hidden.
  const rims = problemRims(props.positions, onTable, props.positionSeverity, props.pieceSeverity, PLACE_HALF, Math.max(6, font * 0.35));
  const badges: Badge[] = [];
  for (const r of rims) {
    const severity = props.positionSeverity?.get(r.position);
    if (!severity) continue;
    badges.push({ key: `p-${r.position}`, x: r.box.x + r.box.width, y: r.box.y, severity, of: `position:${r.position}` });
  }
  for (const p of onTable) {
    const severity = p.ghost ? undefined : props.pieceSeverity?.get(p.id);
    if (!severity) continue;
    const b = pieceBox(p);
    badges.push({ key: `o-${p.id}`, x: b.x + b.side, y: b.y, severity, of: `object:${p.id}` });
  }
  const piles = overlapping(props.positions, PLACE_HALF / UNITS_PER_M);
  const positionTitle = (id: string): string => {
    const lines = [id];
    const under = piles.get(id);
    // The square drawn above hides the others: the tooltip says they are there, and how to reach them.
    if (under) lines.push(`Overlaps ${under.join(', ')}${props.onPositionPointerDown ? ': click again to select the next one here' : ''}`);
    const problems = props.problemTitles?.get(`position:${id}`);
    if (problems) lines.push(problems);
    return lines.join('\n');
  };
  // The table and its grid reach past the view box, which the element's shape may widen.
  const big = { x: vb.x - vb.width, y: vb.y - vb.height, width: vb.width * 3, height: vb.height * 3 };
  return (
    <svg
      ref={setRef}
      className="cell"
      data-testid={props.testid ?? 'cell-svg'}
      viewBox={`${vb.x} ${vb.y} ${vb.width} ${vb.height}`}
      preserveAspectRatio="xMidYMid meet"
      onPointerDown={props.onPointerDown}
      onPointerMove={props.onPointerMove}
      onPointerUp={props.onPointerUp}
      onPointerCancel={props.onPointerUp}
      style={{ cursor: props.cursor, fontSize: font }}
      role="img"
      aria-label="top-down view of the workcell"
    >
      <rect className="table" x={big.x} y={big.y} width={big.width} height={big.height} />
      <g className="gridlines">{gridLines(big)}</g>
      <g className="scale" transform={`translate(${vb.x + font} ${vb.y + vb.height - font})`}>
        <line x1={0} y1={0} x2={100} y2={0} />
        <text x={0} y={-font * 0.4}>
          10 cm
        </text>
      </g>
      {robotBases(props.robots).map((r) => {
        const b = toSvg(r);
        return (
          <g
            key={r.ids.join(' ')}
            className={`robot ${r.ids.map((id) => props.robotSeverity?.get(id)).find(Boolean) ?? ''}`}
            data-testid="cell-robot"
            data-robot={r.ids.join(' ')}
          >
            {r.reach !== null && <circle cx={b.x} cy={b.y} r={r.reach * UNITS_PER_M} className="reach" />}
            <circle cx={b.x} cy={b.y} r={45} className="base" />
            <text x={b.x} y={b.y + 75} textAnchor="middle">
              {r.ids.join(', ')}
            </text>
          </g>
        );
      })}
      {props.cameras?.map((c) => {
        const p = toSvg(c.at);
        // The picture's width runs along the table's x, which is drawn vertically.
        const w = c.heightM * UNITS_PER_M;
        const h = c.widthM * UNITS_PER_M;
        return (
          <rect
            key={`cam-${c.agent}`}
            className="camera"
            data-testid="camera-footprint"
            data-agent={c.agent}
            x={p.x - w / 2}
            y={p.y - h / 2}
            width={w}
            height={h}
            style={{ opacity: 0.25 + 0.75 * c.freshness }}
          />
        );
      })}
      {props.arrows?.map((a) => {
        const f = toSvg(a.from);
        const t = toSvg(a.to);
        return <line key={`arrow-${a.id}`} className="move-arrow" x1={f.x} y1={f.y} x2={t.x} y2={t.y} markerEnd="url(#arrowhead)" />;
      })}
      <defs>
        <marker id="arrowhead" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse">
          <path d="M 0 0 L 10 5 L 0 10 z" className="arrowhead" />
        </marker>
      </defs>
      {/* The selected square last, on top: of a pile of positions, the one selected is the one a press grabs. */}
      {drawOrder(props.positions, props.selectedPosition).map((p) => {
        const c = toSvg(p);
        const sev = props.positionSeverity?.get(p.id);
        const cls = [
          'position',
          props.selectedPosition === p.id ? 'selected' : '',
          props.dropTarget === p.id ? (props.dropRefused ? 'drop refused' : 'drop') : '',
          sev ?? '',
        ]
          .filter(Boolean)
          .join(' ');
        return (
          <g
            key={p.id}
            className={cls}
            data-testid="cell-position"
            data-position={p.id}
            data-x={p.x}
            data-y={p.y}
            transform={`translate(${c.x} ${c.y})`}
            onPointerDown={props.onPositionPointerDown ? (e) => props.onPositionPointerDown?.(p.id, e) : undefined}
          >
            <rect x={-PLACE_HALF} y={-PLACE_HALF} width={2 * PLACE_HALF} height={2 * PLACE_HALF} rx={8} className="place" />
            <line x1={-8} y1={0} x2={8} y2={0} className="cross" />
            <line x1={0} y1={-8} x2={0} y2={8} className="cross" />
            {/* The name on hover too: a name left out of a crowded grid is found here. */}
            <title>{positionTitle(p.id)}</title>
          </g>
        );
      })}
      <g className="pieces">
        {onTable.map((p) => (
          <PieceView
            key={`${p.ghost ? 'g' : 'o'}-${p.id}`}
            p={p}
            onPointerDown={props.onPiecePointerDown}
            stuck={p.ghost ? undefined : props.stuckPieces?.get(p.id)}
            severity={p.ghost ? undefined : props.pieceSeverity?.get(p.id)}
            problems={props.problemTitles?.get(`object:${p.id}`)}
          />
        ))}
      </g>
      <g className="problem-rims">
        {rims.map((r) => (
          <rect
            key={r.position}
            className={`problem-rim ${r.severity}`}
            data-testid="problem-rim"
            data-position={r.position}
            x={r.box.x}
            y={r.box.y}
            width={r.box.width}
            height={r.box.height}
            rx={10}
            style={{ strokeWidth: Math.max(4, font * 0.22) }}
          />
        ))}
      </g>
      {props.agents?.map((a) => {
        const p = toSvg(a.at);
        if (a.kind === 'robot') {
          const b = a.base ? toSvg(a.base) : null;
          return (
            <g key={a.id} className={`gripper${a.active ? ' active' : ''}`} data-testid="agent-robot" data-agent={a.id}>
              {b && <line x1={b.x} y1={b.y} x2={p.x} y2={p.y} className="arm" />}
              <circle cx={p.x} cy={p.y} r={22} />
              <line x1={p.x - 30} y1={p.y} x2={p.x + 30} y2={p.y} />
              <line x1={p.x} y1={p.y - 30} x2={p.x} y2={p.y + 30} />
            </g>
          );
        }
        const spot = layout?.hands.get(a.id);
        return (
          <g
            key={a.id}
            className={`hand${a.active ? ' active' : ''}${a.onBreak ? ' break' : ''}`}
            data-testid="agent-hand"
            data-agent={a.id}
            data-label={spot ? 'shown' : 'hidden'}
          >
            <circle cx={p.x} cy={p.y} r={50} />
            {spot && (
              <text x={spot.x} y={spot.y} textAnchor={spot.anchor} data-testid="hand-label">
                {a.label}
              </text>
            )}
            {/* The label on hover too: one left out of a crowd is found here. */}
            <title>{a.label}</title>
          </g>
        );
      })}
      <g className="held">
        {held.map((p) => (
          <PieceView key={`h-${p.id}`} p={p} />
        ))}
      </g>
      {/* The labels above the objects and rims, and above the gripper and the hands too: a
          tower stepped up and to the right covered the name of the position beyond it, the
          gripper's cross-hair the camera's label, and a hand a position's name. */}
      <g className="names">
        {labels &&
          props.positions.map((p) => {
            const spot = layout?.names.get(p.id);
            if (!spot) return null;
            return (
              <text key={p.id} x={spot.x} y={spot.y} textAnchor={spot.anchor} className="label" data-testid="cell-name" data-position={p.id}>
                {p.id}
              </text>
            );
          })}
      </g>
      <g className="problem-badges">
        {badges.map((b) => (
          <ProblemBadge key={b.key} b={b} r={badgeR} />
        ))}
      </g>
      {props.seen?.map((s) => {
        const c = toSvg(s.at);
        const at = layout?.seen.get(s.position) ?? { x: c.x - 34, y: c.y - 34 };
        const tag = tagSize(s.label, font);
        return (
          <g
            key={`seen-${s.position}`}
            className={`seen ${s.kind}`}
            data-testid="cell-seen"
            data-position={s.position}
            data-saw={s.label}
            transform={`translate(${at.x} ${at.y})`}
            style={{ opacity: 0.35 + 0.65 * s.freshness }}
          >
            <rect x={0} y={0} width={tag.width} height={tag.height} rx={3} />
            <text x={font * 0.25} y={font * 0.66}>
              {s.label}
            </text>
          </g>
        );
      })}
      {props.children}
    </svg>
  );
});
