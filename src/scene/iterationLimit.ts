/**
 * The iteration limit of a frame whose fractal says `iterations: "auto"`, and the census any limit leaves.
 *
 * Auto starts from the depth (proportional to −log₂ of the scale, as deep-zoom explorers do) and asks a probe
 * (`scene/limitProbe.ts`: the view's points on a coarse grid) how its points end at that limit: escaped,
 * proven bounded (an interior test, an orbit that repeats) or still running. While more than
 * `AUTO_AT_LIMIT_SHARE` of the points not proven bounded are still running, the limit doubles and only those
 * points go on (the probe continues them; the others are final), up to `AUTO_LIMIT_CAP`. Two cases stop the
 * raise early: the cap, and fruitless doublings, which let almost none of the view escape (`STALL_SHARE`;
 * one once most points have ended, else two in a row past the first few): the points still running behave
 * as interior points the tests cannot prove, and more iterations would only cost. A view
 * shallower than its depth's start lowers the limit to the smallest halving its escaped points allow, so the
 * limit follows the view both ways.
 */

/** The highest limit auto chooses. */
export const AUTO_LIMIT_CAP = 1_000_000;
/**
 * The lowest, unless the fractal says otherwise: the shallow views' fixed default of old documents, so auto
 * costs no more than it at the full view (a fractal's own former default: `autoFloor`).
 */
export const AUTO_LIMIT_FLOOR = 1000;
/** Iterations per octave of zoom below the full view. */
const ITERATIONS_PER_OCTAVE = 100;
/** The height of the full view, where the depth is 0. */
const FULL_VIEW_SCALE = 3;
/** Auto stops raising once at most this share of the points not proven bounded reach the limit. */
export const AUTO_AT_LIMIT_SHARE = 0.004;
/**
 * A doubling that lets less than this share of the points not proven bounded escape is fruitless (the
 * share `AUTO_AT_LIMIT_SHARE` counts in; not of the points still running, which interior points not yet
 * proven may be nearly all of). Where proofs take most of a view, the few points left open are what a
 * doubling is judged by: two escapes among a hundred open points are not fruitless.
 */
const STALL_SHARE = 0.004;
/** Doublings past the start that a view with no point ended yet gets before its doublings count as stalls. */
const FREE_DOUBLINGS = 4;
/**
 * Auto's limit is at least this much above the highest count its probe saw escape: the grid misses the
 * rarest counts between its points, and the extra iterations cost only the pixels that reach them.
 */
const HEADROOM = 1.5;
/** A fixed limit that leaves more than this share of the view at the limit gets a notice. */
export const MOSTLY_AT_LIMIT = 0.5;

/** How a probe point ends at a limit: its escape count, or bounded (proven) or still running at the limit. */
export type PointEnd = number | 'proven' | 'limit';

/**
 * Iterates the probe's points `indices` up to `limit` iterations and says how each ends. A probe may resume
 * points from where an earlier call left them, since the chooser only asks again for points at the limit
 * with a higher one.
 */
export type LimitProbe = (limit: number, indices: readonly number[]) => readonly PointEnd[];

/** What a limit left: the share of the points not proven bounded that reached it. */
export interface LimitCensus {
  readonly points: number;
  readonly proven: number;
  readonly atLimit: number;
  /** a frame with no interior proof (perturbation): its points at the limit include every interior one */
  readonly provesNone?: true;
}

export interface IterationChoice {
  readonly mode: 'auto' | 'fixed';
  readonly iterations: number;
  /** the probe's points at that limit */
  readonly census: LimitCensus;
  /** auto stopped at its cap (or the probe's work budget) with more than its share still at the limit */
  readonly capped: boolean;
  /**
   * The limit a frame starts at before its probe answered (`provisionalLimit`): its census is not known
   * yet, so nothing is told of it until the frame's own pixels (or the probe) give one.
   */
  readonly provisional?: true;
}

/** The share of the points not proven bounded that reached the limit (0 when every point is proven). */
export function atLimitShare(census: LimitCensus): number {
  const open = census.points - census.proven;
  return open > 0 ? census.atLimit / open : 0;
}

/** Auto's lowest limit for a fractal: the fixed default its documents had before auto, else `AUTO_LIMIT_FLOOR`. */
export function autoFloor(fractal: { readonly autoDefault?: { readonly formerly: number } }): number {
  return fractal.autoDefault?.formerly ?? AUTO_LIMIT_FLOOR;
}

/** Where auto starts: the floor at the full view, rising linearly with the octaves of zoom below it. */
export function depthLimit(scaleLog2: number, floor = AUTO_LIMIT_FLOOR): number {
  const octaves = Math.max(0, Math.log2(FULL_VIEW_SCALE) - scaleLog2);
  return Math.min(AUTO_LIMIT_CAP, Math.max(floor, Math.round(ITERATIONS_PER_OCTAVE * octaves)));
}

function census(ends: readonly PointEnd[], limit: number): LimitCensus {
  let proven = 0;
  let atLimit = 0;
  for (const end of ends) {
    if (end === 'proven') proven++;
    else if (end === 'limit' || end > limit) atLimit++;
  }
  return { points: ends.length, proven, atLimit };
}

/** The fixed limit's census, for the notice and the reports. */
export function fixedChoice(iterations: number, points: number, probe: LimitProbe): IterationChoice {
  const all = Array.from({ length: points }, (_, k) => k);
  return { mode: 'fixed', iterations, census: census(probe(iterations, all), iterations), capped: false };
}

/**
 * The auto limit of a view that starts at `start` (see `depthLimit`), as the module comment describes; a
 * shallow view's limit is lowered no further than `floor`.
 */
export function autoChoice(
  start: number,
  points: number,
  probe: LimitProbe,
  maxWork = Infinity,
  floor = AUTO_LIMIT_FLOOR,
): IterationChoice {
  const ends: PointEnd[] = new Array<PointEnd>(points).fill('limit');
  let limit = Math.min(AUTO_LIMIT_CAP, Math.max(1, Math.round(start)));
  let running = Array.from({ length: points }, (_, k) => k);
  let stalls = 0;
  for (;;) {
    const landed = probe(limit, running);
    const still: number[] = [];
    let escaped = 0;
    running.forEach((k, n) => {
      const end = landed[n] ?? 'limit';
      ends[k] = end;
      if (end === 'limit') still.push(k);
      else if (end !== 'proven') escaped++;
    });
    // two doublings in a row, counted once some point has ended or past two free doublings: a deep
    // view's counts may all lie a few doublings past its start
    const settled = points - still.length;
    const counts = limit > start && (settled > 0 || limit > FREE_DOUBLINGS * start);
    const open = points - ends.filter((end) => end === 'proven').length;
    stalls = counts && escaped < STALL_SHARE * open ? stalls + 1 : 0;
    // once most points have ended, one fruitless doubling is enough; before that, two in a row
    const stalled = stalls >= (2 * settled >= points ? 1 : 2);
    const fruitless = stalls;
    running = still;
    const share = atLimitShare(census(ends, limit));
    const next = Math.min(AUTO_LIMIT_CAP, limit * 2);
    const spent = limit >= AUTO_LIMIT_CAP || running.length * next > maxWork;
    if (share <= AUTO_AT_LIMIT_SHARE || stalled || spent) {
      // the stalled doublings bought (almost) nothing: the limit before them leaves the same points running
      if (stalled && share > AUTO_AT_LIMIT_SHARE) limit = Math.max(start, Math.ceil(limit / 2 ** fruitless));
      else if (share <= AUTO_AT_LIMIT_SHARE) limit = lowered(ends, limit, floor);
      if (!spent) limit = Math.min(AUTO_LIMIT_CAP, Math.max(limit, Math.ceil(HEADROOM * highest(ends))));
      const final = census(ends, limit);
      return {
        mode: 'auto',
        iterations: limit,
        census: final,
        capped: spent && !stalled && atLimitShare(final) > AUTO_AT_LIMIT_SHARE,
      };
    }
    limit = next;
  }
}

function highest(ends: readonly PointEnd[]): number {
  let most = 0;
  for (const end of ends) if (typeof end === 'number' && end > most) most = end;
  return most;
}

/**
 * The smallest halving of `limit` (not under the floor) whose census the escaped counts already tell and that
 * keeps half the allowed share at the limit: a shallow view's counts end far below its depth's start.
 */
function lowered(ends: readonly PointEnd[], limit: number, floor: number): number {
  let best = limit;
  for (let next = Math.ceil(limit / 2); next >= floor; next = Math.ceil(next / 2)) {
    if (atLimitShare(census(ends, next)) > AUTO_AT_LIMIT_SHARE / 2) break;
    best = next;
  }
  return best;
}

/** A choice as the command line's result reports it. */
export interface LimitReport {
  readonly iterations: number;
  readonly mode: 'auto' | 'fixed';
  /** share of the view's probe points, not proven interior, that reached the limit (0..1) */
  readonly atLimit: number;
}

export function limitReport(choice: IterationChoice): LimitReport {
  const share = atLimitShare(choice.census);
  return { iterations: choice.iterations, mode: choice.mode, atLimit: Math.round(share * 1e4) / 1e4 };
}

/** The status line of a choice: the limit used and the share of the view that reached it. */
export function describeLimit(choice: IterationChoice): string {
  const mode = choice.mode === 'auto' ? ' (auto)' : '';
  if (choice.provisional) return `iterations: ${choice.iterations}${mode}`;
  const share = atLimitShare(choice.census);
  const percent = share === 0 ? '0' : share < 0.001 ? '< 0.1' : (share * 100).toFixed(1);
  return `iterations: ${choice.iterations}${mode}, ${percent} % at the limit`;
}

/** The notice of a fixed limit that leaves most of the view at the limit, and of auto at its cap. */
export function limitNotice(choice: IterationChoice): string | undefined {
  if (choice.provisional) return undefined;
  if (choice.mode === 'fixed' && atLimitShare(choice.census) > MOSTLY_AT_LIMIT)
    return `most pixels reached the iteration limit of ${choice.iterations}: try auto`;
  if (choice.capped)
    return `auto stopped raising the iteration limit at ${choice.iterations} with ${(atLimitShare(choice.census) * 100).toFixed(1)} % of the view still at it (the most auto spends is ${AUTO_LIMIT_CAP})`;
  return undefined;
}
