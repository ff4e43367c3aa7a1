/**
 * What a coarse-to-fine frame shows before it is done: the grids of its passes, one computed pixel per
 * `step`×`step` block, and the image each fills. Apart from the passes themselves (`coarsePasses.ts`, which
 * load the worker pool), so that a frame drawn elsewhere (GPU deltas) shows its first look in the same form.
 */

/** Grid steps of the passes, coarsest first; the last pass (step 1) takes every pixel not yet computed. */
export const COARSE_STEPS = [16, 8, 4, 2, 1] as const;

/** The image so far after a pass: every pixel filled from the computed pixel of its `step`×`step` block. */
export interface CoarseImage {
  /** [count, class, nu, trap] rows from the top, classes without the unreliable mark (filled when read) */
  readonly pixels: Float32Array;
  /**
   * The computed pixels of the `step` grid alone, ⌈W/step⌉×⌈H/step⌉ of them in rows from the top, marks
   * cleared: what a renderer that fills the blocks itself uploads.
   */
  readonly grid: Float32Array;
  readonly step: number;
  /** 1-based */
  readonly pass: number;
  readonly passes: number;
}

/**
 * `pixels` with each pixel taken from the top-left pixel of its `step`×`step` block, marks cleared: the top
 * row of each band of blocks is filled, and the band's other rows are copies of it (a memory copy each).
 */
export function blockFill(pixels: Float32Array, width: number, height: number, step: number): Float32Array {
  const out = new Float32Array(pixels.length);
  const rowLength = width * 4;
  for (let j = 0; j < height; j += step) {
    const row = j * rowLength;
    for (let i = 0; i < width; i += step) {
      const from = row + i * 4;
      const count = pixels[from]!;
      const cls = pixels[from + 1]! % 2;
      const nu = pixels[from + 2]!;
      const trap = pixels[from + 3]!;
      const last = row + Math.min(width, i + step) * 4;
      for (let to = from; to < last; to += 4) {
        out[to] = count;
        out[to + 1] = cls;
        out[to + 2] = nu;
        out[to + 3] = trap;
      }
    }
    for (let r = j + 1; r < Math.min(height, j + step); r++)
      out.copyWithin(r * rowLength, row, row + rowLength);
  }
  return out;
}

/** The pixels of the `step` grid of `pixels`, rows from the top, marks cleared (`CoarseImage.grid`). */
export function gridOf(pixels: Float32Array, width: number, height: number, step: number): Float32Array {
  const columns = Math.ceil(width / step);
  const out = new Float32Array(columns * Math.ceil(height / step) * 4);
  let to = 0;
  for (let j = 0; j < height; j += step) {
    for (let i = 0; i < width; i += step, to += 4) {
      const from = (j * width + i) * 4;
      out[to] = pixels[from]!;
      out[to + 1] = pixels[from + 1]! % 2;
      out[to + 2] = pixels[from + 2]!;
      out[to + 3] = pixels[from + 3]!;
    }
  }
  return out;
}

/**
 * The `width`×`height` image of a grid of ⌈width/step⌉×⌈height/step⌉ pixels, each filling its `step`×`step`
 * block (`blockFill` of the grid set on the blocks' top-left pixels).
 */
export function gridFill(grid: Float32Array, width: number, height: number, step: number): Float32Array {
  const columns = Math.ceil(width / step);
  const placed = new Float32Array(width * height * 4);
  for (let b = 0, j = 0; j < height; b++, j += step)
    for (let a = 0, i = 0; i < width; a++, i += step)
      placed.set(grid.subarray((b * columns + a) * 4, (b * columns + a) * 4 + 4), (j * width + i) * 4);
  return blockFill(placed, width, height, step);
}
