import { pixelOffsetUnits } from '../core/pixelContract.ts';
import type { Keyframe } from '../document/schema.ts';
import type { EscapeFractalPlugin, FractalContext, MapExpr, ViewSize } from '../plugins/types.ts';
import { viewBla, type BlaPair } from '../precision/bla/linearBla.ts';
import { plainBla, rowsOrbits } from '../precision/bla/plain.ts';
import { PLAIN_F64_MIN_LOG2 } from '../precision/choose.ts';
import { perturbRange } from '../precision/kernels/doubleRows.ts';
import { perturbPixel } from '../precision/kernels/pixelMirror.ts';
import { directConstant, imageFields, type RowsJob } from '../precision/kernels/rowsJob.ts';
import type { ReferenceOrbit } from '../precision/orbit/referenceOrbit.ts';
import { referenceFor } from '../precision/maps/mapBla.ts';
import { compileDeltaStep, perturbMapPoint, type MapPointResult } from '../precision/maps/mapPerturbation.ts';
import { referencesOf } from '../precision/maps/mapRows.ts';
import { referenceOrbit } from '../precision/orbit/referenceOrbit.ts';
import {
  maxOffsetLog2,
  pixelGeometry,
  pixelOffset,
  type DeepView,
  type PixelGeometry,
} from '../precision/pipeline/view.ts';
import type { IterationChoice, LimitProbe, PointEnd } from './iterationLimit.ts';
import { chooseIterations, limitView, type DeepProbe, type Grid } from './limitProbe.ts';
import type { PlaneFrame } from './viewLevels.ts';

/**
 * The perturbation half of the limit probe (`scene/limitProbe.ts`), for views deeper than doubles resolve:
 * the grid's points by double deltas against a reference orbit of the center, with bilinear approximation
 * (`precision/kernels/pixelMirror.ts`), or for a map given as opcodes (`DeepMap.steps`) by the map's own
 * perturbation and references (`precision/maps/`), as its frames are drawn. It loads with the deep-zoom
 * code, so only a view that needs it loads it, and in the browser it runs in a worker
 * (`scene/resolveLimit.ts`).
 */

/** Relative distance, in units of a double's precision, of the points that must share the center's proof. */
const NEIGHBOUR_ULPS = 2 ** 12;

/**
 * Whether the view lies inside a component the double-precision loop proves bounded: the center and four
 * points well beyond its rounding (and beyond the view) are all proven, so the component is far larger than
 * the view. Perturbation proves no point bounded itself; this keeps an interior view from raising its limit.
 */
function insideComponent(
  fractal: EscapeFractalPlugin,
  params: unknown,
  ctx: FractalContext,
  frame: PlaneFrame,
  limit: number,
): boolean {
  const at = fractal.reference(fractal.withLimit(params, limit), ctx);
  const x = Number(frame.center[0]);
  const y = Number(frame.center[1]);
  const d = Math.max(Number(frame.scale), Math.max(Math.abs(x), Math.abs(y), 1) * NEIGHBOUR_ULPS * 2 ** -52);
  const points: [number, number][] = [
    [x, y],
    [x + d, y],
    [x - d, y],
    [x, y + d],
    [x, y - d],
  ];
  return points.every(([px, py]) => at(px, py).proven === true);
}

/**
 * The grid as the pixels of a map frame (`precision/maps/mapFrame.ts`) of its size: the view's references at
 * the probe's limit (a lasting orbit, and one for a region of stable folds) and each point by double deltas
 * with the map's bilinear approximation, so a probe point ends as that pixel of such a frame would.
 */
function mapProbe(
  steps: readonly MapExpr[],
  bailout: number,
  frame: PlaneFrame,
  g: Grid,
  geometry: PixelGeometry,
  interior: (limit: number) => boolean,
): LimitProbe {
  const pixel = Number(frame.scale) / g.rows;
  const center = [Number(frame.center[0]), Number(frame.center[1])] as const;
  const deltas = steps.map(compileDeltaStep);
  const result: MapPointResult = { count: -1, zx: 0, zy: 0, minR2: Infinity };
  return (limit, indices) => {
    if (interior(limit)) return indices.map((): PointEnd => 'proven');
    const refs = referencesOf({
      req: { steps, center: frame.center, maxiter: limit, bailout, bits: geometry.bits },
      halfWidth: (g.columns / 2) * pixel,
      halfHeight: (g.rows / 2) * pixel,
    });
    return indices.map((k): PointEnd => {
      const [u, v] = pixelOffsetUnits(
        k % g.columns,
        Math.floor(k / g.columns),
        g.columns,
        g.rows,
        geometry.cos,
        geometry.sin,
      );
      const ref = referenceFor(refs, center, u * pixel, v * pixel);
      const count = perturbMapPoint(deltas, ref.orbit, u * pixel, v * pixel, limit, bailout, result, ref.bla);
      return count >= 0 ? count : 'limit';
    });
  };
}

/** Perturbation on the grid, for views deeper than doubles resolve; undefined where the fractal has none. */
export const deepProbe: DeepProbe = ({ fractal, params, ctx, frame }, g) => {
  const support = fractal.deep?.(fractal.withLimit(params, 1));
  if (support === undefined || typeof support === 'string' || typeof support.map === 'string')
    return undefined;
  const map = support.map;
  const view: DeepView = {
    center: frame.center,
    scale: frame.scale,
    rotation: frame.rotation,
    width: g.columns,
    height: g.rows,
  };
  const geometry = pixelGeometry(view);
  const { plane, power, bailout, steps } = map;
  const interior = (limit: number) => insideComponent(fractal, params, ctx, frame, limit);
  if (steps) return mapProbe(steps, bailout, frame, g, geometry, interior);
  const doubles = Math.log2(geometry.mant) + geometry.exp >= PLAIN_F64_MIN_LOG2;
  return (limit, indices) => {
    if (interior(limit)) return indices.map((): PointEnd => 'proven');
    const orbit = referenceOrbit({
      plane,
      power,
      center: frame.center,
      ...(map.c ? { c: map.c } : {}),
      maxiter: limit,
      bailout,
      bits: geometry.bits,
    });
    const bla = viewBla(orbit, plane === 'parameter', power, maxOffsetLog2(g.columns, g.rows, geometry));
    const params = { plane, power, maxiter: limit, bailout };
    // the per-pixel mirror with the strict tables: deeper than doubles hold a pixel, and for the points
    // the double-delta pass flags
    const mirror = (k: number): PointEnd => {
      const dc = pixelOffset(view, geometry, k % g.columns, Math.floor(k / g.columns));
      const end = perturbPixel(orbit, params, dc, 'f64', {
        bla: bla.tables,
        pixel: { mant: geometry.mant, exp: geometry.exp },
      });
      return end.count >= 0 ? end.count : 'limit';
    };
    if (!doubles) return indices.map(mirror);
    // as a frame's pixels are iterated (`precision/kernels/doubleRows.ts`), far faster than the mirror
    const job = {
      ...gridJob(orbit, bla.tables, params, view, geometry, map.c),
      only: Int32Array.from(indices),
    };
    const out = new Float32Array(indices.length * 4);
    perturbRange(job, 0, indices.length, out);
    return indices.map((k, q): PointEnd => {
      if (out[4 * q + 1]! >= 2) return mirror(k);
      return out[4 * q]! >= 0 ? out[4 * q]! : 'limit';
    });
  };
};

/** The double-delta job of the probe's grid (an image of `view`'s size) with the loose linear tables. */
function gridJob(
  orbit: ReferenceOrbit,
  tables: BlaPair,
  params: Parameters<typeof imageFields>[0],
  view: DeepView,
  geometry: PixelGeometry,
  c?: readonly [number, number],
): RowsJob {
  const orbits = rowsOrbits(orbit);
  const main = tables.main.levels > 0 ? plainBla(tables.main, 'loose') : null;
  const rebase =
    tables.rebase === tables.main ? main : tables.rebase.levels > 0 ? plainBla(tables.rebase, 'loose') : null;
  return {
    ...imageFields(params, view, geometry),
    main: orbits.main,
    rebase: orbits.rebase,
    blaMain: main,
    blaRebase: rebase,
    keepTrap: false,
    constant: directConstant(params.plane, view.center, c),
  };
}

/** The limit of a keyframe's view at an output size, perturbation probe included (`chooseIterations`). */
export function deepChoice(keyframe: Keyframe, size: ViewSize): IterationChoice | undefined {
  const view = limitView(keyframe, size);
  return view && chooseIterations(view, deepProbe);
}
