import { z } from '../../schema/zod.ts';
import { num } from '../../schema/fields.ts';
import type { ColoringPlugin } from '../../plugins/types.ts';
import { paletteName } from '../palettes.ts';
import { background, packHex, paletteTable } from './lineColor.ts';

export const gradientSchema = z.strictObject({
  type: z.literal('gradient'),
  palette: paletteName.default('ocean'),
  /** palette cycles from one end of the curve to the other (the default skips the palette's darkest stop) */
  cycles: num(0, 1000).default(0.6),
  offset: num(0, 1).default(0.2),
  background,
});

export const gradient: ColoringPlugin<typeof gradientSchema> = {
  id: 'gradient',
  label: 'Gradient along the curve',
  description: 'The palette runs along the curve (or through the pieces in drawing order) from start to end.',
  schema: gradientSchema,
  interpolation: { palette: 'step', cycles: 'linear', offset: 'linear', background: 'color' },
  appliesTo: ['line'],
  needs: [],
  lineStyle: (p) => {
    const table = paletteTable(p.palette, 1024);
    return {
      background: packHex(p.background),
      color: (_level, _index, t) => table(p.offset + t * p.cycles),
    };
  },
};
