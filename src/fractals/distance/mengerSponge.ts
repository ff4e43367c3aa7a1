import { z } from '../../schema/zod.ts';
import { int } from '../../schema/fields.ts';
import type { DistanceFractalPlugin } from '../../plugins/types.ts';

/**
 * Menger sponge on the cube [−1, 1]³: at each level the middle cross of every cell is removed (the 3D
 * Cantor set the paper plans). Signed distance after Íñigo Quílez: the cube's distance, cut by each level's
 * cross, whose distance in a cell is computed once by repeating space (mod) — exact outside the holes.
 */
export const mengerSpongeSchema = z.strictObject({
  type: z.literal('mengerSponge'),
  iterations: int(0, 12).default(4),
});
export type MengerSpongeParams = z.output<typeof mengerSpongeSchema>;

/** GLSL's mod: x − y·floor(x/y), non-negative for positive y. */
const mod = (x: number, y: number): number => x - y * Math.floor(x / y);

export function mengerDistance(iterations: number) {
  return (x: number, y: number, zz: number): number => {
    // Distance to the cube of half-size 1.
    const qx = Math.abs(x) - 1;
    const qy = Math.abs(y) - 1;
    const qz = Math.abs(zz) - 1;
    let d =
      Math.hypot(Math.max(qx, 0), Math.max(qy, 0), Math.max(qz, 0)) +
      Math.min(Math.max(qx, Math.max(qy, qz)), 0);
    let s = 1;
    for (let m = 0; m < iterations; m++) {
      const ax = mod(x * s, 2) - 1;
      const ay = mod(y * s, 2) - 1;
      const az = mod(zz * s, 2) - 1;
      s *= 3;
      const rx = Math.abs(1 - 3 * Math.abs(ax));
      const ry = Math.abs(1 - 3 * Math.abs(ay));
      const rz = Math.abs(1 - 3 * Math.abs(az));
      const da = Math.max(rx, ry);
      const db = Math.max(ry, rz);
      const dc = Math.max(rz, rx);
      d = Math.max(d, (Math.min(da, Math.min(db, dc)) - 1) / s);
    }
    return d;
  };
}

export const mengerSponge: DistanceFractalPlugin<typeof mengerSpongeSchema> = {
  id: 'mengerSponge',
  kind: 'distance',
  label: 'Menger sponge',
  description: 'The cube with the middle cross of every ninth removed, level after level.',
  schema: mengerSpongeSchema,
  interpolation: { iterations: 'step' },
  methods: ['rayMarch'],
  defaultColoring: 'surface',
  iterations: (p) => p.iterations,
  shader: (p) => ({
    chunks: ['distance/mengerSponge'],
    uniforms: { f_iterations: p.iterations, f_bound: Math.sqrt(3) + 1e-6 },
  }),
  distance: (p) => mengerDistance(p.iterations),
  // the corners of the cube
  bound: () => Math.sqrt(3) + 1e-6,
  defaultRender: {
    method: 'rayMarch',
    camera: { position: [2.4, 1.8, 3.2], target: [0, 0, 0], up: [0, 1, 0], fov: 45 },
  },
};
