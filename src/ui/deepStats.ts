import type { SceneSpec } from '../scene/sceneSpec.ts';

/**
 * The measured error indicators of the last perturbation frame drawn on screen, for the status bar. Light on
 * purpose (no renderer code): the status bar imports it in every session, the deep renderer publishes to it.
 */
export interface DeepFrameStats {
  /** pixels the GPU marked unreliable and the CPU recomputed with double deltas */
  readonly corrected: number;
  readonly correctedRate: number;
  readonly referenceMs: number;
  /** draws the iterations were split into */
  readonly draws: number;
  /** the largest backward error of the frame's counts, in pixels (after correction) */
  readonly backwardMax: number;
}

type Listener = (spec: SceneSpec, stats: DeepFrameStats) => void;

const listeners = new Set<Listener>();

export function publishDeepFrame(spec: SceneSpec, stats: DeepFrameStats): void {
  for (const listener of listeners) listener(spec, stats);
}

export function onDeepFrame(listener: Listener): () => void {
  listeners.add(listener);
  return () => listeners.delete(listener);
}

/** "corrected 12 px (0.05 %)" */
export function describeCorrected(stats: DeepFrameStats): string {
  const pct = stats.correctedRate * 100;
  return `corrected ${stats.corrected} px (${pct < 0.01 && pct > 0 ? '<0.01' : pct.toFixed(2)} %)`;
}

/**
 * "max backward error 3.1e-4 px": the estimated distance from each pixel to the point whose exact count it
 * shows, at its worst over the frame (roundings summed in quadrature, so an estimate, not a bound).
 */
export function describeBackward(stats: DeepFrameStats): string {
  return `max backward error ${stats.backwardMax.toExponential(1)} px`;
}
