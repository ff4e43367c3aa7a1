import { z } from '../../schema/zod.ts';
import { complexNumber, fixedLimit, int, iterationLimit, num, oneOf } from '../../schema/fields.ts';
import type { EscapeChannels, EscapeFractalPlugin, Uniforms } from '../../plugins/types.ts';
import { cmul, cpowi, type Complex } from './complex.ts';
import { powerRoots, rootSet, type RootSet } from './newtonRoots.ts';
import { orbitShaderSlots } from './orbit.ts';

/**
 * Newton basin: z ← z − a·f(z)/f′(z) from z = the point, for f(z) = z^p + C (mode "power") or for a polynomial
 * given by its roots (mode "roots"; a repeated root is a multiple root). The paper prints the power step as
 * a·(z^p + C)/(p·z^(p−1)), leaving out the leading "z −"; this is the Newton step it means.
 *
 * Channels: count = iterations to converge (−1 if none), cls = index of the root (roots ordered by argument
 * in [0, 2π)), −1 for none (an attracting cycle, a vanishing derivative, divergence, the iteration cap),
 * nu = a continuous convergence count, trap = distance of the last iterate to the nearest root. The CPU
 * reference marks every non-converging end but the cap `proven`: only a point that ran out of iterations
 * could still converge with more, which is what an auto limit (`iterations: "auto"`) raises for.
 */

export const NEWTON_MODES = ['power', 'roots'] as const;

const cubeRootsOfUnity: Complex[] = [
  [1, 0],
  [-0.5, Math.sqrt(3) / 2],
  [-0.5, -Math.sqrt(3) / 2],
];

export const newtonSchema = z.strictObject({
  type: z.literal('newton'),
  mode: oneOf(NEWTON_MODES).default('power'),
  /** f(z) = z^power + c in mode "power" */
  power: int(2, 32).default(3),
  c: complexNumber.default([-1, 0]),
  /** f(z) = Π (z − root) in mode "roots"; a root listed twice is a double root */
  roots: z
    .array(complexNumber, { error: 'expected a list of roots [[re, im], ...]' })
    .min(1, { error: 'expected at least 1 root' })
    .max(16, { error: 'expected at most 16 roots' })
    .default(() => cubeRootsOfUnity.map((r): Complex => [r[0], r[1]])),
  /** the relaxation a of z ← z − a·f/f′ */
  relaxation: complexNumber.default([1, 0]),
  iterations: iterationLimit(100_000),
  /** converged within tolerance · max(1, |root|) of a root */
  tolerance: num(1e-9, 0.1).default(1e-5),
});
export type NewtonParams = z.output<typeof newtonSchema>;

/**
 * Limits shared by the GPU chunk (as defines) and the CPU reference, chosen for float32:
 * - log2Max: C·z^(1−p) is formed as 2^(log2|C| + (1−p)·log2|z|) clamped here (2^57 ≈ 1.4e17), so it neither
 *   overflows (z^16 is 3e39 at |z| = 300, past float32's 3.4e38) nor blows up where the derivative vanishes;
 * - far: an iterate beyond this diverged (a relaxation |1 − a/p| > 1 pushes z out); below it |z|² is finite,
 *   so distances can be compared squared;
 * - stall: a step below this (relative) is at float32's resolution; tolerances finer than float32 can reach
 *   end here, classified if within a root's capture radius;
 * - tiny2: |z|² below this is the critical point z = 0 of z^p + C, where the step is undefined.
 */
export const NEWTON_LIMITS = { log2Max: 57, far: 1e18, stall: 1e-6, tiny2: 1e-36 } as const;

/** Everything a Newton pixel needs, computed once per scene. */
export interface NewtonSetup extends RootSet {
  readonly mode: NewtonParams['mode'];
  readonly power: number;
  readonly a: Complex;
  /** C / |C|, and log2 |C| (−∞ for C = 0) */
  readonly cUnit: Complex;
  readonly log2AbsC: number;
  readonly iterations: number;
}

export function newtonSetup(p: NewtonParams): NewtonSetup {
  const points = p.mode === 'power' ? powerRoots(p.power, p.c) : p.roots;
  const absC = Math.hypot(p.c[0], p.c[1]);
  return {
    ...rootSet(points, p.tolerance),
    mode: p.mode,
    power: p.power,
    a: [p.relaxation[0], p.relaxation[1]],
    cUnit: absC === 0 ? [0, 0] : [p.c[0] / absC, p.c[1] / absC],
    log2AbsC: absC === 0 ? -Infinity : Math.log2(absC),
    iterations: fixedLimit(p.iterations),
  };
}

/** Index of the nearest root and its squared distance (the GPU's newtonNearest). */
function nearestRoot(s: NewtonSetup, x: number, y: number): [number, number] {
  let best = 0;
  let d2 = Infinity;
  for (let k = 0; k < s.roots.length; k++) {
    const wx = x - s.roots[k]![0];
    const wy = y - s.roots[k]![1];
    const dk = wx * wx + wy * wy;
    if (dk < d2) {
      d2 = dk;
      best = k;
    }
  }
  return [best, d2];
}

/** The step a·f/f′ at z, or undefined where it is not defined (the derivative vanishes). */
function newtonStep(s: NewtonSetup, x: number, y: number): Complex | undefined {
  if (s.mode === 'roots') {
    // f′/f = Σ m_k / (z − r_k): no powers, so nothing overflows and a multiple root converges to full precision.
    let sx = 0;
    let sy = 0;
    for (let k = 0; k < s.roots.length; k++) {
      const wx = x - s.roots[k]![0];
      const wy = y - s.roots[k]![1];
      const w2 = wx * wx + wy * wy;
      sx += (s.multiplicity[k]! * wx) / w2;
      sy -= (s.multiplicity[k]! * wy) / w2;
    }
    if (sx === 0 && sy === 0) return undefined;
    const s2 = sx * sx + sy * sy;
    // a / S
    return [(s.a[0] * sx + s.a[1] * sy) / s2, (s.a[1] * sx - s.a[0] * sy) / s2];
  }
  // f/f′ = (z + C·z^(1−p)) / p, with C·z^(1−p) = |C|·|z|^(1−p) · (C/|C|)·conj(z/|z|)^(p−1).
  const r2 = x * x + y * y;
  if (r2 < NEWTON_LIMITS.tiny2) return undefined;
  const magnitude = 2 ** Math.min(s.log2AbsC + (1 - s.power) * 0.5 * Math.log2(r2), NEWTON_LIMITS.log2Max);
  const inv = 1 / Math.sqrt(r2);
  const [ux, uy] = cpowi(x * inv, -y * inv, s.power - 1);
  const [wx, wy] = cmul(s.cUnit[0], s.cUnit[1], ux, uy);
  return cmul(s.a[0], s.a[1], (x + magnitude * wx) / s.power, (y + magnitude * wy) / s.power);
}

/** One pixel, in double precision, with the GPU chunk's rules. */
export function newtonPixel(s: NewtonSetup, px: number, py: number, orbitTrap = false): EscapeChannels {
  let x = px;
  let y = py;
  // With an orbit-trap coloring the trap channel is the orbit's minimum |z|, as for the other fractals.
  let minAbs = Math.hypot(x, y);
  let [k, d2] = nearestRoot(s, x, y);
  const done = (count: number, nu: number): EscapeChannels => ({
    count,
    cls: k,
    nu,
    trap: orbitTrap ? minAbs : Math.sqrt(d2),
  });
  if (d2 <= s.tolerance[k]! ** 2) return done(0, 0);
  // Brent's cycle detection: an orbit that repeats exactly can never converge, so stopping changes nothing.
  let savedX = x;
  let savedY = y;
  let since = 0;
  let window = 8;
  // every stop before the cap is final: a higher cap would stop there too, with the same channels
  let final = false;
  for (let n = 1; n <= s.iterations; n++) {
    const step = newtonStep(s, x, y);
    if (!step) {
      final = true;
      break;
    }
    const nx = x - step[0];
    const ny = y - step[1];
    if (!(Math.max(Math.abs(nx), Math.abs(ny)) < NEWTON_LIMITS.far)) {
      final = true;
      break;
    }
    const prevX = x;
    const prevY = y;
    x = nx;
    y = ny;
    minAbs = Math.min(minAbs, Math.hypot(x, y));
    [k, d2] = nearestRoot(s, x, y);
    const tol2 = s.tolerance[k]! ** 2;
    const stalled =
      step[0] * step[0] + step[1] * step[1] <= NEWTON_LIMITS.stall ** 2 * Math.max(1, x * x + y * y);
    if (d2 <= tol2) {
      // Continuous count: where log(distance) crosses log(tolerance) between the last two iterates.
      const lp = Math.log((prevX - s.roots[k]![0]) ** 2 + (prevY - s.roots[k]![1]) ** 2);
      const den = lp - Math.log(Math.max(d2, NEWTON_LIMITS.tiny2));
      const frac = den > 0 ? Math.min(Math.max((lp - Math.log(tol2)) / den, 0), 1) : 1;
      return done(n, n - 1 + frac);
    }
    if (stalled) {
      if (d2 <= s.capture[k]! ** 2) return done(n, n);
      final = true;
      break;
    }
    if (x === savedX && y === savedY) {
      final = true;
      break;
    }
    if (++since === window) {
      savedX = x;
      savedY = y;
      since = 0;
      window *= 2;
    }
  }
  return {
    count: -1,
    cls: -1,
    nu: -1,
    trap: orbitTrap ? minAbs : Math.min(Math.sqrt(d2), NEWTON_LIMITS.far),
    ...(final ? { proven: true as const } : {}),
  };
}

/** A float literal GLSL accepts for every finite value (`5.7e+1`, `1e-6`). */
function glslFloat(v: number): string {
  return v.toExponential();
}

export const newton: EscapeFractalPlugin<typeof newtonSchema> = {
  id: 'newton',
  kind: 'escape',
  label: 'Newton basin',
  description:
    'Newton’s method z ← z − a·f/f′ for z^p + C or a polynomial given by its roots; colored by the root reached.',
  schema: newtonSchema,
  interpolation: {
    mode: 'step',
    power: 'step',
    c: 'linear',
    roots: 'step',
    relaxation: 'linear',
    iterations: 'step',
    tolerance: 'log',
  },
  methods: ['complexPlot'],
  defaultColoring: 'root',
  iterations: (p) => p.iterations,
  autoDefault: { since: 4, formerly: 100 },
  withLimit: (p, iterations) => ({ ...p, iterations }),
  shader: (p, ctx) => {
    const s = newtonSetup(p);
    const trap = ctx.needs.includes('trap');
    const modeUniforms: Uniforms =
      s.mode === 'roots'
        ? { f_mult: s.multiplicity }
        : {
            f_power: s.power,
            f_cUnit: s.cUnit,
            f_log2AbsC: Number.isFinite(s.log2AbsC) ? s.log2AbsC : -1e30,
          };
    return {
      chunks: ['complex/math', 'fractal/newton'],
      defines: {
        F_NEWTON_ROOTS: s.mode === 'roots',
        F_POWER: s.mode === 'power' ? s.power : 0,
        F_ROOT_COUNT: s.roots.length,
        F_ORBIT_TRAP: trap,
        NEWTON_LOG2_MAX: glslFloat(NEWTON_LIMITS.log2Max),
        NEWTON_FAR: glslFloat(NEWTON_LIMITS.far),
        NEWTON_STALL2: glslFloat(NEWTON_LIMITS.stall ** 2),
        NEWTON_TINY2: glslFloat(NEWTON_LIMITS.tiny2),
      },
      slots: orbitShaderSlots(ctx.needs),
      uniforms: {
        f_roots: s.roots,
        // squared: the chunk compares squared distances
        f_rootTol2: s.tolerance.map((t) => t * t),
        f_capture2: s.capture.map((c) => c * c),
        f_a: s.a,
        f_iterations: s.iterations,
        ...modeUniforms,
      },
    };
  },
  reference: (p, ctx) => {
    const s = newtonSetup(p);
    const trap = ctx.needs.includes('trap');
    return (x: number, y: number) => newtonPixel(s, x, y, trap);
  },
};
