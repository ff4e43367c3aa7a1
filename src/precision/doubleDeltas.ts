import { buildBla, type BlaTable } from './bla.ts';
import type { DeepPlan } from './deepScene.ts';
import { pixelGeometry, type DeepView } from './deepView.ts';
import { renderRows, type RowsOptions } from './perturbPool.ts';
import {
  directConstant,
  plainBla,
  rowsOrbits,
  type BlaRadius,
  type PlainBla,
  type PlainOrbit,
  type RowsJob,
} from './perturbRows.ts';
import type { ReferenceOrbit } from './referenceOrbit.ts';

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
  readonly blaLevels: number;
  readonly blaMs: number;
  readonly correctMs: number;
  /** loop steps over the image (iterations plus BLA skips) */
  readonly steps: number;
  readonly workers: number;
}

/** The BLA tables of a view's main and rebase orbits (the same object for Mandelbrot). */
type BlaTables = { readonly main: BlaTable; readonly rebase: BlaTable };

interface Tables {
  readonly main: PlainBla | null;
  readonly rebase: PlainBla | null;
}

interface Prepared {
  readonly orbit: ReferenceOrbit;
  readonly logMaxDc: number;
  readonly levels: number;
  readonly plain: { readonly main: PlainOrbit; readonly rebase: PlainOrbit };
  readonly loose: Tables;
  /** built when a pixel is first flagged: most views never need them */
  readonly strict: () => Tables;
  readonly ms: number;
}

// the last view's tables: recoloring and re-rendering at the same center reuse them
let cache: Prepared | undefined;

function lazy<T>(make: () => T): () => T {
  let value: T | undefined;
  return () => (value ??= make());
}

/** `built`: the view's BLA tables when the GPU pass has them already (the same `buildBla` of the same view). */
function prepare(orbit: ReferenceOrbit, plan: DeepPlan, logMaxDc: number, built?: BlaTables): Prepared {
  // the radius depends on |δc|max continuously: reuse a table built for an image up to 2× larger
  if (cache?.orbit === orbit && cache.logMaxDc >= logMaxDc && cache.logMaxDc - 1 <= logMaxDc) return cache;
  const start = performance.now();
  const mandel = plan.fractal === 'mandelbrot';
  const main = built?.main ?? buildBla(orbit.main, mandel, logMaxDc, plan.power);
  const rebase =
    built?.rebase ??
    (orbit.rebase === orbit.main ? main : buildBla(orbit.rebase, mandel, logMaxDc, plan.power));
  const tables = (radius: BlaRadius): Tables => {
    const m = main.levels > 0 ? plainBla(main, radius) : null;
    return {
      main: m,
      rebase: rebase === main ? m : rebase.levels > 0 ? plainBla(rebase, radius) : null,
    };
  };
  cache = {
    orbit,
    logMaxDc,
    levels: main.levels,
    plain: rowsOrbits(orbit),
    loose: tables('loose'),
    strict: lazy(() => tables('strict')),
    ms: performance.now() - start,
  };
  return cache;
}

/** The view's rows job with the loose tables, and its prepared tables. */
function viewJob(
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  built?: BlaTables,
): { job: RowsJob; prepared: Prepared } {
  const g = pixelGeometry(view);
  const logMaxDc = Math.log2((Math.hypot(view.width, view.height) / 2) * g.mant) + g.exp;
  const prepared = prepare(orbit, plan, logMaxDc, built);
  const job: RowsJob = {
    mandelbrot: plan.fractal === 'mandelbrot',
    power: plan.power,
    maxiter: plan.maxiter,
    bailout: plan.bailout,
    width: view.width,
    height: view.height,
    pixel: g.mant * 2 ** g.exp,
    cos: g.cos,
    sin: g.sin,
    main: prepared.plain.main,
    rebase: prepared.plain.rebase,
    blaMain: prepared.loose.main,
    blaRebase: prepared.loose.rebase,
    keepTrap,
    constant: directConstant(plan.fractal, view.center, plan.c),
  };
  return { job, prepared };
}

export async function doubleDeltaChannels(
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  opts: RowsOptions = {},
): Promise<DoubleDeltaChannels> {
  const { job, prepared } = viewJob(view, plan, orbit, keepTrap);
  const rows = await renderRows(job, opts);
  const correctStart = performance.now();
  const correction =
    rows.flagged > 0
      ? await correctFlagged(rows.pixels, job, prepared.strict, opts.signal)
      : { corrected: 0, backwardMax: 0, steps: 0 };
  return {
    pixels: rows.pixels,
    corrected: correction.corrected,
    backwardMax: Math.max(rows.backwardMax, correction.backwardMax),
    blaLevels: prepared.levels,
    blaMs: prepared.ms,
    correctMs: performance.now() - correctStart,
    steps: rows.steps + correction.steps,
    workers: rows.workers,
  };
}

/**
 * The GPU float32 pass's correction, for views double deltas serve: its flagged pixels (class + 2 in `raw`,
 * [count, class, nu, trap] rows from the top) recomputed in the pool with the strict radii, ~30× faster
 * than the per-pixel mirror on the main thread.
 */
export function correctWithDoubles(
  raw: Float32Array,
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  built: BlaTables,
  signal?: AbortSignal,
): Promise<{ corrected: number; backwardMax: number; steps: number }> {
  const { job, prepared } = viewJob(view, plan, orbit, keepTrap, built);
  return correctFlagged(raw, job, prepared.strict, signal);
}

/**
 * Recomputes the pixels of `pixels` whose class carries the unreliable mark (+ 2) with the strict BLA radii
 * and no direct phase, in the pool, and clears the mark. Returns how many there were and their largest backward error, which may
 * still exceed the limit (a rounding-bound pixel): the frame's report then says so.
 */
export async function correctFlagged(
  pixels: Float32Array,
  job: RowsJob,
  strict: () => Tables,
  signal?: AbortSignal,
): Promise<{ corrected: number; backwardMax: number; steps: number }> {
  const flagged: number[] = [];
  for (let k = 0; k < pixels.length / 4; k++) if (pixels[4 * k + 1]! >= 2) flagged.push(k);
  if (flagged.length === 0) return { corrected: 0, backwardMax: 0, steps: 0 };
  const only = Int32Array.from(flagged);
  const tables = strict();
  const redo = await renderRows(
    { ...job, blaMain: tables.main, blaRebase: tables.rebase, direct: false, only },
    signal ? { signal } : {},
  );
  for (let q = 0; q < only.length; q++) {
    const o = only[q]! * 4;
    pixels.set(redo.pixels.subarray(4 * q, 4 * q + 4), o);
    pixels[o + 1] = pixels[o + 1]! % 2;
  }
  return { corrected: only.length, backwardMax: redo.worstBackward, steps: redo.steps };
}
