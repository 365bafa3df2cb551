//! Replay speeds for short and long runs.
import { describe, expect, it } from 'vitest';
import { firstSpeed, speedLabel, speedsFor } from './speeds';

describe('speedsFor', () => {
  it('offers the usual speeds for a run of seconds', () => {
    expect(speedsFor(16.1)).toEqual([0.5, 1, 2, 5, 10, 20]);
    expect(speedsFor(400)).toEqual([0.5, 1, 2, 5, 10, 20]);
  });
  it('goes on in 1-2-5 steps until the whole run takes at most 20 s', () => {
    expect(speedsFor(401)).toEqual([0.5, 1, 2, 5, 10, 20, 50]);
    const long = speedsFor(295_215.7);
    expect(long.slice(5)).toEqual([20, 50, 100, 200, 500, 1000, 2000, 5000, 10_000, 20_000]);
    expect(295_215.7 / long[long.length - 1]!).toBeLessThanOrEqual(20);
    expect(295_215.7 / long[long.length - 2]!).toBeGreaterThan(20);
  });
  it('stays finite for a run without an end', () => {
    expect(speedsFor(Number.POSITIVE_INFINITY)).toEqual([0.5, 1, 2, 5, 10, 20]);
    expect(speedsFor(Number.NaN)).toEqual([0.5, 1, 2, 5, 10, 20]);
  });
});

describe('firstSpeed', () => {
  it('is 2× for a short run and shows a long one in a minute', () => {
    expect(firstSpeed(speedsFor(16.1), 16.1)).toBe(2);
    expect(firstSpeed(speedsFor(295_215.7), 295_215.7)).toBe(5000);
    expect(firstSpeed(speedsFor(1000), 1000)).toBe(20);
  });
});

describe('speedLabel', () => {
  it('groups the digits of a large speed', () => {
    expect(speedLabel(0.5)).toBe('0.5×');
    expect(speedLabel(5000)).toBe('5,000×');
  });
});
