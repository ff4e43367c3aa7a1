import { z } from './zod.ts';
import {
  DECIMAL_RANGE,
  MAX_DECIMAL_DIGITS,
  MAX_DECIMAL_EXPONENT,
  MAX_DECIMAL_LENGTH,
  MIN_DECIMAL_EXPONENT,
} from './limits.ts';

/**
 * Deep views need more digits than a double holds, so coordinates travel as decimal strings and are only
 * rounded where a renderer consumes them. Numbers are accepted and converted with their shortest exact form.
 */
const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

export function isDecimal(text: string): boolean {
  return DECIMAL.test(text);
}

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

/** Why a well-formed decimal is outside the supported range, or undefined when it is inside. */
function outOfRange(text: string): string | undefined {
  const [mantissa = '', exponent = '0'] = text.replace(/^[+-]/, '').split(/[eE]/);
  const [whole = '', fraction = ''] = mantissa.split('.');
  const digits = (whole + fraction).replace(/^0+/, '');
  if (digits.length > MAX_DECIMAL_DIGITS)
    return `expected at most ${MAX_DECIMAL_DIGITS} significant digits, got ${digits.length}`;
  if (digits.length === 0) return undefined;
  const wholeDigits = whole.replace(/^0+/, '').length;
  const lead = wholeDigits > 0 ? wholeDigits - 1 : -(fraction.length - digits.length) - 1;
  const magnitude = Number(exponent) + lead;
  const shown = `"${text.slice(0, 40)}${text.length > 40 ? '…' : ''}"`;
  if (magnitude >= MAX_DECIMAL_EXPONENT) return `${shown} is too large`;
  if (magnitude < MIN_DECIMAL_EXPONENT) return `${shown} is too small`;
  return undefined;
}

/** A decimal that must be strictly positive (a view height, say). */
export const positiveDecimalSchema = decimalSchema.refine(
  (text) => !/^-/.test(text) && /[1-9]/.test(text.split(/[eE]/)[0]!),
  {
    message: 'expected a positive decimal number',
  },
);

export const complexDecimalSchema = z.tuple([decimalSchema, decimalSchema], {
  error: 'expected a pair [re, im] of decimal numbers',
});
