import {
  AUTO_LIMIT_CAP,
  atLimitShare,
  limitNotice,
  type IterationChoice,
  type LimitCensus,
} from './iterationLimit.ts';
import { keyframeScene, type SceneSpec } from './sceneSpec.ts';

/**
 * Raising an auto limit from a frame's own pixels. The probe (`scene/limitProbe.ts`) chooses from a coarse
 * grid, which misses thin filaments whose counts lie past its choice; the frame's pixels tell the truth.
 * While more of them reach the limit, not proven bounded, than `RAISE_SHARE` beyond the share the probe
 * accepted (points it judged interior but could not prove; for a frame that proves nothing, those it proved
 * too), the limit doubles and the backend continues only the pixels at the limit; a view the probe proved
 * bounded throughout is never raised. A doubling that lets almost none of the view escape (`STALL_SHARE`)
 * ends the raise, since what still runs behaves as interior; but while nothing has escaped at all, a few
 * doublings are free: a deep view's counts may all lie past a low start.
 */

/** A frame raises while more than this share of its open pixels, beyond the probe's own share, are at the limit. */
export const RAISE_SHARE = 0.005;
/** A raise that lets fewer than this share of all pixels escape is the last. */
const STALL_SHARE = 0.002;
/** Raises a frame with no pixel escaped yet takes before its fruitless ones end it. */
const FREE_RAISES = 4;

/**
 * The next limit of a frame at `choice` whose pixels left `census`; `before`: the census at the limit before
 * the last raise of the same frame, `raises` the raises it took. Undefined: the frame is done (a fixed limit,
 * the cap, a fruitless raise, or few enough pixels at the limit).
 */
export function raisedLimit(
  choice: IterationChoice,
  census: LimitCensus,
  before?: LimitCensus,
  raises = 0,
): number | undefined {
  if (choice.mode !== 'auto' || choice.iterations >= AUTO_LIMIT_CAP) return undefined;
  if (before && before.atLimit - census.atLimit < STALL_SHARE * census.points) {
    const escaped = census.points - census.proven - census.atLimit;
    if (escaped > 0 || raises >= FREE_RAISES) return undefined;
  }
  const probe = choice.census;
  // a view the probe proved bounded throughout lies inside a component: a frame that proves nothing (as
  // perturbation does) would only run its free raises on it
  if (probe.points > 0 && probe.proven === probe.points) return undefined;
  if (atLimitShare(census) <= acceptedShare(probe, census) + RAISE_SHARE) return undefined;
  return Math.min(AUTO_LIMIT_CAP, choice.iterations * 2);
}

/**
 * The share of a frame's open pixels its probe accepts at the limit: the probe's own (`atLimitShare`). A
 * frame that proves nothing (`provesNone`: perturbation's deltas) leaves the points the probe proved bounded
 * at the limit too: its open pixels are the whole view, where the probe accepts every point that did not
 * escape, within twice that share's sampling error on the probe's grid. Raising such a frame for its interior
 * would only double its cost.
 */
function acceptedShare(probe: LimitCensus, frame: LimitCensus): number {
  if (!frame.provesNone || probe.points === 0) return atLimitShare(probe);
  const unescaped = (probe.atLimit + probe.proven) / probe.points;
  return unescaped + 2 * Math.sqrt((unescaped * (1 - unescaped)) / probe.points);
}

/** Takes a finished frame's own census at `spec`'s limit; the same view at a higher limit, or undefined. */
export type LimitRaise = (census: LimitCensus, spec: SceneSpec) => SceneSpec | undefined;

/**
 * A `RenderOptions.raise` for one frame: `rebuild` makes the spec of the same view at a given limit (the
 * caller's `keyframeScene`, holding the frame's color levels so its colors stay put). The probe's census
 * stays the accepted share of every raise of the frame.
 */
export function limitRaiser(rebuild: (limit: IterationChoice) => SceneSpec): LimitRaise {
  let before: LimitCensus | undefined;
  let probe: IterationChoice | undefined;
  let raises = 0;
  return (census, spec) => {
    const choice = spec.limit;
    if (!choice) return undefined;
    probe ??= choice;
    const next = raisedLimit({ ...choice, census: probe.census }, census, before, raises);
    before = census;
    raises++;
    if (next === undefined) return undefined;
    return rebuild({ mode: 'auto', iterations: next, census: probe.census, capped: false });
  };
}

/**
 * The largest frame whose pixels' state a backend keeps between slices, so that a raise continues it: the
 * state takes 32 bytes a pixel (two float vectors), twice on WebGL2.
 */
export const MAX_SLICED_PIXELS = 1 << 21;

/**
 * How many pixels a frame too large to keep its pixels' state decides its auto limit at: the same view,
 * smaller, raised there, then drawn once at its limit. Each raise of the frame itself would draw it all
 * again, and the share of a view at the limit is a share of its area, alike at both sizes.
 */
export const CENSUS_PIXELS = 1 << 20;

/** The same view's size at about `CENSUS_PIXELS`, for a frame of `width`×`height`. */
export function censusSize(
  width: number,
  height: number,
): { readonly width: number; readonly height: number } {
  const shrink = Math.sqrt(CENSUS_PIXELS / (width * height));
  return {
    width: Math.max(1, Math.floor(width * shrink)),
    height: Math.max(1, Math.floor(height * shrink)),
  };
}

/**
 * The raise of a frame of `spec` whose limit is auto, or undefined for a fixed limit (never raised, so its
 * frames draw as they always did): the same view and size at each raised limit, holding the frame's count
 * levels so its colors do not jump.
 */
export function frameRaise(spec: SceneSpec): LimitRaise | undefined {
  if (spec.limit?.mode !== 'auto') return undefined;
  const size = { width: spec.width, height: spec.height };
  return limitRaiser((limit) => keyframeScene(spec.keyframe, size, spec.device, spec.viewLevels, limit));
}

/** What a view's probe answered: its choice, or undefined where it chose none (`resolveLimit`). */
export interface ProbeAnswer {
  readonly choice: IterationChoice | undefined;
}

/**
 * The raise of a frame of `spec` started at a provisional auto limit (`provisionalLimit`) while its probe
 * runs beside it; undefined for a fixed one, which is never raised. The frame's first census meets the
 * probe's answer (`answer()`, undefined until it comes): a higher limit continues the frame to it, the same
 * limit goes on as that frame's own raise (`frameRaise`), and every later census is that raise's, so the
 * frame ends as one started at the probe's limit does. A lower limit, or no answer yet, ends the frame here:
 * the caller draws the view again at the probe's limit.
 */
export function provisionalRaise(
  spec: SceneSpec,
  answer: () => ProbeAnswer | undefined,
): LimitRaise | undefined {
  if (spec.limit?.mode !== 'auto') return undefined;
  const size = { width: spec.width, height: spec.height };
  let met: { raise: LimitRaise | undefined } | undefined;
  return (census, at) => {
    if (met) return met.raise?.(census, at);
    const answered = answer();
    if (!answered) return undefined;
    const choice = answered.choice;
    if (choice?.mode !== 'auto' || choice.iterations < at.iterations) {
      met = { raise: undefined };
      return undefined;
    }
    const chosen = keyframeScene(spec.keyframe, size, spec.device, spec.viewLevels, choice);
    met = { raise: frameRaise(chosen) };
    return choice.iterations > at.iterations ? chosen : met.raise?.(census, chosen);
  };
}

/**
 * The limit a frame shows once drawn, from `drawn` (the limit it reports, with its own pixels' census) and
 * its probe's answer: a provisional limit becomes the fixed limit, or the probe's choice where the frame
 * ended at it; undefined where the probe chose none, as a frame that waited for it has none. The notice a
 * scene tells of its limit (`limitNotice`) is told then: of the probe's choice, as a frame that waited for
 * it tells, or of a fixed limit's census, the frame's pixels'.
 */
export function settledLimit(
  drawn: IterationChoice,
  answer: ProbeAnswer | undefined,
): { readonly limit: IterationChoice | undefined; readonly notice: string | undefined } {
  if (!drawn.provisional) return { limit: drawn, notice: undefined };
  const { census, iterations } = drawn;
  if (drawn.mode === 'fixed') {
    const limit: IterationChoice = { mode: 'fixed', iterations, census, capped: false };
    return { limit, notice: limitNotice(limit) };
  }
  const choice = answer?.choice;
  if (choice?.iterations === iterations) return { limit: { ...choice, census }, notice: limitNotice(choice) };
  return { limit: answer && !choice ? undefined : drawn, notice: undefined };
}
