import { z } from '../../schema/zod.ts';
import { int, num } from '../../schema/fields.ts';
import type { DistanceFractalPlugin } from '../../plugins/types.ts';

/**
 * Mandelbox (Tom Lowe): z ← scale·sphereFold(boxFold(z)) + c from z = c, with the running derivative giving
 * the distance |z|/|dr|.
 *
 * The paper's pseudo-code is wrong in two places: its box fold multiplies (`z *= 2·limit − z`) where the fold
 * is a reflection at ±limit (`z = 2·limit − z`, i.e. z = clamp(z, −L, L)·2 − z), and its sphere fold compares
 * r² with the radii themselves instead of their squares. Both are fixed here, on the CPU and the GPU alike.
 */
export const mandelboxSchema = z.strictObject({
  type: z.literal('mandelbox'),
  scale: num(-10, 10).default(-1.5),
  foldLimit: num(0, 10, { exclusiveMin: true }).default(1),
  minRadius: num(0, 10, { exclusiveMin: true }).default(0.5),
  fixedRadius: num(0, 10, { exclusiveMin: true }).default(1),
  // Enough that bounded points' |z|/dr falls below a pixel: with fewer the estimate blurs the surface.
  iterations: int(1, 1000).default(20),
  bailout: num(1, 1e6, { exclusiveMin: true }).default(100),
});
export type MandelboxParams = z.output<typeof mandelboxSchema>;

/** Reflection of one coordinate at ±limit: values inside stay, values outside mirror back in. */
export function boxFold(x: number, limit: number): number {
  return Math.min(Math.max(x, -limit), limit) * 2 - x;
}

/** The factor a sphere fold scales a point at squared radius r2 by: fixed²/min² inside min, fixed²/r² inside fixed, else 1. */
export function sphereFoldFactor(r2: number, minRadius: number, fixedRadius: number): number {
  const min2 = minRadius * minRadius;
  const fixed2 = fixedRadius * fixedRadius;
  if (r2 < min2) return fixed2 / min2;
  if (r2 < fixed2) return fixed2 / r2;
  return 1;
}

export const mandelbox: DistanceFractalPlugin<typeof mandelboxSchema> = {
  id: 'mandelbox',
  kind: 'distance',
  label: 'Mandelbox',
  description: 'Box fold then sphere fold, scaled, plus the point: a folding fractal of boxes and spheres.',
  schema: mandelboxSchema,
  interpolation: {
    scale: 'linear',
    foldLimit: 'linear',
    minRadius: 'linear',
    fixedRadius: 'linear',
    iterations: 'step',
    bailout: 'log',
  },
  methods: ['rayMarch'],
  defaultColoring: 'surface',
  iterations: (p) => p.iterations,
  shader: (p) => ({
    chunks: ['distance/mandelbox'],
    uniforms: {
      f_scale: p.scale,
      f_foldLimit: p.foldLimit,
      f_minRadius2: p.minRadius * p.minRadius,
      f_fixedRadius2: p.fixedRadius * p.fixedRadius,
      f_iterations: p.iterations,
      f_bailout2: p.bailout * p.bailout,
      f_bound: mandelbox.bound(p),
    },
  }),
  // For |scale| > 1 the set lies in the cube of half-size 2(|s|+1)/(|s|−1) (times the fold size); the
  // sphere holds that cube. Otherwise only the bailout bounds it.
  bound: (p) => {
    const s = Math.abs(p.scale);
    const cube = s > 1 ? ((2 * (s + 1)) / (s - 1)) * Math.max(1, p.foldLimit, p.fixedRadius) : Infinity;
    return Math.min(p.bailout, Math.sqrt(3) * cube);
  },
  defaultRender: {
    method: 'rayMarch',
    camera: { position: [3.8, 3.0, 5.6], target: [0, 0, 0], up: [0, 1, 0], fov: 45 },
  },
  distance: (p) => {
    const bailout2 = p.bailout * p.bailout;
    const absScale = Math.abs(p.scale);
    return (cx, cy, cz) => {
      let x = cx;
      let y = cy;
      let zz = cz;
      let dr = 1;
      for (let n = 0; n < p.iterations; n++) {
        x = boxFold(x, p.foldLimit);
        y = boxFold(y, p.foldLimit);
        zz = boxFold(zz, p.foldLimit);
        const f = sphereFoldFactor(x * x + y * y + zz * zz, p.minRadius, p.fixedRadius);
        x = p.scale * f * x + cx;
        y = p.scale * f * y + cy;
        zz = p.scale * f * zz + cz;
        dr = dr * f * absScale + 1;
        if (x * x + y * y + zz * zz > bailout2) break;
      }
      return Math.sqrt(x * x + y * y + zz * zz) / dr;
    };
  },
};
