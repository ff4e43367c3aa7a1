import { describe, expect, it } from 'vitest';
import { loadGmp, mpfrCounter, viewPrecision } from './gmp.ts';
import { referenceCase } from './referenceCases.ts';

/**
 * The MPFR counter behind the fixtures' ground truth reproduces the shared reference (computed
 * independently, at the same pixel contract) on every sample of two of its Mandelbrot views.
 */
describe('MPFR escape counts', () => {
  for (const id of ['pub-full', 'pub-seahorse-1e-5']) {
    it(`equal the shared reference's at every sample of ${id}`, async () => {
      const c = referenceCase(id);
      const g = await loadGmp();
      const view = { ...c, map: 'mandelbrot' as const };
      const counter = mpfrCounter(g, view, viewPrecision(view, 96));
      try {
        const counts = c.samples.map((s) => counter.at(s.i, s.j, 0, 0));
        expect(counts).toEqual(c.samples.map((s) => s.count));
        expect(new Set(counts).size).toBeGreaterThan(10);
      } finally {
        counter.clear();
      }
    });
  }
});
