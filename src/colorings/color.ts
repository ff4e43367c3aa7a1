import type { Rgb } from '../core/color.ts';

/** Small color math shared by the CPU references; each function mirrors a GLSL chunk line for line. */

/** GLSL `mix(a, b, t)` on colors. */
export function mixRgb(a: readonly number[], b: readonly number[], t: number): Rgb {
  return [a[0]! + (b[0]! - a[0]!) * t, a[1]! + (b[1]! - a[1]!) * t, a[2]! + (b[2]! - a[2]!) * t];
}

export function scaleRgb(c: readonly number[], k: number): Rgb {
  return [c[0]! * k, c[1]! * k, c[2]! * k];
}

/** GLSL `fract`. */
export function fract(x: number): number {
  return x - Math.floor(x);
}

export function clamp01(x: number): number {
  return Math.min(Math.max(x, 0), 1);
}

/** A channel value, or `fallback` when it is NaN or infinite (a coloring never turns bad input into NaN). */
export function finiteOr(x: number, fallback: number): number {
  return Number.isFinite(x) ? x : fallback;
}

/** HSV (all in [0, 1], hue wrapping) to RGB, the branch-free form of `coloring/hsv.glsl`. */
export function hsvToRgb(h: number, s: number, v: number): Rgb {
  const channel = (k: number): number => {
    const p = Math.abs(fract(h + k) * 6 - 3);
    return v * (1 + (clamp01(p - 1) - 1) * s);
  };
  return [channel(1), channel(2 / 3), channel(1 / 3)];
}
