import { pixelOffsetUnits } from '../../core/pixelContract.ts';
import { trailingZeros } from '../bla/linearBla.ts';
import { BACKWARD_LIMIT, BLA_MIN_LEVEL, REBASE_ROUNDINGS, STEP_ROUNDINGS } from '../pipeline/limits.ts';
import { binomials } from './pixelMirror.ts';
import type { RowsJob, RowsResult } from './rowsJob.ts';
import { U64, type PlainBla } from '../bla/plain.ts';
import type { QuadBla } from '../bla/quadBla.ts';
import { DIRECT_SLOTS, DIRECT_WEIGHT, directSimd } from './directSimd.ts';
import { attractingPeriod } from './attractingCycle.ts';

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
 * Interior checks (z² + c on the parameter plane, `RowsJob.interior`): at fixed iterations a pixel still
 * running, in either phase, is checked for an attracting cycle (`attractingCycle.ts`); one found ends it
 * bounded, with the channels iterating it to any limit gives, and its reach past every limit.
 *
 * Norms are Euclidean and squared (no square roots or max-norms in the loop): β² += 2k²(|a|² + |b|²)/|D|²
 * bounds (k(|a| + |b|)/|D|)².
 */
/** β² weights of a plain step and of a rebase (see `plainBla` for skips). */
const STEP_WEIGHT = 2 * STEP_ROUNDINGS * STEP_ROUNDINGS;
const REBASE_WEIGHT = 2 * REBASE_ROUNDINGS * REBASE_ROUNDINGS;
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
  pairs: DirectPairs = 'simd',
): RowsResult {
  const totals = new Totals(job, out, start, reach);
  if (Math.round(job.power) === 2) quadratic(job, start, end, totals, checkpoints, resume, pairs);
  else higherPower(job, start, end, totals);
  return totals.result();
}

/**
 * How the direct phase runs two pixels at once: in WebAssembly SIMD (the JavaScript pair where it is
 * missing), in JavaScript, or not at all (one pixel at a time). All three give the same channels.
 */
export type DirectPairs = 'simd' | 'scalar' | 'none';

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
  proven = 0;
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
   * a pixel still running at the limit differs at any higher one. `proven`: bounded at every limit (an
   * attracting cycle), so it differs at none.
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
    proven = false,
  ) {
    this.steps += steps;
    this.direct += direct;
    // NaN (a vanishing derivative) counts as unreliable too
    const reliable = beta2 < this.limit2;
    const backward = beta2 >= 0 ? Math.sqrt(beta2) * this.unit : Infinity;
    if (reliable) {
      this.backwardMax = Math.max(this.backwardMax, backward);
      if (proven) this.proven++;
    } else this.flagged++;
    this.worstBackward = Math.max(this.worstBackward, backward);
    const o = (q - this.start) * 4;
    const out = this.out;
    out[o] = count;
    out[o + 1] = (count < 0 ? 1 : 0) + (reliable ? 0 : 2);
    out[o + 2] = count < 0 ? -1 : count - Math.log((0.5 * Math.log(r2)) / this.logBailout) / this.logP;
    out[o + 3] = this.job.keepTrap ? Math.sqrt(trap2) : 0;
    // float32 holds integers exactly below 2^24 (and Infinity): a larger bound is stored lowered to it
    if (this.reach) {
      this.reach[q - this.start] =
        count >= 0 ? Math.min(bound, REACH_CAP) : proven ? REACH_CAP : this.job.maxiter;
    }
  }

  result(): RowsResult {
    const { backwardMax, worstBackward, flagged, steps, direct, resumed, proven } = this;
    return {
      backwardMax,
      worstBackward,
      flagged,
      steps,
      direct,
      proven,
      ...(resumed > 0 ? { resumed } : {}),
    };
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
 * steps, the largest direct weight, the skip bound, the horizon, the next interior check], where `place` is
 * where the loop goes on: at a lookup (`CHECKPOINT_LOOP`), after a test (`CHECKPOINT_TEST`), or in the
 * direct phase (`CHECKPOINT_DIRECT`, whose δ slots hold z itself); 0: none.
 */
export const CHECKPOINT = 16;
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
 * The state of the two pixels `quadratic` holds (lanes 0 and 1), slot by slot: slot S of lane l at S + l, the
 * first ones those of the SIMD pair's memory (`DIRECT_SLOTS`, `directSimd.ts`). `perturb` leaves a pixel's
 * state there on entering the direct phase, the direct loops (`directSteps`, `directPair`) take it up, and
 * `perturb` again after a refused direct step. Integers (counts, indices) are stored as doubles.
 */
const slot = (name: (typeof DIRECT_SLOTS)[number]) => 2 * DIRECT_SLOTS.indexOf(name);
const S_WX = slot('wx');
const S_WY = slot('wy');
const S_DERX = slot('Dx');
const S_DERY = slot('Dy');
const S_R2 = slot('r2');
const S_BETA2 = slot('beta2');
const S_WORST = slot('worst');
const S_TRAP2 = slot('trap2');
/** the direct phase's c less its high part: lo + δc (parameter plane), lo (dynamical plane) */
const S_CX = slot('cx');
const S_CY = slot('cy');
const S_ONE = slot('one');
const S_CHX = slot('chx');
const S_CHY = slot('chy');
const S_PER_STEP = slot('perStep');
const S_B2 = slot('b2');
const S_Q = 2 * DIRECT_SLOTS.length;
const S_ENTRY = S_Q + 2;
const S_IT = S_Q + 4;
const S_M = S_Q + 6;
const S_ON_REBASE = S_Q + 8;
const S_DX = S_Q + 10;
const S_DY = S_Q + 12;
const S_D2 = S_Q + 14;
const S_STEPS = S_Q + 16;
const S_DIRECT = S_Q + 18;
const S_SKIP = S_Q + 20;
const S_TAKEN = S_Q + 22;
const S_COUNT = S_Q + 24;
const S_DCX = S_Q + 26;
const S_DCY = S_Q + 28;
/** the iteration of the pixel's next interior check (`interiorCycle`; Infinity: none) */
const S_CHECK = S_Q + 30;
const LANES_SIZE = S_Q + 32;
/** the second lane's offset */
const LANE = 1;

/** How `perturb` leaves a pixel: finished (written to the totals), or in the direct phase. */
const FINISHED = 0;
const IN_DIRECT = 1;
/** How a direct loop leaves a pixel: still in the phase (its step cap), escaped, at the limit, or refused. */
const GOES_ON = 0;
const ESCAPED = 1;
const AT_LIMIT = 2;
const REFUSED = 3;

/** What `quadratic`'s loops share over a range of pixels. */
interface QuadRange {
  readonly job: RowsJob;
  readonly start: number;
  readonly totals: Totals;
  readonly checkpoints: Float64Array | undefined;
  readonly resume: Float64Array | undefined;
  /** checkpoints serve limits up to this one (none taken without an array for them) */
  readonly horizon: number;
  readonly b2: number;
  /** the β² a direct step may add: a quarter of the budget over maxiter steps (negative: no direct phase) */
  readonly perStep: number;
  /** the derivative's constant: 1 (parameter plane), 0 (dynamical plane) */
  readonly one: number;
  /** the loop looks for attracting cycles (`RowsJob.interior`) */
  readonly proving: boolean;
  readonly main: ReturnType<typeof lookup>;
  readonly rebase: ReturnType<typeof lookup>;
}

/**
 * z² + c (either plane): skips at the lookup points (reference index ≡ 1 mod 4), single steps between
 * them, and the direct phase. Its own loops, apart from the general power's, so V8 keeps their state in
 * registers. The direct phase iterates two pixels at once where it can (the f64x2 loop of
 * `directSimd.ts`, else `directPair`): one pixel's step is a chain of dependent operations, and two chains
 * overlap. Each pixel keeps its own arithmetic, so the order in which pixels run changes nothing they
 * compute.
 */
function quadratic(
  job: RowsJob,
  start: number,
  end: number,
  totals: Totals,
  checkpoints: Float64Array | undefined,
  resume: Float64Array | undefined,
  pairs: DirectPairs,
): void {
  const range: QuadRange = {
    job,
    start,
    totals,
    checkpoints,
    resume,
    horizon: checkpoints ? (job.horizon ?? -Infinity) : -Infinity,
    b2: job.bailout * job.bailout,
    perStep: job.direct === false ? -1 : totals.limit2 / (4 * job.maxiter),
    one: job.parameterPlane ? 1 : 0,
    proving: job.interior === true && job.parameterPlane && job.direct !== false,
    main: lookup(job.quadMain, job.blaMain),
    rebase: lookup(job.quadRebase, job.blaRebase),
  };
  const simd = pairs === 'simd' ? directSimd() : null;
  const lanes = simd ? simd.state : new Float64Array(LANES_SIZE);
  const { hx, hy } = job.constant;
  for (const at of [0, LANE]) {
    lanes[at + S_ONE] = range.one;
    lanes[at + S_CHX] = hx;
    lanes[at + S_CHY] = hy;
    lanes[at + S_PER_STEP] = range.perStep;
    lanes[at + S_B2] = range.b2;
  }
  const { maxiter } = job;
  const { perStep, b2, one } = range;
  let next = start;
  // a pixel in the direct phase whose interior check is due takes it: false when that proved it bounded
  const goesOn = (lane: number): boolean =>
    !(lanes[lane + S_IT]! >= lanes[lane + S_CHECK]! && interiorCheck(range, lanes, lane));
  // fills a lane with the next pixel that reaches the direct phase, finishing those that end before it
  const fill = (lane: number): boolean => {
    while (next < end) {
      begin(range, lanes, lane, next++);
      if (perturb(range, lanes, lane) === IN_DIRECT && goesOn(lane)) return true;
    }
    return false;
  };
  // a pixel's direct loop ended: finish it, or back to perturbation after a refused step
  const settle = (lane: number, how: number): boolean => {
    if (how === GOES_ON) {
      if (goesOn(lane)) return true;
    } else if (how === REFUSED) {
      rebaseLane(lanes, lane);
      if (perturb(range, lanes, lane) === IN_DIRECT && goesOn(lane)) return true;
    } else finishDirect(range, lanes, lane, how);
    return fill(lane);
  };
  // steps the lane's pixel may take before its limit or its next interior check
  const room = (lane: number): number => Math.min(maxiter, lanes[lane + S_CHECK]!) - lanes[lane + S_IT]!;
  let a = fill(0);
  let b = a && fill(LANE);
  while (a || b) {
    if (a && b && pairs !== 'none') {
      const n = Math.min(room(0), room(LANE));
      if (simd) advanced(lanes, simd.pair(n));
      else directPair(lanes, n, perStep, b2, hx, hy, one);
      // the steps the pair stopped at, one pixel at a time (after a check the pair's end made due)
      a = goesOn(0) ? settle(0, directSteps(lanes, 0, 1, maxiter, perStep, b2, hx, hy, one)) : fill(0);
      b = goesOn(LANE)
        ? settle(LANE, directSteps(lanes, LANE, 1, maxiter, perStep, b2, hx, hy, one))
        : fill(LANE);
    } else if (a) a = settle(0, directSteps(lanes, 0, room(0), maxiter, perStep, b2, hx, hy, one));
    else b = settle(LANE, directSteps(lanes, LANE, room(LANE), maxiter, perStep, b2, hx, hy, one));
  }
}

/** First iteration of the interior checks (either phase); each later one `INTERIOR_GROWTH` times further. */
const INTERIOR_FIRST = 1024;
const INTERIOR_GROWTH = 4;
/** A check looks this share of its iteration ahead for the cycle's period, at most `INTERIOR_PERIOD`. */
const INTERIOR_LOOKAHEAD = 1 / 8;
const INTERIOR_PERIOD = 1024;

/**
 * The interior check due at iteration `due` of a pixel at iteration `it` ≥ `due` whose orbit is at w, its c
 * less the high part at (cx, cy): an attracting cycle (`attractingCycle.ts`) ends the pixel bounded, at
 * any limit. Checks fall at fixed iterations (a pixel that passes one inside a skip takes it at the next
 * test), so a pixel is checked alike at every limit and on every resume. `next`: the next check's iteration.
 */
function interiorCycle(
  range: QuadRange,
  due: number,
  it: number,
  wx: number,
  wy: number,
  cx: number,
  cy: number,
) {
  let next = due;
  while (next <= it) next *= INTERIOR_GROWTH;
  const { hx, hy } = range.job.constant;
  const most = Math.min(INTERIOR_PERIOD, Math.floor(due * INTERIOR_LOOKAHEAD));
  return { next, ...attractingPeriod(wx, wy, cx, cy, hx, hy, most, range.b2) };
}

/**
 * The due interior check of the direct-phase pixel in lane `at` (`interiorCycle`); true when it proved the
 * pixel bounded, which it then finishes. The check's steps count with the pixel's.
 */
function interiorCheck(range: QuadRange, lanes: Float64Array, at: number): boolean {
  const cycle = interiorCycle(
    range,
    lanes[at + S_CHECK]!,
    lanes[at + S_IT]!,
    lanes[at + S_WX]!,
    lanes[at + S_WY]!,
    lanes[at + S_CX]!,
    lanes[at + S_CY]!,
  );
  lanes[at + S_CHECK] = cycle.next;
  lanes[at + S_STEPS] += cycle.steps;
  if (cycle.period === 0) return false;
  // the orbit's least |z|² is on the cycle it came this close to: the search's steps went once round it
  const trap2 = Math.min(lanes[at + S_TRAP2]!, cycle.trap2);
  const q = lanes[at + S_Q]!;
  const r2 = lanes[at + S_R2]!;
  range.totals.pixel(
    q,
    -1,
    r2,
    trap2,
    lanes[at + S_BETA2]!,
    lanes[at + S_STEPS]!,
    lanes[at + S_DIRECT]!,
    Infinity,
    true,
  );
  return true;
}

/** A pixel's starting state in lane `at`: from the orbit's start, or from its checkpoint where that serves. */
function begin(range: QuadRange, lanes: Float64Array, at: number, q: number): void {
  const { job, resume } = range;
  const { maxiter } = job;
  const [dcx, dcy] = plainOffset(job, q);
  lanes[at + S_Q] = q;
  lanes[at + S_DCX] = dcx;
  lanes[at + S_DCY] = dcy;
  const { lx, ly } = job.constant;
  lanes[at + S_CX] = job.parameterPlane ? lx + dcx : lx;
  lanes[at + S_CY] = job.parameterPlane ? ly + dcy : ly;
  lanes[at + S_TAKEN] = range.checkpoints === undefined ? 1 : 0;
  const c = (q - range.start) * CHECKPOINT;
  if (resume && resume[c]! > 0 && resumable(resume, c, maxiter, range.totals.limit2)) {
    range.totals.resumed++;
    const entry = resume[c]!;
    const m = resume[c + 2]!;
    const onRebase = resume[c + 3]!;
    const dx = resume[c + 4]!;
    const dy = resume[c + 5]!;
    lanes[at + S_ENTRY] = entry;
    lanes[at + S_IT] = resume[c + 1]!;
    lanes[at + S_M] = m;
    lanes[at + S_ON_REBASE] = onRebase;
    lanes[at + S_DX] = dx;
    lanes[at + S_DY] = dy;
    lanes[at + S_DERX] = resume[c + 6]!;
    lanes[at + S_DERY] = resume[c + 7]!;
    lanes[at + S_BETA2] = resume[c + 8]!;
    lanes[at + S_TRAP2] = resume[c + 9]!;
    lanes[at + S_STEPS] = resume[c + 10]!;
    lanes[at + S_DIRECT] = resume[c + 11]!;
    lanes[at + S_WORST] = resume[c + 12]!;
    lanes[at + S_SKIP] = resume[c + 13]!;
    lanes[at + S_CHECK] = resume[c + 15]!;
    // what the last test left: z = Z_m + δ, as it computed them (the direct phase: z itself)
    const orbit = onRebase === 1 ? job.rebase : job.main;
    const wx = entry === CHECKPOINT_DIRECT ? dx : orbit.x[m]! + dx;
    const wy = entry === CHECKPOINT_DIRECT ? dy : orbit.y[m]! + dy;
    lanes[at + S_WX] = wx;
    lanes[at + S_WY] = wy;
    lanes[at + S_R2] = wx * wx + wy * wy;
    lanes[at + S_D2] = dx * dx + dy * dy;
    lanes[at + S_COUNT] = -1;
    return;
  }
  // parameter plane from z_1 = c (Z_1 + δc, D_1 = 1); dynamical plane from z_0 = Z_0 + δc (D_0 = 1)
  const m = job.parameterPlane ? 1 : 0;
  const wx = job.main.x[m]! + dcx;
  const wy = job.main.y[m]! + dcy;
  const r2 = wx * wx + wy * wy;
  lanes[at + S_ENTRY] = 0;
  lanes[at + S_IT] = m;
  lanes[at + S_M] = m;
  lanes[at + S_ON_REBASE] = 0;
  lanes[at + S_DX] = dcx;
  lanes[at + S_DY] = dcy;
  lanes[at + S_WX] = wx;
  lanes[at + S_WY] = wy;
  lanes[at + S_DERX] = 1;
  lanes[at + S_DERY] = 0;
  lanes[at + S_R2] = r2;
  lanes[at + S_D2] = dcx * dcx + dcy * dcy;
  lanes[at + S_BETA2] = 0;
  lanes[at + S_TRAP2] = r2;
  lanes[at + S_STEPS] = m;
  lanes[at + S_DIRECT] = 0;
  lanes[at + S_WORST] = 0;
  lanes[at + S_SKIP] = Infinity;
  lanes[at + S_CHECK] = range.proving ? INTERIOR_FIRST : Infinity;
  lanes[at + S_COUNT] = r2 > range.b2 ? m : -1;
}

/** After a refused direct step: perturbation resumes from Z_0 of the rebase orbit with δ = z exactly. */
function rebaseLane(lanes: Float64Array, at: number): void {
  lanes[at + S_DX] = lanes[at + S_WX]!;
  lanes[at + S_DY] = lanes[at + S_WY]!;
  lanes[at + S_D2] = lanes[at + S_R2]!;
  lanes[at + S_ON_REBASE] = 1;
  lanes[at + S_M] = 0;
  lanes[at + S_ENTRY] = 0;
}

/** A pixel whose direct phase ended by escape or at the limit: its checkpoint there, and its channels. */
function finishDirect(range: QuadRange, lanes: Float64Array, at: number, how: number): void {
  const q = lanes[at + S_Q]!;
  const it = lanes[at + S_IT]!;
  const beta2 = lanes[at + S_BETA2]!;
  const trap2 = lanes[at + S_TRAP2]!;
  const steps = lanes[at + S_STEPS]!;
  const direct = lanes[at + S_DIRECT]!;
  const worst = lanes[at + S_WORST]!;
  const skip = lanes[at + S_SKIP]!;
  if (how === AT_LIMIT && lanes[at + S_TAKEN] === 0) {
    lanes[at + S_TAKEN] = 1;
    const m = lanes[at + S_M]!;
    const onRebase = lanes[at + S_ON_REBASE]!;
    const wx = lanes[at + S_WX]!;
    const wy = lanes[at + S_WY]!;
    const Dx = lanes[at + S_DERX]!;
    const Dy = lanes[at + S_DERY]!;
    const c = [CHECKPOINT_DIRECT, it, m, onRebase, wx, wy, Dx, Dy, beta2, trap2, steps, direct];
    const check = lanes[at + S_CHECK]!;
    range.checkpoints!.set([...c, worst, skip, range.horizon, check], (q - range.start) * CHECKPOINT);
  }
  const count = how === ESCAPED ? it : -1;
  const bound = Math.min(skip, directBound(range.totals.limit2, worst));
  range.totals.pixel(q, count, lanes[at + S_R2]!, trap2, beta2, steps, direct, bound);
}

/**
 * Perturbation of the pixel in lane `at` from its state there, until it ends (written to the totals) or
 * enters the direct phase (its state back in the lane).
 */
function perturb(range: QuadRange, lanes: Float64Array, at: number): number {
  const { job, horizon, b2, perStep, one, checkpoints } = range;
  const { maxiter } = job;
  const paramPlane = job.parameterPlane;
  const q = lanes[at + S_Q]!;
  const dcx = lanes[at + S_DCX]!;
  const dcy = lanes[at + S_DCY]!;
  // the constant of a step's δ: δc (parameter plane), none (dynamical plane)
  const ax0 = paramPlane ? dcx : 0;
  const ay0 = paramPlane ? dcy : 0;
  // δc², for the F·δc² term of a quadratic skip
  const c2x = dcx * dcx - dcy * dcy;
  const c2y = 2 * dcx * dcy;
  let onRebase = lanes[at + S_ON_REBASE]!;
  const orbit = onRebase === 1 ? job.rebase : job.main;
  let zx = orbit.x;
  let zy = orbit.y;
  let last = orbit.length - 1;
  // the lookup's arrays in locals, swapped at a rebase: read through `bla.`, V8 reloads the fields of an
  // object the loop reassigns at every use
  let {
    quad,
    bla,
    levels,
    count: bCount,
    offset: bOffset,
    r2: bR2,
  } = onRebase === 1 ? range.rebase : range.main;
  let entry = lanes[at + S_ENTRY]!;
  let it = lanes[at + S_IT]! | 0;
  let m = lanes[at + S_M]! | 0;
  let dx = lanes[at + S_DX]!;
  let dy = lanes[at + S_DY]!;
  let wx = lanes[at + S_WX]!;
  let wy = lanes[at + S_WY]!;
  let Dx = lanes[at + S_DERX]!;
  let Dy = lanes[at + S_DERY]!;
  let r2 = lanes[at + S_R2]!;
  let d2 = lanes[at + S_D2]!;
  let beta2 = lanes[at + S_BETA2]!;
  let trap2 = lanes[at + S_TRAP2]!;
  let steps = lanes[at + S_STEPS]! | 0;
  const direct = lanes[at + S_DIRECT]! | 0;
  // the largest roundings over the derivative a direct step (or the phase's entry) had: `directBound`
  let worstDirect = lanes[at + S_WORST]!;
  let count = lanes[at + S_COUNT]!;
  // the next interior check (`interiorCycle`), and whether one proved the pixel bounded
  let check = lanes[at + S_CHECK]!;
  let proven = false;
  // whether the pixel's checkpoint is taken (a closure writing it would move the loop's state to the heap)
  let taken = lanes[at + S_TAKEN] === 1;
  skipBound = lanes[at + S_SKIP]!;
  const c = (q - range.start) * CHECKPOINT;
  // Z_m and |Z_m|², loaded by each test and kept for the next step (which reads the same m)
  let Zx = zx[m]!;
  let Zy = zy[m]!;
  let zz = Zx * Zx + Zy * Zy;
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
      const state = [CHECKPOINT_LOOP, it, m, onRebase, dx, dy, Dx, Dy, beta2, trap2, steps, direct];
      checkpoints!.set([...state, worstDirect, bound, horizon, lanes[at + S_CHECK]!], c);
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
            const state = [CHECKPOINT_TEST, it, m, onRebase, dx, dy, Dx, Dy, beta2, trap2, steps, direct];
            checkpoints!.set([...state, worstDirect, skipBound, horizon, lanes[at + S_CHECK]!], c);
          }
          break pixel;
        }
        if (it >= check) {
          const cycle = interiorCycle(range, check, it, wx, wy, lanes[at + S_CX]!, lanes[at + S_CY]!);
          check = cycle.next;
          lanes[at + S_CHECK] = check;
          steps += cycle.steps;
          if (cycle.period > 0) {
            if (cycle.trap2 < trap2) trap2 = cycle.trap2;
            proven = true;
            break pixel;
          }
        }
      }
      const rebase = entry !== CHECKPOINT_DIRECT && (m === last || r2 < d2);
      // δ becomes Z + δ: that sum rounds, and Z itself is stored rounded
      if (rebase) beta2 += (REBASE_WEIGHT * (zz + r2)) / (Dx * Dx + Dy * Dy);
      else if (
        entry === CHECKPOINT_DIRECT ||
        (d2 > DIRECT_DEPARTURE * zz && DIRECT_WEIGHT * (r2 * r2 + r2) < perStep * (Dx * Dx + Dy * Dy))
      ) {
        // the direct phase (`directSteps`), until escape, the cap, or a step whose roundings would weigh
        // more than `perStep` over its derivative: that step is not taken, and perturbation resumes from
        // Z_0 = 0 with δ = z exactly (a rebase, `rebaseLane`)
        // a phase resumed from its checkpoint passed its entry before
        if (entry !== CHECKPOINT_DIRECT) {
          const weight = (DIRECT_WEIGHT * (r2 * r2 + r2)) / (Dx * Dx + Dy * Dy);
          if (weight > worstDirect) worstDirect = weight;
        }
        lanes[at + S_ENTRY] = 0;
        lanes[at + S_IT] = it;
        lanes[at + S_M] = m;
        lanes[at + S_ON_REBASE] = onRebase;
        lanes[at + S_WX] = wx;
        lanes[at + S_WY] = wy;
        lanes[at + S_DERX] = Dx;
        lanes[at + S_DERY] = Dy;
        lanes[at + S_R2] = r2;
        lanes[at + S_BETA2] = beta2;
        lanes[at + S_TRAP2] = trap2;
        lanes[at + S_STEPS] = steps;
        lanes[at + S_WORST] = worstDirect;
        lanes[at + S_SKIP] = skipBound;
        lanes[at + S_TAKEN] = taken ? 1 : 0;
        return IN_DIRECT;
      }
      if (rebase) {
        dx = wx;
        dy = wy;
        d2 = r2;
        onRebase = 1;
        zx = job.rebase.x;
        zy = job.rebase.y;
        last = job.rebase.length - 1;
        ({ quad, bla, levels, count: bCount, offset: bOffset, r2: bR2 } = range.rebase);
        m = 0;
        Zx = zx[0]!;
        Zy = zy[0]!;
        zz = Zx * Zx + Zy * Zy;
      }
    } while (((m - 1) & 3) !== 0);
  }
  const bound = Math.min(skipBound, directBound(range.totals.limit2, worstDirect));
  range.totals.pixel(q, count, r2, trap2, beta2, steps, direct, bound, proven);
  return FINISHED;
}

/**
 * The direct phase of the pixel in lane `at`, at most `cap` steps: z ← z² + c with c = hi + (lo + δc) and
 * D ← 2zD + 1 (dynamical plane: 2zD), each step's roundings added to β² over the new derivative. Returns
 * how it stopped (`GOES_ON` at the cap).
 */
function directSteps(
  lanes: Float64Array,
  at: number,
  cap: number,
  maxiter: number,
  perStep: number,
  b2: number,
  chx: number,
  chy: number,
  one: number,
): number {
  let wx = lanes[at + S_WX]!;
  let wy = lanes[at + S_WY]!;
  let Dx = lanes[at + S_DERX]!;
  let Dy = lanes[at + S_DERY]!;
  let r2 = lanes[at + S_R2]!;
  let beta2 = lanes[at + S_BETA2]!;
  let worst = lanes[at + S_WORST]!;
  let trap2 = lanes[at + S_TRAP2]!;
  const cx0 = lanes[at + S_CX]!;
  const cy0 = lanes[at + S_CY]!;
  let it = lanes[at + S_IT]! | 0;
  const from = it;
  let how = AT_LIMIT;
  while (it < maxiter) {
    if (it - from === cap) {
      how = GOES_ON;
      break;
    }
    const nx = 2 * (wx * Dx - wy * Dy) + one;
    const ny = 2 * (wx * Dy + wy * Dx);
    const x = wx * wx - wy * wy + cx0 + chx;
    const y = 2 * wx * wy + cy0 + chy;
    const next = x * x + y * y;
    const e2 = DIRECT_WEIGHT * (r2 * r2 + next);
    const dd = nx * nx + ny * ny;
    if (!(e2 < perStep * dd)) {
      how = REFUSED;
      break;
    }
    const weight = e2 / dd;
    beta2 += weight;
    if (weight > worst) worst = weight;
    Dx = nx;
    Dy = ny;
    wx = x;
    wy = y;
    r2 = next;
    it++;
    if (r2 < trap2) trap2 = r2;
    if (r2 > b2) {
      how = ESCAPED;
      break;
    }
  }
  lanes[at + S_WX] = wx;
  lanes[at + S_WY] = wy;
  lanes[at + S_DERX] = Dx;
  lanes[at + S_DERY] = Dy;
  lanes[at + S_R2] = r2;
  lanes[at + S_BETA2] = beta2;
  lanes[at + S_WORST] = worst;
  lanes[at + S_TRAP2] = trap2;
  lanes[at + S_IT] = it;
  lanes[at + S_STEPS] += it - from;
  lanes[at + S_DIRECT] += it - from;
  return how;
}

/**
 * The direct phases of both lanes' pixels together, `directSteps`'s arithmetic for each, at most n steps and
 * for as long as neither stops: a step either pixel would refuse or escape at is left to `directSteps`.
 */
function directPair(
  lanes: Float64Array,
  n: number,
  perStep: number,
  b2: number,
  chx: number,
  chy: number,
  one: number,
): void {
  const B = LANE;
  let awx = lanes[S_WX]!;
  let awy = lanes[S_WY]!;
  let aDx = lanes[S_DERX]!;
  let aDy = lanes[S_DERY]!;
  let ar2 = lanes[S_R2]!;
  let abeta2 = lanes[S_BETA2]!;
  let aworst = lanes[S_WORST]!;
  let atrap2 = lanes[S_TRAP2]!;
  const acx = lanes[S_CX]!;
  const acy = lanes[S_CY]!;
  let bwx = lanes[B + S_WX]!;
  let bwy = lanes[B + S_WY]!;
  let bDx = lanes[B + S_DERX]!;
  let bDy = lanes[B + S_DERY]!;
  let br2 = lanes[B + S_R2]!;
  let bbeta2 = lanes[B + S_BETA2]!;
  let bworst = lanes[B + S_WORST]!;
  let btrap2 = lanes[B + S_TRAP2]!;
  const bcx = lanes[B + S_CX]!;
  const bcy = lanes[B + S_CY]!;
  let k = 0;
  for (; k < n; k++) {
    const anx = 2 * (awx * aDx - awy * aDy) + one;
    const any = 2 * (awx * aDy + awy * aDx);
    const ax = awx * awx - awy * awy + acx + chx;
    const ay = 2 * awx * awy + acy + chy;
    const bnx = 2 * (bwx * bDx - bwy * bDy) + one;
    const bny = 2 * (bwx * bDy + bwy * bDx);
    const bx = bwx * bwx - bwy * bwy + bcx + chx;
    const by = 2 * bwx * bwy + bcy + chy;
    const anext = ax * ax + ay * ay;
    const bnext = bx * bx + by * by;
    const ae2 = DIRECT_WEIGHT * (ar2 * ar2 + anext);
    const be2 = DIRECT_WEIGHT * (br2 * br2 + bnext);
    const add = anx * anx + any * any;
    const bdd = bnx * bnx + bny * bny;
    if (!(ae2 < perStep * add && be2 < perStep * bdd && anext <= b2 && bnext <= b2)) break;
    const aw = ae2 / add;
    const bw = be2 / bdd;
    abeta2 += aw;
    bbeta2 += bw;
    if (aw > aworst) aworst = aw;
    if (bw > bworst) bworst = bw;
    aDx = anx;
    aDy = any;
    awx = ax;
    awy = ay;
    ar2 = anext;
    bDx = bnx;
    bDy = bny;
    bwx = bx;
    bwy = by;
    br2 = bnext;
    if (ar2 < atrap2) atrap2 = ar2;
    if (br2 < btrap2) btrap2 = br2;
  }
  lanes[S_WX] = awx;
  lanes[S_WY] = awy;
  lanes[S_DERX] = aDx;
  lanes[S_DERY] = aDy;
  lanes[S_R2] = ar2;
  lanes[S_BETA2] = abeta2;
  lanes[S_WORST] = aworst;
  lanes[S_TRAP2] = atrap2;
  lanes[B + S_WX] = bwx;
  lanes[B + S_WY] = bwy;
  lanes[B + S_DERX] = bDx;
  lanes[B + S_DERY] = bDy;
  lanes[B + S_R2] = br2;
  lanes[B + S_BETA2] = bbeta2;
  lanes[B + S_WORST] = bworst;
  lanes[B + S_TRAP2] = btrap2;
  advanced(lanes, k);
}

/** Both lanes' pixels took k direct steps together. */
function advanced(lanes: Float64Array, k: number): void {
  for (const at of [0, LANE]) {
    lanes[at + S_IT] += k;
    lanes[at + S_STEPS] += k;
    lanes[at + S_DIRECT] += k;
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
