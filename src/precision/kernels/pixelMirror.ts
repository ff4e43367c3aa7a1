import type { DeepPlane } from '../../plugins/types.ts';
import { trailingZeros, type BlaPair } from '../bla/linearBla.ts';
import {
  BACKWARD_LIMIT,
  BLA_MIN_LEVEL,
  BLA_ROUNDINGS,
  REBASE_ROUNDINGS,
  STEP_ROUNDINGS,
} from '../pipeline/limits.ts';
import { ZERO_EXP, type OrbitArrays, type ReferenceOrbit } from '../orbit/referenceOrbit.ts';

/**
 * Perturbation iteration of one pixel on the CPU: z_n = Z_m + δ_n with δ a complex number sharing one
 * extended exponent (mantissa pair · 2^e), so deltas below 1e-38 (float32) and 1e-308 (double) work.
 *
 * - `f32` mirrors `shaders/deep/perturbation.glsl` operation by operation (Math.fround after every
 *   operation, float32 flush below 2^-126): the benchmark and the tests measure the GPU algorithm with it.
 * - `f64` is the same algorithm with double mantissas: the accurate mode, and the correction of pixels the
 *   float32 pass marks unreliable.
 *
 * Rebasing (Zhuoran): when |z| < |δ|, or the reference orbit ends, continue from the start of the rebase
 * orbit with δ = z. Bilinear approximation (`precision/bla/linearBla.ts`) skips runs of iterations where it is valid.
 *
 * Reliability by backward error: the computed orbit is, to first order, the exact orbit of a point c' near
 * the pixel's c, and its count is count(c'). A rounding error η committed at iteration k moves z_n as a shift
 * of c by η / (dz_k/dc) would, so β = |c' − c| accumulates η_k / |dz_k/dc| over the steps (the derivative is
 * iterated alongside: D ← p z^(p−1) D + 1, a BLA step D ← A·D + B). Independent roundings add in
 * quadrature (the probabilistic model of Higham and Mary). A pixel is unreliable when β exceeds
 * `BACKWARD_LIMIT` pixels: its count may then differ from the count anywhere in its own neighbourhood.
 * This is what catches long parabolic crawls (10^6 steps of float32 rounding) and cancelling rebases, and
 * it leaves alone chaotic orbits whose z drifts while c' stays put (their counts are right).
 */
export type DeltaPrecision = 'f32' | 'f64';

export interface PerturbParams {
  readonly plane: DeepPlane;
  readonly power: number;
  readonly maxiter: number;
  readonly bailout: number;
}

export interface PixelResult {
  readonly count: number;
  readonly cls: number;
  readonly nu: number;
  /** minimum |z_n| over the orbit (the orbit-trap channel) */
  readonly trap: number;
  /** the backward error says the count may be off (see above) */
  readonly unreliable: boolean;
  /** backward error β in pixels */
  readonly backward: number;
  /** loop steps taken: single iterations plus BLA skips */
  readonly steps: number;
  /** of those, BLA skips */
  readonly skips: number;
  /** rebases to the rebase orbit's start */
  readonly rebases: number;
  /** single iterations where |δ|² > |Z|²/256: where δ is within a few bits of z itself */
  readonly departed: number;
}

/** Unit roundoff of float32 deltas and of double deltas. */
const U32 = 2 ** -24;
const U64 = 2 ** -53;
const POW2_BIAS = 1100;
const POW2 = new Float64Array(2 * POW2_BIAS + 1);
for (let k = -POW2_BIAS; k <= POW2_BIAS; k++) POW2[k + POW2_BIAS] = 2 ** k;

const bits = new Float64Array(1);
const bitsHi = new Uint32Array(bits.buffer, 4, 1);

/** floor(log2 t) for t > 0 from the exponent bits. */
function exponentOf(t: number): number {
  bits[0] = t;
  const k = ((bitsHi[0]! >>> 20) & 0x7ff) - 1023;
  return k === -1023 ? Math.floor(Math.log2(t)) : k;
}

const identity = (x: number): number => x;

interface Arith {
  readonly r: (x: number) => number;
  /** 2^d, or 0 below the smallest normal (GPUs flush float32 subnormals) */
  pow2(d: number): number;
}

const F32: Arith = {
  r: Math.fround,
  pow2: (d) => (d < -126 ? 0 : POW2[Math.min(d, 127) + POW2_BIAS]!),
};
const F64: Arith = {
  r: identity,
  pow2: (d) => (d < -1022 ? 0 : POW2[Math.min(d, 1023) + POW2_BIAS]!),
};

/** A mutable extended-exponent complex number: (x, y) · 2^e, max(|x|, |y|) in [1, 2) or exactly zero. */
class FE {
  x = 0;
  y = 0;
  e = ZERO_EXP;
  set(x: number, y: number, e: number): this {
    const t = Math.max(Math.abs(x), Math.abs(y));
    if (t === 0 || !Number.isFinite(t)) {
      this.x = t === 0 ? 0 : x;
      this.y = t === 0 ? 0 : y;
      this.e = t === 0 ? ZERO_EXP : e;
      return this;
    }
    const k = exponentOf(t);
    const s = POW2[-k + POW2_BIAS]!;
    this.x = x * s;
    this.y = y * s;
    this.e = e + k;
    return this;
  }
  copy(o: FE): this {
    this.x = o.x;
    this.y = o.y;
    this.e = o.e;
    return this;
  }
}

export interface PixelOffset {
  /** δc = (x, y) · 2^e, normalized (see `offsetOf`) */
  readonly x: number;
  readonly y: number;
  readonly e: number;
}

/** Normalizes a pixel offset given as (x, y) · 2^e. */
export function offsetOf(x: number, y: number, e: number): PixelOffset {
  const fe = new FE().set(x, y, e);
  return { x: fe.x, y: fe.y, e: fe.e };
}

/** Squared-magnitude comparison |a| < |b| of two normalized values. */
function smaller(ax: number, ay: number, ae: number, bx: number, by: number, be: number): boolean {
  const d = ae - be;
  if (d < -3) return true;
  if (d > 3) return false;
  return (ax * ax + ay * ay) * POW2[2 * d + POW2_BIAS]! < bx * bx + by * by;
}

export function binomials(p: number): number[] {
  const b = [1];
  for (let k = 1; k <= p; k++) b.push((b[k - 1]! * (p - k + 1)) / k);
  return b;
}

export interface PerturbOptions {
  /** bilinear approximation of the orbit being iterated: `main` and (dynamical plane) `rebase` */
  readonly bla?: BlaPair;
  /**
   * Pixel size mant · 2^exp that the backward error is measured in; a lone point (no image) is taken as one
   * pixel of an image 1024 pixels from its reference.
   */
  readonly pixel?: { readonly mant: number; readonly exp: number };
}

/** Iterates one pixel; `dc` is its offset from the reference point. */
export function perturbPixel(
  orbit: ReferenceOrbit,
  params: PerturbParams,
  dc: PixelOffset,
  precision: DeltaPrecision,
  options: PerturbOptions = {},
): PixelResult {
  const f32 = precision === 'f32';
  const A = f32 ? F32 : F64;
  const u = f32 ? U32 : U64;
  const r = A.r;
  const p = Math.round(params.power);
  const paramPlane = params.plane === 'parameter';
  const maxiter = params.maxiter;
  const b2 = r(params.bailout * params.bailout);
  const logBailout = Math.log(params.bailout);
  const coef = binomials(p);
  const cx = r(dc.x);
  const cy = r(dc.y);
  const ce = dc.e;
  // the pixel size hm·2^he: β in pixels = |η| / (|D|·h)
  const pixel = options.pixel ?? { mant: Math.hypot(cx, cy) || 1, exp: ce - 10 };
  const hm = pixel.mant;
  const he = pixel.exp;

  let ref: OrbitArrays = orbit.main;
  let table = options.bla?.main;
  let m = 0;
  const d = new FE();
  if (!paramPlane) d.set(cx, cy, ce);
  // D = dz/dc (parameter plane, D_0 = 0) or dz/dz_0 (dynamical plane, D_0 = 1)
  const D = new FE();
  if (!paramPlane) D.set(1, 0, 0);
  const w = new FE();
  const acc = new FE();
  const zp = new FE();
  const t = new FE();
  const Z = new FE();
  const one = new FE().set(1, 0, 0);
  const t1 = new FE();
  const t2 = new FE();
  let beta2 = 0;
  let steps = 0;
  let skips = 0;
  let rebases = 0;
  let departed = 0;

  const zAt = (o: OrbitArrays, k: number, out: FE): FE => {
    out.x = r(o.mx[k]!);
    out.y = r(o.my[k]!);
    out.e = o.e[k]!;
    return out;
  };
  const add = (a: FE, b: FE, out: FE): FE => {
    if (a.e >= b.e) {
      const s = A.pow2(b.e - a.e);
      return out.set(r(a.x + r(b.x * s)), r(a.y + r(b.y * s)), a.e);
    }
    const s = A.pow2(a.e - b.e);
    return out.set(r(b.x + r(a.x * s)), r(b.y + r(a.y * s)), b.e);
  };
  const mul = (a: FE, b: FE, out: FE): FE =>
    out.set(r(r(a.x * b.x) - r(a.y * b.y)), r(r(a.x * b.y) + r(a.y * b.x)), a.e + b.e);
  /** max-norm magnitude of (x, y)·2^e relative to |D|·pixel, exponents taken apart so nothing overflows */
  const inD = (x: number, y: number, e: number): number => {
    const d = e - D.e - he;
    return Math.max(Math.abs(x), Math.abs(y)) * (d < -1100 ? 0 : 2 ** Math.min(d, 1100));
  };
  /**
   * Adds a rounding of k·u·(|a| + |b|) to β², in pixels, through max-norms (|v| ≤ √2 |v|∞) exactly as the GPU
   * program does.
   */
  const commit = (k: number, a: FE | null, b: FE | null): void => {
    const dm = Math.max(Math.abs(D.x), Math.abs(D.y));
    const s = (a ? inD(a.x, a.y, a.e) : 0) + (b ? inD(b.x, b.y, b.e) : 0);
    const v = dm === 0 ? (s === 0 ? 0 : Infinity) : (k * u * Math.SQRT2 * s) / (dm * hm);
    beta2 += v * v;
  };

  let r2 = 0;
  let trap = Infinity;
  let it = 0;
  // z_it = Z_m + δ: the escape and rebase tests shared by it = 0 (dynamical plane) and every step
  const test = (): boolean => {
    zAt(ref, m, Z);
    add(Z, d, w);
    const s = A.pow2(w.e);
    const fx = r(w.x * s);
    const fy = r(w.y * s);
    r2 = r(r(fx * fx) + r(fy * fy));
    trap = Math.min(trap, Math.sqrt(r2));
    if (r2 > b2) return true;
    // (not after the last iteration: a rebase there would only add rounding)
    if (it >= maxiter) return false;
    const end = m === ref.length - 1;
    if (end || smaller(w.x, w.y, w.e, d.x, d.y, d.e)) {
      // δ becomes Z + δ: that sum rounds, and Z itself is stored rounded
      commit(REBASE_ROUNDINGS, Z, w);
      rebases++;
      d.copy(w);
      ref = orbit.rebase;
      table = options.bla?.rebase;
      m = 0;
    }
    return false;
  };

  const result = (count: number): PixelResult => {
    const backward = Math.sqrt(beta2);
    const unreliable = !(backward < BACKWARD_LIMIT);
    const tally = { steps, skips, rebases, departed };
    if (count < 0) return { count: -1, cls: 1, nu: -1, trap, unreliable, backward, ...tally };
    const nu = count - Math.log((0.5 * Math.log(r2)) / logBailout) / Math.log(p);
    return { count, cls: 0, nu, trap, unreliable, backward, ...tally };
  };

  if (!paramPlane && test()) return result(0);
  const bA = new FE();
  const bB = new FE();
  while (it < maxiter) {
    steps++;
    // the longest valid BLA skip from m: levels grow while aligned, inside the table and valid
    let skip = -1;
    let skipLen = 0;
    const top = table && m >= 1 ? Math.min(table.levels, trailingZeros(m - 1) - BLA_MIN_LEVEL + 1) : 0;
    if (table && top > 0) {
      // a logarithm only where a skip may start (m − 1 aligned): three steps in four have none
      const s = m - 1;
      const logD = d.e + 0.5 * Math.log2(d.x * d.x + d.y * d.y);
      const logR = f32 ? table.logR32 : table.logR64;
      for (let k = 0; k < top; k++) {
        const lev = BLA_MIN_LEVEL + k;
        const j = s >> lev;
        if (j >= table.count[k]! || it + 2 ** lev > maxiter) break;
        const q = table.offset[k]! + j;
        if (!(logD < logR[q]!)) break;
        skip = q;
        skipLen = 2 ** lev;
      }
    }
    if (table && skip >= 0) {
      const q = skip;
      bA.x = r(table.ax[q]!);
      bA.y = r(table.ay[q]!);
      bA.e = table.ae[q]!;
      bB.x = r(table.bx[q]!);
      bB.y = r(table.by[q]!);
      bB.e = table.be[q]!;
      // δ ← A·δ + B·δc and D ← A·D + B
      mul(bA, d, t);
      mul(bA, D, zp);
      if (paramPlane) {
        add(zp, bB, D);
        zp.set(cx, cy, ce);
        mul(bB, zp, acc);
        add(t, acc, d);
      } else {
        D.copy(zp);
        d.copy(t);
      }
      // the skip's own roundings, and the terms its radius let it drop: at most u of each constituent
      // step's linear term, which the rest of the skip carries to u·|A·δ|, √l of them in quadrature
      commit(BLA_ROUNDINGS + Math.sqrt(skipLen), t, paramPlane ? acc : null);
      trap = Math.min(trap, table.minZ[q]!);
      skips++;
      m += skipLen;
      it += skipLen;
    } else {
      zAt(ref, m, Z);
      if (smaller(Z.x, Z.y, Z.e - 4, d.x, d.y, d.e)) departed++;
      // D ← p z^(p−1) D (+ 1), z = w from the last test (z_0 = 0 on the parameter plane: D_1 = 1)
      if (it === 0 && paramPlane) D.copy(one);
      else {
        zp.set(p, 0, 0);
        for (let k = 1; k < p; k++) mul(zp, w, zp);
        mul(zp, D, t);
        if (paramPlane) add(t, one, D);
        else D.copy(t);
      }
      if (p === 2) {
        // 2Zδ + δ² (+ δc), each term with its own exponent, summed at the largest
        const e1 = Z.e + d.e;
        const x1 = r(2 * r(r(Z.x * d.x) - r(Z.y * d.y)));
        const y1 = r(2 * r(r(Z.x * d.y) + r(Z.y * d.x)));
        const e2 = 2 * d.e;
        const x2 = r(r(d.x * d.x) - r(d.y * d.y));
        const y2 = r(2 * r(d.x * d.y));
        let emax = Math.max(e1, e2);
        if (paramPlane) emax = Math.max(emax, ce);
        const s1 = A.pow2(e1 - emax);
        const s2 = A.pow2(e2 - emax);
        let sx = r(r(x1 * s1) + r(x2 * s2));
        let sy = r(r(y1 * s1) + r(y2 * s2));
        if (paramPlane) {
          const s3 = A.pow2(ce - emax);
          sx = r(sx + r(cx * s3));
          sy = r(sy + r(cy * s3));
        }
        d.set(sx, sy, emax);
        commit(STEP_ROUNDINGS, t1.set(x1, y1, e1), t2.set(x2, y2, e2));
      } else {
        // Σ_k binom(p, k) Z^(p−k) δ^k by Horner in δ: acc ← binom(p, k) Z^(p−k) + δ·acc
        acc.set(1, 0, 0);
        for (let k = p - 1; k >= 1; k--) {
          zp.set(coef[k]!, 0, 0);
          for (let j = 0; j < p - k; j++) mul(zp, Z, zp);
          mul(d, acc, t);
          add(zp, t, acc);
        }
        mul(d, acc, t);
        if (paramPlane) {
          zp.set(cx, cy, ce);
          add(t, zp, d);
        } else d.copy(t);
        commit(STEP_ROUNDINGS * p, t, null);
      }
      m++;
      it++;
    }
    if (test()) return result(it);
  }
  return result(-1);
}
