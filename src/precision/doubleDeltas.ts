import { buildBla, type BlaTable } from './bla.ts';
import { correctUnreliable } from './correct.ts';
import type { DeepPlan } from './deepScene.ts';
import { pixelGeometry, type DeepView } from './deepView.ts';
import { renderRows, type RowsOptions } from './perturbPool.ts';
import { plainBla, rowsOrbits, type PlainBla, type PlainOrbit, type RowsJob } from './perturbRows.ts';
import type { ReferenceOrbit } from './referenceOrbit.ts';

/**
 * The `perturbation-f64` channels of a view: double deltas in the worker pool with the loose BLA radii, then
 * the pixels their backward error flags recomputed with the strict ones (`correct.ts`). No GPU involved; the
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

interface Prepared {
  readonly orbit: ReferenceOrbit;
  readonly logMaxDc: number;
  readonly tables: { readonly main: BlaTable; readonly rebase: BlaTable };
  readonly plain: { readonly main: PlainOrbit; readonly rebase: PlainOrbit };
  readonly bla: { readonly main: PlainBla; readonly rebase: PlainBla };
  readonly ms: number;
}

// the last view's tables: recoloring and re-rendering at the same center reuse them
let cache: Prepared | undefined;

function prepare(orbit: ReferenceOrbit, plan: DeepPlan, logMaxDc: number): Prepared {
  // the radius depends on |δc|max continuously: reuse a table built for an image up to 2× larger
  if (cache?.orbit === orbit && cache.logMaxDc >= logMaxDc && cache.logMaxDc - 1 <= logMaxDc) return cache;
  const start = performance.now();
  const mandel = plan.fractal === 'mandelbrot';
  const main = buildBla(orbit.main, mandel, logMaxDc);
  const rebase = orbit.rebase === orbit.main ? main : buildBla(orbit.rebase, mandel, logMaxDc);
  const blaMain = plainBla(main, 'loose');
  cache = {
    orbit,
    logMaxDc,
    tables: { main, rebase },
    plain: rowsOrbits(orbit),
    bla: { main: blaMain, rebase: rebase === main ? blaMain : plainBla(rebase, 'loose') },
    ms: performance.now() - start,
  };
  return cache;
}

export async function doubleDeltaChannels(
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  opts: RowsOptions & { readonly checkpoint?: () => void } = {},
): Promise<DoubleDeltaChannels> {
  const g = pixelGeometry(view);
  const logMaxDc = Math.log2((Math.hypot(view.width, view.height) / 2) * g.mant) + g.exp;
  const prepared = prepare(orbit, plan, logMaxDc);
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
    blaMain: prepared.tables.main.levels > 0 ? prepared.bla.main : null,
    blaRebase: prepared.tables.rebase.levels > 0 ? prepared.bla.rebase : null,
    keepTrap,
  };
  const rows = await renderRows(job, opts);
  const correctStart = performance.now();
  const correction =
    rows.flagged > 0
      ? await correctUnreliable(rows.pixels, view, plan, orbit, keepTrap, prepared.tables, opts.checkpoint)
      : { corrected: 0, backwardMax: 0 };
  return {
    pixels: rows.pixels,
    corrected: correction.corrected,
    backwardMax: Math.max(rows.backwardMax, correction.backwardMax),
    blaLevels: prepared.tables.main.levels,
    blaMs: prepared.ms,
    correctMs: performance.now() - correctStart,
    steps: rows.steps,
    workers: rows.workers,
  };
}
