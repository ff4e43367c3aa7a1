import { z } from '../../schema/zod.ts';
import { complexNumber, fixedLimit, iterationLimit, num } from '../../schema/fields.ts';
import { complexDf64Uniform } from '../../precision/df64/scene.ts';
import type { EscapeChannels, EscapeFractalPlugin, FractalContext, ShaderPart } from '../../plugins/types.ts';
import { cpow, smoothCount } from './complex.ts';
import { escapeLoop, escapeUniforms, iterateEscape } from './escapeLoop.ts';
import { orbitShaderSlots } from './orbit.ts';

export const juliaSchema = z.strictObject({
  type: z.literal('julia'),
  c: complexNumber.default([-0.8, 0.156]),
  /** Any real power > 1; integer powers take the exact repeated-multiplication path. */
  power: num(1, 64, { exclusiveMin: true }).default(2),
  iterations: iterationLimit(10_000_000),
  bailout: num(1, 1e18, { exclusiveMin: true }).default(2),
  periodicity: z.boolean().default(true),
});
export type JuliaParams = z.output<typeof juliaSchema>;

/** The df64 program part (integer powers): the same loop in float-float arithmetic, c split in hi/lo floats. */
function df64Part(p: JuliaParams, ctx: FractalContext): ShaderPart {
  return {
    chunks: ['fractal/juliaDf64'],
    defines: { F_POWER: p.power, F_PERIODICITY: p.periodicity },
    slots: orbitShaderSlots(ctx.needs),
    uniforms: {
      d_one: 1,
      ...escapeUniforms(p),
      f_cDf: complexDf64Uniform(p.c[0], p.c[1]),
    },
  };
}

export const julia: EscapeFractalPlugin<typeof juliaSchema> = {
  id: 'julia',
  kind: 'escape',
  label: 'Julia',
  description: 'z ← z^p + c from z = the point, for a fixed c.',
  schema: juliaSchema,
  interpolation: { c: 'linear', power: 'linear', iterations: 'step', bailout: 'log', periodicity: 'step' },
  methods: ['complexPlot'],
  defaultColoring: 'smooth',
  iterations: (p) => p.iterations,
  autoDefault: { since: 3, formerly: 1000 },
  withLimit: (p, iterations) => ({ ...p, iterations }),
  shader: (p, ctx) => {
    const integer = Number.isInteger(p.power);
    return {
      chunks: ['complex/math', 'fractal/julia'],
      defines: {
        F_POWER: integer ? p.power : 0,
        F_PERIODICITY: p.periodicity,
        // Four steps per loop pass, unless an orbit trap needs every step's value.
        F_UNROLL: !ctx.needs.includes('trap'),
      },
      slots: orbitShaderSlots(ctx.needs),
      uniforms: {
        f_c: p.c,
        f_power: p.power,
        ...escapeUniforms(p),
      },
    };
  },
  deep: (p) =>
    Number.isInteger(p.power) && p.power >= 2
      ? {
          map: {
            plane: 'dynamical',
            power: p.power,
            c: p.c,
            iterations: fixedLimit(p.iterations),
            bailout: p.bailout,
          },
          df64: (ctx) => df64Part(p, ctx),
        }
      : `perturbation needs an integer power ≥ 2 (got ${p.power})`,
  reference: (p, ctx) => {
    const trap = ctx.needs.includes('trap');
    const [cx, cy] = p.c;
    const loop = escapeLoop(p, trap, (x, y) => cpow(x, y, p.power));
    return (px: number, py: number): EscapeChannels => {
      // Julia also tests z_0, the point itself.
      const r2 = px * px + py * py;
      if (r2 > p.bailout * p.bailout) {
        return {
          count: 0,
          cls: 0,
          nu: smoothCount(0, px, py, p.bailout, p.power),
          trap: trap ? Math.sqrt(r2) : 0,
        };
      }
      return iterateEscape(loop, px, py, cx, cy, Math.sqrt(r2));
    };
  },
};
