import { hexToRgb } from '../core/color.ts';
import { z } from '../schema/zod.ts';
import { color } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { mixRgb } from './color.ts';
import { curve, fractionUniforms, iterationFraction } from './fraction.ts';

export const trichromaticSchema = z.strictObject({
  type: z.literal('trichromatic'),
  first: color.default('#03071e'),
  second: color.default('#d00000'),
  third: color.default('#ffba08'),
  interior: color.default('#000000'),
  curve: curve.default('sqrt'),
});

export const trichromatic: ColoringPlugin<typeof trichromaticSchema> = {
  id: 'trichromatic',
  label: 'Trichromatic',
  description:
    'Three colors by iteration fraction: first to second over the lower half, second to third over the upper.',
  schema: trichromaticSchema,
  interpolation: { first: 'color', second: 'color', third: 'color', interior: 'color', curve: 'step' },
  appliesTo: ['escape'],
  needs: [],
  shader: (p, ctx) => ({
    chunks: ['coloring/trichromatic'],
    uniforms: {
      ...fractionUniforms(ctx.iterations, p.curve),
      c_first: hexToRgb(p.first),
      c_second: hexToRgb(p.second),
      c_third: hexToRgb(p.third),
      c_interior: hexToRgb(p.interior),
    },
  }),
  reference: (p, ctx) => {
    const first = hexToRgb(p.first);
    const second = hexToRgb(p.second);
    const third = hexToRgb(p.third);
    const interior = hexToRgb(p.interior);
    return (ch) => {
      if (!(ch.count >= 0)) return interior;
      const t = iterationFraction(ch, ctx.iterations, p.curve);
      return t < 0.5 ? mixRgb(first, second, 2 * t) : mixRgb(second, third, 2 * t - 1);
    };
  },
};
