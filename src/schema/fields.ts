import { HEX_COLOR } from '../core/color.ts';
import { z } from './zod.ts';

/** Field builders with the messages the document contract promises (`expected an integer ≥ 1`). */
export function int(min: number, max?: number) {
  const atLeast = `expected an integer ≥ ${min}`;
  let schema = z.number({ error: atLeast }).int({ error: atLeast }).min(min, { error: atLeast });
  if (max !== undefined) schema = schema.max(max, { error: `expected an integer ≤ ${max}` });
  return schema;
}

export function num(min?: number, max?: number, opts: { exclusiveMin?: boolean } = {}) {
  const parts: string[] = [];
  if (min !== undefined) parts.push(`${opts.exclusiveMin ? '>' : '≥'} ${min}`);
  if (max !== undefined) parts.push(`≤ ${max}`);
  const message = `expected a number${parts.length ? ' ' + parts.join(' and ') : ''}`;
  let schema = z.number({ error: message }).refine(Number.isFinite, { message });
  if (min !== undefined) schema = schema.refine((v) => (opts.exclusiveMin ? v > min : v >= min), { message });
  if (max !== undefined) schema = schema.refine((v) => v <= max, { message });
  // Refinements are opaque to z.toJSONSchema; the range as JSON Schema metadata lets panels build sliders.
  const range: Record<string, number> = {};
  if (min !== undefined) range[opts.exclusiveMin ? 'exclusiveMinimum' : 'minimum'] = min;
  if (max !== undefined) range.maximum = max;
  return schema.meta(range);
}

export const complexNumber = z.tuple([num(), num()], { error: 'expected a pair [re, im] of numbers' });

export const color = z
  .string({ error: 'expected a color like "#ff8800"' })
  .regex(HEX_COLOR, { error: 'expected a color like "#ff8800"' });

export const flag = z.boolean({ error: 'expected true or false' });

export function oneOf<const T extends readonly [string, ...string[]]>(values: T) {
  return z.enum(values, { error: `expected one of ${values.map((v) => `"${v}"`).join(', ')}` });
}

export function vec3Schema(what = 'a point') {
  return z.tuple([num(), num(), num()], { error: `expected ${what} [x, y, z] of numbers` });
}

export function vec4Schema(what = 'a quaternion') {
  return z.tuple([num(), num(), num(), num()], { error: `expected ${what} [x, y, z, w] of numbers` });
}
