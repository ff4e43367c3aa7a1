import { pixelOffsetUnits } from '../../core/pixelContract.ts';
import { trailingZeros } from '../bla/linearBla.ts';
import { BACKWARD_LIMIT, BLA_MIN_LEVEL, REBASE_ROUNDINGS, STEP_ROUNDINGS } from '../pipeline/limits.ts';
import { binomials } from './pixelMirror.ts';
import type { RowsJob, RowsResult } from './rowsJob.ts';
import { U64, type PlainBla } from '../bla/plain.ts';
import type { QuadBla } from '../bla/quadBla.ts';

/**
 * Perturbation with double deltas over an image's pixels, as tight as JavaScript allows: the `perturbation-f64`
 * mode for views whose pixels stay inside the double range, run in workers (`precision/pipeline/rowPool.ts`).
 *
 * The algorithm is `perturbPixel`'s (rebasing, aligned BLA steps, backward error) with plain doubles in place
 * of mantissa-exponent pairs; scaling by powers of two is exact, so with the same BLA table and no direct phase
 * (below) both round alike and give the same counts (a test holds them to it). What it saves is the
 * mirror's per-operation bookkeeping (`npm run bench:accuracy` times both).
 *
 * BLA radius: the table's float32 radii R = 2^-24·|Z| (`BlaRadius` 'loose'; z^p + c: 2^-24·|Z|/(p − 1)), not
 * the double ones (2^-53·|Z|), under which a skip is valid only while δ < 1e-16, so at moderate depths they skip
 * almost nothing. A skip then drops terms up to 2^-24 of its linear terms, and the backward error counts them:
 * a skip of l iterations drops, at each constituent step k, at most ε·|a_k δ_k| (a_k = 2Z_k, or p·Z_k^(p−1)),
 * which the rest of the skip multiplies to ε·|A·δ| (A_{k+1→end} · a_k · A_{s→k} = A), so the whole skip
 * errs by ε·√l·|A·δ + B·δc| with the constituent errors added in quadrature like roundings. A pixel whose β
 * passes `BACKWARD_LIMIT` is flagged (class + 2) and the correction pass recomputes it with the strict table.
 * Looser radii save few steps and multiply the backward error, until most pixels are flagged.
 *
 * Quadratic skips (z² + c, `precision/bla/quadBla.ts`): where the job has a quadratic table for the orbit, lookups read it
 * instead of the linear one. Its skips keep δ², δ·δc and δc², reach |δ| ~ 2^-17·|Z| over four steps, and add
 * their bounded truncation (a cubic in |δ|) to β with the model's roundings. D goes through the model's
 * derivative (A + 2Cδ + E·δc)·D + B + E·δ + 2F·δc. They take fewer loop steps than the linear table
 * for the same largest backward error.
 *
 * Direct phase (z² + c): once δ is as large as z within a few bits (|δ| > |Z|/16), a delta buys no accuracy,
 * since its roundings are those of z itself, and the loop iterates z ← z² + c directly, with c = hi + (lo + δc)
 * so the pixel's c is exact to ~2^-106. A step then has no orbit loads and no rebase test. Entering the
 * phase earlier (smaller |δ|/|Z|) would let z's roundings outweigh the delta's and grow the backward error.
 * It stays accounted: β adds each direct step's roundings, ≤ 6u(|z|² + |z'|) a component, over the pixel's
 * own derivative. Where the derivative is small, z's absolute roundings would weigh more than a delta's
 * relative ones: a direct step may add at most a quarter of the β² budget over maxiter, and one that would
 * add more (right after z passes near 0, or all along a parabolic crawl) is not taken; the loop rebases to
 * the orbit's start instead, where a delta relative to a small z is exact again.
 *
 * Norms are Euclidean and squared (no square roots or max-norms in the loop): β² += 2k²(|a|² + |b|²)/|D|²
 * bounds (k(|a| + |b|)/|D|)².
 */
/** β² weights of a plain step and of a rebase (see `plainBla` for skips). */
const STEP_WEIGHT = 2 * STEP_ROUNDINGS * STEP_ROUNDINGS;
const REBASE_WEIGHT = 2 * REBASE_ROUNDINGS * REBASE_ROUNDINGS;
/** a direct step's β² weight on |z|⁴ + |z'|²: (3u|z|² + 2u|z'|)² a component, doubled */
const DIRECT_WEIGHT = 36;
/** the direct phase starts where δ² > 2^-8·Z², where δ is within a few bits of z */
const DIRECT_DEPARTURE = 2 ** -8;

/** Rows `rowStart` ≤ j < `rowEnd` of the whole image (see `perturbRange`). */
export function perturbRows(job: RowsJob, rowStart: number, rowEnd: number, out: Float32Array): RowsResult {
  return perturbRange(job, rowStart * job.width, rowEnd * job.width, out);
}

/**
 * Pixels `start` ≤ q < `end` of the job, [count, class, nu, trap] each from `out`'s first element: pixel q
 * of the image (rows from the top), or pixel `only[q]` when the job lists pixels. Class 0 escaped, 1
 * bounded, + 2 when the backward error flags the count.
 */
export function perturbRange(
  job: RowsJob,
  start: number,
  end: number,
  out: Float32Array,
  reach?: Float32Array,
  checkpoints?: Float64Array,
  resume: Float64Array | undefined = job.resume?.subarray(start * CHECKPOINT, end * CHECKPOINT),
): RowsResult {
  const totals = new Totals(job, out, start, reach);
  if (Math.round(job.power) === 2) quadratic(job, start, end, totals, checkpoints, resume);
  else higherPower(job, start, end, totals);
  return totals.result();
}

/** A pixel's offset δc from the reference point (the pixel contract, rotation included). */
function plainOffset(job: RowsJob, q: number): [number, number] {
  const { width, height, pixel, cos, sin, origin } = job;
  const index = job.only === undefined ? q : job.only[q]!;
  const j = Math.floor(index / width);
  const i = index - j * width;
  const [x, y] = pixelOffsetUnits(i, j, width, height, cos, sin);
  return origin ? [x * pixel + origin[0], y * pixel + origin[1]] : [x * pixel, y * pixel];
}

/** Writes each pixel's channels and sums the range's statistics. */
class Totals {
  backwardMax = 0;
  worstBackward = 0;
  flagged = 0;
  steps = 0;
  direct = 0;
  resumed = 0;
  private readonly unit: number;
  readonly limit2: number;
  private readonly logBailout: number;
  private readonly logP: number;

  constructor(
    private readonly job: RowsJob,
    private readonly out: Float32Array,
    private readonly start: number,
    private readonly reach?: Float32Array,
  ) {
    this.unit = U64 / job.pixel;
    this.limit2 = (BACKWARD_LIMIT / this.unit) ** 2;
    this.logBailout = Math.log(job.bailout);
    this.logP = Math.log(Math.round(job.power));
  }

  /**
   * `bound`: the lowest limit above the job's at which this pixel's path may differ (`RowsJob.reach`);
   * a pixel still running at the limit differs at any higher one.
   */
  pixel(
    q: number,
    count: number,
    r2: number,
    trap2: number,
    beta2: number,
    steps: number,
    direct: number,
    bound = Infinity,
  ) {
    this.steps += steps;
    this.direct += direct;
    // NaN (a vanishing derivative) counts as unreliable too
    const reliable = beta2 < this.limit2;
    const backward = beta2 >= 0 ? Math.sqrt(beta2) * this.unit : Infinity;
    if (reliable) this.backwardMax = Math.max(this.backwardMax, backward);
    else this.flagged++;
    this.worstBackward = Math.max(this.worstBackward, backward);
    const o = (q - this.start) * 4;
    const out = this.out;
    out[o] = count;
    out[o + 1] = (count < 0 ? 1 : 0) + (reliable ? 0 : 2);
    out[o + 2] = count < 0 ? -1 : count - Math.log((0.5 * Math.log(r2)) / this.logBailout) / this.logP;
    out[o + 3] = this.job.keepTrap ? Math.sqrt(trap2) : 0;
    // float32 holds integers exactly below 2^24 (and Infinity): a larger bound is stored lowered to it
    if (this.reach) this.reach[q - this.start] = count < 0 ? this.job.maxiter : Math.min(bound, REACH_CAP);
  }

  result(): RowsResult {
    const { backwardMax, worstBackward, flagged, steps, direct, resumed } = this;
    return { backwardMax, worstBackward, flagged, steps, direct, ...(resumed > 0 ? { resumed } : {}) };
  }
}

/**
 * The level of the longest valid skip from reference index s + 1 (−1: none). Levels grow while s stays
 * aligned, the step stays inside the table and the cap, and |δ|² < R².
 */
function longestSkip(
  levels: number,
  count: Int32Array,
  offset: Int32Array,
  r2: Float64Array,
  s: number,
  it: number,
  maxiter: number,
  d2: number,
): number {
  let level = -1;
  const aligned = trailingZeros(s) - BLA_MIN_LEVEL + 1;
  const top = Math.min(levels, aligned);
  let k = 0;
  for (; k < top; k++) {
    const j = s >> (BLA_MIN_LEVEL + k);
    if (j >= count[k]! || it + (1 << (BLA_MIN_LEVEL + k)) > maxiter) break;
    if (!(d2 < r2[offset[k]! + j]!)) return level;
    level = k;
  }
  // Stopped by the cap, the table's end or its last level, not by a radius or the alignment: a skip past
  // the limit. A higher limit takes it where its orbit's longer table has the entry (an entry the shorter
  // one lacks ends past its orbit, so past the limit).
  if (k < aligned) {
    const landing = it + 2 ** (BLA_MIN_LEVEL + k);
    if (landing > maxiter && landing < skipBound) skipBound = landing;
  }
  return level;
}

/**
 * The lowest limit at which the current pixel would take a skip its limit refused (`longestSkip` lowers
 * it; Infinity: none refused). Module state, read and reset per pixel, so the hot loop passes nothing.
 */
let skipBound = Infinity;

/**
 * A checkpoint (`RowsJob.horizon`): [place, it, m, on the rebase orbit, δ, D, β², trap², steps, direct
 * steps, the largest direct weight, the skip bound, the horizon], where `place` is where the loop goes on:
 * at a lookup (`CHECKPOINT_LOOP`), after a test (`CHECKPOINT_TEST`), or in the direct phase
 * (`CHECKPOINT_DIRECT`, whose δ slots hold z itself); 0: none.
 */
export const CHECKPOINT = 15;
const CHECKPOINT_LOOP = 1;
const CHECKPOINT_TEST = 2;
const CHECKPOINT_DIRECT = 3;

/**
 * Whether the checkpoint at `at` lies on the path of a frame at `maxiter`: within its horizon, above its
 * own limit, and with no direct step before it that this limit's smaller budget would refuse.
 */
function resumable(resume: Float64Array, at: number, maxiter: number, limit2: number): boolean {
  return (
    maxiter <= resume[at + 14]! &&
    maxiter > resume[at + 1]! &&
    directBound(limit2, resume[at + 12]!) > maxiter
  );
}

/** `RowsJob.reach` values are float32: bounds at or above this are stored as it (conservative). */
const REACH_CAP = 2 ** 24;

/**
 * The lowest limit at which a direct phase's steps would change: a step is taken while its roundings over
 * its derivative, `worst` at most, stay below `perStep` = limit2 / (4·maxiter), so any maxiter below
 * limit2 / (4·worst) takes the same steps. The margin covers the roundings of that comparison.
 */
function directBound(limit2: number, worst: number): number {
  return worst > 0 ? Math.floor((limit2 / (4 * worst)) * (1 - 2 ** -20)) : Infinity;
}

const EMPTY = new Float64Array(0);
const NO_LEVELS = new Int32Array(0);

/** What a skip lookup reads for one orbit: its quadratic table where there is one, else its linear one. */
function lookup(quadTable: QuadBla | null | undefined, linear: PlainBla | null) {
  const quad = quadTable ?? null;
  const bla = quad ? null : linear;
  const active = quad ?? bla;
  return {
    quad,
    bla,
    levels: active?.levels ?? 0,
    count: active?.count ?? NO_LEVELS,
    offset: active?.offset ?? NO_LEVELS,
    r2: active?.r2 ?? EMPTY,
  };
}

/**
 * z² + c (either plane): skips at the lookup points (reference index ≡ 1 mod 4), single steps between
 * them, and the direct phase. Its own loop, apart from the general power's, so V8 keeps its state in
 * registers.
 */
function quadratic(
  job: RowsJob,
  start: number,
  end: number,
  totals: Totals,
  checkpoints: Float64Array | undefined,
  resume: Float64Array | undefined,
): void {
  const { maxiter } = job;
  // checkpoints serve limits up to this one (none taken without an array for them)
  const horizon = checkpoints ? (job.horizon ?? -Infinity) : -Infinity;
  const paramPlane = job.parameterPlane;
  const b2 = job.bailout * job.bailout;
  // the β² a direct step may add: a quarter of the budget over maxiter steps (negative: no direct phase)
  const perStep = job.direct === false ? -1 : totals.limit2 / (4 * maxiter);
  // c = hi + lo of the direct phase (`directConstant`)
  const { hx: chx, hy: chy, lx: clx, ly: cly } = job.constant;
  const one = paramPlane ? 1 : 0;
  const rebaseOrbit = job.rebase;
  for (let q = start; q < end; q++) {
    const [dcx, dcy] = plainOffset(job, q);
    // the direct phase's c less its high part: lo + δc (parameter plane), lo (dynamical plane)
    const cx0 = paramPlane ? clx + dcx : clx;
    const cy0 = paramPlane ? cly + dcy : cly;
    // the constant of a step's δ: δc (parameter plane), none (dynamical plane)
    const ax0 = paramPlane ? dcx : 0;
    const ay0 = paramPlane ? dcy : 0;
    let zx = job.main.x;
    let zy = job.main.y;
    let last = job.main.length - 1;
    // the lookup's arrays in locals, swapped at a rebase: reading them through `bla.` made the 1e-30
    // target 2.6× slower (V8 reloads fields of an object a loop reassigns)
    let { quad, bla, levels, count: bCount, offset: bOffset, r2: bR2 } = lookup(job.quadMain, job.blaMain);
    // δc², for the F·δc² term of a quadratic skip
    const c2x = dcx * dcx - dcy * dcy;
    const c2y = 2 * dcx * dcy;
    // parameter plane from z_1 = c (Z_1 + δc, D_1 = 1); dynamical plane from z_0 = Z_0 + δc (D_0 = 1)
    let m = paramPlane ? 1 : 0;
    let it = m;
    let dx = dcx;
    let dy = dcy;
    let Dx = 1;
    let Dy = 0;
    let beta2 = 0;
    let steps = m;
    let direct = 0;
    let wx = zx[m]! + dx;
    let wy = zy[m]! + dy;
    let r2 = wx * wx + wy * wy;
    let d2 = dx * dx + dy * dy;
    let trap2 = r2;
    let count = r2 > b2 ? it : -1;
    // the largest roundings over the derivative a direct step (or the phase's entry) had: `directBound`
    let worstDirect = 0;
    skipBound = Infinity;
    // Z_m and |Z_m|², loaded by each test and kept for the next step (which reads the same m)
    let Zx = zx[m]!;
    let Zy = zy[m]!;
    let zz = Zx * Zx + Zy * Zy;
    // where the loop enters: 0 from the start, else a checkpoint's place (`CHECKPOINT_LOOP`, `CHECKPOINT_TEST`)
    let entry = 0;
    let onRebase = 0;
    // this range's checkpoints, the ones to take and the ones to resume from
    const at = (q - start) * CHECKPOINT;
    const from = resume && resume[at]! > 0 && resumable(resume, at, maxiter, totals.limit2) ? at : -1;
    if (from >= 0) {
      totals.resumed++;
      entry = resume![from]!;
      it = resume![from + 1]!;
      m = resume![from + 2]!;
      onRebase = resume![from + 3]!;
      dx = resume![from + 4]!;
      dy = resume![from + 5]!;
      Dx = resume![from + 6]!;
      Dy = resume![from + 7]!;
      beta2 = resume![from + 8]!;
      trap2 = resume![from + 9]!;
      steps = resume![from + 10]!;
      direct = resume![from + 11]!;
      worstDirect = resume![from + 12]!;
      skipBound = resume![from + 13]!;
      if (onRebase === 1) {
        zx = rebaseOrbit.x;
        zy = rebaseOrbit.y;
        last = rebaseOrbit.length - 1;
        ({
          quad,
          bla,
          levels,
          count: bCount,
          offset: bOffset,
          r2: bR2,
        } = lookup(job.quadRebase, job.blaRebase));
      }
      // what the last test left: z = Z_m + δ, as it computed them (the direct phase: z itself)
      Zx = zx[m]!;
      Zy = zy[m]!;
      zz = Zx * Zx + Zy * Zy;
      wx = entry === CHECKPOINT_DIRECT ? dx : Zx + dx;
      wy = entry === CHECKPOINT_DIRECT ? dy : Zy + dy;
      r2 = wx * wx + wy * wy;
      d2 = dx * dx + dy * dy;
      count = -1;
    }
    // whether the pixel's checkpoint is taken (a closure writing it would move the loop's state to the heap)
    let taken = checkpoints === undefined;
    pixel: while (count < 0 && it < maxiter) {
      const s = m - 1;
      const bound = skipBound;
      let level =
        entry <= CHECKPOINT_LOOP && (s & 3) === 0 && m > 0
          ? longestSkip(levels, bCount, bOffset, bR2, s, it, maxiter, d2)
          : -1;
      // a skip refused that a limit up to the horizon takes: the paths part here, so a raise resumes here
      if (skipBound < bound && skipBound <= horizon && !taken) {
        taken = true;
        const c = [CHECKPOINT_LOOP, it, m, onRebase, dx, dy, Dx, Dy, beta2, trap2, steps, direct];
        checkpoints!.set([...c, worstDirect, bound, horizon], at);
      }
      if (level >= 0 && quad !== null) {
        steps++;
        // δ ← A·δ + B·δc + C·δ² + E·δ·δc + F·δc², D ← (A + 2Cδ + E·δc)·D + B + E·δ + 2F·δc
        const e = bOffset[level]! + (s >> (BLA_MIN_LEVEL + level));
        const ax = quad.ax[e]!;
        const ay = quad.ay[e]!;
        const bx = quad.bx[e]!;
        const by = quad.by[e]!;
        const cx = quad.cx[e]!;
        const cy = quad.cy[e]!;
        const ex = quad.ex[e]!;
        const ey = quad.ey[e]!;
        const fx = quad.fx[e]!;
        const fy = quad.fy[e]!;
        const sx = dx * dx - dy * dy;
        const sy = 2 * dx * dy;
        const px = dx * dcx - dy * dcy;
        const py = dx * dcy + dy * dcx;
        const lx = ax * dx - ay * dy;
        const ly = ax * dy + ay * dx;
        const mx = bx * dcx - by * dcy;
        const my = bx * dcy + by * dcx;
        const qx = cx * sx - cy * sy;
        const qy = cx * sy + cy * sx;
        const gx = ex * px - ey * py;
        const gy = ex * py + ey * px;
        const hx = fx * c2x - fy * c2y;
        const hy = fx * c2y + fy * c2x;
        const jx = ax + 2 * (cx * dx - cy * dy) + (ex * dcx - ey * dcy);
        const jy = ay + 2 * (cx * dy + cy * dx) + (ex * dcy + ey * dcx);
        const kx = bx + (ex * dx - ey * dy) + 2 * (fx * dcx - fy * dcy);
        const ky = by + (ex * dy + ey * dx) + 2 * (fx * dcy + fy * dcx);
        const nx = jx * Dx - jy * Dy + kx;
        Dy = jx * Dy + jy * Dx + ky;
        Dx = nx;
        dx = lx + mx + qx + gx + hx;
        dy = ly + my + qy + gy + hy;
        // the model's roundings, and the truncation it drops (bounded, in units of u)
        const r = Math.sqrt(d2);
        const tq = quad.t;
        const t = (tq[4 * e]! + r * (tq[4 * e + 1]! + r * (tq[4 * e + 2]! + r * tq[4 * e + 3]!))) / U64;
        const terms = lx * lx + ly * ly + mx * mx + my * my + qx * qx + qy * qy;
        const cross = gx * gx + gy * gy + hx * hx + hy * hy;
        beta2 += (quad.weight[level]! * (terms + cross) + t * t) / (Dx * Dx + Dy * Dy);
        const tz = quad.minZ2[e]!;
        if (tz < trap2) trap2 = tz;
        const skip = 1 << (BLA_MIN_LEVEL + level);
        m += skip;
        it += skip;
      } else if (level >= 0 && bla !== null) {
        steps++;
        // δ ← A·δ + B·δc, D ← A·D + B (dynamical plane: B = 0)
        const e = bOffset[level]! + (s >> (BLA_MIN_LEVEL + level));
        const ax = bla.ax[e]!;
        const ay = bla.ay[e]!;
        const bx = bla.bx[e]!;
        const by = bla.by[e]!;
        const tx = ax * dx - ay * dy;
        const ty = ax * dy + ay * dx;
        const cx = bx * dcx - by * dcy;
        const cy = bx * dcy + by * dcx;
        const ex = ax * Dx - ay * Dy;
        Dy = ax * Dy + ay * Dx + by;
        Dx = ex + bx;
        dx = tx + cx;
        dy = ty + cy;
        beta2 += (bla.weight[level]! * (tx * tx + ty * ty + cx * cx + cy * cy)) / (Dx * Dx + Dy * Dy);
        const tz = bla.minZ2[e]!;
        if (tz < trap2) trap2 = tz;
        const skip = 1 << (BLA_MIN_LEVEL + level);
        m += skip;
        it += skip;
      }
      // a checkpoint after a test goes on with its decisions: the test again (it gives what it gave), no step
      // (the direct phase's goes on with its steps: no step, no test, into the phase)
      if (entry > CHECKPOINT_LOOP) level = 0;
      if (entry !== CHECKPOINT_DIRECT) entry = 0;
      // single steps up to the next lookup point; after a skip, only the tests
      do {
        if (level >= 0) level = -1;
        else {
          steps++;
          // 2Z·δ formed as (2Z)·δ, which rounds identically and shortens the chain
          const Zx2 = 2 * Zx;
          const Zy2 = 2 * Zy;
          // D ← 2zD + 1 (dynamical plane: 2zD), z = w from the last test
          const nx = 2 * (wx * Dx - wy * Dy) + one;
          Dy = 2 * (wx * Dy + wy * Dx);
          Dx = nx;
          // 2Zδ + δ² (+ δc)
          const x1 = Zx2 * dx - Zy2 * dy;
          const y1 = Zx2 * dy + Zy2 * dx;
          const x2 = dx * dx - dy * dy;
          const y2 = 2 * dx * dy;
          // |2Zδ|² + |δ²|² = |δ|²(4|Z|² + |δ|²), from the last test's |Z|² and |δ|²
          beta2 += (STEP_WEIGHT * d2 * (4 * zz + d2)) / (Dx * Dx + Dy * Dy);
          dx = x1 + x2 + ax0;
          dy = y1 + y2 + ay0;
          m++;
          it++;
        }
        if (entry !== CHECKPOINT_DIRECT) {
          // z = Z_m + δ: escape, then rebase (not after the last iteration: it would only add rounding)
          Zx = zx[m]!;
          Zy = zy[m]!;
          zz = Zx * Zx + Zy * Zy;
          wx = Zx + dx;
          wy = Zy + dy;
          r2 = wx * wx + wy * wy;
          d2 = dx * dx + dy * dy;
          if (r2 < trap2) trap2 = r2;
          if (r2 > b2) {
            count = it;
            break pixel;
          }
          if (it >= maxiter) {
            if (!taken) {
              taken = true;
              const c = [CHECKPOINT_TEST, it, m, onRebase, dx, dy, Dx, Dy, beta2, trap2, steps, direct];
              checkpoints!.set([...c, worstDirect, skipBound, horizon], at);
            }
            break pixel;
          }
        }
        let rebase = entry !== CHECKPOINT_DIRECT && (m === last || r2 < d2);
        // δ becomes Z + δ: that sum rounds, and Z itself is stored rounded
        if (rebase) beta2 += (REBASE_WEIGHT * (zz + r2)) / (Dx * Dx + Dy * Dy);
        else if (
          entry === CHECKPOINT_DIRECT ||
          (d2 > DIRECT_DEPARTURE * zz && DIRECT_WEIGHT * (r2 * r2 + r2) < perStep * (Dx * Dx + Dy * Dy))
        ) {
          // the direct phase, until escape, the cap, or a step whose roundings would weigh more than
          // `perStep` over its derivative: that step is not taken, and perturbation resumes from Z_0 = 0
          // with δ = z exactly (a rebase)
          // a phase resumed from its checkpoint passed its entry before
          if (entry === CHECKPOINT_DIRECT) entry = 0;
          else {
            const weight = (DIRECT_WEIGHT * (r2 * r2 + r2)) / (Dx * Dx + Dy * Dy);
            if (weight > worstDirect) worstDirect = weight;
          }
          while (it < maxiter) {
            const nx = 2 * (wx * Dx - wy * Dy) + one;
            const ny = 2 * (wx * Dy + wy * Dx);
            const x = wx * wx - wy * wy + cx0 + chx;
            const y = 2 * wx * wy + cy0 + chy;
            const next = x * x + y * y;
            const e2 = DIRECT_WEIGHT * (r2 * r2 + next);
            const dd = nx * nx + ny * ny;
            if (!(e2 < perStep * dd)) {
              rebase = true;
              break;
            }
            const weight = e2 / dd;
            beta2 += weight;
            if (weight > worstDirect) worstDirect = weight;
            Dx = nx;
            Dy = ny;
            wx = x;
            wy = y;
            r2 = next;
            it++;
            steps++;
            direct++;
            if (r2 < trap2) trap2 = r2;
            if (r2 > b2) {
              count = it;
              break pixel;
            }
          }
          if (!rebase) {
            // at the limit in the phase
            if (!taken) {
              taken = true;
              const c = [CHECKPOINT_DIRECT, it, m, onRebase, wx, wy, Dx, Dy, beta2, trap2, steps, direct];
              checkpoints!.set([...c, worstDirect, skipBound, horizon], at);
            }
            break pixel;
          }
        }
        if (rebase) {
          dx = wx;
          dy = wy;
          d2 = r2;
          onRebase = 1;
          zx = rebaseOrbit.x;
          zy = rebaseOrbit.y;
          last = rebaseOrbit.length - 1;
          ({
            quad,
            bla,
            levels,
            count: bCount,
            offset: bOffset,
            r2: bR2,
          } = lookup(job.quadRebase, job.blaRebase));
          m = 0;
          Zx = zx[0]!;
          Zy = zy[0]!;
          zz = Zx * Zx + Zy * Zy;
        }
      } while (((m - 1) & 3) !== 0);
    }
    const bound = Math.min(skipBound, directBound(totals.limit2, worstDirect));
    totals.pixel(q, count, r2, trap2, beta2, steps, direct, bound);
  }
}

/**
 * z^p + c for p ≥ 3: the perturbation step by Horner in δ, and the linear table's skips (`buildBla`: A = p·Z^(p−1))
 * at the aligned lookup points, applied as the quadratic loop's linear ones are; no direct phase, no checkpoints.
 */
function higherPower(job: RowsJob, start: number, end: number, totals: Totals): void {
  const { maxiter } = job;
  const paramPlane = job.parameterPlane;
  const p = Math.round(job.power);
  const coef = binomials(p);
  const b2 = job.bailout * job.bailout;
  for (let q = start; q < end; q++) {
    const [dcx, dcy] = plainOffset(job, q);
    let zx = job.main.x;
    let zy = job.main.y;
    let last = job.main.length - 1;
    // the lookup's arrays in locals, swapped at a rebase (as in `quadratic`)
    let { bla, levels, count: bCount, offset: bOffset, r2: bR2 } = lookup(null, job.blaMain);
    let m = 0;
    let it = 0;
    let dx = paramPlane ? 0 : dcx;
    let dy = paramPlane ? 0 : dcy;
    let d2 = dx * dx + dy * dy;
    // D = dz/dc (parameter plane, D_0 = 0) or dz/dz_0 (dynamical plane, D_0 = 1)
    let Dx = paramPlane ? 0 : 1;
    let Dy = 0;
    let beta2 = 0;
    let steps = 0;
    let wx = zx[0]! + dx;
    let wy = zy[0]! + dy;
    let r2 = wx * wx + wy * wy;
    let trap2 = paramPlane ? Infinity : r2;
    let count = !paramPlane && r2 > b2 ? 0 : -1;
    skipBound = Infinity;
    while (count < 0 && it < maxiter) {
      steps++;
      const s = m - 1;
      const level = m > 0 && levels > 0 ? longestSkip(levels, bCount, bOffset, bR2, s, it, maxiter, d2) : -1;
      if (level >= 0 && bla !== null) {
        // δ ← A·δ + B·δc, D ← A·D + B (dynamical plane: B = 0)
        const e = bOffset[level]! + (s >> (BLA_MIN_LEVEL + level));
        const ax = bla.ax[e]!;
        const ay = bla.ay[e]!;
        const bx = bla.bx[e]!;
        const by = bla.by[e]!;
        const tx = ax * dx - ay * dy;
        const ty = ax * dy + ay * dx;
        const cx = bx * dcx - by * dcy;
        const cy = bx * dcy + by * dcx;
        const ex = ax * Dx - ay * Dy;
        Dy = ax * Dy + ay * Dx + by;
        Dx = ex + bx;
        dx = tx + cx;
        dy = ty + cy;
        beta2 += (bla.weight[level]! * (tx * tx + ty * ty + cx * cx + cy * cy)) / (Dx * Dx + Dy * Dy);
        const tz = bla.minZ2[e]!;
        if (tz < trap2) trap2 = tz;
        const skip = 1 << (BLA_MIN_LEVEL + level);
        m += skip;
        it += skip;
      } else {
        const Zx = zx[m]!;
        const Zy = zy[m]!;
        // D ← p z^(p−1) D (+ 1)
        if (it === 0 && paramPlane) {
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
          Dx = paramPlane ? nx + 1 : nx;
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
        dx = paramPlane ? sx + dcx : sx;
        dy = paramPlane ? sy + dcy : sy;
        m++;
        it++;
      }
      // z = Z_m + δ: escape, then rebase (not after the last iteration: it would only add rounding)
      const Wx = zx[m]!;
      const Wy = zy[m]!;
      wx = Wx + dx;
      wy = Wy + dy;
      r2 = wx * wx + wy * wy;
      d2 = dx * dx + dy * dy;
      if (r2 < trap2) trap2 = r2;
      if (r2 > b2) {
        count = it;
        break;
      }
      if (it >= maxiter) break;
      if (m === last || r2 < d2) {
        beta2 += (REBASE_WEIGHT * (Wx * Wx + Wy * Wy + r2)) / (Dx * Dx + Dy * Dy);
        dx = wx;
        dy = wy;
        d2 = r2;
        zx = job.rebase.x;
        zy = job.rebase.y;
        last = job.rebase.length - 1;
        ({ bla, levels, count: bCount, offset: bOffset, r2: bR2 } = lookup(null, job.blaRebase));
        m = 0;
      }
    }
    totals.pixel(q, count, r2, trap2, beta2, steps, 0, skipBound);
  }
}
