import { z } from '../schema/zod.ts';
import { color, num } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { hexToRgb } from '../core/color.ts';
import { paletteName, paletteStops, paletteUniforms, samplePalette } from './palettes.ts';

export const smoothSchema = z.strictObject({
  type: z.literal('smooth'),
  palette: paletteName.default('classic'),
  /** palette cycles per e-fold of the continuous count */
  density: num(0, 1000, { exclusiveMin: true }).default(1),
  offset: num(0, 1).default(0),
  interior: color.default('#000000'),
});

export const smooth: ColoringPlugin<typeof smoothSchema> = {
  id: 'smooth',
  label: 'Smooth',
  description: 'Normalized iteration count through a palette: no bands.',
  schema: smoothSchema,
  interpolation: { palette: 'step', density: 'log', offset: 'linear', interior: 'color' },
  appliesTo: ['escape'],
  needs: [],
  shader: (p) => ({
    chunks: ['coloring/palette', 'coloring/smooth'],
    uniforms: {
      ...paletteUniforms(p.palette),
      c_density: p.density,
      c_offset: p.offset,
      c_interior: hexToRgb(p.interior),
    },
  }),
  reference: (p) => {
    const stops = paletteStops(p.palette);
    const interior = hexToRgb(p.interior);
    return (ch) => {
      if (!(ch.count >= 0)) return interior;
      const nu = ch.nu >= 0 ? Math.min(ch.nu, 1e30) : 0;
      return samplePalette(stops, p.offset + p.density * 0.25 * Math.log(nu + 1));
    };
  },
};
