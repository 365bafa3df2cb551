//! Tests of the undo/redo stack.
import { describe, expect, it } from 'vitest';
import { canRedo, canUndo, push, redo, replace, start, undo } from './history';

describe('history', () => {
  it('undoes and redoes edits in order', () => {
    let h = start('a');
    h = push(h, 'b');
    h = push(h, 'c');
    expect(h.present).toBe('c');
    h = undo(h);
    expect(h.present).toBe('b');
    h = undo(h);
    expect(h.present).toBe('a');
    expect(canUndo(h)).toBe(false);
    h = redo(h);
    h = redo(h);
    expect(h.present).toBe('c');
    expect(canRedo(h)).toBe(false);
  });

  it('drops the redo branch on a new edit', () => {
    let h = push(push(start(1), 2), 3);
    h = undo(undo(h));
    h = push(h, 4);
    expect(h.present).toBe(4);
    expect(canRedo(h)).toBe(false);
    expect(undo(h).present).toBe(1);
  });

  it('is a no-op to undo or redo past the ends', () => {
    const h = start('x');
    expect(undo(h)).toBe(h);
    expect(redo(h)).toBe(h);
  });

  it('keeps at most the limit of past states', () => {
    let h = start(0);
    for (let i = 1; i <= 10; i++) h = push(h, i, 3);
    expect(h.past).toEqual([7, 8, 9]);
    h = undo(undo(undo(h)));
    expect(h.present).toBe(7);
    expect(canUndo(h)).toBe(false);
  });

  it('replaces the present without an undo step', () => {
    let h = push(start('a'), 'b');
    h = replace(h, 'b2');
    expect(h.present).toBe('b2');
    expect(undo(h).present).toBe('a');
  });
});
