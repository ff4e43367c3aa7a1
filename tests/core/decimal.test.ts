import { describe, expect, it } from 'vitest';
import {
  addDec,
  compareDec,
  decFromNumber,
  decimalLog10,
  decToNumber,
  formatDec,
  formatLog10,
  isDecimal,
  magnitude,
  mulDec,
  parseDec,
  roundDec,
  roundSignificant,
} from '../../src/core/decimal.ts';

const f = (text: string) => formatDec(parseDec(text));

describe('decimal', () => {
  it('parses and formats plain and scientific decimals canonically', () => {
    expect(f('-0.500')).toBe('-0.5');
    expect(f('+12')).toBe('12');
    expect(f('.25')).toBe('0.25');
    expect(f('1.5e3')).toBe('1500');
    expect(f('0')).toBe('0');
    expect(f('-0.0')).toBe('0');
    expect(f('1e-300')).toBe('1e-300');
    expect(f('-1.2345e-20')).toBe('-1.2345e-20');
    expect(() => parseDec('abc')).toThrow(/not a decimal/);
    expect(() => parseDec('.')).toThrow(/not a decimal/);
    expect(() => decFromNumber(NaN)).toThrow(/finite/);
  });

  it('adds a tiny offset to a deep center without losing digits', () => {
    const center = parseDec('-0.74364388703715870475219150611477');
    const offset = mulDec(parseDec('1e-300'), decFromNumber(-0.25));
    const sum = addDec(center, offset);
    const text = formatDec(sum);
    expect(text.startsWith('-0.74364388703715870475219150611477')).toBe(true);
    expect(text.endsWith('25')).toBe(true);
    expect(text.length).toBe('-0.'.length + 302);
    // and back: subtracting the offset restores the center exactly
    expect(compareDec(addDec(sum, mulDec(offset, parseDec('-1'))), center)).toBe(0);
  });

  it('multiplies exactly and rounds half away from zero', () => {
    expect(formatDec(mulDec(parseDec('1.5'), parseDec('-0.2')))).toBe('-0.3');
    expect(formatDec(roundDec(parseDec('0.125'), -2))).toBe('0.13');
    expect(formatDec(roundDec(parseDec('-0.125'), -2))).toBe('-0.13');
    expect(formatDec(roundDec(parseDec('0.1249'), -2))).toBe('0.12');
    expect(formatDec(roundSignificant(parseDec('3.14159e-40'), 3))).toBe('3.14e-40');
    expect(magnitude(parseDec('0.00123'))).toBe(-3);
    expect(decToNumber(parseDec('2.5e-10'))).toBe(2.5e-10);
  });

  it('orders values', () => {
    expect(compareDec(parseDec('1e-300'), parseDec('0'))).toBe(1);
    expect(compareDec(parseDec('-2'), parseDec('-1.999999999999999999999'))).toBe(-1);
    expect(compareDec(parseDec('0.10'), parseDec('0.1'))).toBe(0);
  });

  it('accepts the one decimal notation everywhere: digits, point, exponent, at least one digit', () => {
    for (const text of ['1', '-0.5', '+.25', '3.', ' 1e-300 ', '2E+5']) expect(isDecimal(text)).toBe(true);
    for (const text of ['', '.', '-', 'e5', '1e', '0x10', '1.2.3', 'NaN'])
      expect(isDecimal(text)).toBe(false);
  });

  it('writes plain notation on request, however small or large', () => {
    expect(formatDec(parseDec('5e-13'))).toBe('5e-13');
    expect(formatDec(parseDec('5e-13'), 'plain')).toBe('0.0000000000005');
    expect(formatDec(parseDec('-1.5e9'), 'plain')).toBe('-1500000000');
  });

  it('takes log10 beyond the double range, of |value|, and formats powers of ten back', () => {
    expect(decimalLog10('1e-1000')).toBe(-1000);
    expect(decimalLog10('-2.5e-400')).toBeCloseTo(Math.log10(2.5) - 400, 12);
    expect(decimalLog10('0')).toBe(-Infinity);
    expect(() => decimalLog10('abc')).toThrow(/not a decimal number: "abc"/);
    expect(formatLog10(-300)).toBe('1e-300');
    expect(Number(formatLog10(Math.log10(2.5) + 12))).toBeCloseTo(2.5e12, 0);
  });
});
