import { describe, expect, it } from 'vitest';
import { caseOrbit, referenceCase } from '../../support/referenceCases.ts';
import { maxOffsetLog2 } from '../../../src/precision/pipeline/view.ts';
import { buildBla } from '../../../src/precision/bla/linearBla.ts';
import { plainBla, rowsOrbits } from '../../../src/precision/bla/plain.ts';
import { directConstant, type RowsJob } from '../../../src/precision/kernels/rowsJob.ts';
import { renderRows } from '../../../src/precision/pipeline/rowPool.ts';
import {
  blockFill,
  COARSE_STEPS,
  gridFill,
  type CoarseImage,
} from '../../../src/precision/pipeline/coarseImage.ts';
import { coarsePixelLists, renderCoarseToFine } from '../../../src/precision/pipeline/coarsePasses.ts';

const M41 = referenceCase('pub-m41-1e-50');

/** pub-m41-1e-50 at a size that is no multiple of the coarse steps, so the last blocks are partial. */
function job(width: number, height: number): RowsJob {
  const { geometry: g, orbit } = caseOrbit({ ...M41, width, height });
  const bla = plainBla(buildBla(orbit.main, true, maxOffsetLog2(width, height, g), 2), 'loose');
  const plain = rowsOrbits(orbit);
  return {
    parameterPlane: true,
    power: 2,
    maxiter: M41.maxiter,
    bailout: 2,
    width,
    height,
    pixel: g.mant * 2 ** g.exp,
    cos: 1,
    sin: 0,
    main: plain.main,
    rebase: plain.rebase,
    blaMain: bla,
    blaRebase: bla,
    keepTrap: true,
    constant: directConstant('parameter', M41.center),
  };
}

describe('coarse-to-fine passes', () => {
  it('compute every pixel once, coarsest grid first', () => {
    const width = 37;
    const height = 21;
    const lists = coarsePixelLists(width, height);
    expect(lists).toHaveLength(COARSE_STEPS.length);
    const seen = new Int32Array(width * height);
    for (const list of lists) for (const k of list) seen[k]!++;
    expect([...seen].every((n) => n === 1)).toBe(true);
    // the first pass is the 16×16 grid: 3 columns (0, 16, 32) × 2 rows (0, 16)
    expect([...lists[0]!]).toEqual([0, 16, 32, 16 * width, 16 * width + 16, 16 * width + 32]);
    // an odd column lies on no grid but the last pass's; column 2 of row 0 on the 2×2 grid
    expect(lists[4]!.includes(1)).toBe(true);
    expect(lists[3]!.includes(2)).toBe(true);
  });

  it('list each pixel in the pass of the coarsest grid it lies on, rows from the top', () => {
    for (const [width, height] of [
      [37, 21],
      [50, 33],
      [16, 1],
    ] as const) {
      const expected: number[][] = COARSE_STEPS.map(() => []);
      for (let j = 0; j < height; j++)
        for (let i = 0; i < width; i++) {
          const p = COARSE_STEPS.findIndex((step) => i % step === 0 && j % step === 0);
          expected[p]!.push(j * width + i);
        }
      expect(coarsePixelLists(width, height).map((list) => [...list])).toEqual(expected);
    }
  });

  it('fill each block from its top-left pixel and clear the unreliable mark', () => {
    const width = 5;
    const height = 3;
    const pixels = new Float32Array(width * height * 4);
    for (let k = 0; k < width * height; k++) pixels.set([k, 3, k + 0.5, -k], 4 * k);
    const out = blockFill(pixels, width, height, 2);
    // pixel (3, 1) comes from (2, 0) = index 2; pixel (4, 2) from (4, 2) = index 14
    expect([...out.subarray(4 * 8, 4 * 8 + 4)]).toEqual([2, 1, 2.5, -2]);
    expect([...out.subarray(4 * 14, 4 * 14 + 4)]).toEqual([14, 1, 14.5, -14]);
    for (let k = 0; k < width * height; k++) {
      const i = k % width;
      const j = Math.floor(k / width);
      const from = (j - (j % 2)) * width + i - (i % 2);
      expect([...out.subarray(4 * k, 4 * k + 4)]).toEqual([from, 1, from + 0.5, -from]);
    }
  });

  it('give the one-pass image exactly, with a coarse image after every pass but the last', async () => {
    const rowsJob = job(67, 37);
    const one = await renderRows(rowsJob);
    const images: CoarseImage[] = [];
    const passes: number[] = [];
    const progress: number[] = [];
    const fine = await renderCoarseToFine(rowsJob, {
      onCoarse: (image) => images.push(image),
      onPass: (pass) => passes.push(pass),
      onProgress: (done) => progress.push(done),
    });
    expect(fine.pixels).toEqual(one.pixels);
    expect(fine.flagged).toBe(one.flagged);
    expect(fine.backwardMax).toBe(one.backwardMax);
    expect(fine.steps).toBe(one.steps);
    expect(passes).toEqual([1, 2, 3, 4, 5]);
    expect(progress.at(-1)).toBe(67 * 37);
    expect(progress).toEqual([...progress].sort((a, b) => a - b));
    expect(images.map((i) => i.step)).toEqual([16, 8, 4, 2]);
    // each coarse image holds the final channels at its grid's pixels and fills the rest from them
    for (const image of images) {
      const expected = blockFill(one.pixels, 67, 37, image.step);
      expect(image.pixels).toEqual(expected);
      // its grid: the computed pixels alone, ⌈67/step⌉ of them a row, the mark cleared
      const columns = Math.ceil(67 / image.step);
      expect(image.grid).toHaveLength(columns * Math.ceil(37 / image.step) * 4);
      for (let g = 0; g < image.grid.length / 4; g++) {
        const k = Math.floor(g / columns) * image.step * 67 + (g % columns) * image.step;
        const want = [...one.pixels.subarray(4 * k, 4 * k + 4)];
        want[1] = want[1]! % 2;
        expect([...image.grid.subarray(4 * g, 4 * g + 4)]).toEqual(want);
      }
      // a grid alone fills back to its image (the GPU deltas' first look is a grid of its own)
      expect(gridFill(image.grid, 67, 37, image.step)).toEqual(image.pixels);
    }
    // and the coarse image is not the finished one: the frame has detail finer than 16 pixels
    expect(images[0]!.pixels).not.toEqual(blockFill(one.pixels, 67, 37, 1));
  });
});
