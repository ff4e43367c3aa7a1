import { trailingZeros, type BlaTable } from './bla.ts';
import { BACKWARD_LIMIT, BLA_MIN_LEVEL } from './deepLimits.ts';
import { binomials, BLA_ROUNDINGS, STEP_ROUNDINGS } from './perturb.ts';
import type { OrbitArrays, ReferenceOrbit } from './referenceOrbit.ts';

/**
 * Perturbation with double deltas over an image's pixels, as tight as JavaScript allows: the `perturbation-f64`
 * mode for views whose pixels stay inside the double range, run in workers (`perturbPool.ts`).
 *
 * The algorithm is `perturbPixel`'s (rebasing, aligned BLA steps, backward error) with plain doubles in place
 * of mantissa-exponent pairs; scaling by powers of two is exact, so with the same BLA table both round alike
 * and give the same counts (a test holds them to it). What it saves is the per-operation bookkeeping of the
 * mirror: ~10 ns a loop step here against ~300 ns.
 *
 * BLA radius: the table's float32 radii R = 2^-24·|Z| (`BlaRadius` 'loose'), not the double ones (2^-53·|Z|),
 * under which a skip is valid only while δ < 1e-16 and which at 1e-12 skip nothing (measured: 2116 loop
 * steps a pixel for 2114 iterations). A skip then drops terms up to 2^-24 of its linear terms, and the
 * backward error counts them: a skip of l iterations drops, at each constituent step k, at most ε·|2Z_k δ_k|,
 * which the rest of the skip multiplies to ε·|A·δ| (A_{k+1→end} · 2Z_k · A_{s→k} = A), so the whole skip
 * errs by ε·√l·|A·δ + B·δc| with the constituent errors added in quadrature like roundings. A pixel whose β
 * passes `BACKWARD_LIMIT` is flagged (class + 2) and the correction pass recomputes it with the strict table.
 * (Measured on the 1e-12 and 1e-30 targets: 2^-22 saves 13–17 % of the steps but quadruples the backward
 * error, to 1.3e-2 px at 1e-30; 2^-20 flags most pixels there.)
 *
 * Norms are Euclidean and squared (no square roots or max-norms in the loop): β² += 2k²(|a|² + |b|²)/|D|²
 * bounds (k(|a| + |b|)/|D|)².
 */
export interface PlainOrbit {
  readonly length: number;
  readonly x: Float64Array;
  readonly y: Float64Array;
}

/** A BLA table in plain doubles: R² of the chosen radius, and the squared orbit-trap minimum of each step. */
export interface PlainBla {
  readonly levels: number;
  readonly count: Int32Array;
  readonly offset: Int32Array;
  readonly ax: Float64Array;
  readonly ay: Float64Array;
  readonly bx: Float64Array;
  readonly by: Float64Array;
  readonly r2: Float64Array;
  readonly minZ2: Float64Array;
  /** 2·(rounding + truncation in units of u)² of a skip at each stored level */
  readonly weight: Float64Array;
}

export interface RowsJob {
  readonly mandelbrot: boolean;
  readonly power: number;
  readonly maxiter: number;
  readonly bailout: number;
  readonly width: number;
  readonly height: number;
  /** pixel size, a plain double (≥ 2^PLAIN_F64_MIN_LOG2, `choosePrecision.ts`) */
  readonly pixel: number;
  readonly cos: number;
  readonly sin: number;
  readonly main: PlainOrbit;
  readonly rebase: PlainOrbit;
  readonly blaMain: PlainBla | null;
  readonly blaRebase: PlainBla | null;
  readonly keepTrap: boolean;
  /** pixel indices (j·W + i) to compute instead of the whole image: the correction of flagged pixels */
  readonly only?: Int32Array;
}

/** 'strict': the double radii (dropped terms below the rounding); 'loose': the float32 radii (see above). */
export type BlaRadius = 'strict' | 'loose';

const U64 = 2 ** -53;
const LOOSE_EPS = 2 ** -24;

export function plainOrbit(o: OrbitArrays): PlainOrbit {
  const x = new Float64Array(o.length);
  const y = new Float64Array(o.length);
  for (let n = 0; n < o.length; n++) {
    const s = 2 ** o.e[n]!;
    x[n] = o.mx[n]! * s;
    y[n] = o.my[n]! * s;
  }
  return { length: o.length, x, y };
}

export function rowsOrbits(orbit: ReferenceOrbit): { main: PlainOrbit; rebase: PlainOrbit } {
  const main = plainOrbit(orbit.main);
  return { main, rebase: orbit.rebase === orbit.main ? main : plainOrbit(orbit.rebase) };
}

/** A step whose A or B leaves the double range is never valid for such pixels: its R² is 0. */
export function plainBla(t: BlaTable, radius: BlaRadius): PlainBla {
  const logR = radius === 'loose' ? t.logR32 : t.logR64;
  // the radius's ε in units of the rounding: what a skip may drop, as in `perturbPixel`
  const eps = radius === 'loose' ? LOOSE_EPS / U64 : 1;
  const n = t.ax.length;
  const ax = new Float64Array(n);
  const ay = new Float64Array(n);
  const bx = new Float64Array(n);
  const by = new Float64Array(n);
  const r2 = new Float64Array(n);
  const minZ2 = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const sa = 2 ** t.ae[k]!;
    const sb = 2 ** t.be[k]!;
    ax[k] = t.ax[k]! * sa;
    ay[k] = t.ay[k]! * sa;
    bx[k] = t.bx[k]! * sb;
    by[k] = t.by[k]! * sb;
    const ok = Number.isFinite(sa) && Number.isFinite(sb) && logR[k]! > -1000;
    r2[k] = ok ? 2 ** (2 * logR[k]!) : 0;
    minZ2[k] = t.minZ[k]! * t.minZ[k]!;
  }
  const weight = new Float64Array(t.levels);
  for (let k = 0; k < t.levels; k++) {
    const units = BLA_ROUNDINGS + eps * Math.sqrt(2 ** (BLA_MIN_LEVEL + k));
    weight[k] = 2 * units * units;
  }
  return { levels: t.levels, count: t.count, offset: t.offset, ax, ay, bx, by, r2, minZ2, weight };
}

/** β² weights of a plain step and of a rebase (see `plainBla` for skips). */
const STEP_WEIGHT = 2 * STEP_ROUNDINGS * STEP_ROUNDINGS;
const REBASE_WEIGHT = 2;

export interface RowsResult {
  /** largest backward error (pixels) of the counts not flagged */
  readonly backwardMax: number;
  /** largest backward error of all the counts, flagged ones included (Infinity for a NaN) */
  readonly worstBackward: number;
  /** pixels flagged unreliable (class + 2) */
  readonly flagged: number;
  /** loop steps: iterations plus BLA skips */
  readonly steps: number;
}

/** Rows `rowStart` ≤ j < `rowEnd` of the whole image (see `perturbRange`). */
export function perturbRows(job: RowsJob, rowStart: number, rowEnd: number, out: Float32Array): RowsResult {
  return perturbRange(job, rowStart * job.width, rowEnd * job.width, out);
}

/**
 * Pixels `start` ≤ q < `end` of the job, [count, class, nu, trap] each from `out`'s first element: pixel q
 * of the image (rows from the top), or pixel `only[q]` when the job lists pixels. Class 0 escaped, 1
 * bounded, + 2 when the backward error flags the count.
 */
export function perturbRange(job: RowsJob, start: number, end: number, out: Float32Array): RowsResult {
  const { width, height, pixel, cos, sin, maxiter } = job;
  const mandel = job.mandelbrot;
  const p = Math.round(job.power);
  const coef = binomials(p);
  const b2 = job.bailout * job.bailout;
  const logBailout = Math.log(job.bailout);
  const logP = Math.log(p);
  const keepTrap = job.keepTrap;
  const unit = U64 / pixel;
  const limit2 = (BACKWARD_LIMIT / unit) ** 2;
  // locals, not fields: a field that turns from 0 to a fraction makes V8 throw away the optimized loop
  let backwardMax = 0;
  let worstBackward = 0;
  let flagged = 0;
  const empty = new Float64Array(0);
  const noLevels = new Int32Array(0);
  let totalSteps = 0;
  const only = job.only;
  for (let q = start; q < end; q++) {
    const index = only === undefined ? q : only[q]!;
    const j = Math.floor(index / width);
    const i = index - j * width;
    const v = (height / 2 - j - 0.5) * pixel;
    const u = (i + 0.5 - width / 2) * pixel;
    const dcx = u * cos - v * sin;
    const dcy = u * sin + v * cos;
    let zx = job.main.x;
    let zy = job.main.y;
    let last = job.main.length - 1;
    // the lookup's arrays in locals, swapped at a rebase: reading them through `bla.` made the 1e-30
    // target 2.6× slower (V8 reloads fields of an object a loop reassigns)
    let bla = job.blaMain;
    let levels = bla ? bla.levels : 0;
    let bCount = bla ? bla.count : noLevels;
    let bOffset = bla ? bla.offset : noLevels;
    let bR2 = bla ? bla.r2 : empty;
    let m = 0;
    let it = 0;
    let dx = mandel ? 0 : dcx;
    let dy = mandel ? 0 : dcy;
    // D = dz/dc (Mandelbrot, D_0 = 0) or dz/dz_0 (Julia, D_0 = 1)
    let Dx = mandel ? 0 : 1;
    let Dy = 0;
    let beta2 = 0;
    let steps = 0;
    let wx = zx[0]! + dx;
    let wy = zy[0]! + dy;
    let r2 = wx * wx + wy * wy;
    let trap2 = mandel ? Infinity : r2;
    let count = !mandel && r2 > b2 ? 0 : -1;
    while (count < 0 && it < maxiter) {
      steps++;
      // the longest valid skip from m: levels grow while aligned, inside the table and valid
      let q = -1;
      let level = 0;
      const s = m - 1;
      if ((s & 3) === 0 && levels > 0 && m >= 1) {
        const d2 = dx * dx + dy * dy;
        const top = Math.min(levels, trailingZeros(s) - BLA_MIN_LEVEL + 1);
        for (let k = 0; k < top; k++) {
          const jj = s >> (BLA_MIN_LEVEL + k);
          if (jj >= bCount[k]! || it + (1 << (BLA_MIN_LEVEL + k)) > maxiter) break;
          const qq = bOffset[k]! + jj;
          if (!(d2 < bR2[qq]!)) break;
          q = qq;
          level = k;
        }
      }
      if (q >= 0 && bla !== null) {
        // δ ← A·δ + B·δc, D ← A·D + B (Julia: B = 0)
        const ax = bla.ax[q]!;
        const ay = bla.ay[q]!;
        const bx = bla.bx[q]!;
        const by = bla.by[q]!;
        const tx = ax * dx - ay * dy;
        const ty = ax * dy + ay * dx;
        const cx = mandel ? bx * dcx - by * dcy : 0;
        const cy = mandel ? bx * dcy + by * dcx : 0;
        const ex = ax * Dx - ay * Dy;
        Dy = ax * Dy + ay * Dx + by;
        Dx = ex + bx;
        dx = tx + cx;
        dy = ty + cy;
        beta2 += (bla.weight[level]! * (tx * tx + ty * ty + cx * cx + cy * cy)) / (Dx * Dx + Dy * Dy);
        const tz = bla.minZ2[q]!;
        if (tz < trap2) trap2 = tz;
        const skip = 1 << (BLA_MIN_LEVEL + level);
        m += skip;
        it += skip;
      } else if (p === 2) {
        // z² + c, the common case: 2Z·δ formed as (2Z)·δ, which rounds identically and shortens the chain
        const Zx2 = 2 * zx[m]!;
        const Zy2 = 2 * zy[m]!;
        // D ← 2zD + 1, z = w from the last test; D_1 = 1 for Mandelbrot (z_0 = 0)
        if (it === 0 && mandel) {
          Dx = 1;
          Dy = 0;
        } else {
          const nx = 2 * (wx * Dx - wy * Dy);
          Dy = 2 * (wx * Dy + wy * Dx);
          Dx = mandel ? nx + 1 : nx;
        }
        // 2Zδ + δ² (+ δc)
        const x1 = Zx2 * dx - Zy2 * dy;
        const y1 = Zx2 * dy + Zy2 * dx;
        const x2 = dx * dx - dy * dy;
        const y2 = 2 * dx * dy;
        beta2 += (STEP_WEIGHT * (x1 * x1 + y1 * y1 + x2 * x2 + y2 * y2)) / (Dx * Dx + Dy * Dy);
        dx = mandel ? x1 + x2 + dcx : x1 + x2;
        dy = mandel ? y1 + y2 + dcy : y1 + y2;
        m++;
        it++;
      } else {
        const Zx = zx[m]!;
        const Zy = zy[m]!;
        // D ← p z^(p−1) D (+ 1)
        if (it === 0 && mandel) {
          Dx = 1;
          Dy = 0;
        } else {
          let px = p;
          let py = 0;
          for (let k = 1; k < p; k++) {
            const t = px * wx - py * wy;
            py = px * wy + py * wx;
            px = t;
          }
          const nx = px * Dx - py * Dy;
          Dy = px * Dy + py * Dx;
          Dx = mandel ? nx + 1 : nx;
        }
        // z^p − Z^p = δ·Σ_k binom(p, k) Z^(p−k) δ^(k−1), by Horner in δ
        let accx = 1;
        let accy = 0;
        for (let k = p - 1; k >= 1; k--) {
          let zpx = coef[k]!;
          let zpy = 0;
          for (let n = 0; n < p - k; n++) {
            const t = zpx * Zx - zpy * Zy;
            zpy = zpx * Zy + zpy * Zx;
            zpx = t;
          }
          const tx = dx * accx - dy * accy;
          accy = zpy + dx * accy + dy * accx;
          accx = zpx + tx;
        }
        const sx = dx * accx - dy * accy;
        const sy = dx * accy + dy * accx;
        beta2 += (STEP_WEIGHT * p * p * (sx * sx + sy * sy)) / (Dx * Dx + Dy * Dy);
        dx = mandel ? sx + dcx : sx;
        dy = mandel ? sy + dcy : sy;
        m++;
        it++;
      }
      // z = Z_m + δ: escape, then rebase (not after the last iteration: it would only add rounding)
      const Zx = zx[m]!;
      const Zy = zy[m]!;
      wx = Zx + dx;
      wy = Zy + dy;
      r2 = wx * wx + wy * wy;
      if (r2 < trap2) trap2 = r2;
      if (r2 > b2) {
        count = it;
        break;
      }
      if (it >= maxiter) break;
      if (m === last || r2 < dx * dx + dy * dy) {
        // δ becomes Z + δ: that sum rounds, and Z itself is stored rounded
        beta2 += (REBASE_WEIGHT * (Zx * Zx + Zy * Zy + r2)) / (Dx * Dx + Dy * Dy);
        dx = wx;
        dy = wy;
        zx = job.rebase.x;
        zy = job.rebase.y;
        last = job.rebase.length - 1;
        bla = job.blaRebase;
        levels = bla ? bla.levels : 0;
        bCount = bla ? bla.count : noLevels;
        bOffset = bla ? bla.offset : noLevels;
        bR2 = bla ? bla.r2 : empty;
        m = 0;
      }
    }
    totalSteps += steps;
    // NaN (a vanishing derivative) counts as unreliable too
    const reliable = beta2 < limit2;
    const backward = beta2 >= 0 ? Math.sqrt(beta2) * unit : Infinity;
    if (reliable) backwardMax = Math.max(backwardMax, backward);
    else flagged++;
    worstBackward = Math.max(worstBackward, backward);
    const o = (q - start) * 4;
    out[o] = count;
    out[o + 1] = (count < 0 ? 1 : 0) + (reliable ? 0 : 2);
    out[o + 2] = count < 0 ? -1 : count - Math.log((0.5 * Math.log(r2)) / logBailout) / logP;
    out[o + 3] = keepTrap ? Math.sqrt(trap2) : 0;
  }
  return { backwardMax, worstBackward, flagged, steps: totalSteps };
}
