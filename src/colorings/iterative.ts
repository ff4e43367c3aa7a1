import { hexToRgb } from '../core/color.ts';
import { z } from '../schema/zod.ts';
import { color, flag } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { scaleRgb } from './color.ts';
import { curve, fractionUniforms, iterationFraction } from './fraction.ts';

export const iterativeSchema = z.strictObject({
  type: z.literal('iterative'),
  color: color.default('#ffb347'),
  /** only 0 or 1: escaped black, bounded the full color (the paper's Rorschach inkblot) */
  inkblot: flag.default(false),
  curve: curve.default('linear'),
});

export const iterative: ColoringPlugin<typeof iterativeSchema> = {
  id: 'iterative',
  label: 'Iterative',
  description: 'The color times the fraction of the iteration budget used to escape (the paper’s §5.1).',
  schema: iterativeSchema,
  interpolation: { color: 'color', inkblot: 'step', curve: 'step' },
  appliesTo: ['escape'],
  needs: [],
  shader: (p, ctx) => ({
    chunks: ['coloring/iterative'],
    uniforms: {
      ...fractionUniforms(ctx.iterations, p.curve),
      c_color: hexToRgb(p.color),
      c_inkblot: p.inkblot ? 1 : 0,
    },
  }),
  reference: (p, ctx) => {
    const rgb = hexToRgb(p.color);
    return (ch) => {
      const t = p.inkblot ? (ch.count >= 0 ? 0 : 1) : iterationFraction(ch, ctx.iterations, p.curve);
      return scaleRgb(rgb, t);
    };
  },
};
