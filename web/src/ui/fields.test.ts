//! Tests of the form controls' value handling.
import { describe, expect, it } from 'vitest';
import { decimalPoint } from './fields';

describe('decimal fields', () => {
  it('take a decimal comma for a point, and leave anything else as typed', () => {
    expect(decimalPoint('1,5')).toBe('1.5');
    expect(decimalPoint(' -0,25 ')).toBe(' -0.25 ');
    expect(decimalPoint(',5')).toBe('.5');
    expect(decimalPoint('1.5')).toBe('1.5');
    expect(decimalPoint('1,000,5')).toBe('1,000,5');
    expect(decimalPoint('abc')).toBe('abc');
  });
});
