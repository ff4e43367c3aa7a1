import { z } from '../../schema/zod.ts';
import { int, num, oneOf, vec3Schema } from '../../schema/fields.ts';
import type { DistanceFractalPlugin } from '../../plugins/types.ts';

/**
 * Mandelbulb and Juliabulb: White–Nylander triplex powers, z ← zⁿ + c. The paper's spherical mapping
 * (x = ρ cos θ cos φ, y = ρ cos θ sin φ, z = ρ sin θ, θ the latitude) is the default; `polar` measures θ from
 * the z axis instead (x = ρ sin θ cos φ, …), the variant most renderers show. Distance 0.5·log r·r/dr.
 */
export const MAPPINGS = ['spherical', 'polar'] as const;

const bulbFields = {
  power: num(1, 64, { exclusiveMin: true }).default(8),
  iterations: int(1, 1000).default(10),
  bailout: num(1, 1e6, { exclusiveMin: true }).default(2),
  mapping: oneOf(MAPPINGS).default('spherical'),
};

export const mandelbulbSchema = z.strictObject({ type: z.literal('mandelbulb'), ...bulbFields });
export const juliabulbSchema = z.strictObject({
  type: z.literal('juliabulb'),
  ...bulbFields,
  c: vec3Schema('a constant').default([-0.6, 0.5, -0.3]),
});
export type MandelbulbParams = z.output<typeof mandelbulbSchema>;
export type JuliabulbParams = z.output<typeof juliabulbSchema>;

/** zⁿ in triplex algebra, written into `out` (allocation-free: the tests march millions of points). */
export function triplexPower(
  x: number,
  y: number,
  zz: number,
  n: number,
  polar: boolean,
  out: number[],
): void {
  const r = Math.sqrt(x * x + y * y + zz * zz);
  if (r === 0) {
    out[0] = 0;
    out[1] = 0;
    out[2] = 0;
    return;
  }
  // Clamped: rounding can push z/r just past ±1.
  const s = Math.max(-1, Math.min(1, zz / r));
  const theta = (polar ? Math.acos(s) : Math.asin(s)) * n;
  const phi = Math.atan2(y, x) * n;
  const rn = Math.pow(r, n);
  const h = polar ? Math.sin(theta) : Math.cos(theta);
  out[0] = rn * h * Math.cos(phi);
  out[1] = rn * h * Math.sin(phi);
  out[2] = rn * (polar ? Math.cos(theta) : Math.sin(theta));
}

/** Shared estimator: `julia` keeps c fixed and starts the derivative at 1 without the +1 term. */
function bulbDistance(
  power: number,
  iterations: number,
  bailout: number,
  polar: boolean,
  julia: readonly number[] | undefined,
) {
  const out = [0, 0, 0];
  return (px: number, py: number, pz: number): number => {
    const [cx, cy, cz] = julia ?? [px, py, pz];
    let x = px;
    let y = py;
    let zz = pz;
    let dr = 1;
    let r = Math.sqrt(x * x + y * y + zz * zz);
    for (let n = 0; n < iterations && r <= bailout; n++) {
      dr = power * Math.pow(r, power - 1) * dr + (julia ? 0 : 1);
      triplexPower(x, y, zz, power, polar, out);
      x = out[0]! + cx!;
      y = out[1]! + cy!;
      zz = out[2]! + cz!;
      r = Math.sqrt(x * x + y * y + zz * zz);
    }
    // r = 0 only at an exact fixed point (inside anyway); dr = 0 only on the critical point z = 0 of a Julia
    // orbit, where the estimate is undefined: both count as on the surface rather than a step to infinity.
    if (r === 0) return -1;
    return dr > 0 ? (0.5 * Math.log(r) * r) / dr : 0;
  };
}

function bulbShader(p: MandelbulbParams | JuliabulbParams, julia: boolean) {
  return {
    chunks: ['distance/bulb'],
    defines: { F_JULIA: julia, F_POLAR: p.mapping === 'polar' },
    uniforms: {
      f_power: p.power,
      f_iterations: p.iterations,
      f_bailout: p.bailout,
      // the marcher's bounding sphere (see `bound`)
      f_bound: p.bailout,
      ...(julia ? { f_c: (p as JuliabulbParams).c } : {}),
    },
  };
}

const bulbInterpolation = { power: 'linear', iterations: 'step', bailout: 'log', mapping: 'step' } as const;

export const mandelbulb: DistanceFractalPlugin<typeof mandelbulbSchema> = {
  id: 'mandelbulb',
  kind: 'distance',
  label: 'Mandelbulb',
  description: 'White–Nylander triplex power z ← zⁿ + c from z = c, c the point in space.',
  schema: mandelbulbSchema,
  interpolation: bulbInterpolation,
  methods: ['rayMarch'],
  defaultColoring: 'surface',
  iterations: (p) => p.iterations,
  shader: (p) => bulbShader(p, false),
  distance: (p) => bulbDistance(p.power, p.iterations, p.bailout, p.mapping === 'polar', undefined),
  // Beyond the bailout the orbit has escaped before the first step: no surface there.
  bound: (p) => p.bailout,
  // The triplex pole is the z axis: look from the side, z up.
  defaultRender: {
    method: 'rayMarch',
    camera: { position: [1.2, -2.3, 1.0], target: [0, 0, 0], up: [0, 0, 1], fov: 45 },
  },
};

export const juliabulb: DistanceFractalPlugin<typeof juliabulbSchema> = {
  id: 'juliabulb',
  kind: 'distance',
  label: 'Juliabulb',
  description: 'The Mandelbulb iteration with a fixed c, starting from the point: a 3D Julia set.',
  schema: juliabulbSchema,
  interpolation: { ...bulbInterpolation, c: 'linear' },
  methods: ['rayMarch'],
  defaultColoring: 'surface',
  iterations: (p) => p.iterations,
  shader: (p) => bulbShader(p, true),
  distance: (p) => bulbDistance(p.power, p.iterations, p.bailout, p.mapping === 'polar', p.c),
  bound: (p) => p.bailout,
  // The triplex pole is the z axis: look from the side, z up.
  defaultRender: {
    method: 'rayMarch',
    camera: { position: [1.2, -2.3, 1.0], target: [0, 0, 0], up: [0, 0, 1], fov: 45 },
  },
};
