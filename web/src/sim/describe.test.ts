//! Durations in words for the run's metrics.
import { describe, expect, it } from 'vitest';
import { seconds } from './describe';

describe('seconds', () => {
  it('gives a short run in seconds only', () => {
    expect(seconds(16.14)).toBe('16.1 s');
    expect(seconds(3599.9)).toBe('3599.9 s');
  });
  it('adds hours and minutes, or days and hours, to a long one', () => {
    expect(seconds(3600)).toBe('3600.0 s (1 h 0 min)');
    expect(seconds(5000)).toBe('5000.0 s (1 h 23 min)');
    expect(seconds(295_215.7)).toBe('295215.7 s (3 d 10 h)');
  });
  it('leaves a value that is not a number as it is', () => {
    expect(seconds(Number.NaN)).toBe('NaN s');
  });
});
