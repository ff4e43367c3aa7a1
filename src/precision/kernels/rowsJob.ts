import type { DeepPlane } from '../../plugins/types.ts';
import { decimalToDoubles } from '../numbers/bigFixed.ts';
import type { PlainBla, PlainOrbit } from '../bla/plain.ts';
import type { QuadBla } from '../bla/quadBla.ts';

/**
 * The double-delta job protocol: what a worker of the row pool is sent (`precision/pipeline/rowPool.ts`)
 * and what it answers, as plain data.
 */
export interface RowsJob {
  readonly parameterPlane: boolean;
  readonly power: number;
  readonly maxiter: number;
  readonly bailout: number;
  readonly width: number;
  readonly height: number;
  /** pixel size, a plain double (≥ 2^PLAIN_F64_MIN_LOG2, `precision/choose.ts`) */
  readonly pixel: number;
  readonly cos: number;
  readonly sin: number;
  readonly main: PlainOrbit;
  readonly rebase: PlainOrbit;
  readonly blaMain: PlainBla | null;
  readonly blaRebase: PlainBla | null;
  /** z² + c only: the quadratic tables (`precision/bla/quadBla.ts`), used in place of the linear ones where present */
  readonly quadMain?: QuadBla | null;
  readonly quadRebase?: QuadBla | null;
  readonly keepTrap: boolean;
  /** c of the direct phase (parameter plane: the reference point; dynamical plane: the fixed c), see `directConstant` */
  readonly constant: DirectConstant;
  /**
   * The view center less the reference point, added to every pixel's offset: a later view (panned, zoomed
   * in) iterated against the last one's reference orbit. Absent: the reference is the view center.
   */
  readonly origin?: readonly [number, number];
  /** false: perturbation to the end, no direct phase (the per-pixel mirror's algorithm; the strict pass) */
  readonly direct?: boolean;
  /**
   * The loop checks its pixels for attracting cycles (`attractingCycle.ts`), which end them bounded at any
   * limit: for z² + c on the parameter plane, where doubles hold c close enough (`provesInterior`).
   */
  readonly interior?: boolean;
  /** pixel indices (j·W + i) to compute instead of the whole image: the correction of flagged pixels */
  readonly only?: Int32Array;
  /**
   * Also say, per pixel, the lowest limit above `maxiter` at which its path may differ (a skip the limit
   * refused, a direct step a lower per-step budget would refuse; `maxiter` itself for a pixel still
   * running): at any limit below it the pixel ends exactly as here, so a raised limit recomputes only the
   * pixels whose reach it attains.
   */
  readonly reach?: boolean;
  /**
   * Take checkpoints for limits up to this one (`CHECKPOINT` numbers a pixel, `doubleRows.ts`): where the
   * pixel's path at such a limit may first part from this one's (a skip this limit refused), else where it
   * stopped at this limit. A frame at a higher limit up to the horizon resumes its pixels there.
   */
  readonly horizon?: number;
  /**
   * Checkpoints of the listed pixels (`only`), `CHECKPOINT` numbers each, to resume from where they serve;
   * a worker is sent each range's part with the range, not the whole with the job.
   */
  readonly resume?: Float64Array;
}

/**
 * The parts of a job that come with its reference orbit: large (tens of bytes per iteration) and often
 * the same from one render to the next (a recoloring, a resize; the correction of flagged pixels keeps the
 * orbits). A worker keeps the last ones it was sent, so these are sent again only when they change.
 */
export const ORBIT_PARTS = ['main', 'rebase', 'blaMain', 'blaRebase', 'quadMain', 'quadRebase'] as const;
export type OrbitPart = (typeof ORBIT_PARTS)[number];

/** A job as a worker is sent it: the parts listed in `kept` are those of its previous job, left out. */
export interface JobUpdate {
  readonly job: Omit<RowsJob, OrbitPart> & Partial<Pick<RowsJob, OrbitPart>>;
  readonly kept: readonly OrbitPart[];
}

/** The job an update stands for, given the one the worker held before. */
export function applyJobUpdate(update: JobUpdate, previous: RowsJob | undefined): RowsJob {
  if (update.kept.length > 0 && !previous) {
    throw new Error(`the job keeps ${update.kept.join(', ')} of a job this worker never had`);
  }
  const kept = Object.fromEntries(update.kept.map((part) => [part, previous![part]]));
  return { ...update.job, ...kept } as RowsJob;
}

/**
 * The fields of a rows job its map, limit and image give (pixel size and rotation as `PixelGeometry` holds
 * them); its orbits, tables, constant and options are the caller's.
 */
export function imageFields(
  map: {
    readonly plane: DeepPlane;
    readonly power: number;
    readonly maxiter: number;
    readonly bailout: number;
  },
  size: { readonly width: number; readonly height: number },
  g: { readonly mant: number; readonly exp: number; readonly cos: number; readonly sin: number },
) {
  return {
    parameterPlane: map.plane === 'parameter',
    power: map.power,
    maxiter: map.maxiter,
    bailout: map.bailout,
    width: size.width,
    height: size.height,
    pixel: g.mant * 2 ** g.exp,
    cos: g.cos,
    sin: g.sin,
  } satisfies Partial<RowsJob>;
}

/** A constant as hi + lo doubles: x = hx + lx, y = hy + ly to ~2^-106. */
export interface DirectConstant {
  readonly hx: number;
  readonly lx: number;
  readonly hy: number;
  readonly ly: number;
}

/** The c of z² + c for the direct phase: the center's decimal strings (parameter plane) or the fixed c (dynamical plane). */
export function directConstant(
  plane: DeepPlane,
  center: readonly [string, string],
  c?: readonly [number, number],
): DirectConstant {
  if (plane === 'dynamical') return { hx: c?.[0] ?? 0, lx: 0, hy: c?.[1] ?? 0, ly: 0 };
  const [hx, lx] = decimalToDoubles(center[0]);
  const [hy, ly] = decimalToDoubles(center[1]);
  return { hx, lx, hy, ly };
}

export interface RowsResult {
  /** largest backward error (pixels) of the counts not flagged */
  readonly backwardMax: number;
  /** largest backward error of all the counts, flagged ones included (Infinity for a NaN) */
  readonly worstBackward: number;
  /** pixels flagged unreliable (class + 2) */
  readonly flagged: number;
  /** loop steps: iterations plus BLA skips */
  readonly steps: number;
  /** of those, direct steps (z² + c) */
  readonly direct: number;
  /** pixels proven bounded (an attracting cycle, `RowsJob.interior`) with counts not flagged */
  readonly proven: number;
  /** pixels resumed from their checkpoints (`RowsJob.resume`); absent: none */
  readonly resumed?: number;
}

/** A message to a row worker: its job (see `JobUpdate`), then ranges of pixels. */
export type RowsMessage =
  | ({ readonly type: 'job'; readonly id: number } & JobUpdate)
  | {
      readonly type: 'range';
      readonly id: number;
      readonly start: number;
      readonly end: number;
      /** the range's part of the job's `resume`, which the job message leaves out */
      readonly resume?: Float64Array;
    };

export type RowsReply =
  | ({
      readonly id: number;
      readonly start: number;
      readonly end: number;
      readonly out: Float32Array;
      /** per pixel of the range, where the job asks (`RowsJob.reach`) */
      readonly reach?: Float32Array;
      /** per pixel of the range, `CHECKPOINT` numbers each, where the job asks (`RowsJob.horizon`) */
      readonly checkpoints?: Float64Array;
    } & RowsResult)
  | { readonly id: number; readonly start: number; readonly error: string };
