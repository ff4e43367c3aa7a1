import { z } from '../../schema/zod.ts';
import { int, num, vec4Schema } from '../../schema/fields.ts';
import type { DistanceFractalPlugin } from '../../plugins/types.ts';

/**
 * Quaternion Julia set q ← q² + c (Norton's 4D Julia sets), shown as the 3D slice where the fourth
 * component is `slice`. The derivative q′ ← 2·q·q′ gives the distance 0.5·|q|·log|q|/|q′|.
 */
export const quaternionJuliaSchema = z.strictObject({
  type: z.literal('quaternionJulia'),
  c: vec4Schema('a quaternion').default([-0.2, 0.6, 0.2, 0.2]),
  iterations: int(1, 1000).default(12),
  slice: num(-4, 4).default(0),
  bailout: num(1, 1e6, { exclusiveMin: true }).default(4),
});
export type QuaternionJuliaParams = z.output<typeof quaternionJuliaSchema>;

export const quaternionJulia: DistanceFractalPlugin<typeof quaternionJuliaSchema> = {
  id: 'quaternionJulia',
  kind: 'distance',
  label: 'Quaternion Julia',
  description: 'q ← q² + c in the quaternions, a 3D slice of the 4D set at the chosen fourth component.',
  schema: quaternionJuliaSchema,
  interpolation: { c: 'linear', iterations: 'step', slice: 'linear', bailout: 'log' },
  methods: ['rayMarch'],
  defaultColoring: 'surface',
  iterations: (p) => p.iterations,
  shader: (p) => ({
    chunks: ['distance/quaternionJulia'],
    uniforms: {
      f_c: p.c,
      f_iterations: p.iterations,
      f_slice: p.slice,
      f_bailout2: p.bailout * p.bailout,
      f_bound: quaternionJulia.bound(p),
    },
  }),
  // |q|² − |c| > |q| beyond R = (1 + √(1 + 4|c|))/2: such orbits grow for ever, whatever the slice.
  bound: (p) => (1 + Math.sqrt(1 + 4 * Math.hypot(...p.c))) / 2 + 1e-6,
  defaultRender: {
    method: 'rayMarch',
    camera: { position: [0, 0.8, 3.2], target: [0, 0, 0], up: [0, 1, 0], fov: 45 },
  },
  distance: (p) => {
    const [ca, cb, cc, cd] = p.c;
    const bailout2 = p.bailout * p.bailout;
    return (x, y, zz) => {
      let a = x;
      let b = y;
      let c = zz;
      let d = p.slice;
      // q′ starts at 1: the slice point is the variable.
      let da = 1;
      let db = 0;
      let dc = 0;
      let dd = 0;
      for (let n = 0; n < p.iterations; n++) {
        // q′ ← 2·q·q′ (Hamilton product), before q moves on.
        const na = 2 * (a * da - b * db - c * dc - d * dd);
        const nb = 2 * (a * db + b * da + c * dd - d * dc);
        const nc = 2 * (a * dc - b * dd + c * da + d * db);
        const nd = 2 * (a * dd + b * dc - c * db + d * da);
        da = na;
        db = nb;
        dc = nc;
        dd = nd;
        const qa = a * a - b * b - c * c - d * d + ca;
        b = 2 * a * b + cb;
        c = 2 * a * c + cc;
        d = 2 * a * d + cd;
        a = qa;
        if (a * a + b * b + c * c + d * d > bailout2) break;
      }
      const r = Math.sqrt(a * a + b * b + c * c + d * d);
      const dr = Math.sqrt(da * da + db * db + dc * dc + dd * dd);
      // q′ = 0 only when the orbit hits q = 0 (a critical point): call it the surface, not a step to infinity.
      if (r === 0) return -1;
      return dr > 0 ? (0.5 * r * Math.log(r)) / dr : 0;
    };
  },
};
