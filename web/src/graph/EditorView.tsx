//! The task editor: palette, precedence graph and the inspector of the selected element.
import {
  applyEdgeChanges,
  applyNodeChanges,
  Background,
  ControlButton,
  Controls,
  MarkerType,
  MiniMap,
  ReactFlow,
  ReactFlowProvider,
  useReactFlow,
  type Connection,
  type EdgeChange,
  type NodeChange,
} from '@xyflow/react';
import { useCallback, useEffect, useMemo, useRef, useState, type KeyboardEvent } from 'react';
import type { Edit } from '../api/types';
import { useStudio } from '../studio';
import { pageElk } from './elk';
import { boundsOf, readableFit } from './fit';
import { Inspector } from './Inspector';
import { END_SIZE, GOAL_ID, layoutGraph, OP_HEIGHT, OP_WIDTH, inArea, placeNear, quickLayout, START_ID, type Area, type XY } from './layout';
import { edgeEnds, edgeTargetId, renamed } from '../model/ids';
import { ModelEdge } from './ModelEdge';
import { edgeId, reconcileEdges, reconcileNodes, type DataCache, type GraphEdge, type GraphNode } from './nodes';
import { OpNodeComponent, TerminalNodeComponent } from './OpNode';
import { Palette } from './Palette';
import { drawingOf } from './positions';
import { tabSequence, tabTarget, virtualSequence, virtualTarget, type StopKind } from './tabOrder';

const nodeTypes = { op: OpNodeComponent, terminal: TerminalNodeComponent };
const edgeTypes = { model: ModelEdge };
const defaultEdgeOptions = { markerEnd: { type: MarkerType.ArrowClosed, width: 18, height: 18 } };
/**
 * Fitting never zooms in past 1: a two-node graph stays at its natural size. Nor out past
 * READABLE_ZOOM, where a box's name is drawn 9 pixels high and its smallest text 7.7
 * (measured at 1280×720; at 0.6 they were 7.8 and 6.6): a longer graph is shown from its start.
 */
const READABLE_ZOOM = 0.7;
const FIT = { padding: 0.08, maxZoom: 1, readableZoom: READABLE_ZOOM };
/** A minimap helps once the graph no longer fits the view, and costs too much on huge ones. */
const MINIMAP_FROM = 30;
const MINIMAP_UP_TO = 300;
/** Above this many operations only the nodes in view are drawn. */
const VISIBLE_ONLY_ABOVE = 120;

function inField(target: EventTarget | null): boolean {
  const el = target as HTMLElement | null;
  return !!el && ['INPUT', 'TEXTAREA', 'SELECT'].includes(el.tagName);
}

/**
 * The part of the graph's area in sight, relative to that area: on a narrow screen the panels
 * stack and the page scrolls, and at 800 x 600 the area ran on 70 pixels below the window's
 * edge, so a graph fitted to all of it had its lower boxes cut off there. A part too small
 * to fit a graph into (the page scrolled away from it) gives the whole area.
 */
function inSight(el: HTMLElement): { x: number; y: number; width: number; height: number } {
  const r = el.getBoundingClientRect();
  const clip = el.closest('.main')?.getBoundingClientRect();
  const top = Math.max(r.top, clip?.top ?? -Infinity, 0);
  const bottom = Math.min(r.bottom, clip?.bottom ?? Infinity, window.innerHeight);
  const left = Math.max(r.left, clip?.left ?? -Infinity, 0);
  const right = Math.min(r.right, clip?.right ?? Infinity, window.innerWidth);
  const whole = { x: 0, y: 0, width: r.width, height: r.height };
  if (bottom - top < Math.min(200, r.height) || right - left < Math.min(200, r.width)) return whole;
  return { x: left - r.left, y: top - r.top, width: right - left, height: bottom - top };
}

type Stop = HTMLElement | SVGElement;
const TABBABLE = 'a[href], button, input, select, textarea, [tabindex]';
/** What the browser's Tab would stop on inside `root`, in the document's order. */
function tabStops(root: HTMLElement): Stop[] {
  return [...root.querySelectorAll<Stop>(TABBABLE)].filter(
    (el) => el.tabIndex >= 0 && !el.matches(':disabled') && el.getClientRects().length > 0,
  );
}
const stopKind = (el: Stop): StopKind =>
  el.classList.contains('react-flow__node') ? 'node' : el.classList.contains('react-flow__edge') ? 'edge' : 'other';
/** React Flow's own controls stand after its layers of edges and boxes; the toolbar before them. */
const afterBoxes = (el: Stop) => el.closest('.react-flow') !== null;
/** Whether a box stands wholly inside `frame`. */
function wholly(box: DOMRect, frame: Element | null): boolean {
  const f = frame?.getBoundingClientRect();
  return !!f && box.left >= f.left && box.right <= f.right && box.top >= f.top && box.bottom <= f.bottom;
}
/** Frames to wait for a box Tab moved to (React Flow draws it a few frames later); then Tab gives up on it. */
const DRAWN_WITHIN_FRAMES = 30;

export interface GraphApi {
  /** Where a new node should go: near the centre of what the user is looking at. */
  freeSpot: () => XY;
  /** Records a position for an operation that is about to be added. */
  reserve: (id: string, at: XY) => void;
}

function GraphCanvas({ onApi }: { onApi: (api: GraphApi) => void }) {
  const s = useStudio();
  const rf = useReactFlow<GraphNode, GraphEdge>();
  const wrapper = useRef<HTMLDivElement>(null);
  const frame = useRef<HTMLDivElement>(null);
  const drawing = useMemo(() => drawingOf(s.loadId), [s.loadId]);
  const positions = drawing.positions;
  const cache = useRef<DataCache>(new Map());
  // The operations last drawn, so that a renamed one stays where it was.
  const drawnIds = useRef<string[]>([]);
  const [nodes, setNodes] = useState<GraphNode[]>([]);
  const [edges, setEdges] = useState<GraphEdge[]>([]);
  const [showConditions, setShowConditions] = useState(true);
  const [layingOut, setLayingOut] = useState(false);
  const [layoutTick, setLayoutTick] = useState(0);
  const model = s.doc?.model ?? null;

  const center = useCallback((): XY => {
    const el = wrapper.current;
    if (!el) return { x: 0, y: 0 };
    const r = el.getBoundingClientRect();
    return rf.screenToFlowPosition({ x: r.left + r.width / 2, y: r.top + r.height / 2 });
  }, [rf]);

  /** What the graph shows, in flow coordinates. */
  const shownArea = useCallback((): Area | undefined => {
    const el = wrapper.current;
    if (!el) return undefined;
    const r = el.getBoundingClientRect();
    const a = rf.screenToFlowPosition({ x: r.left, y: r.top });
    const b = rf.screenToFlowPosition({ x: r.right, y: r.bottom });
    return { x: a.x, y: a.y, width: b.x - a.x, height: b.y - a.y };
  }, [rf]);

  // Worked out here rather than by React Flow's fitView: given a least zoom, that shows the
  // middle of a long chain, where the user has nowhere to start reading.
  const fit = useCallback(() => {
    const el = wrapper.current;
    if (!el) return;
    const r = inSight(el);
    // Not yet measured (just laid out, or never drawn on a large graph): the nominal size.
    const nodes = rf.getNodes();
    const boxOf = (n: GraphNode) => {
      const m = rf.getInternalNode(n.id)?.measured;
      const op = n.type === 'op';
      return { ...n.position, width: m?.width || (op ? OP_WIDTH : END_SIZE), height: m?.height || (op ? OP_HEIGHT : END_SIZE) };
    };
    const bounds = boundsOf(nodes.map(boxOf));
    if (!bounds || r.width === 0 || r.height === 0) return;
    const first = nodes.find((n) => n.type === 'op');
    const inPart = readableFit(bounds, r.width, r.height, FIT, first && boxOf(first));
    const viewport = { ...inPart, x: inPart.x + r.x, y: inPart.y + r.y };
    void rf.setViewport(viewport);
    drawing.fitted = { viewport, width: r.width, height: r.height };
  }, [rf, drawing]);

  // The first fit of a file is made for the graph's area as it was then: a window narrowed
  // after that (or a tab left at one size and come back to at another) showed the graph off
  // to one side or out of view, until ⤢ Fit was pressed.
  useEffect(() => {
    const el = wrapper.current;
    if (!el) return;
    const refit = () => {
      const was = drawing.fitted;
      if (!was) return;
      const r = inSight(el);
      if (r.width === 0 || r.height === 0 || (r.width === was.width && r.height === was.height)) return;
      const now = rf.getViewport();
      const near = (a: number, b: number, by: number) => Math.abs(a - b) <= by;
      const untouched = near(now.x, was.viewport.x, 0.5) && near(now.y, was.viewport.y, 0.5) && near(now.zoom, was.viewport.zoom, 1e-4);
      if (untouched) fit();
      else drawing.fitted = null;
    };
    const seen = new ResizeObserver(refit);
    seen.observe(el);
    // A window made taller or shorter changes how much of a stacked page's graph is in
    // sight, not always the graph's area itself.
    window.addEventListener('resize', refit);
    return () => {
      seen.disconnect();
      window.removeEventListener('resize', refit);
    };
  }, [drawing, rf, fit]);

  // Where the operations' boxes stand: elk's layout also gives start and goal places, but
  // those nodes are drawn beside the boxes wherever they are, and counted as boxes they
  // kept new ones off the middle of an empty model's view.
  const boxes = useCallback(() => [...positions].filter(([id]) => id !== START_ID && id !== GOAL_ID).map(([, p]) => p), [positions]);
  const freeSpot = useCallback((): XY => placeNear(center(), boxes(), shownArea()), [center, boxes, shownArea]);

  useEffect(() => {
    onApi({
      freeSpot,
      reserve: (id, at) => positions.set(id, at),
    });
  }, [onApi, freeSpot, positions]);

  // Set by a layout that should end with the view fitted to it (see the effect below).
  const fitPending = useRef(false);
  const runLayout = useCallback(
    async (fit: boolean) => {
      if (!model) return;
      const input = { ops: model.operations, edges: model.edges };
      setLayingOut(true);
      try {
        const laid = await layoutGraph(pageElk(), input);
        for (const [id, p] of laid) positions.set(id, p);
      } catch {
        // elk could not lay the graph out (e.g. no workers): the quick layout stays.
      } finally {
        setLayingOut(false);
      }
      if (fit) fitPending.current = true;
      setLayoutTick((t) => t + 1);
    },
    [model, positions],
  );

  // Fit the view to a new layout only once the nodes stand at their new places: fitting
  // in the same frame as the layout fitted the old places (or nodes not measured yet) and
  // left a large graph out of view. A second fit covers nodes measured late.
  useEffect(() => {
    if (!fitPending.current) return;
    fitPending.current = false;
    const frame = window.requestAnimationFrame(fit);
    const late = window.setTimeout(fit, 300);
    return () => {
      window.cancelAnimationFrame(frame);
      window.clearTimeout(late);
    };
  }, [layoutTick, fit]);

  // On a newly opened document: elk's layout when it is ready (the quick one is there at
  // once). Coming back from another tab shows the drawing and the view as they were.
  const hasModel = model !== null;
  useEffect(() => {
    if (!hasModel) return;
    if (drawing.laidOut) {
      if (drawing.viewport) void rf.setViewport(drawing.viewport);
      return;
    }
    drawing.laidOut = true;
    window.requestAnimationFrame(fit);
    void runLayout(true);
    // Deliberately not on `model` or `runLayout`: an edit of the model is never laid out.
  }, [drawing, hasModel]);
  useEffect(
    () => () => {
      drawing.viewport = rf.getViewport();
    },
    [drawing, rf],
  );

  // Every change of the document rebuilds the nodes in the same render (not in an effect,
  // which would paint the old graph first): operations without a place go near the middle
  // of the view, and unchanged nodes keep their objects so React Flow redraws only the rest.
  const sources = [model, s.doc, s.diagnostics, s.faultsByOp, layoutTick, showConditions] as const;
  const [synced, setSynced] = useState<readonly unknown[] | null>(null);
  if (model && s.doc && (synced === null || sources.some((v, i) => v !== synced[i]))) {
    setSynced(sources);
    if (!drawing.placed) {
      drawing.placed = true;
      for (const [id, p] of quickLayout({ ops: model.operations, edges: model.edges })) positions.set(id, p);
    }
    const ids = model.operations.map((o) => o.id);
    for (const [to, from] of renamed(drawnIds.current, ids)) {
      const at = positions.get(from);
      if (at && !positions.has(to)) positions.set(to, at);
    }
    drawnIds.current = ids;
    // Of several boxes added at once (a goal state's operations), one joined to a box placed
    // just before it goes on its right, as a chain reads; one that is not goes under it:
    // side by side, two independent moves' dashed start and goal lines read as an arrow.
    const fresh = new Set<string>();
    for (const op of model.operations) {
      if (positions.has(op.id)) continue;
      const joined = model.edges.some((e) => (fresh.has(e.from) && e.to === op.id) || (fresh.has(e.to) && e.from === op.id));
      positions.set(op.id, placeNear(center(), boxes(), shownArea(), fresh.size > 0 && !joined));
      fresh.add(op.id);
    }
    const conditions = showConditions ? s.doc.conditions : {};
    setNodes(reconcileNodes(nodes, model, s.diagnostics, conditions, s.faultsByOp, positions, cache.current, center()));
    setEdges(reconcileEdges(edges, model, s.diagnostics));
  }

  // A selection made elsewhere (a problem, a fault, a rename) is the graph's selection too,
  // for an edge as for an operation: ✕ Delete acts on what the graph has selected, and it
  // deleted the box clicked before a problem's edge was chosen. What it selects is brought
  // into view only when it is not in view already: the view jumped on every rename.
  const sel = s.selection;
  const clicked = useRef<string | null>(null);
  /** Centres the view on these operations at `zoom`, unless all of them are in view (or `always`). */
  const bringIntoView = useCallback(
    (ids: readonly string[], zoom: number, { duration = 200, always = false } = {}) => {
      const places = ids.map((id) => positions.get(id)).filter((p): p is XY => p !== undefined);
      const area = shownArea();
      if (places.length === 0 || !area) return;
      if (!always && places.every((p) => inArea(p, area))) return;
      const cx = places.reduce((a, p) => a + p.x, 0) / places.length + OP_WIDTH / 2;
      const cy = places.reduce((a, p) => a + p.y, 0) / places.length + OP_HEIGHT / 2;
      void rf.setCenter(cx, cy, { zoom, duration });
    },
    [rf, positions, shownArea],
  );
  useEffect(() => {
    if (!sel) return;
    const nodeId = sel.kind === 'operation' ? sel.id : null;
    const edgeKey = sel.kind === 'edge' ? edgeId(...edgeEnds(sel.id)) : null;
    setNodes((ns) => ns.map((n) => (!!n.selected === (n.id === nodeId) ? n : { ...n, selected: n.id === nodeId })));
    setEdges((es) => es.map((e) => (!!e.selected === (e.id === edgeKey) ? e : { ...e, selected: e.id === edgeKey })));
    if (clicked.current === sel.id) return;
    const ends = sel.kind === 'edge' ? edgeEnds(sel.id) : nodeId ? [nodeId] : [];
    bringIntoView(ends, Math.max(rf.getZoom(), 0.8));
  }, [sel, rf, bringIntoView]);

  // The selection through a ref and the (stable) setter: this handler must not change on
  // every render of a large graph.
  const selectionNow = useRef(s.selection);
  selectionNow.current = s.selection;
  const selectInForm = s.select;
  const onNodesChange = useCallback(
    (changes: NodeChange<GraphNode>[]) => {
      for (const c of changes) {
        if (c.type === 'position' && c.position && !c.dragging) positions.set(c.id, c.position);
      }
      // Removal goes through the server (see onKeyDown), never straight into the view.
      setNodes((ns) => applyNodeChanges(changes.filter((c) => c.type !== 'remove'), ns));
      // An operation selected from the keyboard (Tab to it, Enter) opens in the form, as a
      // click does: before, the keyboard could select it for deletion but not edit it.
      const picked = changes.filter((c) => c.type === 'select' && c.selected).map((c) => (c as { id: string }).id);
      if (picked.length === 1 && picked[0] !== START_ID && picked[0] !== GOAL_ID) {
        const id = picked[0];
        const cur = selectionNow.current;
        // Chosen in the graph, so in view already: no need to bring it there.
        clicked.current = id;
        if (cur?.kind !== 'operation' || cur.id !== id) selectInForm({ kind: 'operation', id });
      }
    },
    [positions, selectInForm],
  );
  const onNodeDragStop = useCallback(
    (_: unknown, node: GraphNode, dragged: GraphNode[]) => {
      for (const n of [node, ...dragged]) positions.set(n.id, n.position);
      setLayoutTick((t) => t + 1);
    },
    [positions],
  );
  const onEdgesChange = useCallback((changes: EdgeChange<GraphEdge>[]) => {
    setEdges((es) => applyEdgeChanges(changes.filter((c) => c.type !== 'remove'), es));
  }, []);

  const edit = s.edit;
  const onConnect = useCallback(
    (c: Connection) => {
      if (!c.source || !c.target || c.source === START_ID || c.target === GOAL_ID) return;
      void edit([{ kind: 'add_edge', from: c.source, to: c.target }]);
    },
    [edit],
  );
  const isValidConnection = useCallback(
    (c: Connection | GraphEdge) =>
      c.source !== c.target &&
      c.source !== START_ID &&
      c.target !== GOAL_ID &&
      c.source !== GOAL_ID &&
      c.target !== START_ID &&
      !model?.edges.some((e) => e.from === c.source && e.to === c.target),
    [model],
  );

  const deleteSelected = useCallback(() => {
    const ops = nodes.filter((n) => n.selected && n.type === 'op').map((n) => n.id);
    const gone = new Set(ops);
    const edits: Edit[] = ops.map((id) => ({ kind: 'remove_operation', id }));
    for (const e of edges) {
      if (!e.selected || !e.data || e.data.implicit) continue;
      if (gone.has(e.data.from) || gone.has(e.data.to)) continue;
      edits.push({ kind: 'remove_edge', from: e.data.from, to: e.data.to });
    }
    if (edits.length === 0) return;
    // The focused box or edge is about to go, and the focus with it to the page's body: 18
    // Tabs from the graph. Kept on the graph instead, Tab goes on with its first box.
    if (document.activeElement?.closest('.react-flow__node, .react-flow__edge')) frame.current?.focus({ preventScroll: true });
    s.select(null);
    void edit(edits);
  }, [nodes, edges, edit, s]);

  const onKeyDown = (e: KeyboardEvent<HTMLDivElement>) => {
    if ((e.key === 'Delete' || e.key === 'Backspace') && !inField(e.target)) {
      e.preventDefault();
      deleteSelected();
    }
    if (e.key === 'Tab' && !e.altKey && !e.ctrlKey && !e.metaKey) onTab(e);
  };
  // Tab takes the boxes, in the model's order, before the edges (see tabSequence); leaving
  // the graph, before its first stop or after its last, is left to the browser.
  const onTab = (e: KeyboardEvent<HTMLDivElement>) => {
    const stops = tabStops(e.currentTarget);
    const active = document.activeElement as Stop | null;
    const current = active && stops.includes(active) ? active : null;
    if (model && ops > VISIBLE_ONLY_ABOVE) return onLargeTab(e, stops, current, model.operations.map((o) => o.id));
    const to = tabTarget(tabSequence(stops, stopKind), current, stopKind, e.shiftKey);
    if (!to) return;
    e.preventDefault();
    focusStop(to);
  };
  const focusStop = (to: Stop) => {
    // React Flow pans to a box that gets the focus out of view, but not to an edge.
    to.focus({ preventScroll: true });
    const edge = stopKind(to) === 'edge' ? edges.find((g) => g.id === to.dataset.id) : undefined;
    if (edge) bringIntoView([edge.source, edge.target], rf.getZoom());
  };

  // Only the boxes in view are drawn: Tab to an operation out of view brings it into view and
  // focuses its box once drawn. Meanwhile the graph itself holds the focus (the box left may
  // be gone from the page), and `awaited` is where the focus stands for a Tab pressed then.
  const awaited = useRef<{ op: string; frame: number } | null>(null);
  const onLargeTab = (e: KeyboardEvent<HTMLDivElement>, stops: Stop[], current: Stop | null, opIds: string[]) => {
    const graph = e.currentTarget;
    const waiting = awaited.current && document.activeElement === graph ? { op: awaited.current.op } : null;
    const seq = virtualSequence(stops, stopKind, (el) => el.dataset.id, afterBoxes, opIds);
    const to = virtualTarget(seq, current ? { stop: current } : waiting, stopKind, e.shiftKey);
    if (!to) return;
    e.preventDefault();
    if (awaited.current) window.cancelAnimationFrame(awaited.current.frame);
    awaited.current = null;
    // At once, not animated: a box out of view is drawn only when the view has reached it.
    const centre = { duration: 0, always: true };
    if (to.stop) {
      focusStop(to.stop);
      // React Flow draws a box the view cuts, and does not pan to it when it gets the focus.
      if (to.op !== undefined && !wholly(to.stop.getBoundingClientRect(), graph.querySelector('.graph-canvas')))
        bringIntoView([to.op], rf.getZoom(), centre);
      return;
    }
    const op = to.op;
    graph.focus({ preventScroll: true });
    bringIntoView([op], rf.getZoom(), centre);
    const wait = (left: number) => {
      const box = graph.querySelector<HTMLElement>(`.react-flow__node[data-id="${CSS.escape(op)}"]`);
      // Focus that went elsewhere meanwhile (a click) stays there.
      if (box && document.activeElement === graph) box.focus({ preventScroll: true });
      if (box || document.activeElement !== graph) awaited.current = null;
      // Given up on its box (an operation with no place to centre on): the next Tab goes
      // on from it, not from the first operation.
      else if (left === 0) awaited.current = { op, frame: 0 };
      else awaited.current = { op, frame: window.requestAnimationFrame(() => wait(left - 1)) };
    };
    awaited.current = { op, frame: window.requestAnimationFrame(() => wait(DRAWN_WITHIN_FRAMES)) };
  };

  // React Flow's attribution stays in view, but as a link in the graph it was a Tab stop
  // between the graph and the inspector, where a keyboard user has nothing to do.
  useEffect(() => {
    wrapper.current?.querySelector('.react-flow__attribution a')?.setAttribute('tabindex', '-1');
  }, []);

  const select = s.select;
  const current = s.selection;
  const onNodeClick = useCallback(
    (_: unknown, n: GraphNode) => {
      if (n.type !== 'op') return;
      clicked.current = n.id;
      if (current?.kind !== 'operation' || current.id !== n.id) select({ kind: 'operation', id: n.id });
    },
    [select, current],
  );
  const onEdgeClick = useCallback(
    (_: unknown, e: GraphEdge) => {
      if (!e.data || e.data.implicit) return;
      clicked.current = edgeTargetId(e.data.from, e.data.to);
      select({ kind: 'edge', id: clicked.current });
    },
    [select],
  );
  const onPaneClick = useCallback(() => select(null), [select]);
  const ops = model?.operations.length ?? 0;
  const anySelected = nodes.some((n) => n.selected && n.type === 'op') || edges.some((e) => e.selected && !e.data?.implicit);

  return (
    <div className="graph-wrap" ref={frame} onKeyDown={onKeyDown} tabIndex={-1} data-testid="graph">
      <div className="graph-toolbar">
        <button data-testid="auto-layout" onClick={() => void runLayout(true)} disabled={layingOut}>
          {layingOut ? 'Laying out…' : '⇄ Auto layout'}
        </button>
        <button data-testid="fit-view" onClick={fit}>
          ⤢ Fit
        </button>
        <button data-testid="delete-selection" onClick={deleteSelected} disabled={!anySelected}>
          ✕ Delete
        </button>
        <label className="toggle">
          <input
            type="checkbox"
            data-testid="toggle-conditions"
            checked={showConditions}
            onChange={(e) => setShowConditions(e.target.checked)}
          />
          conditions
        </label>
      </div>
      <div className="graph-canvas" ref={wrapper}>
        <ReactFlow<GraphNode, GraphEdge>
          nodes={nodes}
          edges={edges}
          nodeTypes={nodeTypes}
          edgeTypes={edgeTypes}
          defaultEdgeOptions={defaultEdgeOptions}
          onNodesChange={onNodesChange}
          onEdgesChange={onEdgesChange}
          onNodeDragStop={onNodeDragStop}
          onConnect={onConnect}
          isValidConnection={isValidConnection}
          onNodeClick={onNodeClick}
          onEdgeClick={onEdgeClick}
          onPaneClick={onPaneClick}
          deleteKeyCode={null}
          minZoom={0.05}
          maxZoom={2}
          onlyRenderVisibleElements={ops > VISIBLE_ONLY_ABOVE}
          connectionRadius={30}
          zoomOnDoubleClick={false}
        >
          <Background gap={24} />
          {/* Its own fit button would fit a long chain down to unreadable boxes. */}
          <Controls showInteractive={false} showFitView={false}>
            <ControlButton onClick={fit} className="react-flow__controls-fitview" title="Fit view" aria-label="Fit view">
              <FitIcon />
            </ControlButton>
          </Controls>
          {ops > MINIMAP_FROM && ops <= MINIMAP_UP_TO && <MiniMap pannable zoomable className="minimap" />}
        </ReactFlow>
      </div>
    </div>
  );
}

/** Four corners of a frame, like React Flow's own fit button. */
function FitIcon() {
  return (
    <svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 32 30">
      <path d="M0 0h10v4H4v6H0zM22 0h10v10h-4V4h-6zM28 20h4v10H22v-4h6zM0 20h4v6h6v4H0z" />
    </svg>
  );
}

export function EditorView() {
  const s = useStudio();
  const graphApi = useRef<GraphApi | null>(null);
  const onApi = useCallback((api: GraphApi) => {
    graphApi.current = api;
  }, []);
  if (!s.doc) return null;
  return (
    <ReactFlowProvider>
      <div className="editor" data-testid="editor">
        <Palette graph={graphApi} />
        <GraphCanvas onApi={onApi} />
        <Inspector />
      </div>
    </ReactFlowProvider>
  );
}
