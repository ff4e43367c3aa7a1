import { ZERO_EXP, type OrbitArrays, type ReferenceOrbit } from './referenceOrbit.ts';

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
 * orbit with δ = z. A rebase that cancels more than `lossBits` bits of Z + δ makes the pixel unreliable.
 */
export type DeltaPrecision = 'f32' | 'f64';

export interface PerturbParams {
  readonly fractal: 'mandelbrot' | 'julia';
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
  /** a rebase cancelled too many bits: the float32 result may be off */
  readonly unreliable: boolean;
}

/** Bits a float32 rebase may cancel before the pixel counts as unreliable (the GPU uses the same). */
export const F32_LOSS_BITS = 12;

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

function binomials(p: number): number[] {
  const b = [1];
  for (let k = 1; k <= p; k++) b.push((b[k - 1]! * (p - k + 1)) / k);
  return b;
}

/** Iterates one pixel; `dc` is its offset from the reference point. */
export function perturbPixel(
  orbit: ReferenceOrbit,
  params: PerturbParams,
  dc: PixelOffset,
  precision: DeltaPrecision,
  lossBits = precision === 'f32' ? F32_LOSS_BITS : 40,
): PixelResult {
  const A = precision === 'f32' ? F32 : F64;
  const r = A.r;
  const p = Math.round(params.power);
  const mandel = params.fractal === 'mandelbrot';
  const b2 = r(params.bailout * params.bailout);
  const logBailout = Math.log(params.bailout);
  const coef = binomials(p);
  const cx = r(dc.x);
  const cy = r(dc.y);
  const ce = dc.e;

  let ref: OrbitArrays = orbit.main;
  let m = 0;
  const d = new FE();
  if (!mandel) d.set(cx, cy, ce);
  const w = new FE();
  const acc = new FE();
  const zp = new FE();
  const t = new FE();
  let unreliable = false;

  const zAt = (o: OrbitArrays, k: number, out: FE): FE => {
    out.x = r(o.mx[k]!);
    out.y = r(o.my[k]!);
    out.e = o.e[k]!;
    return out;
  };
  const Z = new FE();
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

  // z_n = Z_m + δ, then the escape and rebase tests shared by n = 0 (Julia) and every step
  let r2 = 0;
  let trap = Infinity;
  const test = (n: number): number => {
    zAt(ref, m, Z);
    add(Z, d, w);
    const s = A.pow2(w.e);
    const fx = r(w.x * s);
    const fy = r(w.y * s);
    r2 = r(r(fx * fx) + r(fy * fy));
    trap = Math.min(trap, Math.sqrt(r2));
    if (r2 > b2) return n;
    const end = m === ref.length - 1;
    if (end || smaller(w.x, w.y, w.e, d.x, d.y, d.e)) {
      if (!end && Math.max(Z.e, d.e) - w.e > lossBits) unreliable = true;
      d.copy(w);
      ref = orbit.rebase;
      m = 0;
    }
    return -1;
  };

  const escaped = (n: number): PixelResult => ({
    count: n,
    cls: 0,
    nu: n - Math.log((0.5 * Math.log(r2)) / logBailout) / Math.log(p),
    trap,
    unreliable,
  });

  if (!mandel && test(0) === 0) return escaped(0);
  for (let n = 1; n <= params.maxiter; n++) {
    zAt(ref, m, Z);
    if (p === 2) {
      // 2Zδ + δ² (+ δc), each term with its own exponent, summed at the largest
      const e1 = Z.e + d.e;
      const x1 = r(2 * r(r(Z.x * d.x) - r(Z.y * d.y)));
      const y1 = r(2 * r(r(Z.x * d.y) + r(Z.y * d.x)));
      const e2 = 2 * d.e;
      const x2 = r(r(d.x * d.x) - r(d.y * d.y));
      const y2 = r(2 * r(d.x * d.y));
      let emax = Math.max(e1, e2);
      if (mandel) emax = Math.max(emax, ce);
      const s1 = A.pow2(e1 - emax);
      const s2 = A.pow2(e2 - emax);
      let sx = r(r(x1 * s1) + r(x2 * s2));
      let sy = r(r(y1 * s1) + r(y2 * s2));
      if (mandel) {
        const s3 = A.pow2(ce - emax);
        sx = r(sx + r(cx * s3));
        sy = r(sy + r(cy * s3));
      }
      d.set(sx, sy, emax);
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
      if (mandel) {
        zp.set(cx, cy, ce);
        add(t, zp, d);
      } else d.copy(t);
    }
    m++;
    if (test(n) === n) return escaped(n);
  }
  return { count: -1, cls: 1, nu: -1, trap, unreliable };
}
