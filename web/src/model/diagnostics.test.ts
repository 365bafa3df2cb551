//! Tests of attaching diagnostics to model elements and fields.
import { describe, expect, it } from 'vitest';
import type { DiagnosticView } from '../api/types';
import {
  diagnosticsOf,
  diagnosticsOfField,
  indexDiagnostics,
  problemPlace,
  summary,
  targetFromPath,
  reachWarnings,
  studioHelp,
  targetOf,
  worst,
} from './diagnostics';

function diag(over: Partial<DiagnosticView>): DiagnosticView {
  return {
    severity: 'error',
    code: 'E105',
    message: 'unknown position',
    help: null,
    line: 1,
    column: 1,
    path: '',
    target: null,
    related: [],
    ...over,
  };
}

describe('targets of diagnostics', () => {
  it('prefers the target the server resolved', () => {
    const d = diag({
      path: "/task/operations/operation[@id='lid-1']/@from",
      target: { kind: 'operation', id: 'other', field: 'to' },
    });
    expect(targetOf(d)).toEqual({ kind: 'operation', id: 'other', field: 'to' });
  });

  it('reads an operation attribute from the path', () => {
    expect(targetFromPath("/task/operations/operation[@id='lid-1']/@from")).toEqual({
      kind: 'operation',
      id: 'lid-1',
      field: 'from',
    });
  });

  it('attributes nested elements to the enclosing element with an id', () => {
    expect(targetFromPath("/task/operations/operation[@id='op-2']/pre/empty")).toEqual({
      kind: 'operation',
      id: 'op-2',
      field: null,
    });
  });

  it('reads positions, object types, objects and edges', () => {
    expect(targetFromPath("/task/workcell/position[@id='p-1']/@x")?.kind).toBe('position');
    expect(targetFromPath("/task/object-types/object-type[@id='lid']")).toEqual({
      kind: 'object_type',
      id: 'lid',
      field: null,
    });
    expect(targetFromPath("/task/objects/object[@id='b']/@type")).toEqual({
      kind: 'object',
      id: 'b',
      field: 'type',
    });
    expect(targetFromPath("/task/precedence/edge[@from='a'][@to='b']")).toEqual({
      kind: 'edge',
      id: 'a->b',
      field: null,
    });
  });

  it('makes task-level paths a task target and nonsense none', () => {
    expect(targetFromPath('/task/@format')).toEqual({ kind: 'task', id: '', field: 'format' });
    expect(targetFromPath('')).toBeNull();
    expect(targetFromPath('/other')).toBeNull();
  });
});

describe('the diagnostic index', () => {
  const list = [
    diag({ code: 'E105', target: { kind: 'operation', id: 'lid-1', field: 'from' } }),
    diag({ code: 'E203', target: { kind: 'operation', id: 'lid-1', field: null } }),
    diag({ code: 'W301', severity: 'warning', target: { kind: 'position', id: 'far', field: null } }),
    diag({ code: 'E001', path: '' }),
    diag({ code: 'E008', path: '/task/@format' }),
  ];
  const index = indexDiagnostics(list);

  it('files each diagnostic under its element and field', () => {
    expect(diagnosticsOf(index, 'operation', 'lid-1').map((d) => d.code)).toEqual(['E105', 'E203']);
    expect(diagnosticsOfField(index, 'operation', 'lid-1', 'from').map((d) => d.code)).toEqual(['E105']);
    expect(diagnosticsOfField(index, 'operation', 'lid-1', 'to')).toEqual([]);
    expect(diagnosticsOf(index, 'position', 'far').map((d) => d.code)).toEqual(['W301']);
    expect(diagnosticsOf(index, 'operation', 'nope')).toEqual([]);
  });

  it('keeps untargeted and task diagnostics as general ones', () => {
    expect(index.general.map((d) => d.code)).toEqual(['E001', 'E008']);
  });

  it('summarises severities', () => {
    expect(worst(diagnosticsOf(index, 'position', 'far'))).toBe('warning');
    expect(worst(diagnosticsOf(index, 'operation', 'lid-1'))).toBe('error');
    expect(worst([])).toBeNull();
    expect(summary(list)).toBe('4 errors, 1 warning');
    expect(summary([])).toBe('no problems');
    expect(summary(list.slice(2, 3))).toBe('1 warning');
  });
});

describe('studioHelp', () => {
  const missing = diag({
    code: 'E107',
    message: 'operation `place-1` (pick-and-place) needs the parameter `object`: the object to move',
    help: 'add object="..." to the operation',
    target: { kind: 'operation', id: 'place-1', field: 'object' },
  });
  it("points at the form's drop-down instead of the XML for a missing parameter", () => {
    expect(studioHelp(missing, true)).toBe('choose the object above');
    expect(studioHelp(missing)).toBe("choose the object in the operation's form");
  });
  it('names a position parameter as the form labels it', () => {
    const at = { ...missing, target: { kind: 'operation' as const, id: 'stamp-1', field: 'at' } };
    expect(studioHelp(at, true)).toBe('choose the position for “at” above');
    expect(studioHelp(at)).toBe("choose the position for “at” in the operation's form");
  });
  it("keeps the checker's help otherwise", () => {
    expect(studioHelp(diag({ help: 'pick it at `plate-in-1`' }))).toBe('pick it at `plate-in-1`');
    expect(studioHelp({ ...missing, target: null, path: '' })).toBe('add object="..." to the operation');
  });
});

describe('reachWarnings', () => {
  it("says a position's out-of-reach warning of the operations that use it", () => {
    const far = diag({ code: 'W301', severity: 'warning', message: 'position `far` is out of reach', target: { kind: 'position', id: 'far', field: null } });
    const index = indexDiagnostics([far, diag({ target: { kind: 'position', id: 'far', field: null } })]);
    const op = { params: [['object', 'box'], ['from', 'far'], ['to', 'far']] as [string, string][] };
    expect(reachWarnings(index, op).map((d) => [d.code, d.message])).toEqual([['W301', 'uses `far`: position `far` is out of reach']]);
    expect(reachWarnings(index, { params: [['from', 'near']] })).toEqual([]);
  });
});

describe('problemPlace', () => {
  it('names the element a message does not name', () => {
    const gone = diag({ message: 'there is no position `pos-3`', target: { kind: 'operation', id: 'stamp-1', field: 'at' } });
    expect(problemPlace(gone)).toBe('stamp-1');
  });
  it('adds nothing when the message names it, or for the task', () => {
    expect(problemPlace(diag({ message: 'operation `stamp-1` needs `at`', target: { kind: 'operation', id: 'stamp-1', field: 'at' } }))).toBe(null);
    expect(problemPlace(diag({ message: 'no operations', target: { kind: 'task', id: '', field: null } }))).toBe(null);
    expect(problemPlace(diag({ message: 'x', target: null, path: '' }))).toBe(null);
  });
});
