import { describe, expect, it } from 'vitest';
import { deepProbe } from '../../src/scene/deepLimit.ts';
import { limitView } from '../../src/scene/limitProbe.ts';
import type { PointEnd } from '../../src/scene/iterationLimit.ts';
import { perturbPixel } from '../../src/precision/kernels/pixelMirror.ts';
import { pixelOffset } from '../../src/precision/pipeline/view.ts';
import { caseOrbit, SEAHORSE, seahorseKeyframe, type CaseView } from '../support/referenceCases.ts';

describe('the perturbation probe of a deep view', () => {
  // the grid the probe takes for a 320×180 frame: 8 rows, 14 columns
  const grid = { rows: 8, columns: 14 };
  for (const [scale, limit] of [
    ['1e-16', 20_000],
    ['1e-30', 50_000],
  ] as const) {
    it(`at ${scale}: its points end as the per-pixel mirror iterates them`, () => {
      const view = limitView(seahorseKeyframe(scale, limit), { width: 320, height: 180 })!;
      const probe = deepProbe(view, grid)!;
      const indices = Array.from({ length: grid.rows * grid.columns }, (_, k) => k);
      const ends = probe(limit, indices);
      const c: CaseView = {
        fractal: 'mandelbrot',
        center: SEAHORSE,
        scale,
        width: grid.columns,
        height: grid.rows,
        maxiter: limit,
        bailout: 2,
      };
      const { view: deep, geometry, orbit, params } = caseOrbit(c);
      let equal = 0;
      let escaped = 0;
      let highest = [0, 0];
      for (const k of indices) {
        const dc = pixelOffset(deep, geometry, k % grid.columns, Math.floor(k / grid.columns));
        const count = perturbPixel(orbit, params, dc, 'f64', {
          pixel: { mant: geometry.mant, exp: geometry.exp },
        }).count;
        const expected: PointEnd = count >= 0 ? count : 'limit';
        if (ends[k] === expected) equal++;
        if (expected !== 'limit') escaped++;
        if (typeof expected === 'number') highest = [Math.max(highest[0]!, expected), highest[1]!];
        const end = ends[k];
        if (typeof end === 'number') highest = [highest[0]!, Math.max(highest[1]!, end)];
        // a count may differ within its backward error, never by escaping or not
        expect(ends[k] === 'limit', `point ${k}`).toBe(expected === 'limit');
      }
      expect(escaped).toBeGreaterThan(indices.length / 2);
      // the counts are held to the grid's spacing, as a frame's to its pixels: most agree exactly, the highest
      // (which the limit is chosen from) within a few percent
      expect(equal).toBeGreaterThan(0.75 * indices.length);
      expect(Math.abs(highest[1]! - highest[0]!)).toBeLessThan(0.03 * highest[0]!);
    });
  }
});
