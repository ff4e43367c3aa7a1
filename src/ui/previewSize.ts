/** Preview frames aim at this draw time, so a moving view stays above 20 frames per second. */
const PREVIEW_TARGET_MS = 30;
/** Preview resolution divisors, finest first. */
const PREVIEW_LEVELS = [1, 1.5, 2, 3, 4, 6, 8, 12, 16];

/**
 * The resolution of a moving view's previews, sized from the measured wall time of the last one (draw, GPU
 * sync, yields: what limits the rate). Pixel cost goes with the square of the divisor; it moves one level at
 * a time with a dead band, since resizing the canvas every frame costs more than the frame on a software GPU.
 */
export class PreviewSize {
  #divisor = 4;

  /** A preview's size for a full size. */
  of(full: { width: number; height: number }): { width: number; height: number } {
    const f = this.#divisor;
    return {
      width: Math.max(1, Math.round(full.width / f)),
      height: Math.max(1, Math.round(full.height / f)),
    };
  }

  /** Takes the wall time of a finished preview. */
  record(wallMs: number): void {
    const level = PREVIEW_LEVELS.indexOf(this.#divisor);
    if (wallMs > PREVIEW_TARGET_MS * 1.4 && level < PREVIEW_LEVELS.length - 1)
      this.#divisor = PREVIEW_LEVELS[level + 1]!;
    else if (wallMs < PREVIEW_TARGET_MS * 0.45 && level > 0) this.#divisor = PREVIEW_LEVELS[level - 1]!;
  }
}
