import { oneOf } from '../schema/fields.ts';
import type { EscapeChannels } from '../plugins/types.ts';
import { clamp01, finiteOr } from './color.ts';

/**
 * The paper's "iteration percent" (§5.1): how far through the iteration budget a pixel escaped. The curve
 * spreads low counts, which the linear fraction crushes into black at high iteration caps.
 */
export const CURVES = ['linear', 'sqrt', 'log'] as const;
export type Curve = (typeof CURVES)[number];
export const curve = oneOf(CURVES);

/** Uniform value of a curve in `coloring/fraction.glsl`. */
export function curveIndex(c: Curve): number {
  return CURVES.indexOf(c);
}

/** CPU reference of `iterationFraction`: count / iterations through the curve, in [0, 1]; -1 (bounded) gives 1. */
export function iterationFraction(ch: EscapeChannels, iterations: number, c: Curve): number {
  const count = finiteOr(ch.count, -1);
  if (count < 0) return 1;
  const n = Math.max(iterations, 1);
  const k = Math.min(count, n);
  if (c === 'sqrt') return clamp01(Math.sqrt(k / n));
  if (c === 'log') return clamp01(Math.log(1 + k) / Math.log(1 + n));
  return clamp01(k / n);
}

/** The uniforms `coloring/fraction.glsl` reads. */
export function fractionUniforms(iterations: number, c: Curve): { c_iterations: number; c_curve: number } {
  return { c_iterations: Math.max(iterations, 1), c_curve: curveIndex(c) };
}
