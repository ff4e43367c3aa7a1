import { fitLevel, levelQuantiles } from '../colorings/fit.ts';
import type { EscapeFractalPlugin, FractalContext } from '../plugins/types.ts';
import { pixelToPoint } from '../core/pixelContract.ts';
import { fixedLimit } from '../schema/fields.ts';

/**
 * The view's counts, for a coloring that fits its palette to them: the escape-time fractal's CPU reference
 * on a coarse grid over the view, the same for every output size (the app, a thumbnail, the CLI and an
 * export at any size map counts alike). Pure: the same keyframe always gives the same levels.
 *
 * The levels do not follow the iteration limit: the grid is the same at every limit, and its points are
 * counted up to the lower of the limit and a cap that bounds the sampling's work; a point still running
 * there only lies above the levels that escaped (`levelQuantiles`). So a limit that rises, auto's from one
 * frame to the next or a frame raised after it rendered, leaves the levels as they were wherever few points
 * escape past the lower limit, and pixels whose counts did not change keep their colors. Where the grid's
 * points lie only a few roundings of a double apart, the CPU reference's counts no longer tell the view's
 * spread: there are no levels, and the coloring cycles.
 */

/** Grid rows over the view's height; columns follow the aspect ratio. */
const ROWS = 16;
const MAX_COLUMNS = 48;
/**
 * Point-iterations one sampling may cost at most: it runs on the main thread with a full frame, so the
 * points are counted up to this over their number at most, never more.
 */
const MAX_WORK = 4e6;
/** Relative spacing of grid points below which doubles no longer tell them apart. */
const DOUBLE_RESOLVES = 2 ** -49;
/**
 * Recent views: a settling view asks again at full size, and an animation's frame, sampled first as a
 * neighbour of the frames before it (`scene/frameLevels.ts`), asks again as itself.
 */
const CACHE_SIZE = 24;
const cache = new Map<string, readonly number[] | undefined>();

export interface PlaneFrame {
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  readonly aspect: number;
}

/** The limit the grid's points are counted up to: the view's, within the sampling's work. */
export function levelsLimit(iterations: number, points: number): number {
  return Math.max(1, Math.min(iterations, Math.floor(MAX_WORK / points)));
}

export function viewLevels(
  fractal: EscapeFractalPlugin,
  params: unknown,
  ctx: FractalContext,
  frame: PlaneFrame,
): readonly number[] | undefined {
  const rows = ROWS;
  const columns = Math.max(1, Math.min(MAX_COLUMNS, Math.round(rows * frame.aspect)));
  const center: [number, number] = [Number(frame.center[0]), Number(frame.center[1])];
  const scale = Number(frame.scale);
  const magnitude = Math.max(Math.abs(center[0]), Math.abs(center[1]), 1);
  if (!(scale / rows >= DOUBLE_RESOLVES * magnitude)) return undefined;
  const limit = levelsLimit(fixedLimit(fractal.iterations(params)), rows * columns);
  const sampled = fractal.withLimit(params, limit);
  const key = JSON.stringify([
    fractal.id,
    sampled,
    ctx.needs,
    frame.center,
    frame.scale,
    frame.rotation,
    rows,
    columns,
  ]);
  if (cache.has(key)) {
    const hit = cache.get(key);
    cache.delete(key); // most recent last
    cache.set(key, hit);
    return hit;
  }
  const at = fractal.reference(sampled, ctx);
  const levels: number[] = [];
  let running = 0;
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < columns; i++) {
      const [x, y] = pixelToPoint(i, j, columns, rows, center, scale, frame.rotation);
      const ch = at(x, y);
      if (ch.count >= 0) levels.push(fitLevel(ch.nu));
      else if (!ch.proven) running++;
    }
  }
  const quantiles = levelQuantiles(levels, running);
  cache.set(key, quantiles);
  if (cache.size > CACHE_SIZE) cache.delete(cache.keys().next().value!);
  return quantiles;
}
