import { pixelOffset } from '../src/precision/deepView.ts';
import { perturbPixel } from '../src/precision/perturb.ts';
import { caseOrbit } from '../tests/referenceCases.ts';
import type { BenchCase } from './accuracyCases.ts';
import { compareCounts, type ErrorStats } from './accuracyCompare.ts';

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

/** Direct double-precision iteration with exact-repeat periodicity, as the GPU chunks do. */
function f64Count(c: BenchCase, i: number, j: number): number {
  const px = Number(c.scale) / c.height;
  const u = (i + 0.5 - c.width / 2) * px;
  const v = (c.height / 2 - j - 0.5) * px;
  const r = c.rotation ?? 0;
  const x0 = Number(c.center[0]) + (u * Math.cos(r) - v * Math.sin(r));
  const y0 = Number(c.center[1]) + (u * Math.sin(r) + v * Math.cos(r));
  const b2 = c.bailout * c.bailout;
  const julia = c.fractal === 'julia';
  const cx = julia ? Number(c.c![0]) : x0;
  const cy = julia ? Number(c.c![1]) : y0;
  let x = julia ? x0 : 0;
  let y = julia ? y0 : 0;
  if (julia && x * x + y * y > b2) return 0;
  let sx = x;
  let sy = y;
  let since = 0;
  let window = 8;
  for (let n = 1; n <= c.maxiter; n++) {
    const nx = x * x - y * y + cx;
    y = 2 * x * y + cy;
    x = nx;
    if (x * x + y * y > b2) return n;
    if (x === sx && y === sy) break;
    if (++since === window) {
      sx = x;
      sy = y;
      since = 0;
      window *= 2;
    }
  }
  return -1;
}

export function runCpu(c: BenchCase, mode: CpuMode): CpuRow {
  const start = performance.now();
  if (mode === 'f64') {
    const error = compareCounts(c.samples, (s) => f64Count(c, s.i, s.j));
    return { case: c.id, mode, error, ms: performance.now() - start };
  }
  const { view, geometry: g, orbit, params } = caseOrbit(c);
  const referenceMs = performance.now() - start;
  const error = compareCounts(
    c.samples,
    (s) => perturbPixel(orbit, params, pixelOffset(view, g, s.i, s.j), 'f64').count,
  );
  return { case: c.id, mode, error, ms: performance.now() - start, referenceMs };
}
