import type { DeepStats } from '../precision/pipeline/deepFrame.ts';

/** How the status bar words the measured error of a perturbation frame (`RenderStatus.deep`). */

/** "corrected 12 px (0.05 %)" */
export function describeCorrected(stats: Pick<DeepStats, 'corrected' | 'correctedRate'>): string {
  const pct = stats.correctedRate * 100;
  return `corrected ${stats.corrected} px (${pct < 0.01 && pct > 0 ? '<0.01' : pct.toFixed(2)} %)`;
}

/**
 * "max backward error 3.1e-4 px": the estimated distance from each pixel to the point whose exact count it
 * shows, at its worst over the frame (roundings summed in quadrature, so an estimate, not a bound).
 */
export function describeBackward(stats: Pick<DeepStats, 'backwardMax'>): string {
  return `max backward error ${stats.backwardMax.toExponential(1)} px`;
}
