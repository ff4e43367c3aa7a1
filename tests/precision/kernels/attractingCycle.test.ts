import { describe, expect, it } from 'vitest';
import { attractingPeriod, provesInterior } from '../../../src/precision/kernels/attractingCycle.ts';
import { pixelToPoint } from '../../../src/core/pixelContract.ts';
import { SEAHORSE } from '../../support/referenceCases.ts';

/** z_n of c's critical orbit, or undefined where it escapes first. */
function orbitPoint(cx: number, cy: number, n: number): [number, number] | undefined {
  let x = 0;
  let y = 0;
  for (let k = 0; k < n; k++) {
    const t = x * x - y * y + cx;
    y = 2 * x * y + cy;
    x = t;
    if (x * x + y * y > 4) return undefined;
  }
  return [x, y];
}

/** The first n ≤ most with |z_n| > 2 (plain doubles), else −1. */
function escapeCount(cx: number, cy: number, most: number): number {
  let x = 0;
  let y = 0;
  for (let n = 1; n <= most; n++) {
    const t = x * x - y * y + cx;
    y = 2 * x * y + cy;
    x = t;
    if (x * x + y * y > 4) return n;
  }
  return -1;
}

/** The proof from z_n of c, with c given whole (no low part). */
function periodAt(cx: number, cy: number, n: number, most = 1024): number {
  const z = orbitPoint(cx, cy, n);
  return z ? attractingPeriod(z[0], z[1], 0, 0, cx, cy, most, 4).period : 0;
}

describe('the attracting-cycle proof of z² + c', () => {
  it('finds the period of points inside known components', () => {
    expect(periodAt(0, 0, 50)).toBe(1);
    expect(periodAt(-0.2, 0.3, 200)).toBe(1);
    expect(periodAt(-1, 0, 50)).toBe(2);
    // the rabbit's and the airplane's period-3 components, a period-4 bulb on the period-2 one
    expect(periodAt(-0.122561, 0.744862, 200)).toBe(3);
    expect(periodAt(-1.754877, 0, 200)).toBe(3);
    expect(periodAt(-1.3107, 0, 400)).toBe(4);
  });

  it('proves nothing at parabolic points and outside the set', () => {
    // the cusp and the period-2 bulb's root (multiplier 1 and −1): the orbit crawls, never attracted
    expect(periodAt(0.25, 0, 5000)).toBe(0);
    expect(periodAt(-0.75, 0, 5000)).toBe(0);
    // just outside the cusp and the neck, long before they escape
    expect(periodAt(0.2501, 0, 100)).toBe(0);
    expect(periodAt(-0.75, 1e-4, 1000)).toBe(0);
    // Misiurewicz points (on the boundary, preperiodic: repelling cycles)
    expect(periodAt(0, 1, 200)).toBe(0);
    expect(periodAt(-2, 0, 200)).toBe(0);
  });

  it('looks no further than it is told: a period past `most` is not found', () => {
    expect(periodAt(-1.754877, 0, 200, 2)).toBe(0);
    expect(periodAt(-1.754877, 0, 200, 3)).toBe(3);
  });

  // The seahorse valley where a deep zoom passes a period-39 minibrot and its satellites: most of the view is
  // interior, much of it near the boundary, where slow escapers lie beside slowly attracted points.
  for (const scale of [1e-6, 2.154434690031882e-7]) {
    it(`seahorse at ${scale}: every point it proves stays bounded for 300000 iterations, and it proves most of those`, () => {
      const center = [Number(SEAHORSE[0]), Number(SEAHORSE[1])] as const;
      const [columns, rows] = [32, 18];
      let proven = 0;
      let bounded = 0;
      for (let j = 0; j < rows; j++) {
        for (let i = 0; i < columns; i++) {
          const [cx, cy] = pixelToPoint(i, j, columns, rows, center, scale, 0);
          const truth = escapeCount(cx, cy, 300_000);
          if (truth < 0) bounded++;
          // the checks the double-delta kernel takes: at 1024, 4096, 16384 and 65536 iterations
          const found = [1024, 4096, 16_384, 65_536].some(
            (n) => periodAt(cx, cy, n, Math.min(1024, n / 8)) > 0,
          );
          if (found) {
            proven++;
            expect(truth, `point (${i}, ${j})`).toBe(-1);
          }
        }
      }
      expect(bounded).toBeGreaterThan(columns * rows * 0.4);
      expect(proven).toBeGreaterThan(0.95 * bounded);
    });
  }

  it('speaks for a view only where doubles hold c within the share of a pixel', () => {
    // four roundings of 2^-53·max(|c|, 1) against 2^-6 of a pixel: pixels down to about 2.8e-14
    expect(provesInterior(1e-9, 0.76, 2 ** -6)).toBe(true);
    expect(provesInterior(3e-14, 0.76, 2 ** -6)).toBe(true);
    expect(provesInterior(2.5e-14, 0.76, 2 ** -6)).toBe(false);
    expect(provesInterior(1e-20, 0.76, 2 ** -6)).toBe(false);
    // a larger c rounds coarser
    expect(provesInterior(3e-14, 1.9, 2 ** -6)).toBe(false);
  });
});
