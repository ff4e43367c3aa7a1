import { isDecimal, parseDec } from '../core/decimal.ts';
import { z } from './zod.ts';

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
      return String(value);
    }
    const text = value.trim();
    if (!isDecimal(text)) {
      ctx.addIssue({ code: 'custom', message: `expected a decimal number, got "${value.slice(0, 40)}"` });
      return z.NEVER;
    }
    return text;
  });

/** A decimal that must be strictly positive (a view height, say). */
export const positiveDecimalSchema = decimalSchema.refine((text) => parseDec(text).m > 0n, {
  message: 'expected a positive decimal number',
});

export const complexDecimalSchema = z.tuple([decimalSchema, decimalSchema], {
  error: 'expected a pair [re, im] of decimal numbers',
});
