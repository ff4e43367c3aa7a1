import { viewBla, type BlaPair } from '../bla/linearBla.ts';
import type { DeepPlan } from './plan.ts';
import { maxOffsetLog2, pixelGeometry, type DeepReference, type DeepView } from './view.ts';
import { renderRows } from './rowPool.ts';
import { renderCoarseToFine, type CoarseOptions } from './coarsePasses.ts';
import { directConstant, imageFields, type RowsJob } from '../kernels/rowsJob.ts';
import { CHECKPOINT } from '../kernels/doubleRows.ts';
import { provesInterior } from '../kernels/attractingCycle.ts';
import { BACKWARD_LIMIT } from './limits.ts';
import {
  plainBlaSliced,
  rowsOrbitsSliced,
  type BlaRadius,
  type PlainBla,
  type PlainOrbit,
} from '../bla/plain.ts';
import { buildQuadBlaSliced, type QuadBla } from '../bla/quadBla.ts';
import type { ReferenceOrbit } from '../orbit/referenceOrbit.ts';

/**
 * The `perturbation-f64` channels of a view: double deltas in the worker pool with the loose BLA radii, then
 * the pixels their backward error flags recomputed in the pool with the strict ones. No GPU involved; the
 * renderer only colors the result.
 */
export interface DoubleDeltaChannels {
  /** [count, class, nu, trap] per pixel, rows from the top */
  readonly pixels: Float32Array;
  readonly corrected: number;
  readonly backwardMax: number;
  /**
   * Pixels the loop proved bounded, none of them corrected; absent where the frame checks none for
   * attracting cycles (`RowsJob.interior`).
   */
  readonly proven?: number;
  readonly blaLevels: number;
  /** the double-delta forms of the tables and the quadratic ones (the linear ones are the frame's) */
  readonly blaMs: number;
  /** the loose pass over the image in the worker pool */
  readonly iterateMs: number;
  readonly correctMs: number;
  /** what a raise of the limit continues from, where the frame was asked to keep it */
  readonly state?: DoubleDeltaState;
  /** pixels a continued frame iterated again (absent: the frame was computed whole) */
  readonly reiterated?: number;
  /** of those, pixels resumed from their checkpoints */
  readonly resumed?: number;
}

/**
 * What a double-delta frame keeps so that the same view at a higher limit recomputes only the pixels whose
 * reach (`RowsJob.reach`) that limit attains: every other pixel ends there exactly as it did.
 */
export interface DoubleDeltaState {
  readonly maxiter: number;
  /** the loose pass's channels, unreliable marks kept */
  readonly loose: Float32Array;
  readonly looseReach: Float32Array;
  /** the loose pass's checkpoints (`RowsJob.horizon`), where the image is small enough to keep them */
  readonly checkpoints?: Float64Array;
  /** the frame's channels: the loose ones with the flagged pixels corrected */
  readonly pixels: Float32Array;
  /** the reach of each corrected pixel's strict pass (NaN where the loose pass was reliable) */
  readonly strictReach: Float32Array;
  /** which orbits had quadratic tables: a limit whose longer orbit changes that starts afresh */
  readonly quad: readonly [boolean, boolean];
  readonly backwardMax: number;
  /** pixels proven bounded: their reach is past every limit, so a raise keeps them */
  readonly proven: number;
}

interface Tables {
  readonly main: PlainBla | null;
  readonly rebase: PlainBla | null;
}

interface QuadTables {
  readonly main: QuadBla | null;
  readonly rebase: QuadBla | null;
}

interface Prepared {
  readonly orbit: ReferenceOrbit;
  readonly tables: BlaPair;
  readonly levels: number;
  readonly plain: { readonly main: PlainOrbit; readonly rebase: PlainOrbit };
  /** the GPU pass's correction needs only the strict ones; most views never need them */
  readonly loose: (signal?: AbortSignal) => Promise<Tables>;
  readonly strict: (signal?: AbortSignal) => Promise<Tables>;
  /** the quadratic tables of the loose pass, for z² + c, built in slices on first use */
  readonly quad: (signal?: AbortSignal) => Promise<QuadTables>;
}

// the last view's doubles: recoloring and re-rendering at the same center reuse them
let cache: Prepared | undefined;

/**
 * `built`: the view's BLA tables when the GPU pass has them already (else `viewBla`'s). The conversions to
 * doubles run in slices: a long orbit's take hundreds of milliseconds.
 */
async function prepare(
  orbit: ReferenceOrbit,
  plan: DeepPlan,
  logMaxDc: number,
  built?: BlaPair,
  signal?: AbortSignal,
): Promise<Prepared> {
  const view = built ? undefined : viewBla(orbit, plan.plane === 'parameter', plan.power, logMaxDc);
  const tables = built ?? view!.tables;
  if (cache?.tables === tables) return cache;
  const { main, rebase } = tables;
  const plainTables = async (radius: BlaRadius, signal?: AbortSignal): Promise<Tables> => {
    const m = main.levels > 0 ? await plainBlaSliced(main, radius, signal) : null;
    return {
      main: m,
      rebase: rebase === main ? m : rebase.levels > 0 ? await plainBlaSliced(rebase, radius, signal) : null,
    };
  };
  const plain = cache?.orbit === orbit ? cache.plain : await rowsOrbitsSliced(orbit, signal);
  // another render may have prepared these tables while this one converted
  if (cache?.tables === tables) return cache;
  cache = {
    orbit,
    tables,
    levels: main.levels,
    plain,
    loose: builtOnce((s) => plainTables('loose', s)),
    strict: builtOnce((s) => plainTables('strict', s)),
    quad: quadTables(plain, plan, logMaxDc),
  };
  return cache;
}

/**
 * The quadratic tables of a view's orbits (whose bailout is the plan's: an orbit is computed for one), built
 * on first use and kept; a build a cancelled render left unfinished is not.
 */
function quadTables(plain: Prepared['plain'], plan: DeepPlan, logMaxDc: number): Prepared['quad'] {
  return builtOnce(async (signal) => {
    if (Math.round(plan.power) !== 2) return { main: null, rebase: null };
    const parameterPlane = plan.plane === 'parameter';
    const table = (o: PlainOrbit) => buildQuadBlaSliced(o, parameterPlane, logMaxDc, plan.bailout, signal);
    const main = await table(plain.main);
    return { main, rebase: plain.rebase === plain.main ? main : await table(plain.rebase) };
  });
}

/**
 * A sliced build run on first use and kept; one a cancelled render left unfinished is not: it stops at its
 * next slice, and a later render starts its own.
 */
function builtOnce<T>(build: (signal?: AbortSignal) => Promise<T>): (signal?: AbortSignal) => Promise<T> {
  // `pending`: the signal of the render building it, until it is built
  let built: { pending: AbortSignal | undefined; tables: Promise<T> } | undefined;
  return (signal) => {
    // a build whose render was cancelled stops at its next slice: a later render starts its own
    if (!built || built.pending?.aborted) {
      const tables = build(signal);
      const entry = { tables, pending: signal };
      built = entry;
      tables.then(
        () => (entry.pending = undefined),
        () => {
          if (built === entry) built = undefined;
        },
      );
    }
    return built.tables;
  };
}

/** The view center as the reference point, tables for the image's half diagonal. */
function ownReference(view: DeepView): DeepReference {
  return { center: view.center, logMaxDc: maxOffsetLog2(view.width, view.height, pixelGeometry(view)) };
}

/**
 * The view's rows job, its tables left for the pass to choose (none yet), and its prepared tables.
 * `reference`: the point `orbit` was computed at and the |δc| its tables serve.
 */
async function viewJob(
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  reference: DeepReference,
  built?: BlaPair,
  signal?: AbortSignal,
): Promise<{ job: RowsJob; prepared: Prepared }> {
  const g = pixelGeometry(view);
  const prepared = await prepare(orbit, plan, reference.logMaxDc, built, signal);
  const fields = imageFields(plan, view, g);
  const constant = directConstant(plan.plane, reference.center, plan.c);
  // a cycle proven for c as doubles hold it speaks for the pixel within the budget its count may err by
  const interior =
    plan.plane === 'parameter' &&
    Math.round(plan.power) === 2 &&
    provesInterior(fields.pixel, Math.hypot(constant.hx, constant.hy), BACKWARD_LIMIT);
  const job: RowsJob = {
    ...fields,
    main: prepared.plain.main,
    rebase: prepared.plain.rebase,
    blaMain: null,
    blaRebase: null,
    keepTrap,
    constant,
    ...(reference.origin ? { origin: reference.origin } : {}),
    ...(interior ? { interior } : {}),
  };
  return { job, prepared };
}

/**
 * How a double-delta frame relates to a raise of its limit: `keep`, keep the state a raise continues from;
 * `from`, the state of the same view (same reference) at a lower limit, continued here.
 */
export interface RaiseState {
  readonly keep?: boolean;
  readonly from?: DoubleDeltaState;
}

/** `reference`: where `orbit` was computed and the |δc| its tables serve; by default the view's own. */
export async function doubleDeltaChannels(
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  opts: CoarseOptions = {},
  reference: DeepReference = ownReference(view),
  raise: RaiseState = {},
): Promise<DoubleDeltaChannels> {
  // timed, not taken from the tables: a view that reuses the last one's pays nothing for them
  const tablesStart = performance.now();
  const { job: base, prepared } = await viewJob(
    view,
    plan,
    orbit,
    keepTrap,
    reference,
    undefined,
    opts.signal,
  );
  const quad = await prepared.quad(opts.signal);
  const tablesMs = performance.now() - tablesStart;
  // the loose linear tables only where no quadratic one serves (they are not read there, nor copied)
  const loose = quad.main && quad.rebase ? undefined : await prepared.loose(opts.signal);
  let job: RowsJob = {
    ...base,
    quadMain: quad.main,
    quadRebase: quad.rebase,
    blaMain: quad.main ? null : (loose?.main ?? null),
    blaRebase: quad.rebase ? null : (loose?.rebase ?? null),
  };
  const quadKinds = [quad.main !== null, quad.rebase !== null] as const;
  const from = raise.from;
  if (from && from.quad[0] === quadKinds[0] && from.quad[1] === quadKinds[1]) {
    return continued(from, { ...job, reach: true }, prepared, opts, {
      blaMs: tablesMs,
      levels: quad.main?.levels ?? prepared.levels,
    });
  }
  if (raise.keep || from) job = { ...job, reach: true };
  const iterateStart = performance.now();
  // coarse to fine only for a frame shown as it fills in: the same pixels, a few hand-offs more
  // a frame that keeps its state keeps checkpoints for the next doubling, where the image is small enough
  const loosePass = job.reach && keepsCheckpoints(view) ? { ...job, horizon: 2 * plan.maxiter } : job;
  const rows =
    opts.onCoarse || opts.onPass
      ? await renderCoarseToFine(loosePass, opts)
      : await renderRows(loosePass, opts);
  const correctStart = performance.now();
  if (rows.reach) {
    const loose = rows.pixels.slice();
    const flagged = flaggedIn(loose);
    const correction = await correctListed(rows.pixels, flagged, job, prepared.strict, opts.signal);
    const strictReach = new Float32Array(loose.length / 4).fill(NaN);
    flagged.forEach((k, q) => (strictReach[k] = correction.reach[q]!));
    const backwardMax = Math.max(rows.backwardMax, correction.backwardMax);
    return {
      pixels: rows.pixels,
      corrected: flagged.length,
      backwardMax,
      ...provenOf(job, rows.proven),
      blaLevels: quad.main?.levels ?? prepared.levels,
      blaMs: tablesMs,
      iterateMs: correctStart - iterateStart,
      correctMs: performance.now() - correctStart,
      state: {
        maxiter: plan.maxiter,
        loose,
        looseReach: rows.reach,
        ...(rows.checkpoints ? { checkpoints: rows.checkpoints } : {}),
        pixels: rows.pixels,
        strictReach,
        quad: quadKinds,
        backwardMax,
        proven: rows.proven,
      },
    };
  }
  const correction =
    rows.flagged > 0
      ? await correctFlagged(rows.pixels, job, prepared.strict, opts.signal)
      : { corrected: 0, backwardMax: 0 };
  return {
    pixels: rows.pixels,
    corrected: correction.corrected,
    backwardMax: Math.max(rows.backwardMax, correction.backwardMax),
    ...provenOf(job, rows.proven),
    // the levels of the table the pass read: the quadratic one where built
    blaLevels: quad.main?.levels ?? prepared.levels,
    blaMs: tablesMs,
    iterateMs: correctStart - iterateStart,
    correctMs: performance.now() - correctStart,
  };
}

/** A frame's `proven` field: its count where its job checks for attracting cycles. */
function provenOf(job: RowsJob, proven: number): { proven?: number } {
  return job.interior ? { proven } : {};
}

/**
 * Most bytes of checkpoints a frame keeps (`CHECKPOINT` doubles a pixel): a larger image's raise iterates
 * its pixels again from their start.
 */
const CHECKPOINT_BYTES = 2 ** 27;

function keepsCheckpoints(view: DeepView): boolean {
  return view.width * view.height * CHECKPOINT * 8 <= CHECKPOINT_BYTES;
}

/** The checkpoints of the listed pixels, in the list's order. */
function gathered(checkpoints: Float64Array, only: Int32Array): Float64Array {
  const out = new Float64Array(only.length * CHECKPOINT);
  for (let q = 0; q < only.length; q++) {
    out.set(checkpoints.subarray(only[q]! * CHECKPOINT, (only[q]! + 1) * CHECKPOINT), q * CHECKPOINT);
  }
  return out;
}

/** The pixels of `pixels` ([count, class, nu, trap] each) whose class carries the unreliable mark (+ 2). */
function flaggedIn(pixels: Float32Array): Int32Array {
  const flagged: number[] = [];
  for (let k = 0; k < pixels.length / 4; k++) if (pixels[4 * k + 1]! >= 2) flagged.push(k);
  return Int32Array.from(flagged);
}

/**
 * The frame of `from`'s view at the job's higher limit: the pixels whose reach it attains iterated again
 * (`job.only`), the others kept, then the flagged pixels whose strict pass that limit may change corrected
 * again. Each pixel ends as in a frame computed at this limit from the start.
 */
async function continued(
  from: DoubleDeltaState,
  job: RowsJob,
  prepared: Prepared,
  opts: CoarseOptions,
  tables: { readonly blaMs: number; readonly levels: number },
): Promise<DoubleDeltaChannels> {
  const limit = job.maxiter;
  const iterateStart = performance.now();
  const loose = from.loose.slice();
  const looseReach = from.looseReach.slice();
  const checkpoints = from.checkpoints?.slice();
  const again: number[] = [];
  for (let k = 0; k < looseReach.length; k++) if (looseReach[k]! <= limit) again.push(k);
  const only = Int32Array.from(again);
  let backwardMax = from.backwardMax;
  let resumed = 0;
  // the pixels iterated again were not proven: a proven one's reach is past every limit
  let proven = from.proven;
  if (only.length > 0) {
    // the pixels resume from their checkpoints where those lie on this limit's path (the kernel checks)
    const resume = from.checkpoints ? gathered(from.checkpoints, only) : undefined;
    const rows = await renderRows({ ...job, only, ...(resume ? { resume, horizon: 2 * limit } : {}) }, opts);
    for (let q = 0; q < only.length; q++) {
      loose.set(rows.pixels.subarray(4 * q, 4 * q + 4), 4 * only[q]!);
      looseReach[only[q]!] = rows.reach![q]!;
    }
    if (checkpoints && rows.checkpoints) {
      for (let q = 0; q < only.length; q++) {
        checkpoints.set(
          rows.checkpoints.subarray(q * CHECKPOINT, (q + 1) * CHECKPOINT),
          only[q]! * CHECKPOINT,
        );
      }
    }
    backwardMax = Math.max(backwardMax, rows.backwardMax);
    resumed = rows.resumed ?? 0;
    proven += rows.proven;
  }
  const correctStart = performance.now();
  const redone = new Uint8Array(looseReach.length);
  for (const k of only) redone[k] = 1;
  const pixels = loose.slice();
  const flagged = flaggedIn(loose);
  const strictReach = new Float32Array(looseReach.length).fill(NaN);
  const strict: number[] = [];
  for (const k of flagged) {
    const kept = from.strictReach[k]!;
    // a strict pass still valid at this limit, of a loose pass that did not change
    if (redone[k] === 0 && kept > limit) {
      pixels.set(from.pixels.subarray(4 * k, 4 * k + 4), 4 * k);
      strictReach[k] = kept;
    } else strict.push(k);
  }
  const list = Int32Array.from(strict);
  const correction = await correctListed(pixels, list, job, prepared.strict, opts.signal);
  list.forEach((k, q) => (strictReach[k] = correction.reach[q]!));
  // an upper bound: the kept pixels' largest error is not known apart from the frame's
  backwardMax = Math.max(backwardMax, correction.backwardMax);
  return {
    pixels,
    corrected: flagged.length,
    backwardMax,
    ...provenOf(job, proven),
    blaLevels: tables.levels,
    blaMs: tables.blaMs,
    iterateMs: correctStart - iterateStart,
    correctMs: performance.now() - correctStart,
    reiterated: only.length,
    resumed,
    state: {
      maxiter: limit,
      loose,
      looseReach,
      ...(checkpoints ? { checkpoints } : {}),
      pixels,
      strictReach,
      quad: from.quad,
      backwardMax,
      proven,
    },
  };
}

/**
 * The GPU float32 pass's correction, for views double deltas serve: its flagged pixels (class + 2 in `raw`,
 * [count, class, nu, trap] rows from the top) recomputed in the pool with the strict radii, ~30× faster
 * than the per-pixel mirror on the main thread.
 */
export async function correctWithDoubles(
  raw: Float32Array,
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  built: BlaPair,
  signal?: AbortSignal,
): Promise<{ corrected: number; backwardMax: number }> {
  const { job, prepared } = await viewJob(view, plan, orbit, keepTrap, ownReference(view), built, signal);
  return correctFlagged(raw, job, prepared.strict, signal);
}

/**
 * Recomputes the pixels of `pixels` whose class carries the unreliable mark (+ 2) with the strict BLA radii
 * and no direct phase, in the pool, and clears the mark. Returns how many there were and their largest
 * backward error, which may still exceed the limit (a rounding-bound pixel): the frame's report then says so.
 */
export async function correctFlagged(
  pixels: Float32Array,
  job: RowsJob,
  strict: (signal?: AbortSignal) => Tables | Promise<Tables>,
  signal?: AbortSignal,
): Promise<{ corrected: number; backwardMax: number }> {
  const only = flaggedIn(pixels);
  const { backwardMax } = await correctListed(pixels, only, job, strict, signal);
  return { corrected: only.length, backwardMax };
}

/**
 * Recomputes the listed pixels of `pixels` with the strict radii and no direct phase and clears their
 * marks; their largest backward error, and their reach where the job asks for it (else empty).
 */
async function correctListed(
  pixels: Float32Array,
  only: Int32Array,
  job: RowsJob,
  strict: (signal?: AbortSignal) => Tables | Promise<Tables>,
  signal?: AbortSignal,
): Promise<{ backwardMax: number; reach: Float32Array }> {
  if (only.length === 0) return { backwardMax: 0, reach: new Float32Array(0) };
  const tables = await strict(signal);
  const redo = await renderRows(
    {
      ...job,
      blaMain: tables.main,
      blaRebase: tables.rebase,
      quadMain: null,
      quadRebase: null,
      direct: false,
      only,
    },
    signal ? { signal } : {},
  );
  for (let q = 0; q < only.length; q++) {
    const o = only[q]! * 4;
    pixels.set(redo.pixels.subarray(4 * q, 4 * q + 4), o);
    pixels[o + 1] = pixels[o + 1]! % 2;
  }
  return { backwardMax: redo.worstBackward, reach: redo.reach ?? new Float32Array(0) };
}
