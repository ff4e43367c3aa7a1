import { MAX_TILE_SIDE, type TileRect } from './tiles.ts';

/**
 * Tiles cut to a measured cost map. A ray-marched pixel's cost spans two orders of magnitude (a ray into
 * empty sky stops after a few steps, one grazing the surface runs to the step cap), so tiles sized by the
 * worst case are either far too small in the sky or far too long on the surface. Every anti-aliasing sample
 * draws the same scene shifted by under a pixel, so what each tile of one sample took predicts the next
 * sample almost exactly: the map keeps milliseconds per pixel on a grid of cells, and the planner halves a
 * rect until its predicted time fits the target. A rect the map has not seen yet is predicted at the
 * densest cost measured so far (or the caller's estimate, if higher), so a tile only runs long where the
 * scene is costlier than anything drawn before it. The target bounds a tile's own pixels' time; the fixed
 * part every tile pays comes on top (`CostMap`).
 */

/** Side of a cost cell, px; tiles are cut on cell lines, so each measurement covers whole cells. */
export const COST_CELL = 8;
/** How many times the pixels of the tile its cells were timed in a tile may hold where their cost is unsure. */
const GROWTH = 4;

/**
 * A tile's time is a fixed part, paid by every draw whatever its size (the submission, the wait for its
 * fence, a presentation of the canvas it may trigger), plus its pixels' own cost. The map keeps the two
 * apart: the fixed part is taken as the least time any tile took, and a cell's cost is its tile's time less
 * that part. Counted whole, a fixed part over the target would make every cell look too costly to share a
 * tile with another, and each would pay it alone. The least time also holds that tile's own pixels, so where
 * it leaves a cell nearly nothing the cell is still counted at what keeps a tile over it within `GROWTH`
 * times the tile it was timed in: a fixed part taken too high lets tiles grow by that factor a sample, never
 * at once over cheap-looking pixels.
 */
export class CostMap {
  readonly #cols: number;
  readonly #rows: number;
  /** ms per pixel of each cell, fixed part included; NaN until a tile over it is timed */
  readonly #gross: Float64Array;
  /** pixels of the tile each cell was timed in, whose fixed part its gross cost holds */
  readonly #tilePixels: Float64Array;
  /** the least time a tile took, ms */
  #fixed = Number.POSITIVE_INFINITY;
  /** the highest cost per pixel of the cells, once computed since the last record */
  #densest: number | undefined = 0;

  constructor(
    readonly width: number,
    readonly height: number,
  ) {
    this.#cols = Math.ceil(width / COST_CELL);
    this.#rows = Math.ceil(height / COST_CELL);
    this.#gross = new Float64Array(this.#cols * this.#rows).fill(Number.NaN);
    this.#tilePixels = new Float64Array(this.#cols * this.#rows);
  }

  /** What every tile costs whatever its size, ms (0 before any was timed). */
  get fixedMs(): number {
    return Number.isFinite(this.#fixed) ? this.#fixed : 0;
  }

  /** The highest cost per pixel measured so far, fixed part apart, ms (0 before any). */
  get densest(): number {
    // a record may lower a cell (a tile timed again) or the fixed part, so the highest is found again after one
    if (this.#densest === undefined) {
      let max = 0;
      for (let k = 0; k < this.#gross.length; k++) max = Math.max(max, this.#net(k, 0) || 0);
      this.#densest = max;
    }
    return this.#densest;
  }

  /** A drawn tile took `ms`: every cell it covers is set to its mean cost per pixel. */
  record(tile: TileRect, ms: number): void {
    const pixels = tile.width * tile.height;
    if (!(ms >= 0) || pixels === 0) return;
    this.#fixed = Math.min(this.#fixed, ms);
    this.#densest = undefined;
    this.#eachCell(tile, (index) => {
      this.#gross[index] = ms / pixels;
      this.#tilePixels[index] = pixels;
    });
  }

  /**
   * Predicted ms of `rect`'s pixels, the fixed part apart: its cells' measured costs, `unseen` ms per pixel
   * where none was measured; `targetMs`, the time a tile should take, bounds how far a tile may grow.
   */
  predict(rect: TileRect, unseen: number, targetMs = 0): number {
    let ms = 0;
    this.#eachCell(rect, (index, pixels) => {
      const density = this.#net(index, targetMs);
      ms += pixels * (Number.isNaN(density) ? unseen : density);
    });
    return ms;
  }

  /**
   * A cell's cost per pixel less its tile's share of the fixed part, at least what fills `targetMs` at
   * `GROWTH` times its tile's pixels (never more than its whole cost); NaN where none was measured.
   */
  #net(index: number, targetMs: number): number {
    const gross = this.#gross[index]!;
    const tilePixels = this.#tilePixels[index]!;
    const floor = Math.min(gross, targetMs / (GROWTH * tilePixels));
    return Math.max(floor, gross - this.fixedMs / tilePixels);
  }

  #eachCell(rect: TileRect, visit: (index: number, pixels: number) => void): void {
    const x1 = rect.x + rect.width;
    const y1 = rect.y + rect.height;
    for (let row = Math.floor(rect.y / COST_CELL); row * COST_CELL < y1 && row < this.#rows; row++) {
      const h = Math.min(y1, (row + 1) * COST_CELL) - Math.max(rect.y, row * COST_CELL);
      for (let col = Math.floor(rect.x / COST_CELL); col * COST_CELL < x1 && col < this.#cols; col++) {
        const w = Math.min(x1, (col + 1) * COST_CELL) - Math.max(rect.x, col * COST_CELL);
        visit(row * this.#cols + col, w * h);
      }
    }
  }
}

export interface CostTileOptions {
  /** how long one tile should take, ms */
  readonly targetMs: number;
  /** most pixels one tile may hold, whatever it is predicted to take (the worst case's watchdog bound) */
  readonly maxPixels: number;
  /** ms per pixel of a rect the map has not measured, when higher than the densest measured */
  readonly unseen: number;
}

/**
 * The tiles of one image, planned lazily: each is cut when it is asked for, so the measurements of the
 * tiles drawn before it count. Together they cover every pixel once; rows of the image come top first.
 */
export function* costTiles(map: CostMap, opts: CostTileOptions): Generator<TileRect> {
  const stack: TileRect[] = [{ x: 0, y: 0, width: map.width, height: map.height }];
  for (let rect = stack.pop(); rect; rect = stack.pop()) {
    const pixels = rect.width * rect.height;
    const tooBig =
      pixels > opts.maxPixels ||
      Math.max(rect.width, rect.height) > MAX_TILE_SIDE ||
      map.predict(rect, Math.max(opts.unseen, map.densest), opts.targetMs) > opts.targetMs;
    const halves = tooBig ? split(rect) : undefined;
    if (!halves) {
      yield rect;
      continue;
    }
    // the first half (top, or left) is drawn first
    stack.push(halves[1], halves[0]);
  }
}

/** Halves on a cell line across the longer side (GL rects: y up, so the top half has the larger y). */
function split(rect: TileRect): [TileRect, TileRect] | undefined {
  const across = (side: number) => Math.round(side / 2 / COST_CELL) * COST_CELL;
  const wide = rect.width >= rect.height;
  for (const byWidth of wide ? [true, false] : [false, true]) {
    const side = byWidth ? rect.width : rect.height;
    const cut = across(side);
    if (cut <= 0 || cut >= side) continue;
    if (byWidth) {
      return [
        { ...rect, width: cut },
        { ...rect, x: rect.x + cut, width: rect.width - cut },
      ];
    }
    return [
      { ...rect, y: rect.y + cut, height: rect.height - cut },
      { ...rect, height: cut },
    ];
  }
  return undefined;
}
