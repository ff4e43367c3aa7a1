import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import type { DeepPlane } from '../../src/plugins/types.ts';
import { pixelGeometry, type DeepView } from '../../src/precision/pipeline/view.ts';
import type { PerturbParams } from '../../src/precision/kernels/pixelMirror.ts';
import { referenceOrbit } from '../../src/precision/orbit/referenceOrbit.ts';
import { pixelToPoint } from '../../src/core/pixelContract.ts';
import { parseDocument } from '../../src/document/document.ts';
import type { Keyframe } from '../../src/document/schema.ts';
import { supportOf } from './deepSupport.ts';
import { fractalReference } from './fractalReference.ts';

/**
 * The ground-truth views of `shared/reference/escape-reference.json` (MPFR escape counts), read once for the
 * unit tests, the browser tests and the accuracy benchmark. CI lays shared/ beside the clone.
 */
export interface ReferenceSample {
  i: number;
  j: number;
  count: number;
  stable: boolean;
}

export interface ReferenceCase {
  id: string;
  fractal: 'mandelbrot' | 'julia';
  c?: [string, string];
  center: [string, string];
  scale: string;
  rotation?: number;
  width: number;
  height: number;
  maxiter: number;
  bailout: number;
  samples: ReferenceSample[];
}

/** The target point in the seahorse valley. */
export const SEAHORSE = [
  '-0.743643887037158704752191506114774',
  '0.131825904205311970493132056385139',
] as const;

/**
 * A tall view (90×320, height 1.2e-14) of the period-998 minibrot next to the seahorse point (its nucleus by
 * Newton's method in arbitrary precision), float32 deltas forced: the minibrot lies between the two columns
 * of the deep limit probe's grid, so the probe sees no interior and the frame's own pixels raise its auto
 * limit (a GPU frame proves none bounded, so the minibrot stays at every limit).
 */
export function minibrotRaiseDocument(iterations: number | 'auto') {
  return {
    format: 'chaos',
    version: 1,
    settings: { width: 90, height: 320 },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: {
          method: 'complexPlot',
          center: [
            '-0.7436438870371588707780645434936425750476',
            '0.131825904205312292821097354874767265263',
          ],
          scale: '1.2e-14',
          precision: 'perturbation',
        },
        shader: { type: 'smooth' },
      },
    ],
  };
}

const PATH = resolve(import.meta.dirname, '../../../shared/reference/escape-reference.json');
let cached: ReferenceCase[] | undefined;

export function referenceCases(): ReferenceCase[] {
  cached ??= JSON.parse(readFileSync(PATH, 'utf8')) as ReferenceCase[];
  return cached;
}

export function referenceCase(id: string): ReferenceCase {
  const found = referenceCases().find((c) => c.id === id);
  if (!found) throw new Error(`reference case ${id} not in ${PATH}`);
  return found;
}

/** A view in the reference format: a shared case or a benchmark's own. */
export interface CaseView {
  readonly fractal: 'mandelbrot' | 'julia';
  readonly c?: readonly [string, string];
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation?: number;
  readonly width: number;
  readonly height: number;
  readonly maxiter: number;
  readonly bailout: number;
}

/** A Mandelbrot keyframe at the seahorse point at `scale`, as a parsed document holds it. */
export function seahorseKeyframe(scale: string, iterations: number | 'auto' = 'auto'): Keyframe {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: { method: 'complexPlot', center: SEAHORSE, scale },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc.keyframes[0]!;
}

/** The 1e-12 target view (seahorse point, 5000 iterations) at a test's size. */
export function seahorseTarget(width: number, height: number): CaseView {
  return {
    fractal: 'mandelbrot',
    center: SEAHORSE,
    scale: '1e-12',
    width,
    height,
    maxiter: 5000,
    bailout: 2,
  };
}

/** The plane the deep pipeline iterates a case's fractal on. */
export function casePlane(c: Pick<CaseView, 'fractal'>): DeepPlane {
  const support = supportOf({ type: c.fractal });
  if (typeof support === 'string') throw new Error(`${c.fractal}: ${support}`);
  if (typeof support.map === 'string') throw new Error(`${c.fractal}: ${support.map}`);
  return support.map.plane;
}

/**
 * What perturbation needs for a view: its geometry, the reference orbit (`extraBits` finer, of z^`power` + c)
 * and parameters.
 */
export function caseOrbit(c: CaseView, extraBits = 0, power = 2) {
  const view: DeepView = {
    center: c.center,
    scale: c.scale,
    rotation: c.rotation ?? 0,
    width: c.width,
    height: c.height,
  };
  const geometry = pixelGeometry(view);
  const plane = casePlane(c);
  const orbit = referenceOrbit({
    plane,
    power,
    center: c.center,
    ...(c.c ? { c: [Number(c.c[0]), Number(c.c[1])] as const } : {}),
    maxiter: c.maxiter,
    bailout: c.bailout,
    bits: geometry.bits + extraBits,
  });
  const params: PerturbParams = { plane, power, maxiter: c.maxiter, bailout: c.bailout };
  return { view, geometry, orbit, params };
}

/**
 * Direct double-precision counts of a view's pixels: the fractal's CPU reference (its plugin's `reference`)
 * at the pixel contract's points.
 */
export function caseReference(c: CaseView): (i: number, j: number) => number {
  const at = pointReference(c);
  const center = [Number(c.center[0]), Number(c.center[1])] as const;
  return (i, j) => at(...pixelToPoint(i, j, c.width, c.height, center, Number(c.scale), c.rotation ?? 0));
}

/** Direct double-precision counts at points of the plane: the fractal's CPU reference. */
export function pointReference(
  c: Pick<CaseView, 'fractal' | 'c' | 'maxiter' | 'bailout'>,
): (x: number, y: number) => number {
  const at = fractalReference(caseFractal(c));
  return (x, y) => at(x, y).count;
}

/** The fractal parameters of a view, as its document holds them. */
function caseFractal(c: Pick<CaseView, 'fractal' | 'c' | 'maxiter' | 'bailout'>): {
  type: string;
  [field: string]: unknown;
} {
  return {
    type: c.fractal,
    ...(c.c ? { c: [Number(c.c[0]), Number(c.c[1])] } : {}),
    iterations: c.maxiter,
    bailout: c.bailout,
  };
}

/** The Chaos document of a view (raw exports ignore its coloring); `fractal` overrides fractal fields. */
export function caseDocument(c: CaseView, fractal: Record<string, unknown> = {}): unknown {
  return {
    format: 'chaos',
    version: 1,
    settings: { width: c.width, height: c.height },
    keyframes: [
      {
        fractal: { ...caseFractal(c), ...fractal },
        render: { method: 'complexPlot', center: c.center, scale: c.scale, rotation: c.rotation ?? 0 },
        shader: { type: 'smooth' },
      },
    ],
  };
}
