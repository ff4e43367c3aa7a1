import { isDecimal } from '../core/decimal.ts';
import { z } from './zod.ts';
import {
  DECIMAL_RANGE,
  MAX_DECIMAL_DIGITS,
  MAX_DECIMAL_EXPONENT,
  MAX_DECIMAL_LENGTH,
  MIN_DECIMAL_EXPONENT,
  MIN_DIGIT_EXPONENT,
} from './limits.ts';

/**
 * Deep views need more digits than a double holds, so coordinates travel as decimal strings and are only
 * rounded where a renderer consumes them. Numbers are accepted and converted with their shortest exact form.
 */
export const decimalSchema = z
  .union([z.string(), z.number()], { error: 'expected a decimal number or string' })
  .transform((value, ctx) => {
    if (typeof value === 'number') {
      if (!Number.isFinite(value)) {
        ctx.addIssue({ code: 'custom', message: 'expected a finite decimal number' });
        return z.NEVER;
      }
      const text = String(value);
      const problem = outOfRange(text);
      if (problem) {
        ctx.addIssue({ code: 'custom', message: `${problem}; supported: ${DECIMAL_RANGE}` });
        return z.NEVER;
      }
      return text;
    }
    // Before any parsing, so a megabyte of digits costs nothing.
    if (value.length > MAX_DECIMAL_LENGTH) {
      ctx.addIssue({
        code: 'custom',
        message: `expected at most ${MAX_DECIMAL_DIGITS} digits, got a text of ${value.length} characters`,
      });
      return z.NEVER;
    }
    const text = value.trim();
    if (!isDecimal(text)) {
      ctx.addIssue({ code: 'custom', message: `expected a decimal number, got "${value.slice(0, 40)}"` });
      return z.NEVER;
    }
    const problem = outOfRange(text);
    if (problem) {
      ctx.addIssue({ code: 'custom', message: `${problem}; supported: ${DECIMAL_RANGE}` });
      return z.NEVER;
    }
    return text;
  });

/** The decimal exponent of the leading digit of a well-formed, nonzero decimal. */
function magnitudeOf(text: string): number {
  const [mantissa = '', exponent = '0'] = text.replace(/^[+-]/, '').split(/[eE]/);
  const [whole = '', fraction = ''] = mantissa.split('.');
  const wholeDigits = whole.replace(/^0+/, '').length;
  const leadingZeros = fraction.length - fraction.replace(/^0+/, '').length;
  return Number(exponent) + (wholeDigits > 0 ? wholeDigits - 1 : -leadingZeros - 1);
}

/**
 * Why a well-formed decimal is outside the supported range, or undefined when it is inside. No lower bound
 * on the magnitude: a coordinate between two keyframes may come as close to 0 as it likes, its digits stay
 * as coarse as theirs; view heights have their own lower bound (`positiveDecimalSchema`).
 */
function outOfRange(text: string): string | undefined {
  const [mantissa = '', exponent = '0'] = text.replace(/^[+-]/, '').split(/[eE]/);
  const [whole = '', fraction = ''] = mantissa.split('.');
  const digits = (whole + fraction).replace(/^0+/, '');
  if (digits.length > MAX_DECIMAL_DIGITS)
    return `expected at most ${MAX_DECIMAL_DIGITS} significant digits, got ${digits.length}`;
  if (digits.length === 0) return undefined;
  const magnitude = magnitudeOf(text);
  const shown = `"${text.slice(0, 40)}${text.length > 40 ? '…' : ''}"`;
  if (magnitude >= MAX_DECIMAL_EXPONENT) return `${shown} is too large`;
  const finest = Number(exponent) - fraction.replace(/0+$/, '').length;
  if (finest < MIN_DIGIT_EXPONENT) return `${shown} has digits finer than 1e${MIN_DIGIT_EXPONENT}`;
  return undefined;
}

/** A decimal that must be strictly positive (a view height, say), and no smaller than the deepest view. */
export const positiveDecimalSchema = decimalSchema
  .refine((text) => !/^-/.test(text) && /[1-9]/.test(text.split(/[eE]/)[0]!), {
    message: 'expected a positive decimal number',
    abort: true,
  })
  .refine((text) => magnitudeOf(text) >= MIN_DECIMAL_EXPONENT, {
    error: (issue) =>
      `"${String(issue.input).slice(0, 40)}" is too small; supported: from 1e${MIN_DECIMAL_EXPONENT} to below 1e${MAX_DECIMAL_EXPONENT}`,
  });

export const complexDecimalSchema = z.tuple([decimalSchema, decimalSchema], {
  error: 'expected a pair [re, im] of decimal numbers',
});
