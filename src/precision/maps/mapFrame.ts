import { throwIfAborted } from '../../core/work.ts';
import { MAP_MIN_PIXEL_LOG2 } from '../choose.ts';
import type { MapExpr } from '../../plugins/types.ts';
import { frexp } from '../numbers/bigFixed.ts';
import { ZERO_EXP, type OrbitArrays, type ReferenceOrbit } from '../orbit/referenceOrbit.ts';
import type { DeepPlan } from '../pipeline/plan.ts';
import { pixelGeometry } from '../pipeline/view.ts';
import type { MapReferences } from './mapBla.ts';
import { bandFrom, MapKeptBuilder, type MapKept } from './mapKept.ts';
import { MAP_STATE } from './mapPerturbation.ts';
import { mapPool } from './mapPool.ts';
import { mapRows, referencesOf, type MapReferencesRequest, type MapRowsJob } from './mapRows.ts';
import type { MapOrbit } from './mapOrbit.ts';

/**
 * A perturbation frame of a map given as opcodes: a lasting reference orbit in fixed point (and one for the
 * part of the view where the signs of c keep a fold from folding) with its bilinear approximation
 * (`mapBla.ts`), then every pixel by double deltas (`mapPerturbation.ts`): in module workers where there
 * are any (`mapPool.ts`), else in bands of rows on the main thread, so a cancelled render stops between
 * bands. Double deltas hold pixels down to about 1e-304 (`MAP_MIN_PIXEL_LOG2`); deeper views are refused
 * rather than drawn wrong.
 */

/** The smallest pixel double deltas serve here (`MAP_MIN_PIXEL_LOG2`); the scene spec asks for none deeper. */
const MIN_PIXEL = 2 ** MAP_MIN_PIXEL_LOG2;

/** Rows between two turns for the page where the frame runs on the main thread. */
const BAND_ROWS = 8;

/** The orbit in the pipeline's extended-exponent format, for the frame's result. */
function asReferenceOrbit(orbit: MapOrbit, ms: number): ReferenceOrbit {
  const n = orbit.length;
  const main: OrbitArrays = {
    length: n,
    mx: new Float64Array(n),
    my: new Float64Array(n),
    e: new Int32Array(n),
  };
  for (let k = 0; k < n; k++) {
    const x = orbit.x[k]!;
    const y = orbit.y[k]!;
    if (x === 0 && y === 0) {
      main.e[k] = ZERO_EXP;
      continue;
    }
    const exp = frexp(Math.max(Math.abs(x), Math.abs(y)))[1] - 1;
    main.mx[k] = x * 2 ** -exp;
    main.my[k] = y * 2 ** -exp;
    main.e[k] = exp;
  }
  return { main, rebase: main, ms };
}

/** A map frame's channels: [count, class, nu, trap] rows from the top, and its reference. */
export interface MapPixels {
  readonly pixels: Float32Array;
  readonly orbit: ReferenceOrbit;
  readonly referenceMs: number;
  /** with `keep`: what a raise of the limit continues */
  readonly kept?: MapKept;
  /** the pixels continued from `keep.from` (absent: every pixel iterated from its start) */
  readonly resumed?: number;
}

/** Which references a frame ran against: where each sits, and the region the second serves. */
function referencesKey(refs: MapReferences): string {
  const region = refs.region && { offset: refs.region.orbit.offset, signs: refs.region.signs };
  return JSON.stringify({ main: refs.main.orbit.offset, region });
}

export async function mapPixels(
  frame: {
    readonly plan: DeepPlan;
    readonly width: number;
    readonly height: number;
    readonly keepTrap: boolean;
  },
  steps: readonly MapExpr[],
  opts: { readonly signal?: AbortSignal; readonly onProgress?: (done: number, total: number) => void },
  keep?: { readonly from?: MapKept },
): Promise<MapPixels> {
  const { plan, width, height } = frame;
  const start = performance.now();
  const pixel = Number(plan.scale) / height;
  if (!(pixel >= MIN_PIXEL))
    throw new Error(
      `double deltas of a map reach pixels of about ${MIN_PIXEL.toExponential(1)}; this view's are ${pixel.toExponential(1)}`,
    );
  const geometry = pixelGeometry({
    center: plan.center,
    scale: plan.scale,
    rotation: plan.rotation,
    width,
    height,
  });
  const request: MapReferencesRequest = {
    req: { steps, center: plan.center, maxiter: plan.maxiter, bailout: plan.bailout, bits: geometry.bits },
    halfWidth: (width / 2) * pixel,
    halfHeight: (height / 2) * pixel,
  };
  // in a worker where there are workers: a view whose center escapes tries a grid of orbits
  const refs = mapPool ? await mapPool.references(request, opts.signal) : referencesOf(request);
  const orbit = refs.main.orbit;
  const referenceMs = performance.now() - start;
  const job: MapRowsJob = {
    steps,
    refs,
    width,
    height,
    cos: geometry.cos,
    sin: geometry.sin,
    pixel,
    center: [Number(plan.center[0]), Number(plan.center[1])],
    maxiter: plan.maxiter,
    bailout: plan.bailout,
    power: plan.power,
    keepTrap: frame.keepTrap,
  };
  // a raise continues the kept frame where it ran against the same references, else starts over
  const key = referencesKey(refs);
  const from = keep?.from?.references === key ? keep.from : undefined;
  const builder = keep && new MapKeptBuilder(width, height, plan.maxiter, key);
  const raise = { ...(from ? { from } : {}), ...(builder ? { keep: builder } : {}) };
  let pixels: Float32Array;
  if (mapPool) pixels = await mapPool.rows(job, opts.signal, opts.onProgress, raise);
  else {
    pixels = new Float32Array(width * height * 4);
    for (let j = 0; j < height; j += BAND_ROWS) {
      throwIfAborted(opts.signal);
      opts.onProgress?.(j * width, width * height + 1);
      // let the page breathe between bands of rows
      await new Promise((resolve) => setTimeout(resolve, 0));
      const j1 = Math.min(height, j + BAND_ROWS);
      const kept = builder && new Float64Array((j1 - j) * width * MAP_STATE);
      mapRows(job, j, j1, pixels.subarray(j * width * 4, j1 * width * 4), {
        ...(from ? { from: bandFrom(from, j, j1, width) } : {}),
        ...(kept ? { kept } : {}),
      });
      if (kept) builder!.add(j, j1, kept);
    }
  }
  return {
    pixels,
    orbit: asReferenceOrbit(orbit, referenceMs),
    referenceMs,
    ...(builder ? { kept: builder.finish(pixels) } : {}),
    ...(from ? { resumed: from.states.length / MAP_STATE } : {}),
  };
}
