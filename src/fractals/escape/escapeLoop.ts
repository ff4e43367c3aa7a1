import type { EscapeChannels } from '../../plugins/types.ts';
import { fixedLimit, type IterationLimit } from '../../schema/fields.ts';
import { smoothCount } from './complex.ts';

/** What the escape-time loop needs of a fractal: its power map z ↦ z^p (p = `exponent`) and the stopping rules. */
export interface EscapeLoop {
  power(x: number, y: number): [number, number];
  readonly iterations: number;
  readonly bailout: number;
  readonly exponent: number;
  readonly periodicity: boolean;
  readonly trap: boolean;
}

/** The loop of a fractal's parameters; built once per reference, not per pixel. */
export function escapeLoop(
  params: { iterations: IterationLimit; bailout: number; power: number; periodicity: boolean },
  trap: boolean,
  power: (x: number, y: number) => [number, number],
): EscapeLoop {
  const { bailout, periodicity } = params;
  return {
    power,
    iterations: fixedLimit(params.iterations),
    bailout,
    exponent: params.power,
    periodicity,
    trap,
  };
}

/**
 * CPU reference of `shaders/fractal/escapeLoop.glsl` in double precision, z ← z^p + c: count = the first n in
 * 1..iterations with |z_n| > bailout from z_0 (which the caller has tested), else −1. Cycle detection stops on an exact
 * repeat (Brent), which cannot change a count because the iteration is deterministic.
 */
export function iterateEscape(
  loop: EscapeLoop,
  x0: number,
  y0: number,
  cx: number,
  cy: number,
  trap0: number,
): EscapeChannels {
  const bailout2 = loop.bailout * loop.bailout;
  let x = x0;
  let y = y0;
  let minTrap = trap0;
  let savedX = x;
  let savedY = y;
  let since = 0;
  let window = 8;
  // z² written out (the map's own arithmetic, so the same doubles): no array a step, where the probes and a
  // palette's sampling run millions of steps on the page's thread
  const square = loop.exponent === 2;
  for (let n = 1; n <= loop.iterations; n++) {
    if (square) {
      const sx = x * x - y * y;
      y = 2 * x * y;
      x = sx;
    } else [x, y] = loop.power(x, y);
    x += cx;
    y += cy;
    const r2 = x * x + y * y;
    if (loop.trap) minTrap = Math.min(minTrap, Math.sqrt(r2));
    if (r2 > bailout2) {
      return {
        count: n,
        cls: 0,
        nu: smoothCount(n, x, y, loop.bailout, loop.exponent),
        trap: loop.trap ? minTrap : 0,
      };
    }
    if (loop.periodicity) {
      if (x === savedX && y === savedY)
        return { count: -1, cls: 1, nu: -1, trap: loop.trap ? minTrap : 0, proven: true };
      if (++since === window) {
        savedX = x;
        savedY = y;
        since = 0;
        window *= 2;
      }
    }
  }
  return { count: -1, cls: 1, nu: -1, trap: loop.trap ? minTrap : 0 };
}

/** The escape loop's uniforms (`fractal/escapeLoop` and the df64 loop read them): cap and bailout. */
export function escapeUniforms(p: { readonly iterations: IterationLimit; readonly bailout: number }) {
  return {
    f_iterations: fixedLimit(p.iterations),
    f_bailout2: p.bailout * p.bailout,
    f_logBailout: Math.log(p.bailout),
  };
}
