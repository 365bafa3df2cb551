//! Attaching each diagnostic to the model element (and attribute) it concerns.
import type { DiagnosticView, Severity, Target, TargetKind } from '../api/types';
import { edgeTargetId } from './ids';

/** The element kinds of a `path` (`/task/workcell/position[@id='p']/@x`) and their target kinds. */
const PATH_KINDS: Record<string, TargetKind> = {
  robot: 'robot',
  position: 'position',
  'object-type': 'object_type',
  object: 'object',
  operation: 'operation',
};

/**
 * The target of a diagnostic: the server's `target`, else what its XPath-like `path` names.
 * The fallback matters for diagnostics the server could not resolve, which still carry a path.
 */
export function targetOf(d: DiagnosticView): Target | null {
  if (d.target) return d.target;
  return targetFromPath(d.path);
}

export function targetFromPath(path: string): Target | null {
  if (!path) return null;
  // The deepest element step with an id wins: an operation's <pre> still belongs to the operation.
  const steps = path.split('/').filter((s) => s.length > 0);
  let found: Target | null = null;
  let field: string | null = null;
  for (const step of steps) {
    if (step.startsWith('@')) {
      field = step.slice(1);
      continue;
    }
    const m = /^([a-z-]+)\[@id='((?:[^']|'')*)'\]$/.exec(step);
    if (m && PATH_KINDS[m[1]]) {
      found = { kind: PATH_KINDS[m[1]], id: m[2], field: null };
      field = null;
      continue;
    }
    const e = /^edge\[@from='((?:[^']|'')*)'\]\[@to='((?:[^']|'')*)'\]$/.exec(step);
    if (e) {
      found = { kind: 'edge', id: edgeTargetId(e[1], e[2]), field: null };
      field = null;
    }
  }
  if (found && field) found = { ...found, field };
  if (!found && steps[0] === 'task') return { kind: 'task', id: '', field: field };
  return found;
}

export function elementKey(kind: TargetKind, id: string): string {
  return `${kind}:${id}`;
}

export function fieldKey(kind: TargetKind, id: string, field: string): string {
  return `${kind}:${id}:${field}`;
}

/** Diagnostics looked up by element and by element attribute. */
export interface DiagnosticIndex {
  readonly all: readonly DiagnosticView[];
  readonly byElement: ReadonlyMap<string, DiagnosticView[]>;
  readonly byField: ReadonlyMap<string, DiagnosticView[]>;
  /** Diagnostics of the whole task, or of nothing the studio draws. */
  readonly general: readonly DiagnosticView[];
}

const EMPTY: DiagnosticView[] = [];

export function indexDiagnostics(diagnostics: readonly DiagnosticView[]): DiagnosticIndex {
  const byElement = new Map<string, DiagnosticView[]>();
  const byField = new Map<string, DiagnosticView[]>();
  const general: DiagnosticView[] = [];
  const add = (m: Map<string, DiagnosticView[]>, k: string, d: DiagnosticView) => {
    const list = m.get(k);
    if (list) list.push(d);
    else m.set(k, [d]);
  };
  for (const d of diagnostics) {
    const t = targetOf(d);
    if (!t || t.kind === 'task') {
      general.push(d);
      continue;
    }
    add(byElement, elementKey(t.kind, t.id), d);
    if (t.field) add(byField, fieldKey(t.kind, t.id, t.field), d);
  }
  return { all: diagnostics, byElement, byField, general };
}

export function diagnosticsOf(index: DiagnosticIndex, kind: TargetKind, id: string): DiagnosticView[] {
  return index.byElement.get(elementKey(kind, id)) ?? EMPTY;
}

export function diagnosticsOfField(
  index: DiagnosticIndex,
  kind: TargetKind,
  id: string,
  field: string,
): DiagnosticView[] {
  return index.byField.get(fieldKey(kind, id, field)) ?? EMPTY;
}

/** The more serious severity in a list, or null for an empty list. */
export function worst(list: readonly DiagnosticView[]): Severity | null {
  let w: Severity | null = null;
  for (const d of list) {
    if (d.severity === 'error') return 'error';
    w = 'warning';
  }
  return w;
}

/** A one-line summary such as "2 errors, 1 warning". */
export function summary(list: readonly DiagnosticView[]): string {
  const errors = list.filter((d) => d.severity === 'error').length;
  const warnings = list.length - errors;
  const part = (n: number, word: string) => `${n} ${word}${n === 1 ? '' : 's'}`;
  if (errors === 0 && warnings === 0) return 'no problems';
  if (warnings === 0) return part(errors, 'error');
  if (errors === 0) return part(warnings, 'warning');
  return `${part(errors, 'error')}, ${part(warnings, 'warning')}`;
}

/**
 * A problem's help as the studio shows it. The checker's help is written for the XML file
 * (E107: "add object=\"...\" to the operation"), where the studio has a drop-down: told to
 * edit XML, a domain expert is lost. `atField`: shown under the field it is about.
 */
export function studioHelp(d: DiagnosticView, atField = false): string | null {
  const field = targetOf(d)?.field;
  if (d.code === 'E107' && field) {
    // The form labels a parameter by its name ("at", "to"): "choose the at above" read as a typo.
    const what = field === 'object' ? 'the object' : `the position for “${field}”`;
    return atField ? `choose ${what} above` : `choose ${what} in the operation's form`;
  }
  return d.help;
}

/**
 * The element a problem in the Problems list is about, when its message does not name it:
 * two "there is no position `pos-3`" lines, one for each operation, could not be told apart.
 */
export function problemPlace(d: DiagnosticView): string | null {
  const t = targetOf(d);
  if (!t || t.kind === 'task' || !t.id) return null;
  return d.message.includes(`\`${t.id}\``) ? null : t.id;
}

/**
 * The out-of-reach warnings (W301) of the positions an operation uses, said of the
 * operation: the checker puts them on the position only, and the operation that the robot
 * cannot do then looked fine in the task editor.
 */
export function reachWarnings(index: DiagnosticIndex, op: { params: readonly (readonly [string, string])[] }): DiagnosticView[] {
  const out: DiagnosticView[] = [];
  const seen = new Set<string>();
  for (const [, v] of op.params) {
    if (seen.has(v)) continue;
    seen.add(v);
    for (const d of diagnosticsOf(index, 'position', v)) {
      if (d.code === 'W301') out.push({ ...d, message: `uses \`${v}\`: ${d.message}` });
    }
  }
  return out;
}

/** Whether a diagnostic stands on an operation's lines: how operations that share an id (E101) are told apart. */
export function onLinesOf(d: DiagnosticView, op: { line: number; end_line: number }): boolean {
  return d.line >= op.line && d.line <= op.end_line;
}
