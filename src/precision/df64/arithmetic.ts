import type { DeepPlane } from '../../plugins/types.ts';
import { splitDouble } from './scene.ts';

/**
 * The df64 escape-time program on the CPU, operation by operation as `shaders/complex/df64.glsl`,
 * `shaders/fractal/escapeDf64.glsl` and `shaders/method/complexPlotDf64.glsl` do it on the GPU: every
 * float32 operation is one Math.fround (rounding a double result to float32 gives the correctly rounded
 * float32 result for +, −, ×, so this is the GPU's arithmetic as long as the GPU fuses nothing). The tests
 * check the GPU algorithm with it, and the accuracy benchmark can score df64 at reference samples with it.
 *
 * A df64 is a pair [hi, lo] of float32 values, value hi + lo (about 48 significant bits).
 */
export { splitDouble };
export type Df64 = readonly [number, number];
/** A complex df64: [re, im]. */
export type ComplexDf64 = readonly [Df64, Df64];

const f = Math.fround;

/** a + b = s + e exactly, given |a| ≥ |b| (or a = 0). */
export function quickTwoSum(a: number, b: number): Df64 {
  const s = f(a + b);
  return [s, f(b - f(s - a))];
}

/** a + b = s + e exactly (Knuth). */
export function twoSum(a: number, b: number): Df64 {
  const s = f(a + b);
  const bb = f(s - a);
  return [s, f(f(a - f(s - bb)) + f(b - bb))];
}

/** a = hi + lo with 12-bit halves (Dekker's split by 2^12 + 1). */
export function split(a: number): Df64 {
  const c = f(4097 * a);
  const hi = f(c - f(c - a));
  return [hi, f(a - hi)];
}

/** a · b = p + e exactly (Dekker, no fma). */
export function twoProd(a: number, b: number): Df64 {
  const p = f(a * b);
  const [ah, al] = split(a);
  const [bh, bl] = split(b);
  return [p, f(f(f(f(f(ah * bh) - p) + f(ah * bl)) + f(al * bh)) + f(al * bl))];
}

/** a² = p + e exactly. */
export function twoSqr(a: number): Df64 {
  const p = f(a * a);
  const [ah, al] = split(a);
  return [p, f(f(f(f(ah * ah) - p) + f(f(2 * ah) * al)) + f(al * al))];
}

export function df64Add(a: Df64, b: Df64): Df64 {
  const s = twoSum(a[0], b[0]);
  const t = twoSum(a[1], b[1]);
  const u = quickTwoSum(s[0], f(s[1] + t[0]));
  return quickTwoSum(u[0], f(u[1] + t[1]));
}

export function df64Mul(a: Df64, b: Df64): Df64 {
  const p = twoProd(a[0], b[0]);
  return quickTwoSum(p[0], f(p[1] + f(f(a[0] * b[1]) + f(a[1] * b[0]))));
}

export function df64Sqr(a: Df64): Df64 {
  const p = twoSqr(a[0]);
  return quickTwoSum(p[0], f(p[1] + f(f(2 * a[0]) * a[1])));
}

const neg = (a: Df64): Df64 => [-a[0], -a[1]];
const scale = (k: number, a: Df64): Df64 => [f(k * a[0]), f(k * a[1])];

function df64Less(a: Df64, b: Df64): boolean {
  return a[0] < b[0] || (a[0] === b[0] && a[1] < b[1]);
}

export function cdfAdd(a: ComplexDf64, b: ComplexDf64): ComplexDf64 {
  return [df64Add(a[0], b[0]), df64Add(a[1], b[1])];
}

export function cdfMul(a: ComplexDf64, b: ComplexDf64): ComplexDf64 {
  return [
    df64Add(df64Mul(a[0], b[0]), neg(df64Mul(a[1], b[1]))),
    df64Add(df64Mul(a[0], b[1]), df64Mul(a[1], b[0])),
  ];
}

export function cdfSqr(a: ComplexDf64): ComplexDf64 {
  return [df64Add(df64Sqr(a[0]), neg(df64Sqr(a[1]))), scale(2, df64Mul(a[0], a[1]))];
}

/** z^n, integer n ≥ 1, by repeated squaring in the shader's order. */
export function cdfPowi(z: ComplexDf64, n: number): ComplexDf64 {
  if (n === 2) return cdfSqr(z);
  let r: ComplexDf64 = [
    [1, 0],
    [0, 0],
  ];
  let b = z;
  let k = n;
  while (k > 0) {
    if ((k & 1) === 1) r = cdfMul(r, b);
    k >>= 1;
    if (k > 0) b = cdfSqr(b);
  }
  return r;
}

/** a / b, as `df64Div` in `shaders/complex/df64Div.glsl`: the high parts' quotient and one correction. */
export function df64Div(a: Df64, b: Df64): Df64 {
  const q1 = f(a[0] / b[0]);
  const r = df64Add(a, neg(df64Mul([q1, 0], b)));
  return quickTwoSum(q1, f(r[0] / b[0]));
}

/** a / b, as `cdfDiv`: a·conj(b) / |b|² scaled by a power of two near 1/max(|Re b|, |Im b|); b = 0 gives 0. */
export function cdfDiv(a: ComplexDf64, b: ComplexDf64): ComplexDf64 {
  const s = Math.max(Math.abs(b[0][0]), Math.abs(b[1][0]));
  if (s === 0)
    return [
      [0, 0],
      [0, 0],
    ];
  const k = 2 ** -Math.min(126, Math.max(-126, Math.floor(Math.log2(s))));
  const sa = [scale(k, a[0]), scale(k, a[1])] as const;
  const sb = [scale(k, b[0]), scale(k, b[1])] as const;
  const d = df64Add(df64Sqr(sb[0]), df64Sqr(sb[1]));
  const re = df64Add(df64Mul(sa[0], sb[0]), df64Mul(sa[1], sb[1]));
  const im = df64Add(df64Mul(sa[1], sb[0]), neg(df64Mul(sa[0], sb[1])));
  return [df64Div(re, d), df64Div(im, d)];
}

/**
 * A map's df64 step in place of z^power + c: z ← step(z, c, n) at the 1-based iteration n, with `logPower`
 * the log of its growth exponent (the smooth count's divisor, as the program's ESCAPE_LOG_POWER).
 */
export interface Df64Map {
  step(z: ComplexDf64, c: ComplexDf64, n: number): ComplexDf64;
  readonly logPower: number;
}

export interface Df64Params {
  readonly plane: DeepPlane;
  /** integer ≥ 2 */
  readonly power: number;
  /** a step other than z^power + c (then `power` and `interiorCheck` are not read) */
  readonly map?: Df64Map;
  readonly maxiter: number;
  readonly bailout: number;
  /** the fixed c of the dynamical plane */
  readonly c?: readonly [number, number];
  /** parameter plane, power 2: skip the main cardioid and period-2 bulb (the shader's F_INTERIOR_CHECK) */
  readonly interiorCheck?: boolean;
  /** stop on an exact repetition of the orbit (F_PERIODICITY) */
  readonly periodicity?: boolean;
  /** compute the orbit-trap channel (min |z_n|); else trap is 0, as without the trap slots */
  readonly trap?: boolean;
}

export interface Df64Channels {
  readonly count: number;
  readonly cls: number;
  readonly nu: number;
  readonly trap: number;
}

/**
 * The float32 offset (u·s, v·s rotated) of pixel (i, j) from the center, as `method/complexPlotDf64`
 * computes it from its float32 uniforms.
 */
export function df64Offset(
  i: number,
  j: number,
  width: number,
  height: number,
  viewScale: string | number,
  rotation = 0,
): readonly [number, number] {
  const s = f(Number(viewScale) / height);
  const cos = f(Math.cos(rotation));
  const sin = f(Math.sin(rotation));
  const u = f(f(i + 0.5 - 0.5 * width) * s);
  const v = f(f(0.5 * height - j - 0.5) * s);
  return [f(f(u * cos) - f(v * sin)), f(f(u * sin) + f(v * cos))];
}

/** 3.4e38 as the shader writes it (rounded to float32, as its literal is). */
const FLOAT_MAX = f(3.4e38);

/** One pixel of the df64 program: center as decimal strings, offset from `df64Offset`. */
export function df64Pixel(
  params: Df64Params,
  center: readonly [string, string],
  offset: readonly [number, number],
): Df64Channels {
  const point: ComplexDf64 = [
    df64Add(splitDouble(Number(center[0])), [offset[0], 0]),
    df64Add(splitDouble(Number(center[1])), [offset[1], 0]),
  ];
  const p = Math.round(params.power);
  const b2 = f(params.bailout * params.bailout);
  const logBailout = f(Math.log(params.bailout));
  const logPower = f(params.map ? params.map.logPower : Math.log(p));
  const paramPlane = params.plane === 'parameter';
  const c: ComplexDf64 = paramPlane
    ? point
    : [splitDouble(params.c?.[0] ?? 0), splitDouble(params.c?.[1] ?? 0)];
  const bounded: Df64Channels = { count: -1, cls: 1, nu: -1, trap: 0 };

  if (paramPlane && !params.map && params.interiorCheck && p === 2) {
    const xq = df64Add(c[0], [-0.25, 0]);
    const y2 = df64Sqr(c[1]);
    const q = df64Add(df64Sqr(xq), y2);
    if (df64Less(df64Mul(q, df64Add(q, xq)), scale(0.25, y2))) return bounded;
    if (df64Less(df64Add(df64Sqr(df64Add(c[0], [1, 0])), y2), [0.0625, 0])) return bounded;
  }

  let z: ComplexDf64 = paramPlane
    ? [
        [0, 0],
        [0, 0],
      ]
    : point;
  let trap = 1e30;
  const trapOf = (): number => (params.trap ? f(trap) : 0);
  if (!paramPlane) {
    const r2 = f(f(z[0][0] * z[0][0]) + f(z[1][0] * z[1][0]));
    trap = Math.min(trap, f(Math.sqrt(r2)));
    if (!(r2 <= b2)) {
      return {
        count: 0,
        cls: 0,
        nu: f(-Math.log((0.5 * Math.log(r2)) / logBailout) / logPower),
        trap: trapOf(),
      };
    }
  }
  let saved = z;
  let since = 0;
  let window = 8;
  for (let n = 1; n <= params.maxiter; n++) {
    z = params.map ? params.map.step(z, c, n) : cdfAdd(cdfPowi(z, p), c);
    const r2raw = f(f(z[0][0] * z[0][0]) + f(z[1][0] * z[1][0]));
    // an overflow (inf, or NaN from inf − inf) counts as the largest float, as in the shader
    const r2 = r2raw <= FLOAT_MAX ? r2raw : FLOAT_MAX;
    trap = Math.min(trap, f(Math.sqrt(r2)));
    if (r2 > b2) {
      const nu = n - Math.log((0.5 * Math.log(r2)) / logBailout) / logPower;
      return { count: n, cls: 0, nu: f(nu), trap: trapOf() };
    }
    if (params.periodicity) {
      if (sameComplex(z, saved)) break;
      since++;
      if (since === window) {
        saved = z;
        since = 0;
        window *= 2;
      }
    }
  }
  return { ...bounded, trap: trapOf() };
}

function sameComplex(a: ComplexDf64, b: ComplexDf64): boolean {
  return a[0][0] === b[0][0] && a[0][1] === b[0][1] && a[1][0] === b[1][0] && a[1][1] === b[1][1];
}
