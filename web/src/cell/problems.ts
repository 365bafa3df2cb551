//! The model's problems that concern what the workcell draws, each tied to the position or
//! object it can be shown on.
import type { DiagnosticView, ModelView, Severity } from '../api/types';
import type { Selection } from '../studio';
import { targetOf } from '../model/diagnostics';

/** One problem as the workcell shows it. */
export interface CellProblem {
  diagnostic: DiagnosticView;
  /** The position it is drawn on, if it can be tied to one. */
  position: string | null;
  /** The object it is drawn on, if it can be tied to one. */
  object: string | null;
  /** What clicking it selects: the drawn element it is tied to, else what it is about. */
  select: Selection | null;
}

export interface CellProblems {
  list: CellProblem[];
  /** Problems of what the workcell does not draw (edges, timing, the task): the editor's. */
  others: number;
  positionSeverity: Map<string, Severity>;
  objectSeverity: Map<string, Severity>;
  robotSeverity: Map<string, Severity>;
  /** The messages drawn on each element (`position:<id>`, `object:<id>`), one a line: its tooltip. */
  titles: Map<string, string>;
}

function raise(m: Map<string, Severity>, id: string, s: Severity) {
  if (m.get(id) !== 'error') m.set(id, s);
}

/**
 * The diagnostics about positions, objects, object types and the robot, and those of an
 * operation whose faulty parameter names a position or an object: moving a position out of
 * reach, or an object away from where an operation picks it, shows up here, in the view
 * where it was done, and not only in the task editor.
 */
export function cellProblems(model: ModelView, diagnostics: readonly DiagnosticView[]): CellProblems {
  const positions = new Set(model.positions.map((p) => p.id));
  const objects = new Set(model.objects.map((o) => o.id));
  const robots = new Set(model.robots.map((r) => r.id));
  const ops = new Map(model.operations.map((o) => [o.id, new Map(o.params)] as const));
  const out: CellProblems = {
    list: [],
    others: 0,
    positionSeverity: new Map(),
    objectSeverity: new Map(),
    robotSeverity: new Map(),
    titles: new Map(),
  };
  const title = (key: string, d: DiagnosticView) => {
    const line = `${d.code} ${d.message}`;
    const had = out.titles.get(key);
    out.titles.set(key, had ? `${had}\n${line}` : line);
  };
  for (const d of diagnostics) {
    const t = targetOf(d);
    let position: string | null = null;
    let object: string | null = null;
    let drawn = false;
    if (t?.kind === 'position' && positions.has(t.id)) position = t.id;
    else if (t?.kind === 'object' && objects.has(t.id)) object = t.id;
    else if (t?.kind === 'robot' && robots.has(t.id)) {
      drawn = true;
      raise(out.robotSeverity, t.id, d.severity);
    } else if (t?.kind === 'object_type') drawn = true;
    else if (t?.kind === 'operation' && t.field) {
      // The parameter at fault names what is drawn: `from`, `to`, `at` a position, `object` an object.
      const value = ops.get(t.id)?.get(t.field);
      if (value !== undefined && positions.has(value)) position = value;
      else if (value !== undefined && objects.has(value)) object = value;
    }
    if (!drawn && !position && !object) {
      out.others++;
      continue;
    }
    if (position) {
      raise(out.positionSeverity, position, d.severity);
      title(`position:${position}`, d);
    }
    if (object) {
      raise(out.objectSeverity, object, d.severity);
      title(`object:${object}`, d);
    }
    const select: Selection | null = position
      ? { kind: 'position', id: position }
      : object
        ? { kind: 'object', id: object }
        : t && t.kind !== 'task'
          ? { kind: t.kind, id: t.id, field: t.field }
          : null;
    out.list.push({ diagnostic: d, position, object, select });
  }
  return out;
}
