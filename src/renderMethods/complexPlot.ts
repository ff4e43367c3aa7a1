import { z } from '../schema/zod.ts';
import { complexDecimalSchema, positiveDecimalSchema } from '../schema/decimal.ts';
import { num, oneOf } from '../schema/fields.ts';
import type { RenderMethodPlugin } from '../plugins/types.ts';

/** `auto` picks per view (see `precision/choose.ts`); the others force a mode. */
export const PRECISIONS = ['auto', 'f32', 'df64', 'perturbation', 'perturbation-f64'] as const;
export type Precision = (typeof PRECISIONS)[number];

export const complexPlotSchema = z.strictObject({
  method: z.literal('complexPlot'),
  center: complexDecimalSchema.default(['-0.5', '0']),
  /** height of the view in the complex plane */
  scale: positiveDecimalSchema.default('2.5'),
  /** radians, counter-clockwise */
  rotation: num().default(0),
  precision: oneOf(PRECISIONS).default('auto'),
});
export type ComplexPlotParams = z.output<typeof complexPlotSchema>;

export const complexPlot: RenderMethodPlugin<typeof complexPlotSchema> = {
  id: 'complexPlot',
  label: 'Complex plot',
  description: 'Each pixel is a point of the complex plane, evaluated on a full-screen pass.',
  schema: complexPlotSchema,
  interpolation: { center: 'decimal', scale: 'logDecimal', rotation: 'angle', precision: 'step' },
  renderer: 'webgl2',
  fractalKinds: ['escape'],
  shader: (p, size) => ({
    chunks: ['method/complexPlot'],
    uniforms: {
      r_center: [Number(p.center[0]), Number(p.center[1])],
      r_pixelSize: Number(p.scale) / size.height,
      r_rotation: [Math.cos(p.rotation), Math.sin(p.rotation)],
    },
  }),
};
