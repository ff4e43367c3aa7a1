import { z } from '../../schema/zod.ts';
import { fixedLimit, int, iterationLimit, num } from '../../schema/fields.ts';
import type { EscapeChannels, EscapeFractalPlugin, FractalContext, ShaderPart } from '../../plugins/types.ts';
import { cpowi } from './complex.ts';
import { escapeLoop, escapeUniforms, iterateEscape } from './escapeLoop.ts';
import { orbitShaderSlots } from './orbit.ts';

export const mandelbrotSchema = z.strictObject({
  type: z.literal('mandelbrot'),
  power: int(2, 32).default(2),
  iterations: iterationLimit(10_000_000),
  bailout: num(1, 1e18, { exclusiveMin: true }).default(2),
  /** Skip the main cardioid and period-2 bulb analytically (power 2 only): exact, and far cheaper. */
  interiorCheck: z.boolean().default(true),
  /** Stop when the orbit repeats exactly (Brent's cycle detection); the count cannot change. */
  periodicity: z.boolean().default(true),
});
export type MandelbrotParams = z.output<typeof mandelbrotSchema>;

/** Inside the main cardioid or the period-2 bulb: bounded in exact arithmetic. */
export function inMainComponents(x: number, y: number): boolean {
  const xq = x - 0.25;
  const q = xq * xq + y * y;
  if (q * (q + xq) < 0.25 * y * y) return true;
  const xb = x + 1;
  return xb * xb + y * y < 0.0625;
}

/** The df64 program part: the same loop in float-float arithmetic, with the same interior shortcut. */
function df64Part(p: MandelbrotParams, ctx: FractalContext): ShaderPart {
  return {
    chunks: ['fractal/mandelbrotDf64'],
    defines: {
      F_POWER: p.power,
      F_PERIODICITY: p.periodicity,
      F_INTERIOR_CHECK: p.interiorCheck && p.power === 2 && !ctx.needs.includes('trap'),
    },
    slots: orbitShaderSlots(ctx.needs),
    uniforms: {
      d_one: 1,
      ...escapeUniforms(p),
    },
  };
}

export const mandelbrot: EscapeFractalPlugin<typeof mandelbrotSchema> = {
  id: 'mandelbrot',
  kind: 'escape',
  label: 'Mandelbrot',
  description: 'z ← z^p + c from z = 0, c the point; p = 2 is the Mandelbrot set, higher p the multibrots.',
  schema: mandelbrotSchema,
  interpolation: {
    power: 'step',
    iterations: 'step',
    bailout: 'log',
    interiorCheck: 'step',
    periodicity: 'step',
  },
  methods: ['complexPlot'],
  defaultColoring: 'smooth',
  iterations: (p) => p.iterations,
  autoDefault: { since: 3, formerly: 1000 },
  withLimit: (p, iterations) => ({ ...p, iterations }),
  shader: (p, ctx) => ({
    chunks: ['complex/math', 'fractal/mandelbrot'],
    defines: {
      F_POWER: p.power,
      // An orbit trap needs the interior orbits too, so the shortcut is off then.
      F_INTERIOR_CHECK: p.interiorCheck && p.power === 2 && !ctx.needs.includes('trap'),
      F_PERIODICITY: p.periodicity,
      // Four steps per loop pass, unless an orbit trap needs every step's value.
      F_UNROLL: !ctx.needs.includes('trap'),
    },
    slots: orbitShaderSlots(ctx.needs),
    uniforms: {
      ...escapeUniforms(p),
    },
  }),
  deep: (p) => ({
    map: { plane: 'parameter', power: p.power, iterations: fixedLimit(p.iterations), bailout: p.bailout },
    df64: (ctx) => df64Part(p, ctx),
  }),
  reference: (p, ctx) => {
    const trap = ctx.needs.includes('trap');
    const interior = p.interiorCheck && p.power === 2 && !trap;
    const loop = escapeLoop(p, trap, (x, y) => cpowi(x, y, p.power));
    return (cx: number, cy: number): EscapeChannels => {
      if (interior && inMainComponents(cx, cy)) return { count: -1, cls: 1, nu: -1, trap: 0, proven: true };
      return iterateEscape(loop, 0, 0, cx, cy, Infinity);
    };
  },
};
