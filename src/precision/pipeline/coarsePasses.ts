import type { RowsJob } from '../kernels/rowsJob.ts';
import { CHECKPOINT } from '../kernels/doubleRows.ts';
import { accumulator, renderRows, rowsRender, tally, type RowsOptions, type RowsRender } from './rowPool.ts';
import { SLICE_MS, throwIfAborted, yieldToBrowser } from '../../core/work.ts';

/**
 * Coarse-to-fine passes over an image of independent pixels: one pixel in 16×16 first, then the rest of the
 * 8×8 grid, the 4×4, the 2×2 and the remaining pixels. Every pixel is computed once, in the pass of the
 * coarsest grid it lies on, so the finished image is the one-pass image; after each pass the image so far
 * is shown with each computed pixel filling its block.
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

export interface CoarseOptions extends RowsOptions {
  /** as each pass starts (1-based) */
  readonly onPass?: (pass: number, passes: number) => void;
  /** after each pass but the last (whose image is the frame itself, before its correction) */
  readonly onCoarse?: (image: CoarseImage) => void;
}

/**
 * Per pass (in `COARSE_STEPS` order), the indices j·W + i of the pixels it computes, rows from the top: a
 * pass's pixels are those on its grid and not on the coarser one before it. Walking each grid alone costs
 * about 4/3 of a visit per pixel, which keeps a screen-size frame's lists well inside one short task.
 */
export function coarsePixelLists(width: number, height: number): Int32Array[] {
  return COARSE_STEPS.map((step, p) => {
    const coarser = p > 0 ? COARSE_STEPS[p - 1]! : 0;
    const onCoarser = (i: number, j: number) => coarser > 0 && i % coarser === 0 && j % coarser === 0;
    let n = 0;
    for (let j = 0; j < height; j += step) for (let i = 0; i < width; i += step) if (!onCoarser(i, j)) n++;
    const list = new Int32Array(n);
    let k = 0;
    for (let j = 0; j < height; j += step)
      for (let i = 0; i < width; i += step) if (!onCoarser(i, j)) list[k++] = j * width + i;
    return list;
  });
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

/** Pixels placed from a pass's result between two looks at the clock. */
const PLACE_CHUNK = 4096;

/**
 * The job's whole image in coarse-to-fine passes (`job.only` must be unset): the same pixels and totals as
 * one `renderRows` call, with `onCoarse` shown between passes.
 */
export async function renderCoarseToFine(job: RowsJob, opts: CoarseOptions): Promise<RowsRender> {
  const { width, height } = job;
  const total = width * height;
  const lists = coarsePixelLists(width, height);
  const pixels = new Float32Array(total * 4);
  const reach = job.reach ? new Float32Array(total) : undefined;
  const checkpoints = job.horizon === undefined ? undefined : new Float64Array(total * CHECKPOINT);
  const acc = accumulator();
  let workers = 0;
  for (let p = 0; p < lists.length; p++) {
    const only = lists[p]!;
    if (only.length === 0) continue;
    const done = acc.done;
    opts.onPass?.(p + 1, lists.length);
    const passStart = performance.now();
    const pass = await renderRows(
      { ...job, only },
      {
        ...(opts.signal ? { signal: opts.signal } : {}),
        onProgress: (n) => opts.onProgress?.(done + n, total),
      },
    );
    performance.measure('chaos:deep-pass', { start: passStart, detail: { pass: p + 1 } });
    const got = pass.pixels;
    const gotReach = pass.reach;
    const gotCheckpoints = pass.checkpoints;
    // a fine pass places most of a screen's pixels: in slices, the page keeps its turns
    let since = performance.now();
    for (let q = 0; q < only.length; q++) {
      if (q % PLACE_CHUNK === PLACE_CHUNK - 1 && performance.now() - since > SLICE_MS) {
        await yieldToBrowser();
        throwIfAborted(opts.signal);
        since = performance.now();
      }
      const k = only[q]!;
      const to = k * 4;
      pixels[to] = got[4 * q]!;
      pixels[to + 1] = got[4 * q + 1]!;
      pixels[to + 2] = got[4 * q + 2]!;
      pixels[to + 3] = got[4 * q + 3]!;
      if (reach) reach[k] = gotReach![q]!;
      if (checkpoints) {
        const from = q * CHECKPOINT;
        const at = k * CHECKPOINT;
        for (let c = 0; c < CHECKPOINT; c++) checkpoints[at + c] = gotCheckpoints![from + c]!;
      }
    }
    tally(acc, pass, only.length);
    workers = Math.max(workers, pass.workers);
    if (p < lists.length - 1 && opts.onCoarse) {
      const step = COARSE_STEPS[p]!;
      // the fill and the coloring that follows it are a task of their own
      await yieldToBrowser();
      throwIfAborted(opts.signal);
      // filled when read: a later pass writes no pixel of this grid, so the fill is the same then
      let filled: Float32Array | undefined;
      opts.onCoarse({
        get pixels() {
          filled ??= blockFill(pixels, width, height, step);
          return filled;
        },
        grid: gridOf(pixels, width, height, step),
        step,
        pass: p + 1,
        passes: lists.length,
      });
    }
  }
  return rowsRender({ pixels, reach, checkpoints }, acc, workers);
}
