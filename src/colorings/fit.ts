import { oneOf } from '../schema/fields.ts';

/**
 * Fitting a palette to the view. `cycle` maps the continuous count to the palette by a fixed rule (a cycle
 * per so many e-folds), the same for every view; `view` spreads the view's own counts over the palette, so
 * a deep view whose counts all lie in a narrow band still spans every color. The spread is half histogram
 * (equal shares of pixels get equal shares of the palette) and half log range (the view's lowest to highest
 * count, linearly in the log, its top FIT_TOP_SHARE left out): the histogram alone turns a shallow view's
 * few low counts into broad rings.
 */
export const paletteFit = oneOf(['cycle', 'view']);
export type PaletteFit = 'cycle' | 'view';

/** How many equal shares of the view's pixels the fitted mapping distinguishes (its histogram bins). */
export const FIT_BINS = 16;

/** The quantity fitted: the log of the continuous count, which grows slowly enough to sample coarsely. */
export function fitLevel(nu: number): number {
  return Math.log((nu >= 0 ? Math.min(nu, 1e30) : 0) + 1);
}

/**
 * CPU twin of `fitted(level)` in `coloring/fit.glsl`, from the FIT_BINS + 1 quantiles `levels` (lowest
 * first): the mean of the share of the view's escaped pixels below `level` (interpolated between the
 * quantiles) and the level's place between the lowest and the highest; 0 below the lowest, 1 above.
 */
export function fitted(levels: readonly number[], level: number): number {
  const lo = levels[0]!;
  const hi = levels[FIT_BINS]!;
  if (!(level > lo)) return 0;
  if (!(level < hi)) return 1;
  let share = 1;
  for (let k = 0; k < FIT_BINS; k++) {
    const a = levels[k]!;
    const b = levels[k + 1]!;
    if (level < b) {
      share = (k + (b > a ? (level - a) / (b - a) : 0)) / FIT_BINS;
      break;
    }
  }
  return 0.5 * share + 0.5 * ((level - lo) / (hi - lo));
}

/**
 * Share of the view's points above the fitted range: its top level is the view's level at this share from the
 * top, and the points above map to the end of the palette. The points at the iteration limit sit up there as
 * long as they are fewer (auto leaves well under this share of a view at its limit), so a frame whose limit
 * rises keeps its levels, and its pixels whose counts did not change keep their colors.
 */
export const FIT_TOP_SHARE = 1 / 64;

/**
 * Quantiles 0, 1/FIT_BINS, …, 1 of the view's levels up to its top FIT_TOP_SHARE: `levels` of the points
 * that escaped (sorted in place) and `above` points still running at the limit they were sampled with, which
 * lie above them all. A quantile among those, known only to lie above the highest escaped level, takes that
 * level. Undefined when no point escaped.
 */
export function levelQuantiles(levels: number[], above = 0): number[] | undefined {
  if (levels.length === 0) return undefined;
  levels.sort((a, b) => a - b);
  const top = levels.length - 1;
  const span = (1 - FIT_TOP_SHARE) * (top + above);
  const level = (k: number) => levels[Math.min(k, top)]!;
  return Array.from({ length: FIT_BINS + 1 }, (_, k) => {
    const at = (k / FIT_BINS) * span;
    const i = Math.floor(at);
    return level(i) + (level(i + 1) - level(i)) * (at - i);
  });
}

/** The fit's uniforms: `c_fit` 1 when the view's quantiles are known (else the chunk falls back to cycling). */
export function fitUniforms(
  fit: PaletteFit,
  levels: readonly number[] | undefined,
): { c_fit: number; c_fitLevels: number[] } {
  const on = fit === 'view' && levels !== undefined;
  return { c_fit: on ? 1 : 0, c_fitLevels: on ? [...levels] : new Array<number>(FIT_BINS + 1).fill(0) };
}
