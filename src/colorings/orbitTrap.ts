import { z } from '../schema/zod.ts';
import { num } from '../schema/fields.ts';
import type { ColoringPlugin } from '../plugins/types.ts';
import { paletteName, paletteStops, paletteUniforms, samplePalette } from './palettes.ts';

export const orbitTrapSchema = z.strictObject({
  type: z.literal('orbitTrap'),
  palette: paletteName.default('electric'),
  /** palette cycles per unit of distance */
  density: num(0, 1000, { exclusiveMin: true }).default(1.5),
  offset: num(0, 1).default(0),
});

export const orbitTrap: ColoringPlugin<typeof orbitTrapSchema> = {
  id: 'orbitTrap',
  label: 'Orbit trap',
  description:
    'The orbit’s minimum distance to the origin through a palette (the paper’s minimum-distance shader).',
  schema: orbitTrapSchema,
  interpolation: { palette: 'step', density: 'log', offset: 'linear' },
  appliesTo: ['escape'],
  // Only this coloring makes the fractal track the trap, so other scenes carry none of that code.
  needs: ['trap'],
  shader: (p) => ({
    chunks: ['coloring/orbitTrap'],
    uniforms: { ...paletteUniforms(p.palette), c_density: p.density, c_offset: p.offset },
  }),
  reference: (p) => {
    const stops = paletteStops(p.palette);
    return (ch) => {
      const d = ch.trap >= 0 ? Math.min(ch.trap, 1e6) : 0;
      return samplePalette(stops, p.offset + p.density * d);
    };
  },
};
