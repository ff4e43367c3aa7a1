import type { DeepPlane } from '../../plugins/types.ts';
import { bitLength, decimalToFixed, numberToFixed } from '../numbers/bigFixed.ts';

/**
 * The reference orbit of perturbation rendering: Z_0..Z_N computed at arbitrary precision (BigInt fixed
 * point) and stored as complex numbers with a shared extended exponent, Z_n = (mx, my) · 2^e with
 * max(|mx|, |my|) in [1, 2), so an orbit passing 1e-400 from zero keeps its digits.
 *
 * Parameter plane: orbit A starts at Z_0 = 0 with c = the view center; rebasing returns to it.
 * Dynamical plane: orbit A starts at the view center, and rebasing uses orbit B, the critical orbit (from 0), because
 * a rebased delta is the whole value z, which is only small relative to an orbit that starts at 0.
 */
export interface OrbitRequest {
  readonly plane: DeepPlane;
  readonly power: number;
  /** decimal strings, never rounded to doubles on the way */
  readonly center: readonly [string, string];
  /** the fixed c of the dynamical plane */
  readonly c?: readonly [number, number];
  readonly maxiter: number;
  readonly bailout: number;
  /** fractional bits of the fixed point */
  readonly bits: number;
}

export interface OrbitArrays {
  /** number of stored points, Z_0..Z_{length-1} */
  readonly length: number;
  readonly mx: Float64Array;
  readonly my: Float64Array;
  readonly e: Int32Array;
}

export interface ReferenceOrbit {
  readonly main: OrbitArrays;
  /** orbit used after a rebase (the same object as `main` on the parameter plane) */
  readonly rebase: OrbitArrays;
  readonly ms: number;
}

/** Exponent of an exact zero: far below anything a view reaches, so alignment shifts it to nothing. */
export const ZERO_EXP = -(2 ** 28);

/** Fractional bits a view needs: the pixel size's binary exponent plus guard bits. */
export function orbitBits(pixelExp2: number): number {
  return Math.max(64, Math.ceil(-pixelExp2) + 64);
}

function computeOrbit(
  zx0: bigint,
  zy0: bigint,
  cx: bigint,
  cy: bigint,
  power: number,
  maxiter: number,
  bailout: number,
  F: number,
): OrbitArrays {
  const cap = maxiter + 1;
  const mx = new Float64Array(cap);
  const my = new Float64Array(cap);
  const e = new Int32Array(cap);
  const bf = BigInt(F);
  const bf1 = BigInt(F - 1);
  // escape test on a 30-bit view of the values: exact enough for |Z|² > bailout²
  const probe = BigInt(Math.max(0, F - 30));
  const scale = 2 ** -(F - Number(probe));
  const limit = bailout * bailout;
  let x = zx0;
  let y = zy0;
  let n = 0;
  for (;;) {
    store(x, y, F, mx, my, e, n);
    const fx = Number(x >> probe) * scale;
    const fy = Number(y >> probe) * scale;
    if (fx * fx + fy * fy > limit || n === maxiter) break;
    if (power === 2) {
      const xx = x * x;
      const yy = y * y;
      const xy = x * y;
      x = ((xx - yy) >> bf) + cx;
      y = (xy >> bf1) + cy;
    } else {
      let rx = x;
      let ry = y;
      for (let k = 1; k < power; k++) {
        const tx = (rx * x - ry * y) >> bf;
        ry = (rx * y + ry * x) >> bf;
        rx = tx;
      }
      x = rx + cx;
      y = ry + cy;
    }
    n++;
  }
  const length = n + 1;
  return { length, mx: mx.subarray(0, length), my: my.subarray(0, length), e: e.subarray(0, length) };
}

/** Stores x, y (fixed point, F bits) as a normalized extended-exponent pair at index n. */
function store(
  x: bigint,
  y: bigint,
  F: number,
  mx: Float64Array,
  my: Float64Array,
  e: Int32Array,
  n: number,
): void {
  const len = Math.max(bitLength(x), bitLength(y));
  if (len === 0) {
    mx[n] = 0;
    my[n] = 0;
    e[n] = ZERO_EXP;
    return;
  }
  const sh = len - 54;
  const xs = sh > 0 ? x >> BigInt(sh) : x << BigInt(-sh);
  const ys = sh > 0 ? y >> BigInt(sh) : y << BigInt(-sh);
  mx[n] = Number(xs) * 2 ** -53;
  my[n] = Number(ys) * 2 ** -53;
  e[n] = len - 1 - F;
}

export function referenceOrbit(req: OrbitRequest): ReferenceOrbit {
  const start = performance.now();
  const F = req.bits;
  const px = decimalToFixed(req.center[0], F);
  const py = decimalToFixed(req.center[1], F);
  const power = Math.round(req.power);
  if (req.plane === 'parameter') {
    const main = computeOrbit(0n, 0n, px, py, power, req.maxiter, req.bailout, F);
    return { main, rebase: main, ms: performance.now() - start };
  }
  const c = req.c ?? [0, 0];
  const cx = numberToFixed(c[0], F);
  const cy = numberToFixed(c[1], F);
  const main = computeOrbit(px, py, cx, cy, power, req.maxiter, req.bailout, F);
  const rebase = computeOrbit(0n, 0n, cx, cy, power, req.maxiter, req.bailout, F);
  return { main, rebase, ms: performance.now() - start };
}
