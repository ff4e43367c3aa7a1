import {
  addDec,
  decFromNumber,
  decimalLog10,
  formatDec,
  mulDec,
  parseDec,
  roundDec,
  subDec,
} from '../../core/decimal.ts';
import { dot } from './easing.ts';

/**
 * Decimal parameters between keyframes, in exact decimals. A center whose segment zooms follows the zoom:
 * with s(t) the interpolated scale, the center moves by (s0 − s(t)) / (s0 − s1) of the way. Then the target
 * keeps its place on screen while the view shrinks around it, whatever the depth. Both weights are kept so
 * the center can be formed from the nearer end: near the target its offset (and its rounding error) shrinks
 * with the view.
 */
export interface ZoomFrame {
  /** fraction of the way from the first end */
  readonly along: number;
  /** 1 − along, computed without cancellation */
  readonly remaining: number;
  /** log10 of the interpolated scale, to size the digits kept */
  readonly log10Scale: number;
}

/** digits kept below the view's height (or below the inputs' last digit): far beyond any pixel */
const KEPT_DIGITS = 20;

/**
 * The zoom frame of a segment whose scale (decimal strings) goes from `a` to `b`, the blend's points giving
 * each weighted scale; none when the scale does not change.
 */
export function zoomFrame(
  scales: readonly string[],
  weights: readonly number[],
  a: string,
  b: string,
): ZoomFrame | undefined {
  const ln10 = Math.LN10;
  const l0 = decimalLog10(a) * ln10;
  const total = decimalLog10(b) * ln10 - l0;
  if (Math.abs(total) < 1e-12) return undefined;
  const log10Scale = dot(scales.map(decimalLog10), weights);
  const moved = log10Scale * ln10 - l0;
  return {
    along: Math.expm1(moved) / Math.expm1(total),
    remaining: (-Math.exp(total) * Math.expm1(moved - total)) / Math.expm1(total),
    log10Scale,
  };
}

/** A coordinate of the segment's center from `a` to `b` at the zoom frame's point. */
export function followZoom(a: string, b: string, zoom: ZoomFrame): string {
  const from = parseDec(a);
  const to = parseDec(b);
  const digits = Math.min(from.e, to.e, Math.floor(zoom.log10Scale) - KEPT_DIGITS);
  const value =
    zoom.along <= 0.5
      ? addDec(from, mulDec(subDec(to, from), decFromNumber(zoom.along)))
      : addDec(to, mulDec(subDec(from, to), decFromNumber(zoom.remaining)));
  return formatDec(roundDec(value, digits), 'plain');
}

/** A weighted blend of decimals, formed as offsets from the segment's first keyframe (`baseIndex`). */
export function blendDecimals(
  values: readonly string[],
  weights: readonly number[],
  baseIndex: number,
): string {
  const decimals = values.map(parseDec);
  const base = decimals[baseIndex]!;
  let sum = base;
  for (let i = 0; i < decimals.length; i++) {
    if (i !== baseIndex && weights[i] !== 0)
      sum = addDec(sum, mulDec(subDec(decimals[i]!, base), decFromNumber(weights[i]!)));
  }
  const finest = Math.min(...decimals.map((d) => d.e));
  return formatDec(roundDec(sum, finest - KEPT_DIGITS), 'plain');
}
