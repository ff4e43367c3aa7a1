import { describe, expect, it } from 'vitest';
import { compareCounts } from '../../support/compareCounts.ts';
import {
  iterationsOf,
  multibrotCases,
  multibrotFloat32,
  multibrotRows,
  multibrotSetup,
  type MultibrotCase,
} from '../../support/multibrotCases.ts';

/**
 * Deep multibrot views (z^p + c, p = 3 and 4, at 1e-20 and 1e-30) with their BLA tables against the MPFR
 * ground truth: the double-delta rows of `perturbation-f64` (loose radii, flagged pixels again with the strict
 * ones) and the float32 algorithm of the GPU pass (its flagged pixels corrected with double deltas), each on
 * the case's own image so the tables serve its |δc|max.
 */

/**
 * Most loop steps per iteration a view's BLA may leave: a linear skip holds while |δ| < 2^-24·|Z|/(p − 1), so
 * the deeper view, whose deltas start smaller, skips more of its orbit.
 */
const skipShare = (c: MultibrotCase) => (c.scale === '1e-30' ? 0.4 : 0.6);

describe('deep multibrots with BLA against MPFR', () => {
  for (const c of multibrotCases()) {
    it(`${c.id}: double-delta rows, no in/out flips, ≥ 95 % exact, ≥ 99 % within one, skips ≥ 40 % of the iterations (≥ 60 % at 1e-30)`, () => {
      const s = multibrotSetup(c);
      expect(s.table.levels).toBeGreaterThan(5);
      const rows = multibrotRows(s);
      const stats = compareCounts(c.samples, (_, k) => rows.counts[k]!);
      expect(stats.stable).toBeGreaterThan(100);
      expect(stats.flips).toBe(0);
      expect(stats.exact).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1).toBeGreaterThanOrEqual(0.99);
      // without a table every loop step is one iteration
      const plain = multibrotRows(s, false);
      expect(plain.steps).toBe(iterationsOf(plain.counts, c.maxiter));
      expect(rows.steps / plain.steps).toBeLessThan(skipShare(c));
    });

    it(`${c.id}: the float32 GPU algorithm, no in/out flips, ≥ 95 % exact, ≥ 99 % within one, skips ≥ 40 % of the iterations (≥ 60 % at 1e-30)`, () => {
      const s = multibrotSetup(c);
      const gpu = multibrotFloat32(s, c);
      const stats = compareCounts(c.samples, (_, k) => gpu.counts[k]!);
      expect(stats.flips).toBe(0);
      expect(stats.exact).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1).toBeGreaterThanOrEqual(0.99);
      expect(gpu.flagged).toBeLessThan(c.samples.length / 2);
      expect(gpu.steps / iterationsOf(gpu.counts, c.maxiter)).toBeLessThan(skipShare(c));
    });
  }
});
