import { pixelOffset } from '../src/precision/pipeline/view.ts';
import { perturbPixel } from '../src/precision/kernels/pixelMirror.ts';
import { caseOrbit, caseReference } from '../tests/support/referenceCases.ts';
import type { BenchCase } from './accuracyCases.ts';
import { compareCounts, type ErrorStats } from '../tests/support/compareCounts.ts';

/**
 * CPU rows of the accuracy benchmark, for comparison with the app's modes: direct double iteration (`f64`, no
 * app mode: WebGL2 has no doubles) and `perturbPixel` with double deltas (`mirror-f64`, the per-pixel mirror
 * that corrects flagged pixels and counts the target views' references). Times are Node milliseconds for the
 * case's samples only, not for a whole image.
 */
export type CpuMode = 'f64' | 'mirror-f64';
export const CPU_MODES: readonly CpuMode[] = ['f64', 'mirror-f64'];

export interface CpuRow {
  readonly case: string;
  readonly mode: CpuMode;
  readonly error: ErrorStats;
  /** samples only, reference orbit included */
  readonly ms: number;
  readonly referenceMs?: number;
}

export function runCpu(c: BenchCase, mode: CpuMode): CpuRow {
  const start = performance.now();
  if (mode === 'f64') {
    const count = caseReference(c);
    const error = compareCounts(c.samples, (s) => count(s.i, s.j));
    return { case: c.id, mode, error, ms: performance.now() - start };
  }
  const { view, geometry: g, orbit, params } = caseOrbit(c);
  const referenceMs = orbit.ms;
  const error = compareCounts(
    c.samples,
    (s) => perturbPixel(orbit, params, pixelOffset(view, g, s.i, s.j), 'f64').count,
  );
  return { case: c.id, mode, error, ms: performance.now() - start, referenceMs };
}
