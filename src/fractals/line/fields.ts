import { z } from '../../schema/zod.ts';
import { int } from '../../schema/fields.ts';

/**
 * Recursion depth of a line fractal. Drawing also stops where pieces shrink below about half a pixel, so the
 * largest value behaves as unbounded depth (3^64 is far beyond any zoom a double can show).
 */
export const MAX_DEPTH = 64;
export const depthField = (fallback: number) => int(0, MAX_DEPTH).default(fallback);

/** Which of the `denominator` equal parts a Cantor-like construction keeps (the paper's variants). */
export const cantorRule = {
  denominator: int(2, 16).default(3),
  keep: z.array(int(0, 15), { error: 'expected a list of part indices' }).default([0, 2]),
};

/** Message-bearing check that `keep` fits `denominator`, for `.superRefine` on a Cantor-like schema. */
export function checkKeep(
  value: { denominator: number; keep: readonly number[] },
  ctx: z.RefinementCtx,
): void {
  const { denominator, keep } = value;
  if (keep.length === 0)
    ctx.addIssue({ code: 'custom', path: ['keep'], message: 'expected at least one part to keep' });
  if (keep.length >= denominator && new Set(keep).size >= denominator) {
    ctx.addIssue({ code: 'custom', path: ['keep'], message: 'expected to remove at least one part' });
  }
  keep.forEach((k, i) => {
    if (k >= denominator) {
      ctx.addIssue({
        code: 'custom',
        path: ['keep', i],
        message: `expected an index below the denominator ${denominator}`,
      });
    } else if (keep.indexOf(k) !== i) {
      ctx.addIssue({ code: 'custom', path: ['keep', i], message: `part ${k} is listed twice` });
    }
  });
}

/** Sorted kept indices (the drawing order along the line). */
export function keptParts(keep: readonly number[]): number[] {
  return [...keep].sort((a, b) => a - b);
}
