//! Tests of which problems the workcell shows, and where it draws them.
import { describe, expect, it } from 'vitest';
import type { DiagnosticView } from '../api/types';
import { palletizing } from '../test/fixtures';
import { cellProblems } from './problems';

function diag(path: string, severity: DiagnosticView['severity'] = 'error', code = 'E202'): DiagnosticView {
  return { severity, code, message: code, help: null, line: 1, column: 1, path, target: null, related: [] };
}

describe('problems in the workcell', () => {
  it('ties a position out of reach to the position', () => {
    const p = cellProblems(palletizing, [diag("/task/workcell/position[@id='pallet-4']", 'warning', 'W301')]);
    expect(p.list.map((x) => [x.position, x.object])).toEqual([['pallet-4', null]]);
    expect(p.positionSeverity.get('pallet-4')).toBe('warning');
    expect(p.list[0].select).toEqual({ kind: 'position', id: 'pallet-4' });
    expect(p.others).toBe(0);
  });

  it("ties an operation's problem to the position or object its parameter names", () => {
    // An object moved away from where its operation picks it; one covered by another.
    const p = cellProblems(palletizing, [
      diag("/task/operations/operation[@id='bottle-1']/@from"),
      diag("/task/operations/operation[@id='bottle-2']/@object", 'error', 'E204'),
    ]);
    expect(p.list.map((x) => [x.position, x.object])).toEqual([
      ['bottle-in-1', null],
      [null, 'bottle-2'],
    ]);
    expect(p.positionSeverity.get('bottle-in-1')).toBe('error');
    expect(p.objectSeverity.get('bottle-2')).toBe('error');
    expect(p.list[1].select).toEqual({ kind: 'object', id: 'bottle-2' });
  });

  it('keeps the worst severity of a position', () => {
    const p = cellProblems(palletizing, [
      diag("/task/workcell/position[@id='pallet-1']", 'warning', 'W302'),
      diag("/task/operations/operation[@id='bottle-1']/@to"),
      diag("/task/workcell/position[@id='pallet-1']", 'warning', 'W301'),
    ]);
    expect(p.positionSeverity.get('pallet-1')).toBe('error');
    expect(p.titles.get('position:pallet-1')).toBe('W302 W302\nE202 E202\nW301 W301');
  });

  it('lists the robot and object types without a place, and counts the rest', () => {
    const p = cellProblems(palletizing, [
      diag("/task/workcell/robot[@id='robot-1']/@reach", 'error', 'E006'),
      diag("/task/object-types/object-type[@id='lid']/@color", 'error', 'E007'),
      diag("/task/precedence/edge[@from='bottle-1'][@to='lid-1']", 'warning', 'W206'),
      diag("/task/operations/operation[@id='lid-1']/@robot-duration-s", 'error', 'E006'),
      diag('/task', 'error', 'E005'),
    ]);
    expect(p.list.map((x) => x.diagnostic.code)).toEqual(['E006', 'E007']);
    expect(p.robotSeverity.get('robot-1')).toBe('error');
    expect(p.list.every((x) => x.position === null && x.object === null)).toBe(true);
    expect(p.others).toBe(3);
  });
});
