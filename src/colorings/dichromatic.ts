import { hexToRgb } from '../core/color.ts';
import { z } from '../schema/zod.ts';
import { color } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { mixRgb } from './color.ts';
import { curve, fractionUniforms, iterationFraction } from './fraction.ts';

export const dichromaticSchema = z.strictObject({
  type: z.literal('dichromatic'),
  from: color.default('#0b1d51'),
  to: color.default('#ffd166'),
  interior: color.default('#000000'),
  curve: curve.default('sqrt'),
});

export const dichromatic: ColoringPlugin<typeof dichromaticSchema> = {
  id: 'dichromatic',
  label: 'Dichromatic',
  description: 'Blends two colors by iteration fraction.',
  schema: dichromaticSchema,
  interpolation: { from: 'color', to: 'color', interior: 'color', curve: 'step' },
  appliesTo: ['escape'],
  needs: [],
  shader: (p, ctx) => ({
    chunks: ['coloring/dichromatic'],
    uniforms: {
      ...fractionUniforms(ctx.iterations, p.curve),
      c_from: hexToRgb(p.from),
      c_to: hexToRgb(p.to),
      c_interior: hexToRgb(p.interior),
    },
  }),
  reference: (p, ctx) => {
    const from = hexToRgb(p.from);
    const to = hexToRgb(p.to);
    const interior = hexToRgb(p.interior);
    return (ch) =>
      ch.count >= 0 ? mixRgb(from, to, iterationFraction(ch, ctx.iterations, p.curve)) : interior;
  },
};
