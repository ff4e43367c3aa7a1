import { DEFAULT_TILE_BUDGET } from './tiles.ts';

/**
 * Sizes on-screen tiles to the GPU's measured speed. The pixel-cost budget (`DEFAULT_TILE_BUDGET`) bounds a
 * draw for the watchdog; where the GPU is slower than that budget assumes (a software rasterizer, a phone,
 * a busy machine), the measured speed shrinks the tiles so each takes about `TILE_TARGET_MS` and the page
 * paints and answers between them. Speed is counted in planned (worst-case) pixel-iterations per
 * millisecond of a tile's own time (its fixed part apart); it falls at once when a tile is slow and rises
 * gently when tiles are quick.
 */

export const TILE_TARGET_MS = 25;
/** Before any tile is timed, a software rasterizer is taken as this many times slower than the budget's GPU. */
const SOFTWARE_GL_SLOWDOWN = 32;
/** Smallest budget: a draw of a few pixels at the iteration cap still has to fit. */
const MIN_BUDGET = DEFAULT_TILE_BUDGET / 1e5;
/** The fixed part taken off a tile's time leaves it at least this share of it (see `record`). */
const OWN_SHARE = 2;

/** One GPU's pace: each renderer keeps its own, measured on its own context. */
export class TilePace {
  #rate: number | undefined;
  /** the least time a timed tile took, ms: what every draw costs whatever its size */
  #fixedMs = Number.POSITIVE_INFINITY;

  /**
   * `targetMs`: how long a tile may take; draws with a large fixed cost of their own (deep-zoom passes, which
   * read and write their whole state) take longer ones, still well inside a frame gap the page tolerates.
   */
  constructor(
    readonly softwareGl: boolean,
    readonly targetMs = TILE_TARGET_MS,
  ) {}

  /** Pixel-iterations the next on-screen tile may cost. */
  budget(): number {
    if (this.#rate === undefined) {
      const guess = DEFAULT_TILE_BUDGET / (this.softwareGl ? SOFTWARE_GL_SLOWDOWN : 1);
      return Math.min(DEFAULT_TILE_BUDGET, (guess * this.targetMs) / TILE_TARGET_MS);
    }
    return Math.min(DEFAULT_TILE_BUDGET, Math.max(MIN_BUDGET, this.#rate * this.targetMs));
  }

  /** A finished tile: its planned cost (pixels × pixel cost) and how long the GPU took, ms. */
  record(cost: number, ms: number): void {
    // below a millisecond the timer's resolution dominates; above, the fence polling's delay is part of the
    // fixed part taken off below
    if (!(cost > 0) || !(ms > 1)) return;
    const fixed = this.#fixedMs;
    this.#fixedMs = Math.min(fixed, ms, this.targetMs);
    // A tile's time holds a fixed part every draw pays (its submission, the wait for its fence), taken as the
    // least time a tile took (a draw's overhead, so never more than a tile's target); counted as the pixels',
    // it would shrink the tiles until each paid mostly it. That least time holds its own pixels too: the part
    // left is never taken as under 1/OWN_SHARE of the time.
    const own = Number.isFinite(fixed) ? Math.max(ms - this.#fixedMs, ms / OWN_SHARE) : ms;
    const measured = cost / own;
    this.#rate =
      this.#rate === undefined || measured < this.#rate
        ? measured
        : this.#rate + 0.25 * (measured - this.#rate);
  }
}

/** Least time between two presentations of a canvas drawn in tiles, ms. */
const PRESENT_MIN_MS = 100;
/** Most: the page shows the progress of a long frame at least this often, ms. */
const PRESENT_MAX_MS = 200;

/**
 * When a frame drawn in tiles off the canvas is shown on it. Each presentation has a fixed cost of its own,
 * whatever was drawn since the last (the compositor waits for the draws in flight and, on a software GPU,
 * reads the canvas back), which a canvas drawn tile by tile pays once per tile. Shown at this cadence it is
 * paid once an interval: twice its measured cost (presentations take about a third of the time), within
 * [PRESENT_MIN_MS, PRESENT_MAX_MS].
 */
export class PresentCadence {
  #last: number;
  #costMs = 0;
  /** the excess measured over the tiles since the last presentation */
  #measured = 0;

  constructor(now = performance.now()) {
    this.#last = now;
  }

  get intervalMs(): number {
    return Math.min(PRESENT_MAX_MS, Math.max(PRESENT_MIN_MS, 2 * this.#costMs));
  }

  /** A presentation's measured cost, ms. */
  get costMs(): number {
    return this.#costMs;
  }

  /** Whether the canvas is due to be shown. */
  due(now: number): boolean {
    return now - this.#last >= this.intervalMs;
  }

  /** The canvas was shown. */
  presented(now: number): void {
    this.#last = now;
    if (this.#measured > 0) this.#costMs += 0.5 * (this.#measured - this.#costMs);
    this.#measured = 0;
  }

  /** A tile a presentation fell in took `excessMs` more than predicted. */
  record(excessMs: number): void {
    if (excessMs > 0) this.#measured += excessMs;
  }
}
