import type { RowsJob } from '../kernels/rowsJob.ts';
import { CHECKPOINT } from '../kernels/doubleRows.ts';
import { renderRows, type RowsOptions, type RowsRender } from './rowPool.ts';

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
  /** [count, class, nu, trap] rows from the top, classes without the unreliable mark */
  readonly pixels: Float32Array;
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

/** The coarsest step whose grid (multiples of it in both axes) holds pixel (i, j). */
function stepOf(i: number, j: number): number {
  for (const step of COARSE_STEPS) if (i % step === 0 && j % step === 0) return step;
  return 1;
}

/** Per pass (in `COARSE_STEPS` order), the indices j·W + i of the pixels it computes. */
export function coarsePixelLists(width: number, height: number): Int32Array[] {
  const sizes = COARSE_STEPS.map(() => 0);
  const passOf = (i: number, j: number) => COARSE_STEPS.indexOf(stepOf(i, j) as 1);
  for (let j = 0; j < height; j++) for (let i = 0; i < width; i++) sizes[passOf(i, j)]!++;
  const lists = sizes.map((n) => new Int32Array(n));
  const filled = sizes.map(() => 0);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const p = passOf(i, j);
      lists[p]![filled[p]!++] = j * width + i;
    }
  }
  return lists;
}

/** `pixels` with each pixel taken from the top-left pixel of its `step`×`step` block, marks cleared. */
export function blockFill(pixels: Float32Array, width: number, height: number, step: number): Float32Array {
  const out = new Float32Array(pixels.length);
  for (let j = 0; j < height; j++) {
    const row = (j - (j % step)) * width;
    for (let i = 0; i < width; i++) {
      const from = (row + i - (i % step)) * 4;
      const to = (j * width + i) * 4;
      out[to] = pixels[from]!;
      out[to + 1] = pixels[from + 1]! % 2;
      out[to + 2] = pixels[from + 2]!;
      out[to + 3] = pixels[from + 3]!;
    }
  }
  return out;
}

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
  let before = 0;
  let backwardMax = 0;
  let worstBackward = 0;
  let flagged = 0;
  let steps = 0;
  let direct = 0;
  let workers = 0;
  for (let p = 0; p < lists.length; p++) {
    const only = lists[p]!;
    if (only.length === 0) continue;
    const done = before;
    opts.onPass?.(p + 1, lists.length);
    const pass = await renderRows(
      { ...job, only },
      {
        ...(opts.signal ? { signal: opts.signal } : {}),
        onProgress: (n) => opts.onProgress?.(done + n, total),
      },
    );
    const got = pass.pixels;
    for (let q = 0; q < only.length; q++) {
      const to = only[q]! * 4;
      pixels[to] = got[4 * q]!;
      pixels[to + 1] = got[4 * q + 1]!;
      pixels[to + 2] = got[4 * q + 2]!;
      pixels[to + 3] = got[4 * q + 3]!;
      if (reach) reach[only[q]!] = pass.reach![q]!;
      if (checkpoints) {
        const own = pass.checkpoints!.subarray(q * CHECKPOINT, (q + 1) * CHECKPOINT);
        checkpoints.set(own, only[q]! * CHECKPOINT);
      }
    }
    before += only.length;
    backwardMax = Math.max(backwardMax, pass.backwardMax);
    worstBackward = Math.max(worstBackward, pass.worstBackward);
    flagged += pass.flagged;
    steps += pass.steps;
    direct += pass.direct;
    workers = Math.max(workers, pass.workers);
    if (p < lists.length - 1 && opts.onCoarse) {
      const step = COARSE_STEPS[p]!;
      opts.onCoarse({
        pixels: blockFill(pixels, width, height, step),
        step,
        pass: p + 1,
        passes: lists.length,
      });
    }
  }
  return {
    pixels,
    ...(reach ? { reach } : {}),
    ...(checkpoints ? { checkpoints } : {}),
    backwardMax,
    worstBackward,
    flagged,
    steps,
    direct,
    workers,
  };
}
