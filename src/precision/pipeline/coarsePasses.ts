import type { RowsJob } from '../kernels/rowsJob.ts';
import { CHECKPOINT } from '../kernels/doubleRows.ts';
import { accumulator, renderRows, rowsRender, tally, type RowsOptions, type RowsRender } from './rowPool.ts';
import { SLICE_MS, throwIfAborted, yieldToBrowser } from '../../core/work.ts';
import { blockFill, COARSE_STEPS, gridOf, type CoarseImage } from './coarseImage.ts';

/**
 * Coarse-to-fine passes over an image of independent pixels: one pixel in 16×16 first, then the rest of the
 * 8×8 grid, the 4×4, the 2×2 and the remaining pixels. Every pixel is computed once, in the pass of the
 * coarsest grid it lies on, so the finished image is the one-pass image; after each pass the image so far
 * is shown with each computed pixel filling its block.
 */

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
