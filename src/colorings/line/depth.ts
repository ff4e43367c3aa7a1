import { z } from '../../schema/zod.ts';
import { num } from '../../schema/fields.ts';
import type { ColoringPlugin } from '../../plugins/types.ts';
import { paletteName } from '../palettes.ts';
import { background, packHex, paletteTable } from './lineColor.ts';

export const depthSchema = z.strictObject({
  type: z.literal('depth'),
  palette: paletteName.default('fire'),
  /** palette cycles per recursion level */
  density: num(0, 10).default(0.08),
  offset: num(0, 1).default(0.15),
  background,
});

export const depth: ColoringPlugin<typeof depthSchema> = {
  id: 'depth',
  label: 'By depth',
  description: 'Each recursion level takes the next color of the palette.',
  schema: depthSchema,
  interpolation: { palette: 'step', density: 'linear', offset: 'linear', background: 'color' },
  appliesTo: ['line'],
  needs: [],
  lineStyle: (p) => {
    const table = paletteTable(p.palette);
    return { background: packHex(p.background), color: (level) => table(p.offset + level * p.density) };
  },
};
