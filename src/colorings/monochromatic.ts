import { hexToRgb } from '../core/color.ts';
import { z } from '../schema/zod.ts';
import { color } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { mixRgb } from './color.ts';
import { curve, fractionUniforms, iterationFraction } from './fraction.ts';

export const monochromaticSchema = z.strictObject({
  type: z.literal('monochromatic'),
  color: color.default('#2f7dd1'),
  interior: color.default('#000000'),
  curve: curve.default('sqrt'),
});

const BLACK = [0, 0, 0] as const;
const WHITE = [1, 1, 1] as const;

export const monochromatic: ColoringPlugin<typeof monochromaticSchema> = {
  id: 'monochromatic',
  label: 'Monochromatic',
  description: 'Shades then tints of one color by iteration fraction: black, the color, white.',
  schema: monochromaticSchema,
  interpolation: { color: 'color', interior: 'color', curve: 'step' },
  appliesTo: ['escape'],
  needs: [],
  shader: (p, ctx) => ({
    chunks: ['coloring/monochromatic'],
    uniforms: {
      ...fractionUniforms(ctx.iterations, p.curve),
      c_color: hexToRgb(p.color),
      c_interior: hexToRgb(p.interior),
    },
  }),
  reference: (p, ctx) => {
    const rgb = hexToRgb(p.color);
    const interior = hexToRgb(p.interior);
    return (ch) => {
      if (!(ch.count >= 0)) return interior;
      const t = iterationFraction(ch, ctx.iterations, p.curve);
      return t < 0.5 ? mixRgb(BLACK, rgb, 2 * t) : mixRgb(rgb, WHITE, 2 * t - 1);
    };
  },
};
