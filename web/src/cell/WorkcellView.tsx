//! The workcell view: positions added by clicking and moved by dragging, objects placed by
//! dragging, and the goal-state mode that turns dragged objects into proposed operations.
import { forwardRef, useMemo, useRef, useState, type PointerEvent as ReactPointerEvent } from 'react';
import { api, ApiError } from '../api/client';
import type { Edit, ModelView } from '../api/types';
import { diagnosticsOf, summary } from '../model/diagnostics';
import { initialStacks, locate, moveObject, movesBetween, stacksFromGoal, toGoal, type Stacks } from '../model/goal';
import { freshId } from '../model/ids';
import { ObjectForm, PositionForm } from '../graph/Inspector';
import { useStudio } from '../studio';
import { CommitInput, ProblemButton, Problems } from '../ui/fields';
import { CellDrawing, stackPieces, type Piece } from './CellDrawing';
import { describeEdit, droppedWith, keptEdits } from './proposal';
import { cellProblems, type CellProblems } from './problems';
import { contains, distance, fromSvg, nearestPosition, PLACE_HALF, snap, UNITS_PER_M, viewBoxFor, type Pt, type ViewBox } from './geometry';
import { clickSelects, grabbed, overlapping, positionsUnder } from './picking';

type Mode = 'select' | 'add' | 'goal';

/** Where one object may be dropped in the goal: each position, with why it is refused there. */
interface DropCheck {
  object: string;
  refusals: Map<string, string | null>;
}

type Drag =
  /** `click`: what a press let go without moving selects, which on a pile of positions is the next one down. */
  | { kind: 'position'; id: string; click: string; pointer: number; origin: Pt; at: Pt }
  | { kind: 'piece'; piece: Piece; pointer: number; origin: Pt; at: Pt };

/** How far (m) a drop may land from a position and still be on it. */
const DROP_RADIUS = 0.07;
/** Below this (m) a pointer press is a click, not a drag. */
const CLICK_SLOP = 0.004;

/** Converts a pointer event to table metres through the SVG's current transform. */
export function pointerToTable(svg: SVGSVGElement, clientX: number, clientY: number): Pt {
  const ctm = svg.getScreenCTM();
  if (!ctm) return { x: 0, y: 0 };
  const p = new DOMPoint(clientX, clientY).matrixTransform(ctm.inverse());
  return fromSvg({ x: p.x, y: p.y });
}

function RobotForm({ model }: { model: ModelView }) {
  const s = useStudio();
  const r = model.robots[0];
  const set = (x: number, y: number, reach: number | null) => {
    if (![x, y].every(Number.isFinite) || (reach !== null && !(reach > 0))) {
      s.notify({ kind: 'error', text: 'The robot base is at x, y metres; its reach is a number of metres above 0.', refused: true });
      return Promise.resolve(false);
    }
    return s.edit([{ kind: 'set_robot', id: r?.id ?? 'robot-1', x, y, reach }]);
  };
  return (
    <div className="form" data-testid="robot-form">
      <h3>Robot {r && <code>{r.id}</code>}</h3>
      <div className="row">
        <label className="field">
          <span className="label">x (m)</span>
          <CommitInput inputMode="decimal" value={String(r?.x ?? 0)} onCommit={(v) => set(Number(v), r?.y ?? 0, r?.reach ?? null)} />
        </label>
        <label className="field">
          <span className="label">y (m)</span>
          <CommitInput inputMode="decimal" value={String(r?.y ?? 0)} onCommit={(v) => set(r?.x ?? 0, Number(v), r?.reach ?? null)} />
        </label>
        <label className="field">
          <span className="label">reach (m)</span>
          <CommitInput
            inputMode="decimal"
            placeholder="unlimited"
            value={r?.reach === null || r?.reach === undefined ? '' : String(r.reach)}
            onCommit={(v) => set(r?.x ?? 0, r?.y ?? 0, v.trim() === '' ? null : Number(v))}
          />
        </label>
      </div>
      {r && <Problems list={diagnosticsOf(s.diagnostics, 'robot', r.id)} />}
    </div>
  );
}

export function WorkcellView() {
  const s = useStudio();
  const model = s.doc?.model;
  const svg = useRef<SVGSVGElement>(null);
  const [mode, setMode] = useState<Mode>('select');
  const [drag, setDrag] = useState<Drag | null>(null);
  const [goal, setGoal] = useState<Stacks | null>(null);
  const [proposal, setProposal] = useState<{ edits: Edit[]; dropped: Set<number> } | null>(null);
  const [busy, setBusy] = useState(false);

  const initial = useMemo(() => (model ? initialStacks(model) : new Map()), [model]);
  // Goals start from the world the model's operations already leave, so deriving adds to them.
  const base = useMemo<Stacks>(() => {
    if (model && model.goal.length > 0 && model.operations.length > 0) return stacksFromGoal(model.goal);
    return initial;
  }, [model, initial]);
  const problems = useMemo(() => (model ? cellProblems(model, s.doc?.diagnostics ?? []) : null), [model, s.doc]);
  const problemList = useRef<HTMLDivElement>(null);
  // In goal mode, where the dragged object may go, as the derivation itself says
  // (`POST /api/derive/drops`): asked when it is picked up, so that a drop "Propose" would
  // refuse is refused there and then, by the same rules (no second copy of them here).
  const [dropCheck, setDropCheck] = useState<DropCheck | null>(null);
  const pendingCheck = useRef<Promise<DropCheck | null> | null>(null);
  // Objects found to have nowhere to go in this goal (one lying on them stays): marked.
  const [stuck, setStuck] = useState<{ goal: Stacks; why: Map<string, string> } | null>(null);

  // The drawing frames the positions and the robot when a file is opened, and moves only
  // when an edit puts something outside it: refitted after every edit, the table moved
  // under the pointer while positions were added one click after the other. With no
  // positions yet, it frames what the robot reaches, where they will go.
  const framed = useRef<{ loadId: number; box: ViewBox } | null>(null);
  const viewBox = useMemo(() => {
    if (!model) return viewBoxFor([]);
    const pts: Pt[] = [...model.positions, ...model.robots];
    if (model.positions.length === 0) {
      for (const r of model.robots) {
        const reach = r.reach ?? 0.85;
        pts.push({ x: r.x + reach, y: r.y - reach }, { x: r.x + reach, y: r.y + reach });
      }
    }
    const fitted = viewBoxFor(pts, 0.18, 0.9);
    const kept = framed.current;
    const box = kept && kept.loadId === s.loadId && contains(kept.box, pts) ? kept.box : fitted;
    framed.current = { loadId: s.loadId, box };
    return box;
  }, [model, s.loadId]);

  if (!model) return <p className="muted pad">This text is not a task model.</p>;

  // The proposed edges of an unticked operation, dropped with it.
  const orphaned = proposal ? droppedWith(proposal.edits, proposal.dropped) : new Set<number>();

  const posMap = new Map(model.positions.map((p) => [p.id, { x: p.x, y: p.y }] as const));
  if (drag?.kind === 'position') posMap.set(drag.id, snap(drag.at));
  const positions = model.positions.map((p) => (drag?.kind === 'position' && drag.id === p.id ? { ...p, ...snap(drag.at) } : p));
  const objectType = new Map(model.objects.map((o) => [o.id, o.type] as const));
  const types = new Map(model.object_types.map((t) => [t.id, t] as const));
  const shownStacks = mode === 'goal' ? (goal ?? base) : initial;
  let pieces = stackPieces(shownStacks, posMap, objectType, types);
  const moves = mode === 'goal' ? movesBetween(base, goal ?? base) : [];
  const arrows: { from: Pt; to: Pt; id: string }[] = [];
  if (mode === 'goal') {
    const ghosts: Piece[] = [];
    for (const m of moves) {
      const from = posMap.get(m.from.position);
      const to = posMap.get(m.to.position);
      const t = types.get(objectType.get(m.object) ?? '');
      if (from && m.from.position !== m.to.position) {
        ghosts.push({
          id: m.object,
          type: objectType.get(m.object) ?? '',
          color: t?.color ?? '#888',
          size: t?.size ?? 0.05,
          at: from,
          position: m.from.position,
          level: m.from.level,
          stamped: false,
          heldBy: null,
          ghost: true,
        });
        if (to) arrows.push({ from, to, id: m.object });
      }
    }
    pieces = [...ghosts, ...pieces];
  }
  if (drag?.kind === 'piece') {
    pieces = pieces.map((p) => (p.id === drag.piece.id && !p.ghost ? { ...p, at: drag.at, heldBy: 'you', position: null } : p));
  }
  const dropTarget = drag?.kind === 'piece' ? (nearestPosition(model.positions, drag.at, DROP_RADIUS)?.id ?? null) : null;
  // In goal mode a drop that would make the goal unreachable is refused while still hovering.
  const dropRefusal =
    mode === 'goal' && drag?.kind === 'piece' && dropTarget && dropTarget !== drag.piece.position && dropCheck?.object === drag.piece.id
      ? (dropCheck.refusals.get(dropTarget) ?? null)
      : null;
  const stuckPieces = stuck && stuck.goal === (goal ?? base) ? stuck.why : undefined;

  const tableAt = (e: { clientX: number; clientY: number }): Pt =>
    svg.current ? pointerToTable(svg.current, e.clientX, e.clientY) : { x: 0, y: 0 };

  const onBackgroundDown = (e: ReactPointerEvent<SVGSVGElement>) => {
    if (drag) return;
    if (mode === 'add') {
      const at = snap(tableAt(e));
      const id = freshId(
        model.positions.map((p) => p.id),
        'pos',
      );
      void s.edit([{ kind: 'add_position', id, x: at.x, y: at.y, z: null }]).then((ok) => ok && s.select({ kind: 'position', id }));
    } else {
      s.select(null);
    }
  };

  /** Starts a drag: the SVG keeps the pointer, so the drag goes on outside the element. */
  const startDrag = (e: ReactPointerEvent<SVGGElement>, what: { kind: 'position'; id: string; click: string } | { kind: 'piece'; piece: Piece }) => {
    e.stopPropagation();
    svg.current?.setPointerCapture(e.pointerId);
    const at = tableAt(e);
    setDrag({ ...what, pointer: e.pointerId, origin: at, at });
  };
  // Of positions lying on each other only the top square gets the press: which one is meant
  // is worked out from all the squares under the pointer, so that the lower ones can be
  // selected, and then dragged, too.
  const startPositionDrag = (hit: string, e: ReactPointerEvent<SVGGElement>) => {
    if (mode === 'goal') return;
    const under = positionsUnder(model.positions, tableAt(e), PLACE_HALF / UNITS_PER_M);
    const selected = s.selection?.kind === 'position' ? s.selection.id : null;
    startDrag(e, { kind: 'position', id: grabbed(under, selected, hit), click: clickSelects(under, selected, hit) });
  };
  const startPieceDrag = (piece: Piece, e: ReactPointerEvent<SVGGElement>) => {
    if (mode === 'add') return;
    const why = stuckPieces?.get(piece.id);
    if (why) {
      e.stopPropagation();
      s.notify({ kind: 'error', text: why, refused: true });
      return;
    }
    const pointer = e.pointerId;
    startDrag(e, { kind: 'piece', piece });
    if (mode === 'goal' && s.doc) checkDrops(s.doc.text, goal ?? base, piece, pointer);
  };

  /** Asks where `piece` may go; lets go of it at once when nowhere else is allowed. */
  const checkDrops = (text: string, current: Stacks, piece: Piece, pointer: number) => {
    setDropCheck(null);
    const answer = api.drops(text, toGoal(current), piece.id).then(
      (r): DropCheck => ({ object: piece.id, refusals: new Map(r.drops.map((d) => [d.position, d.refusal ?? null])) }),
      // Without an answer the drop is taken, and "Propose" says what is wrong, as before.
      () => null,
    );
    pendingCheck.current = answer;
    void answer.then((check) => {
      if (pendingCheck.current !== answer || !check) return;
      setDropCheck(check);
      const here = locate(current, piece.id)?.position;
      const elsewhere = [...check.refusals].filter(([p]) => p !== here);
      const first = elsewhere[0]?.[1];
      if (!first || elsewhere.some(([, r]) => r === null)) return;
      const why = `${piece.id} cannot be moved anywhere in this goal: ${first}`;
      setStuck((st) => ({ goal: current, why: new Map(st && st.goal === current ? st.why : []).set(piece.id, why) }));
      if (svg.current?.hasPointerCapture(pointer)) svg.current.releasePointerCapture(pointer);
      setDrag((d) => (d?.kind === 'piece' && d.piece.id === piece.id ? null : d));
      s.notify({ kind: 'error', text: why, refused: true });
    });
  };

  const onMove = (e: ReactPointerEvent<SVGSVGElement>) => {
    if (!drag || e.pointerId !== drag.pointer) return;
    const at = tableAt(e);
    if (drag.kind === 'position') {
      const p = model.positions.find((q) => q.id === drag.id);
      // The position follows the pointer by the offset it was grabbed at.
      if (p) setDrag({ ...drag, at: { x: p.x + at.x - drag.origin.x, y: p.y + at.y - drag.origin.y } });
    } else {
      setDrag({ ...drag, at });
    }
  };

  const onUp = (e: ReactPointerEvent<SVGSVGElement>) => {
    if (!drag || e.pointerId !== drag.pointer) return;
    svg.current?.releasePointerCapture(e.pointerId);
    const d = drag;
    setDrag(null);
    const end = tableAt(e);
    const clicked = distance(end, d.origin) < CLICK_SLOP;
    if (d.kind === 'position') {
      if (clicked) {
        s.select({ kind: 'position', id: d.click });
        return;
      }
      s.select({ kind: 'position', id: d.id });
      const at = snap(d.at);
      void s.edit([{ kind: 'move_position', id: d.id, x: at.x, y: at.y }]);
      return;
    }
    const target = nearestPosition(model.positions, end, DROP_RADIUS);
    if (clicked || !target) {
      if (mode !== 'goal') s.select({ kind: 'object', id: d.piece.id });
      return;
    }
    if (mode === 'goal') {
      const current = goal ?? base;
      // Dropped back where it lies: nothing changes (it would not go on top of its own stack).
      if (locate(current, d.piece.id)?.position === target.id) return;
      const answer = pendingCheck.current;
      void (answer ?? Promise.resolve(null)).then((check) => {
        const refusal = check?.object === d.piece.id ? (check.refusals.get(target.id) ?? null) : null;
        if (refusal) {
          s.notify({ kind: 'error', text: refusal, refused: true });
          return;
        }
        // Unless another drop came first: this one was checked against the goal before it.
        setGoal((g) => ((g ?? base) === current ? moveObject(current, d.piece.id, target.id) : g));
        setProposal(null);
        // The refusal of an earlier drop no longer holds once one is taken.
        if (s.notice?.refused) s.notify(null);
      });
    } else if (target.id !== d.piece.position) {
      void s.edit([{ kind: 'set_object', id: d.piece.id, type: null, at: target.id }]);
      s.select({ kind: 'object', id: d.piece.id });
    }
  };

  const propose = async () => {
    if (!s.doc) return;
    setBusy(true);
    try {
      const r = await api.derive(s.doc.text, toGoal(goal ?? base));
      setProposal({ edits: r.edits, dropped: new Set() });
      if (r.edits.length === 0) s.notify({ kind: 'info', text: 'Nothing to add: the operations already reach this goal.' });
      // The goal is reachable: a drop refused before it no longer has anything to say.
      else if (s.notice?.refused) s.notify(null);
    } catch (e) {
      s.notify({ kind: 'error', text: `No operations could be proposed: ${e instanceof ApiError ? e.message : String(e)}` });
    } finally {
      setBusy(false);
    }
  };

  const apply = async () => {
    if (!proposal) return;
    const edits = keptEdits(proposal.edits, proposal.dropped);
    const ops = edits.filter((e) => e.kind === 'add_operation').length;
    const edges = edits.filter((e) => e.kind === 'add_edge').length;
    const ok = await s.edit(edits);
    if (ok) {
      setProposal(null);
      setGoal(null);
      s.notify({ kind: 'info', text: `Added ${ops} operation${ops === 1 ? '' : 's'} and ${edges} edge${edges === 1 ? '' : 's'}.` });
    }
  };

  const sel = s.selection;
  const selectedPosition = sel?.kind === 'position' ? sel.id : null;
  const piles = overlapping(model.positions, PLACE_HALF / UNITS_PER_M);
  const selectedPile = selectedPosition ? piles.get(selectedPosition) : undefined;

  return (
    <div className="workcell" data-testid="workcell">
      <div className="cell-main">
        <div className="cell-toolbar" role="toolbar">
          <div className="segmented">
            <button className={mode === 'select' ? 'active' : ''} data-testid="mode-select" onClick={() => setMode('select')}>
              ✥ Arrange
            </button>
            <button className={mode === 'add' ? 'active' : ''} data-testid="mode-add-position" onClick={() => setMode('add')}>
              + Add positions
            </button>
            <button
              className={mode === 'goal' ? 'active' : ''}
              data-testid="mode-goal"
              onClick={() => {
                setMode('goal');
                setProposal(null);
              }}
            >
              ◎ Goal state
            </button>
          </div>
          <span className="muted hint">
            {mode === 'select' && 'Drag positions to move them, objects to change where they lie at the start.'}
            {mode === 'add' && 'Click on the table to add a position there.'}
            {mode === 'goal' && 'Drag each object to where it must end up, then propose the operations.'}
          </span>
        </div>
        <div className="cell-stage">
          <CellDrawing
            ref={svg}
            viewBox={viewBox}
            positions={positions}
            robots={model.robots}
            pieces={pieces}
            arrows={arrows}
            selectedPosition={selectedPosition}
            positionSeverity={problems?.positionSeverity}
            pieceSeverity={problems?.objectSeverity}
            robotSeverity={problems?.robotSeverity}
            problemTitles={problems?.titles}
            dropTarget={dropTarget}
            dropRefused={dropRefusal !== null}
            stuckPieces={stuckPieces}
            onPointerDown={onBackgroundDown}
            onPointerMove={onMove}
            onPointerUp={onUp}
            onPositionPointerDown={startPositionDrag}
            onPiecePointerDown={startPieceDrag}
            cursor={mode === 'add' ? 'crosshair' : undefined}
          />
          {/* Over the drawing, not in the toolbar: a line more there would move the table mid-drag. */}
          {dropRefusal && (
            <div className="drop-refusal" data-testid="drop-refusal" role="status">
              ✗ {dropRefusal}
            </div>
          )}
          {problems && problems.list.length > 0 && (
            <button
              className={`cell-problem-count ${problems.list.some((p) => p.diagnostic.severity === 'error') ? 'error' : 'warning'}`}
              data-testid="cell-problem-count"
              data-count={problems.list.length}
              title="Show the problems of what is drawn"
              onClick={() => problemList.current?.scrollIntoView({ block: 'nearest', behavior: 'smooth' })}
            >
              ⚠ {summary(problems.list.map((p) => p.diagnostic))}
            </button>
          )}
        </div>
      </div>
      <aside className="inspector" data-testid="cell-panel">
        {mode === 'goal' ? (
          <div className="form" data-testid="goal-panel">
            <h3>Goal state</h3>
            {moves.length === 0 ? (
              <p className="muted">No object moved yet.</p>
            ) : (
              <ul className="moves" data-testid="goal-moves">
                {moves.map((m) => (
                  <li key={m.object} data-testid="goal-move" data-object={m.object}>
                    <b>{m.object}</b>: {m.from.position} → {m.to.position}
                    {/* What it goes onto, in words: "(level 1)" read as a code. */}
                    {m.to.level > 0 && goal ? ` (on ${goal.get(m.to.position)?.[m.to.level - 1] ?? 'another object'})` : ''}
                  </li>
                ))}
              </ul>
            )}
            <div className="row">
              <button className="primary" data-testid="propose-operations" disabled={busy || moves.length === 0} onClick={() => void propose()}>
                {busy ? 'Proposing…' : 'Propose operations'}
              </button>
              <button
                data-testid="goal-reset"
                disabled={!goal}
                onClick={() => {
                  setGoal(null);
                  setProposal(null);
                }}
              >
                Reset
              </button>
            </div>
            {proposal && proposal.edits.length > 0 && (
              <div className="proposal" data-testid="proposal">
                <h4>Proposed</h4>
                <ul>
                  {proposal.edits.map((e, i) => (
                    <li key={i} data-testid="proposal-item" data-kind={e.kind}>
                      <label title={orphaned.has(i) ? 'goes with an operation you unticked' : undefined}>
                        <input
                          type="checkbox"
                          // An edge of an unticked operation is dropped with it, and shown so.
                          disabled={orphaned.has(i)}
                          checked={!proposal.dropped.has(i) && !orphaned.has(i)}
                          onChange={(ev) => {
                            const dropped = new Set(proposal.dropped);
                            if (ev.target.checked) dropped.delete(i);
                            else dropped.add(i);
                            setProposal({ ...proposal, dropped });
                          }}
                        />{' '}
                        {describeEdit(e)}
                      </label>
                    </li>
                  ))}
                </ul>
                <button className="primary" data-testid="apply-proposal" onClick={() => void apply()}>
                  Add to the model
                </button>
              </div>
            )}
          </div>
        ) : sel?.kind === 'position' ? (
          <>
            <PositionForm id={sel.id} model={model} />
            {/* The squares under this one are hard to make out on the drawing: named here, one press away (from the keyboard too). */}
            {selectedPile && (
              <div className="form" data-testid="position-overlaps">
                <h4>Overlapping positions</h4>
                <p className="muted">Their squares lie on this one's. Click again on the same spot to select the next one there, or choose it here.</p>
                <ul className="chips wrap">
                  {selectedPile.map((id) => (
                    <li key={id}>
                      <button
                        className={`chip ${problems?.positionSeverity.get(id) ?? ''}`}
                        data-testid="position-overlap"
                        data-position={id}
                        onClick={() => s.select({ kind: 'position', id })}
                      >
                        {id}
                      </button>
                    </li>
                  ))}
                </ul>
              </div>
            )}
            <div className="form">
              <h4>Put an object here</h4>
              {model.object_types.length === 0 && <p className="muted">Add an object type in the task editor first.</p>}
              {model.object_types.map((t) => (
                <button
                  key={t.id}
                  className="palette-item"
                  data-testid={`cell-add-object-${t.id}`}
                  onClick={() => {
                    const id = freshId(
                      model.objects.map((o) => o.id),
                      t.id,
                    );
                    void s.edit([{ kind: 'add_object', id, type: t.id, at: sel.id }]);
                  }}
                >
                  + <span className="block" style={{ background: t.color }} /> {t.id}
                </button>
              ))}
            </div>
          </>
        ) : sel?.kind === 'object' ? (
          <ObjectForm id={sel.id} model={model} />
        ) : (
          <>
            <RobotForm model={model} />
            <div className="form muted">
              <p>
                The table seen from behind the robot: x points up (away from the robot), y to the left. The grid is 10 cm; the dashed circle is the
                robot's reach.
              </p>
              <p>{model.positions.length} positions, {model.objects.length} objects.</p>
            </div>
            {/* Every position reached without the drawing: from the keyboard, and one drawn under another. */}
            {model.positions.length > 0 && (
              <div className="form" data-testid="cell-position-list">
                <h4>Positions</h4>
                <ul className="chips wrap">
                  {model.positions.map((p) => (
                    <li key={p.id}>
                      <button
                        className={`chip ${problems?.positionSeverity.get(p.id) ?? ''}`}
                        data-testid="cell-position-item"
                        data-position={p.id}
                        title={piles.has(p.id) ? `Overlaps ${piles.get(p.id)!.join(', ')}` : undefined}
                        onClick={() => s.select({ kind: 'position', id: p.id })}
                      >
                        {p.id}
                      </button>
                    </li>
                  ))}
                </ul>
              </div>
            )}
          </>
        )}
        {problems && (problems.list.length > 0 || problems.others > 0) && <CellProblemList ref={problemList} problems={problems} />}
      </aside>
    </div>
  );
}

/**
 * The problems of what is drawn, under the panel's form (at its top, a list that grows with
 * an edit would move the form under the pointer). Clicking one selects what it is tied to.
 */
const CellProblemList = forwardRef<HTMLDivElement, { problems: CellProblems }>(function CellProblemList({ problems }, ref) {
  const s = useStudio();
  const { list, others } = problems;
  return (
    <div className="diagnostics" data-testid="cell-problems" ref={ref}>
      <h3>
        Problems in the workcell <span className="muted">({list.length > 0 ? summary(list.map((p) => p.diagnostic)) : 'none here'})</span>
      </h3>
      <ul>
        {list.map((p, i) => (
          <li
            key={i}
            className={p.diagnostic.severity}
            data-testid="cell-problem"
            data-code={p.diagnostic.code}
            data-position={p.position ?? undefined}
            data-object={p.object ?? undefined}
          >
            <ProblemButton diagnostic={p.diagnostic} onSelect={p.select ? () => p.select && s.select(p.select) : undefined} />
          </li>
        ))}
      </ul>
      {others > 0 && (
        <p className="muted" data-testid="cell-other-problems">
          {others === 1 ? '1 other problem' : `${others} other problems`} (of operations, edges or the task) in the task editor.
        </p>
      )}
    </div>
  );
});
