import { z } from '../schema/zod.ts';
import { color, num } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { hexToRgb } from '../core/color.ts';
import { paletteName, paletteStops, paletteUniforms, samplePalette } from './palettes.ts';
import { fitLevel, fitted, fitUniforms, paletteFit } from './fit.ts';

export const smoothSchema = z.strictObject({
  type: z.literal('smooth'),
  palette: paletteName.default('classic'),
  /** palette cycles per e-fold of the continuous count */
  density: num(0, 1000, { exclusiveMin: true }).default(1),
  /** `view`: the view's counts spread over the palette (density cycles from its lowest to its highest) */
  fit: paletteFit.default('view'),
  offset: num(0, 1).default(0),
  interior: color.default('#000000'),
});

export const smooth: ColoringPlugin<typeof smoothSchema> = {
  id: 'smooth',
  label: 'Smooth',
  description: 'Normalized iteration count through a palette: no bands.',
  schema: smoothSchema,
  interpolation: { palette: 'step', density: 'log', fit: 'step', offset: 'linear', interior: 'color' },
  appliesTo: ['escape'],
  needs: [],
  fitsView: (p) => p.fit === 'view',
  shader: (p, ctx) => ({
    chunks: ['coloring/palette', 'coloring/fit', 'coloring/smooth'],
    uniforms: {
      ...paletteUniforms(p.palette),
      ...fitUniforms(p.fit, ctx.viewLevels),
      c_density: p.density,
      c_offset: p.offset,
      c_interior: hexToRgb(p.interior),
    },
  }),
  reference: (p, ctx) => {
    const stops = paletteStops(p.palette);
    const interior = hexToRgb(p.interior);
    const levels = p.fit === 'view' ? ctx.viewLevels : undefined;
    return (ch) => {
      if (!(ch.count >= 0)) return interior;
      const level = fitLevel(ch.nu);
      return samplePalette(stops, p.offset + p.density * (levels ? fitted(levels, level) : 0.25 * level));
    };
  },
};
