import { z } from '../schema/zod.ts';
import { complexDecimalSchema, positiveDecimalSchema } from '../schema/decimal.ts';
import { num } from '../schema/fields.ts';
import type { RenderMethodPlugin } from '../plugins/types.ts';

/** The same 2D view as the complex plot, so navigation and the pixel contract are shared. */
export const drawSchema = z.strictObject({
  method: z.literal('draw'),
  center: complexDecimalSchema.default(['0', '0']),
  /** height of the view in world units */
  scale: positiveDecimalSchema.default('2.5'),
  /** radians, counter-clockwise */
  rotation: num().default(0),
  /** stroke width in pixels, whatever the zoom */
  lineWidth: num(0.1, 64).default(1),
});
export type DrawParams = z.output<typeof drawSchema>;

export const draw: RenderMethodPlugin<typeof drawSchema> = {
  id: 'draw',
  label: 'Drawing',
  description: 'Lines, polygons and circles on a Canvas2D context, recursing only as deep as the view shows.',
  schema: drawSchema,
  interpolation: { center: 'decimal', scale: 'logDecimal', rotation: 'angle', lineWidth: 'log' },
  renderer: 'canvas2d',
  fractalKinds: ['line'],
};
