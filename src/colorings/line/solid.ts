import { z } from '../../schema/zod.ts';
import { color } from '../../schema/fields.ts';
import type { ColoringPlugin } from '../../plugins/types.ts';
import { background, packHex } from './lineColor.ts';

export const solidSchema = z.strictObject({
  type: z.literal('solid'),
  color: color.default('#f2efe6'),
  background,
});

export const solid: ColoringPlugin<typeof solidSchema> = {
  id: 'solid',
  label: 'Solid',
  description: 'One color for every line, the way the drawing method of the paper paints.',
  schema: solidSchema,
  interpolation: { color: 'color', background: 'color' },
  appliesTo: ['line'],
  needs: [],
  lineStyle: (p) => {
    const rgb = packHex(p.color);
    return { background: packHex(p.background), color: () => rgb };
  },
};
