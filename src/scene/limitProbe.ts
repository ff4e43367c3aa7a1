import { pixelToPoint } from '../core/pixelContract.ts';
import type { Keyframe } from '../document/schema.ts';
import type { EscapeFractalPlugin, FractalContext, ViewSize } from '../plugins/types.ts';
import { decimalToFloatExp } from '../precision/numbers/floatExp.ts';
import { colorings, fractals } from '../registry/registry.ts';
import { complexPlotSchema } from '../renderMethods/complexPlot.ts';
import { fixedLimit } from '../schema/fields.ts';
import {
  autoChoice,
  autoFloor,
  depthLimit,
  fixedChoice,
  type IterationChoice,
  type LimitProbe,
  type PointEnd,
} from './iterationLimit.ts';
import type { PlaneFrame } from './viewLevels.ts';

/**
 * The probe behind an iteration limit (`scene/iterationLimit.ts`): the view's points on a coarse grid, the
 * same for every output size, iterated by the fractal's CPU reference in double precision where doubles
 * resolve the grid, and by perturbation against a reference orbit of the center (double deltas with bilinear
 * approximation, `scene/deepLimit.ts`) past that. Pure, so the same keyframe always gets the same limit: a
 * video frame, the CLI and the app agree. The perturbation probe loads with the deep-zoom code, only for a
 * view that needs it, and runs off the main thread (`scene/resolveLimit.ts`); this module holds the rest.
 */

/** Grid rows over the view's height; columns follow the aspect ratio. */
const ROWS = 24;
const MAX_COLUMNS = 48;
/**
 * Perturbation costs far more per step than the double loop, and proves no point bounded: a deep view's
 * grid has this many rows, and its raises stop at a smaller budget of steps.
 */
const DEEP_ROWS = 8;
const DEEP_MAX_WORK = 8e6;
/**
 * Point-iterations one probe may cost: a fixed limit so high that even a few points exceed it has no census
 * (its notice cannot be told), and auto's cap is within it.
 */
const MAX_WORK = 4e7;
/** Fewest points a census is taken on. */
const MIN_POINTS = 24;
/** Relative spacing of grid points below which doubles no longer tell them apart. */
const DOUBLE_RESOLVES = 2 ** -40;
const CACHE_SIZE = 16;
const cache = new Map<string, IterationChoice | undefined>();

export interface Grid {
  readonly rows: number;
  readonly columns: number;
}

/** What a limit is chosen from: the fractal at its parsed parameters, what the coloring needs, the view. */
export interface LimitView {
  readonly fractal: EscapeFractalPlugin;
  readonly params: unknown;
  readonly ctx: FractalContext;
  readonly frame: PlaneFrame;
}

/** The perturbation probe of a deep view on grid `g`; undefined where the fractal has none. */
export type DeepProbe = (view: LimitView, g: Grid) => LimitProbe | undefined;

function grid(frame: PlaneFrame, limit: number): Grid | undefined {
  const fit = Math.floor(Math.sqrt(MAX_WORK / (limit * frame.aspect)));
  const rows = Math.min(ROWS, fit);
  const columns = Math.max(1, Math.min(MAX_COLUMNS, Math.round(rows * frame.aspect)));
  return rows * columns >= MIN_POINTS ? { rows, columns } : undefined;
}

/** The CPU reference on the grid; not resumable, so a raised limit iterates its points from the start. */
function doubleProbe(
  fractal: EscapeFractalPlugin,
  params: unknown,
  ctx: FractalContext,
  frame: PlaneFrame,
  g: Grid,
): LimitProbe {
  const center: [number, number] = [Number(frame.center[0]), Number(frame.center[1])];
  const scale = Number(frame.scale);
  return (limit, indices) => {
    const at = fractal.reference(fractal.withLimit(params, limit), ctx);
    return indices.map((k): PointEnd => {
      const [x, y] = pixelToPoint(
        k % g.columns,
        Math.floor(k / g.columns),
        g.columns,
        g.rows,
        center,
        scale,
        frame.rotation,
      );
      const ch = at(x, y);
      return ch.count >= 0 ? ch.count : ch.proven ? 'proven' : 'limit';
    });
  };
}

/** The deep grid: fewer rows over the same view. */
function coarser(frame: PlaneFrame, g: Grid): Grid {
  const rows = Math.min(g.rows, DEEP_ROWS);
  return { rows, columns: Math.max(1, Math.min(MAX_COLUMNS, Math.round(rows * frame.aspect))) };
}

/** Whether doubles tell the grid's points apart (the spacing against the center's magnitude). */
function doublesResolve(frame: PlaneFrame, g: Grid): boolean {
  const scale = decimalToFloatExp(frame.scale);
  const spacingLog2 = Math.log2(scale.mant / g.rows) + scale.exp;
  const centerLog2 = Math.log2(
    Math.max(Math.abs(Number(frame.center[0])), Math.abs(Number(frame.center[1])), 1),
  );
  return spacingLog2 - centerLog2 > Math.log2(DOUBLE_RESOLVES);
}

/** The limit a probe starts from (and a view uses until one chose): auto's from the depth, or the fixed one. */
export function startLimit({ fractal, params, frame }: LimitView): number {
  const requested = fractal.iterations(params);
  const scale = decimalToFloatExp(frame.scale);
  return requested === 'auto'
    ? depthLimit(Math.log2(scale.mant) + scale.exp, autoFloor(fractal))
    : fixedLimit(requested);
}

/** The grid a perturbation probe would use, or undefined when doubles resolve the view (or it has no grid). */
function deepGrid(view: LimitView, start: number): Grid | undefined {
  // auto's grid is the full one: its raises continue only the points still running, within MAX_WORK
  const g = grid(view.frame, view.fractal.iterations(view.params) === 'auto' ? 1 : start);
  return g && !doublesResolve(view.frame, g) ? coarser(view.frame, g) : undefined;
}

/**
 * Whether choosing this view's limit takes the perturbation probe: doubles do not resolve its grid and the
 * fractal offers perturbation. Such a limit is resolved beforehand (`scene/resolveLimit.ts`).
 */
export function probesDeep(view: LimitView): boolean {
  if (!deepGrid(view, startLimit(view))) return false;
  const support = view.fractal.deep?.(view.fractal.withLimit(view.params, 1));
  return support !== undefined && typeof support !== 'string' && typeof support.map !== 'string';
}

/**
 * Point-iterations a probe may be expected to cost and still run where the scene is made (the main thread
 * in the app): the full view's auto probe is far below it, a high fixed limit's census or a deeper view's
 * raises far above.
 */
const INLINE_WORK = 5e6;
/** Doublings an auto probe is expected to take past its start, for the estimate of its cost. */
const EXPECTED_DOUBLINGS = 1;

/**
 * Whether this view's limit is resolved beforehand, off the main thread (`scene/resolveLimit.ts`): it takes
 * the perturbation probe, or its grid's expected work is past `INLINE_WORK`.
 */
export function probesApart(view: LimitView): boolean {
  if (probesDeep(view)) return true;
  const start = startLimit(view);
  const auto = view.fractal.iterations(view.params) === 'auto';
  const g = grid(view.frame, auto ? 1 : start);
  if (!g) return false;
  const work = g.rows * g.columns * start * (auto ? 2 ** EXPECTED_DOUBLINGS : 1);
  return Math.min(work, MAX_WORK) > INLINE_WORK;
}

/** Keys the cache: equal keys choose equal limits. */
export function limitKey(view: LimitView): string {
  const { fractal, params, ctx, frame } = view;
  return JSON.stringify([fractal.id, params, ctx.needs, frame, startLimit(view)]);
}

/**
 * What a keyframe's limit is chosen from at an output size; undefined for a view that has no limit to
 * choose (not an escape-time fractal on the complex plane).
 */
export function limitView(keyframe: Keyframe, size: ViewSize): LimitView | undefined {
  const fractal = fractals.require(keyframe.fractal.type);
  if (fractal.kind !== 'escape' || keyframe.render.method !== 'complexPlot') return undefined;
  const coloring = colorings.require(keyframe.shader.type);
  return {
    fractal,
    params: fractal.schema.parse(keyframe.fractal),
    ctx: { needs: coloring.needs },
    frame: { ...complexPlotSchema.parse(keyframe.render), aspect: size.width / size.height },
  };
}

/**
 * The limit a view uses and the census it leaves: auto's choice, or a fixed limit with its census (undefined
 * when a fixed limit is too high to probe). A view that `probesDeep` needs `deep`, the perturbation probe.
 */
export function chooseIterations(view: LimitView, deep?: DeepProbe): IterationChoice | undefined {
  const { fractal, params, ctx, frame } = view;
  const requested = fractal.iterations(params);
  const start = startLimit(view);
  const key = limitKey(view);
  if (cache.has(key)) {
    const hit = cache.get(key);
    cache.delete(key); // most recent last
    cache.set(key, hit);
    return hit;
  }
  const g = grid(frame, requested === 'auto' ? 1 : start);
  let choice: IterationChoice | undefined;
  if (g) {
    const coarse = deepGrid(view, start);
    if (coarse && !deep && probesDeep(view))
      throw new Error("a deep view's iteration limit is resolved beforehand (resolveLimit)");
    const perturbed = coarse && deep?.(view, coarse);
    const used = perturbed ? coarse : g;
    const probe = perturbed ?? doubleProbe(fractal, params, ctx, frame, g);
    const points = used.rows * used.columns;
    const budget = perturbed ? DEEP_MAX_WORK : MAX_WORK;
    if (requested === 'auto') choice = autoChoice(start, points, probe, budget, autoFloor(fractal));
    // a fixed limit's census is only worth its cost while the probe stays within the budget
    else if (points * start <= budget) choice = fixedChoice(start, points, probe);
  }
  cache.set(key, choice);
  if (cache.size > CACHE_SIZE) cache.delete(cache.keys().next().value!);
  return choice;
}
