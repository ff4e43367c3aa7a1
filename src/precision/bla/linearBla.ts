import { BLA_MAX_LEVELS, BLA_MIN_LEVEL } from '../pipeline/limits.ts';
import { ZERO_EXP, type OrbitArrays, type ReferenceOrbit } from '../orbit/referenceOrbit.ts';
import { RenderAborted, SLICE_MS, yieldToBrowser } from '../../core/work.ts';

/**
 * Bilinear approximation (BLA) of perturbation: l iterations of δ ← 2Zδ + δ² + δc (z² + c; z^p + c below)
 * starting at reference index s collapse into one step δ ← A·δ + B·δc, valid while |δ| < R. The entries are
 * merged in a binary tree: level k holds the steps of length 2^k starting at s = 1 + j·2^k (index 0 of an orbit
 * from zero has Z = 0, where the step is purely quadratic).
 *
 * Validity (why "provably"): a single step drops δ², which is below ε·|2Zδ| whenever |δ| < ε·|Z| (R_1 = ε|Z|,
 * a factor 2 to spare). For z^p + c (the multibrots) the same holds with A = p·Z^(p−1) and
 * R_1 = ε|Z|/(p − 1), shrunk by the tail factor below. The step drops Σ_{k≥2} C(p,k)·Z^(p−k)·δ^k; over its linear
 * term p·Z^(p−1)·δ that is Σ_{k≥2} (C(p,k)/p)·t^(k−1) with t = |δ|/|Z|, whose first term is (p − 1)·t/2 and whose
 * terms then shrink by (p − k)/(k + 1)·t ≤ (p − 2)·t/3 each, so it is at most ((p − 1)t/2) / (1 − (p − 2)t/3).
 * At t = ε·k/(p − 1) with k = 1 − (p − 2)ε/(3(p − 1)) that is ≤ ε/2 (since k·(2 − k) ≤ 1): the relative error
 * the power-2 entries accept, exactly, at every power (k = 1 and the bound is exact for p = 2). This is the
 * validity radius of "Bivariate linear approximation" (Claude Heiland-Allen), made rigorous for the dropped
 * higher powers of δ. Merging x then y keeps every constituent step inside its own radius:
 *   A = A_y·A_x,  B = A_y·B_x + B_y,  R = min(R_x, (R_y − |B_x|·|δc|max) / |A_x|),
 * with |δc|max the largest pixel offset of the image. With ε equal to the unit roundoff of the deltas, the
 * dropped terms are no larger than the rounding a plain step commits anyway.
 *
 * Magnitudes leave the double range (|A| reaches 4^l, R 1e-1000), so A and B are mantissa · 2^exponent and R
 * is kept as log2. Levels below `BLA_MIN_LEVEL` are not stored: a skip of one or two steps costs about what
 * the steps do, and at most BLA_MAX_LEVELS levels are kept (the GPU's uniform arrays).
 */

export interface BlaTable {
  /** stored levels are BLA_MIN_LEVEL .. BLA_MIN_LEVEL + levels − 1 */
  readonly levels: number;
  /** entries of each stored level, and where the level starts in the arrays */
  readonly count: Int32Array;
  readonly offset: Int32Array;
  readonly ax: Float64Array;
  readonly ay: Float64Array;
  readonly ae: Int32Array;
  readonly bx: Float64Array;
  readonly by: Float64Array;
  readonly be: Int32Array;
  /** log2 R for float32 deltas (ε = 2^-24) and for double deltas (ε = 2^-53) */
  readonly logR32: Float64Array;
  readonly logR64: Float64Array;
  /** min |Z| over the points the step lands on (s + 1 .. s + l): the orbit trap of skipped iterations */
  readonly minZ: Float64Array;
}

/** The tables of a view's main and rebase orbits (the same object on the parameter plane). */
export interface BlaPair {
  readonly main: BlaTable;
  readonly rebase: BlaTable;
}

/** A view's tables as `viewBla` built them: for which orbit and image size, in how long. */
export interface ViewBla {
  readonly orbit: ReferenceOrbit;
  readonly logMaxDc: number;
  readonly tables: BlaPair;
  readonly ms: number;
}

// the last view's: the GPU pass, its correction and the CPU pool of one view share them, and so do re-renders
let last: ViewBla | undefined;

/**
 * The BLA tables of a view's orbit for an image whose largest |δc| is 2^logMaxDc. The radii depend on
 * |δc|max continuously, so the last tables serve an image up to 2× smaller as well.
 */
export function viewBla(
  orbit: ReferenceOrbit,
  parameterPlane: boolean,
  power: number,
  logMaxDc: number,
): ViewBla {
  return cachedBla(orbit, logMaxDc) ?? drain(viewBlaSlices(orbit, parameterPlane, power, logMaxDc));
}

/**
 * `viewBla` built in slices, a turn for the browser between them (`runSliced`): a 10⁶-step orbit's tables
 * take about half a second. A render awaits it first, and its `viewBla` calls then find the tables built.
 */
export function viewBlaSliced(
  orbit: ReferenceOrbit,
  parameterPlane: boolean,
  power: number,
  logMaxDc: number,
  signal?: AbortSignal,
): Promise<ViewBla> {
  const hit = cachedBla(orbit, logMaxDc);
  return hit
    ? Promise.resolve(hit)
    : runSliced(viewBlaSlices(orbit, parameterPlane, power, logMaxDc), signal);
}

function cachedBla(orbit: ReferenceOrbit, logMaxDc: number): ViewBla | undefined {
  return last?.orbit === orbit && last.logMaxDc >= logMaxDc && last.logMaxDc - 1 <= logMaxDc
    ? last
    : undefined;
}

function* viewBlaSlices(
  orbit: ReferenceOrbit,
  parameterPlane: boolean,
  power: number,
  logMaxDc: number,
): Generator<void, ViewBla> {
  const start = performance.now();
  const main = yield* blaSlices(orbit.main, parameterPlane, logMaxDc, power);
  const rebase =
    orbit.rebase === orbit.main ? main : yield* blaSlices(orbit.rebase, parameterPlane, logMaxDc, power);
  // from the first slice to the last (with the pauses, when built in slices)
  last = { orbit, logMaxDc, tables: { main, rebase }, ms: performance.now() - start };
  return last;
}

const LOG_EPS32 = -24;
const LOG_EPS64 = -53;

interface Level {
  ax: Float64Array;
  ay: Float64Array;
  ae: Int32Array;
  bx: Float64Array;
  by: Float64Array;
  be: Int32Array;
  r32: Float64Array;
  r64: Float64Array;
  minZ: Float64Array;
}

function level(n: number): Level {
  return {
    ax: new Float64Array(n),
    ay: new Float64Array(n),
    ae: new Int32Array(n),
    bx: new Float64Array(n),
    by: new Float64Array(n),
    be: new Int32Array(n),
    r32: new Float64Array(n),
    r64: new Float64Array(n),
    minZ: new Float64Array(n),
  };
}

/** Writes (x, y)·2^e normalized (max(|x|, |y|) in [1, 2)) at index j of mantissa/exponent arrays. */
function put(
  xs: Float64Array,
  ys: Float64Array,
  es: Int32Array,
  j: number,
  x: number,
  y: number,
  e: number,
): void {
  const t = Math.max(Math.abs(x), Math.abs(y));
  if (t === 0 || e <= ZERO_EXP / 2) {
    xs[j] = 0;
    ys[j] = 0;
    es[j] = ZERO_EXP;
    return;
  }
  const k = Math.floor(Math.log2(t));
  const s = 2 ** -k;
  xs[j] = x * s;
  ys[j] = y * s;
  es[j] = e + k;
}

function log2Abs(x: number, y: number, e: number): number {
  return x === 0 && y === 0 ? -Infinity : e + 0.5 * Math.log2(x * x + y * y);
}

/** log2(2^a − 2^b), −∞ when b ≥ a. */
function log2Minus(a: number, b: number): number {
  if (b === -Infinity) return a;
  if (b >= a) return -Infinity;
  return a + Math.log2(1 - 2 ** (b - a));
}

/**
 * The BLA tree of one orbit. `parameterPlane`: the step adds δc (B = 1); on the dynamical plane it does not (B = 0).
 * `logMaxDc`: log2 of the largest |δc| of the image. The entries linearize z^p + c (A = p·Z^(p−1), the radius
 * above), any integer power p ≥ 2.
 */
export function buildBla(
  orbit: OrbitArrays,
  parameterPlane: boolean,
  logMaxDc: number,
  power: number,
): BlaTable {
  return drain(blaSlices(orbit, parameterPlane, logMaxDc, power));
}

function* blaSlices(
  orbit: OrbitArrays,
  parameterPlane: boolean,
  logMaxDc: number,
  power: number,
): Generator<void, BlaTable> {
  const p = Math.round(power);
  const L = p >= 2 ? orbit.length : 0;
  // log2 of R_1/|Z|, less log2 ε: 1/(p − 1) and the tail factor k(ε) (see above; both 1 for p = 2)
  const shrink32 = -Math.log2(p - 1) + Math.log2(1 - ((p - 2) * 2 ** LOG_EPS32) / (3 * (p - 1)));
  const shrink64 = -Math.log2(p - 1) + Math.log2(1 - ((p - 2) * 2 ** LOG_EPS64) / (3 * (p - 1)));
  // level 0: one step from s = 1 + j to s + 1, for s + 1 ≤ L − 1
  const n = Math.max(0, L - 2);
  const cur = level(n);
  for (let j = 0; j < n; j++) {
    const s = 1 + j;
    const zx = orbit.mx[s]!;
    const zy = orbit.my[s]!;
    const ze = orbit.e[s]!;
    // Z^(p−1) on the mantissas (each of magnitude below 2√2: p ≤ 32 factors stay far inside the double range)
    let rx = zx;
    let ry = zy;
    for (let k = 2; k < p; k++) {
      const t = rx * zx - ry * zy;
      ry = rx * zy + ry * zx;
      rx = t;
    }
    put(cur.ax, cur.ay, cur.ae, j, p * rx, p * ry, (p - 1) * ze);
    if (parameterPlane) put(cur.bx, cur.by, cur.be, j, 1, 0, 0);
    else put(cur.bx, cur.by, cur.be, j, 0, 0, ZERO_EXP);
    const logZ = log2Abs(zx, zy, ze);
    cur.r32[j] = LOG_EPS32 + shrink32 + logZ;
    cur.r64[j] = LOG_EPS64 + shrink64 + logZ;
    const next = s + 1;
    cur.minZ[j] = Math.hypot(orbit.mx[next]!, orbit.my[next]!) * 2 ** orbit.e[next]!;
    if (j % MERGE_SLICE === MERGE_SLICE - 1) yield;
  }
  const {
    levels: stored,
    counts,
    offset,
    total,
  } = yield* mergeSlices(cur, n, level, (cur, x, y, nxt, j) => {
    // A = A_y·A_x
    const axx = cur.ax[x]!;
    const axy = cur.ay[x]!;
    const ayx = cur.ax[y]!;
    const ayy = cur.ay[y]!;
    put(nxt.ax, nxt.ay, nxt.ae, j, ayx * axx - ayy * axy, ayx * axy + ayy * axx, cur.ae[x]! + cur.ae[y]!);
    // B = A_y·B_x + B_y, summed at the larger exponent
    const e1 = cur.ae[y]! + cur.be[x]!;
    const p1x = ayx * cur.bx[x]! - ayy * cur.by[x]!;
    const p1y = ayx * cur.by[x]! + ayy * cur.bx[x]!;
    const e2 = cur.be[y]!;
    const em = Math.max(e1, e2);
    const s1 = 2 ** Math.max(e1 - em, -1100);
    const s2 = 2 ** Math.max(e2 - em, -1100);
    put(nxt.bx, nxt.by, nxt.be, j, p1x * s1 + cur.bx[y]! * s2, p1y * s1 + cur.by[y]! * s2, em);
    // R = min(R_x, (R_y − |B_x|·|δc|) / |A_x|)
    const logAx = log2Abs(axx, axy, cur.ae[x]!);
    const logBc = log2Abs(cur.bx[x]!, cur.by[x]!, cur.be[x]!) + logMaxDc;
    nxt.r32[j] = Math.min(cur.r32[x]!, log2Minus(cur.r32[y]!, logBc) - logAx);
    nxt.r64[j] = Math.min(cur.r64[x]!, log2Minus(cur.r64[y]!, logBc) - logAx);
    if (Number.isNaN(nxt.r32[j]!)) nxt.r32[j] = -Infinity;
    if (Number.isNaN(nxt.r64[j]!)) nxt.r64[j] = -Infinity;
    nxt.minZ[j] = Math.min(cur.minZ[x]!, cur.minZ[y]!);
    return nxt.r32[j]! > -Infinity;
  });
  const t = level(total);
  // one array at a time: a long orbit's are megabytes each
  for (const key of ['ax', 'ay', 'bx', 'by', 'r32', 'r64', 'minZ', 'ae', 'be'] as const) {
    stored.forEach((lv, k) => t[key].set(lv[key], offset[k]!));
    yield;
  }
  return {
    levels: stored.length,
    count: Int32Array.from(counts),
    offset,
    ax: t.ax,
    ay: t.ay,
    ae: t.ae,
    bx: t.bx,
    by: t.by,
    be: t.be,
    logR32: t.r32,
    logR64: t.r64,
    minZ: t.minZ,
  };
}

/** The kept levels of a merge tree and where each starts once they are placed one after another. */
export interface MergedTree<L> {
  readonly levels: L[];
  readonly counts: number[];
  readonly offset: Int32Array;
  readonly total: number;
}

/** Merges a slice holds between two points where the caller may pause (`mergeSlices`). */
export const MERGE_SLICE = 4096;

/**
 * The merge tree of a BLA table (this one's and `precision/bla/quadBla.ts`'s): level 0 holds `n` single steps, and each
 * level above merges entries 2j and 2j + 1 of the one below (`merge` writes entry j and says whether it is
 * valid). Levels from BLA_MIN_LEVEL are kept, at most BLA_MAX_LEVELS, until one has no valid entry.
 * A generator, so a long orbit's tree can be built in slices (it yields after each MERGE_SLICE merges).
 */
export function* mergeSlices<L>(
  first: L,
  n: number,
  make: (count: number) => L,
  merge: (cur: L, x: number, y: number, next: L, j: number) => boolean,
): Generator<void, MergedTree<L>> {
  const levels: L[] = [];
  const counts: number[] = [];
  let cur = first;
  for (let k = 1; n >= 2; k++) {
    const m = n >> 1;
    const next = make(m);
    let anyValid = false;
    for (let j = 0; j < m; j++) {
      if (merge(cur, 2 * j, 2 * j + 1, next, j)) anyValid = true;
      if (j % MERGE_SLICE === MERGE_SLICE - 1) yield;
    }
    cur = next;
    n = m;
    if (k >= BLA_MIN_LEVEL) {
      if (!anyValid || levels.length === BLA_MAX_LEVELS) break;
      levels.push(cur);
      counts.push(m);
    }
  }
  const offset = new Int32Array(levels.length);
  let total = 0;
  counts.forEach((count, k) => {
    offset[k] = total;
    total += count;
  });
  return { levels, counts, offset, total };
}

/**
 * Runs a generator to its end, giving the browser a turn whenever SLICE_MS have passed at one of its yields.
 * Rejects with an AbortError once `signal` fires.
 */
export async function runSliced<T>(work: Generator<void, T>, signal?: AbortSignal): Promise<T> {
  const start = performance.now();
  let since = start;
  for (;;) {
    const step = work.next();
    if (step.done) {
      // a User Timing entry: the tables' share of a deep frame's first image can be read in devtools or benches
      performance.measure('chaos:deep-tables', { start });
      return step.value;
    }
    if (performance.now() - since < SLICE_MS) continue;
    await yieldToBrowser();
    if (signal?.aborted) throw new RenderAborted();
    since = performance.now();
  }
}

/** Runs a generator to its end, without pausing; its result. */
export function drain<T>(work: Generator<void, T>): T {
  for (;;) {
    const step = work.next();
    if (step.done) return step.value;
  }
}

/** Number of trailing zero bits of a positive integer below 2^31 (32 for zero). */
export function trailingZeros(v: number): number {
  return v === 0 ? 32 : 31 - Math.clz32(v & -v);
}
