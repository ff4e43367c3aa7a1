import { z } from '../../schema/zod.ts';
import { int, num, oneOf, vec3Schema } from '../../schema/fields.ts';
import type { DistanceFractalPlugin } from '../../plugins/types.ts';

/**
 * Kaleidoscopic IFS (Knighty): fold space by the mirror planes of a regular solid, scale about a vertex
 * (`offset`), repeat. The tetrahedral folds give the Sierpiński tetrahedron, the octahedral ones an
 * octahedron flake. The distance is (|z| − radius)·scale⁻ⁿ, n the folds done: each leaf is a ball.
 */
export const SYMMETRIES = ['tetrahedral', 'octahedral'] as const;

export const kaleidoscopicIFSSchema = z.strictObject({
  type: z.literal('kaleidoscopicIFS'),
  symmetry: oneOf(SYMMETRIES).default('tetrahedral'),
  scale: num(1, 10, { exclusiveMin: true }).default(2),
  offset: vec3Schema('an offset').default([1, 1, 1]),
  iterations: int(1, 100).default(10),
  /** radius of each leaf ball, in units of the whole figure */
  radius: num(0, 10).default(1),
  bailout: num(1, 1e6, { exclusiveMin: true }).default(1000),
});
export type KaleidoscopicIFSParams = z.output<typeof kaleidoscopicIFSSchema>;

export const kaleidoscopicIFS: DistanceFractalPlugin<typeof kaleidoscopicIFSSchema> = {
  id: 'kaleidoscopicIFS',
  kind: 'distance',
  label: 'Kaleidoscopic IFS',
  description:
    'Mirror folds of a regular solid, scaled about a vertex: Sierpiński tetrahedra and octahedron flakes.',
  schema: kaleidoscopicIFSSchema,
  interpolation: {
    symmetry: 'step',
    scale: 'linear',
    offset: 'linear',
    iterations: 'step',
    radius: 'linear',
    bailout: 'log',
  },
  methods: ['rayMarch'],
  defaultColoring: 'surface',
  iterations: (p) => p.iterations,
  shader: (p) => ({
    chunks: ['distance/kaleidoscopicIFS'],
    defines: { F_OCTAHEDRAL: p.symmetry === 'octahedral' },
    uniforms: {
      f_scale: p.scale,
      f_offset: p.offset,
      f_iterations: p.iterations,
      f_radius: p.radius,
      f_bailout2: p.bailout * p.bailout,
      f_bound: kaleidoscopicIFS.bound(p),
    },
  }),
  // The attractor lies in the hull of the offset's mirror images (all at |offset|), plus a leaf's radius.
  bound: (p) => Math.hypot(...p.offset) + p.radius,
  defaultRender: {
    method: 'rayMarch',
    camera: { position: [2.2, 1.6, 3.0], target: [0, 0, 0], up: [0, 1, 0], fov: 45 },
  },
  distance: (p) => {
    const [ox, oy, oz] = p.offset;
    const s = p.scale;
    const bailout2 = p.bailout * p.bailout;
    const octahedral = p.symmetry === 'octahedral';
    return (px, py, pz) => {
      let x = px;
      let y = py;
      let zz = pz;
      let n = 0;
      let t: number;
      for (; n < p.iterations && x * x + y * y + zz * zz <= bailout2; n++) {
        if (octahedral) {
          x = Math.abs(x);
          y = Math.abs(y);
          zz = Math.abs(zz);
          if (x < y) [x, y] = [y, x];
          if (x < zz) [x, zz] = [zz, x];
          if (y < zz) [y, zz] = [zz, y];
        } else {
          // Mirrors x = −y, x = −z, y = −z: bring the point into the octant of vertex (1, 1, 1).
          if (x + y < 0) {
            t = -y;
            y = -x;
            x = t;
          }
          if (x + zz < 0) {
            t = -zz;
            zz = -x;
            x = t;
          }
          if (y + zz < 0) {
            t = -zz;
            zz = -y;
            y = t;
          }
        }
        x = x * s - ox * (s - 1);
        y = y * s - oy * (s - 1);
        zz = zz * s - oz * (s - 1);
      }
      return (Math.sqrt(x * x + y * y + zz * zz) - p.radius) * Math.pow(s, -n);
    };
  },
};
