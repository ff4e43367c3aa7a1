import { julia, juliaSchema } from '../src/fractals/escape/julia.ts';
import { mandelbrot, mandelbrotSchema } from '../src/fractals/escape/mandelbrot.ts';
import { pixelOffset } from '../src/precision/deepView.ts';
import { perturbPixel } from '../src/precision/perturb.ts';
import { pixelToPoint } from '../src/scene/pixelContract.ts';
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

const NO_NEEDS = { needs: [] } as const;

/** Direct double-precision iteration of Mandelbrot at a point: the plugin's own CPU reference. */
export function directMandelbrot(maxiter: number): (cx: number, cy: number) => number {
  const at = mandelbrot.reference(
    mandelbrotSchema.parse({ type: 'mandelbrot', iterations: maxiter, bailout: 2 }),
    NO_NEEDS,
  );
  return (cx, cy) => at(cx, cy).count;
}

/** Direct double-precision counts of a view's pixels: the fractal's CPU reference at the pixel contract's points. */
function directCounts(c: BenchCase): (i: number, j: number) => number {
  const at =
    c.fractal === 'julia'
      ? julia.reference(
          juliaSchema.parse({
            type: 'julia',
            c: [Number(c.c![0]), Number(c.c![1])],
            iterations: c.maxiter,
            bailout: c.bailout,
          }),
          NO_NEEDS,
        )
      : mandelbrot.reference(
          mandelbrotSchema.parse({ type: 'mandelbrot', iterations: c.maxiter, bailout: c.bailout }),
          NO_NEEDS,
        );
  const center = [Number(c.center[0]), Number(c.center[1])] as const;
  return (i, j) =>
    at(...pixelToPoint(i, j, c.width, c.height, center, Number(c.scale), c.rotation ?? 0)).count;
}

export function runCpu(c: BenchCase, mode: CpuMode): CpuRow {
  const start = performance.now();
  if (mode === 'f64') {
    const count = directCounts(c);
    const error = compareCounts(c.samples, (s) => count(s.i, s.j));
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
