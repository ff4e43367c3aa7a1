import { z } from '../../schema/zod.ts';
import { num } from '../../schema/fields.ts';
import type { ColoringPlugin } from '../../plugins/types.ts';
import { paletteName } from '../palettes.ts';
import { background, packHex, paletteTable } from './lineColor.ts';

export const branchSchema = z.strictObject({
  type: z.literal('branch'),
  palette: paletteName.default('electric'),
  /** palette distance between neighbouring branches */
  spread: num(0, 1).default(0.3),
  offset: num(0, 1).default(0.2),
  background,
});

export const branch: ColoringPlugin<typeof branchSchema> = {
  id: 'branch',
  label: 'By branch',
  description: 'Sibling pieces (left, middle, right branch; the chaos game’s vertex) get their own colors.',
  schema: branchSchema,
  interpolation: { palette: 'step', spread: 'linear', offset: 'linear', background: 'color' },
  appliesTo: ['line'],
  needs: [],
  lineStyle: (p) => {
    const table = paletteTable(p.palette);
    return {
      background: packHex(p.background),
      color: (_level, index) => table(p.offset + index * p.spread),
    };
  },
};
