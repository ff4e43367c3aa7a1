import { pixelOffsetUnits } from '../../core/pixelContract.ts';
import type { MapExpr } from './mapExpr.ts';
import { mapReferences, referenceFor, type MapReferences } from './mapBla.ts';
import {
  compileDeltaStep,
  MAP_STATE,
  perturbMapPoint,
  type DeltaStep,
  type MapPointKeep,
  type MapPointResult,
} from './mapPerturbation.ts';

/**
 * The rows of a map frame, the same on the main thread and in a worker (`mapRows.worker.ts`): plain data in,
 * [count, class, nu, trap] per pixel out.
 */
export interface MapRowsJob {
  readonly steps: readonly MapExpr[];
  readonly refs: MapReferences;
  readonly width: number;
  readonly height: number;
  readonly cos: number;
  readonly sin: number;
  readonly pixel: number;
  /** the view's center as doubles (which side of an axis a pixel lies on) */
  readonly center: readonly [number, number];
  readonly maxiter: number;
  readonly bailout: number;
  readonly power: number;
  readonly keepTrap: boolean;
}

/** What a job's references are computed from (`mapReferences`). */
export interface MapReferencesRequest {
  readonly req: Parameters<typeof mapReferences>[0];
  readonly halfWidth: number;
  readonly halfHeight: number;
}

export const referencesOf = (r: MapReferencesRequest): MapReferences =>
  mapReferences(r.req, r.halfWidth, r.halfHeight);

/** A job's compiled delta steps, kept for the rows that follow. */
const compiled = new WeakMap<readonly MapExpr[], DeltaStep[]>();

/**
 * A band's part in a raise of its frame's limit (`MapKept`), `MAP_STATE` numbers a pixel, row j0 first:
 * `from`, the state each pixel continues from (n = 0: it keeps its channels in `before`); `kept`, written,
 * the state a raise of this frame continues each pixel from.
 */
export interface MapBand {
  readonly from?: { readonly states: Float64Array; readonly before: Float32Array };
  readonly kept?: Float64Array;
}

/** Rows j0 ≤ j < j1 of the job into `out` (4 floats per pixel, row j0 first). */
export function mapRows(
  job: MapRowsJob,
  j0: number,
  j1: number,
  out: Float32Array,
  band: MapBand = {},
): void {
  const { width, height, pixel } = job;
  let deltas = compiled.get(job.steps);
  if (!deltas) {
    deltas = job.steps.map(compileDeltaStep);
    compiled.set(job.steps, deltas);
  }
  const logBailout = Math.log(job.bailout);
  const logPower = Math.log(job.power);
  const result: MapPointResult = { count: -1, zx: 0, zy: 0, minR2: Infinity };
  const { from, kept } = band;
  const keep: MapPointKeep = {
    from: from ? new Float64Array(MAP_STATE) : null,
    kept: kept ? new Float64Array(MAP_STATE) : null,
  };
  for (let j = j0; j < j1; j++)
    for (let i = 0; i < width; i++) {
      const q = (j - j0) * width + i;
      const o = 4 * q;
      const s = MAP_STATE * q;
      if (from) {
        if (from.states[s] === 0) {
          // it ends alike at this limit: its channels and no state
          out.set(from.before.subarray(o, o + 4), o);
          if (kept) kept[s] = 0;
          continue;
        }
        keep.from!.set(from.states.subarray(s, s + MAP_STATE));
      }
      const [u, v] = pixelOffsetUnits(i, j, width, height, job.cos, job.sin);
      const ref = referenceFor(job.refs, job.center, u * pixel, v * pixel);
      const count = perturbMapPoint(
        deltas,
        ref.orbit,
        u * pixel,
        v * pixel,
        job.maxiter,
        job.bailout,
        result,
        ref.bla,
        keep,
      );
      if (kept) kept.set(keep.kept!, s);
      out[o] = count;
      out[o + 1] = count < 0 ? 1 : 0;
      out[o + 2] =
        count < 0
          ? -1
          : count -
            Math.log((0.5 * Math.log(result.zx * result.zx + result.zy * result.zy)) / logBailout) / logPower;
      out[o + 3] = job.keepTrap ? Math.sqrt(result.minR2) : 0;
    }
}

/** Messages to a map worker: compute a view's references, take a job, iterate rows of it. */
export type MapWorkerMessage =
  | { readonly type: 'refs'; readonly id: number; readonly request: MapReferencesRequest }
  | { readonly type: 'job'; readonly id: number; readonly job: MapRowsJob }
  | {
      readonly type: 'rows';
      readonly id: number;
      readonly j0: number;
      readonly j1: number;
      readonly from?: MapBand['from'];
      readonly keep: boolean;
    };

export type MapWorkerReply =
  | { readonly type: 'refs'; readonly id: number; readonly refs: MapReferences }
  | {
      readonly type: 'rows';
      readonly id: number;
      readonly j0: number;
      readonly j1: number;
      readonly out: Float32Array;
      readonly kept?: Float64Array;
    }
  | { readonly type: 'error'; readonly id: number; readonly error: string };
