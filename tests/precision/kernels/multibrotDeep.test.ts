import { describe, expect, it } from 'vitest';
import { buildBla } from '../../../src/precision/bla/linearBla.ts';
import { plainBla, rowsOrbits, type PlainBla } from '../../../src/precision/bla/plain.ts';
import { perturbRange } from '../../../src/precision/kernels/doubleRows.ts';
import { perturbPixel } from '../../../src/precision/kernels/pixelMirror.ts';
import { directConstant, type RowsJob } from '../../../src/precision/kernels/rowsJob.ts';
import { maxOffsetLog2, pixelOffset } from '../../../src/precision/pipeline/view.ts';
import { compareCounts } from '../../support/compareCounts.ts';
import { multibrotCases, type MultibrotCase } from '../../support/multibrotCases.ts';
import { caseOrbit } from '../../support/referenceCases.ts';

/**
 * Deep multibrot views (z^p + c, p = 3 and 4, at 1e-20 and 1e-30) with their BLA tables against the MPFR
 * ground truth: the double-delta rows of `perturbation-f64` (loose radii, flagged pixels again with the strict
 * ones) and the float32 algorithm of the GPU pass (`perturbPixel` 'f32', its flagged pixels corrected with
 * double deltas), each on the case's own image so the tables serve its |δc|max.
 */
function setup(c: MultibrotCase) {
  const { view, geometry: g, orbit, params } = caseOrbit(c, 0, c.power);
  const table = buildBla(orbit.main, true, maxOffsetLog2(c.width, c.height, g), c.power);
  const plain = rowsOrbits(orbit);
  const only = Int32Array.from(c.samples.map((s) => s.j * c.width + s.i));
  const job = (bla: PlainBla | null, list = only): RowsJob => ({
    parameterPlane: true,
    power: c.power,
    maxiter: c.maxiter,
    bailout: c.bailout,
    width: c.width,
    height: c.height,
    pixel: g.mant * 2 ** g.exp,
    cos: g.cos,
    sin: g.sin,
    main: plain.main,
    rebase: plain.rebase,
    blaMain: bla,
    blaRebase: bla,
    keepTrap: false,
    constant: directConstant('parameter', c.center),
    only: list,
  });
  return { view, g, orbit, params, table, job, only };
}

/** The iterations a list of counts stands for (a bounded pixel ran to the limit). */
const iterations = (counts: readonly number[], maxiter: number) =>
  counts.reduce((sum, n) => sum + (n < 0 ? maxiter : n), 0);

/**
 * Most loop steps per iteration a view's BLA may leave: a linear skip holds while |δ| < 2^-24·|Z|/(p − 1), so
 * the deeper view, whose deltas start smaller, skips more of its orbit.
 */
const skipShare = (c: MultibrotCase) => (c.scale === '1e-30' ? 0.4 : 0.6);

describe('deep multibrots with BLA against MPFR', () => {
  for (const c of multibrotCases()) {
    it(`${c.id}: double-delta rows, no in/out flips, ≥ 95 % exact, ≥ 99 % within one, skips ≥ 40 % of the iterations (≥ 60 % at 1e-30)`, () => {
      const { table, job, only } = setup(c);
      expect(table.levels).toBeGreaterThan(5);
      const n = only.length;
      const out = new Float32Array(4 * n);
      const loose = perturbRange(job(plainBla(table, 'loose')), 0, n, out);
      // the flagged pixels as the correction pass computes them: strict radii, no direct phase
      const strict = plainBla(table, 'strict');
      const one = new Float32Array(4);
      const counts = c.samples.map((_, k) => {
        if (out[4 * k + 1]! < 2) return out[4 * k]!;
        perturbRange({ ...job(strict, only.subarray(k, k + 1)), direct: false }, 0, 1, one);
        return one[0]!;
      });
      const stats = compareCounts(c.samples, (_, k) => counts[k]!);
      expect(stats.stable).toBeGreaterThan(100);
      expect(stats.flips).toBe(0);
      expect(stats.exact).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1).toBeGreaterThanOrEqual(0.99);
      // one loop step a skip or a single iteration: the skips replace most of the iterations
      // (without a table every loop step is one iteration)
      const plainSteps = perturbRange(job(null), 0, n, new Float32Array(4 * n)).steps;
      expect(loose.steps / plainSteps).toBeLessThan(skipShare(c));
    });

    it(`${c.id}: the float32 GPU algorithm, no in/out flips, ≥ 95 % exact, ≥ 99 % within one, skips ≥ 40 % of the iterations (≥ 60 % at 1e-30)`, () => {
      const { view, g, orbit, params, table } = setup(c);
      const options = { bla: { main: table, rebase: table }, pixel: { mant: g.mant, exp: g.exp } };
      let steps = 0;
      let flagged = 0;
      const counts = c.samples.map((s) => {
        const dc = pixelOffset(view, g, s.i, s.j);
        const r = perturbPixel(orbit, params, dc, 'f32', options);
        steps += r.steps;
        if (!r.unreliable) return r.count;
        flagged++;
        return perturbPixel(orbit, params, dc, 'f64', options).count;
      });
      const stats = compareCounts(c.samples, (_, k) => counts[k]!);
      expect(stats.flips).toBe(0);
      expect(stats.exact).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1).toBeGreaterThanOrEqual(0.99);
      expect(flagged).toBeLessThan(c.samples.length / 2);
      expect(steps / iterations(counts, c.maxiter)).toBeLessThan(skipShare(c));
    });
  }
});
