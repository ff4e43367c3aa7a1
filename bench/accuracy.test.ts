import { describe, expect, it } from 'vitest';
import { compareCounts } from '../tests/support/compareCounts.ts';
import type { ReferenceSample } from '../tests/support/referenceCases.ts';
import { perturbationReference, samplePixels, sharedCases } from './accuracyCases.ts';
import { accurateCriterion, autoCriteria } from './accuracyCompare.ts';
import { accuracySvg } from './accuracyPlot.ts';

const samples: ReferenceSample[] = [
  { i: 0, j: 0, count: 10, stable: true },
  { i: 1, j: 0, count: 20, stable: true },
  { i: 2, j: 0, count: -1, stable: true },
  { i: 3, j: 0, count: 30, stable: true },
  { i: 4, j: 0, count: 99, stable: false },
];

describe('accuracy criteria', () => {
  it("applies the issue's criteria", () => {
    const perfect = compareCounts(samples, (s) => s.count);
    expect(autoCriteria(perfect).pass).toBe(true);
    expect(accurateCriterion(perfect).pass).toBe(true);
    const flipped = compareCounts(samples, (s) => (s.count < 0 ? 5 : s.count));
    expect(autoCriteria(flipped).pass).toBe(false);
    expect(accurateCriterion(flipped).text).toBe('75.0 % exact (≥ 99.5 %)');
  });
});

describe('own reference samples', () => {
  it('are deterministic pixels inside the image, one per grid cell', () => {
    const a = samplePixels(640, 360, 100);
    expect(a).toEqual(samplePixels(640, 360, 100));
    expect(new Set(a.map(([i, j]) => `${i},${j}`)).size).toBe(100);
    for (const [i, j] of a) {
      expect(i).toBeGreaterThanOrEqual(0);
      expect(i).toBeLessThan(640);
      expect(j).toBeGreaterThanOrEqual(0);
      expect(j).toBeLessThan(360);
    }
  });

  it('match the MPFR counts where they call a sample stable (pub-m41-1e-50)', () => {
    const c = sharedCases().find((x) => x.id === 'pub-m41-1e-50')!;
    const subset = c.samples.slice(0, 40);
    const mine = perturbationReference(
      c,
      subset.map((s) => [s.i, s.j]),
    );
    const stable = mine.filter((m) => m.stable);
    expect(stable.length).toBeGreaterThan(30);
    for (const m of stable) expect(m.count).toBe(subset.find((s) => s.i === m.i && s.j === m.j)!.count);
  });
});

describe('accuracySvg', () => {
  it('draws one marker per point and a legend entry per mode and case', () => {
    const svg = accuracySvg([
      { case: 'a', mode: 'f32', ms: 12, mismatch: 0.4, cpu: false },
      { case: 'a', mode: 'perturbation', ms: 900, mismatch: 0, cpu: false },
      { case: 'b', mode: 'f64', ms: 3, mismatch: 0.01, cpu: true },
    ]);
    expect(svg.startsWith('<svg')).toBe(true);
    expect(svg).toContain('f32 (GPU)');
    expect(svg).toContain('f64 (CPU, Node)');
    // 3 points + 3 mode legend markers (circles) + 2 case legend markers
    const markers = svg.match(/<(circle|rect x|polygon)/g) ?? [];
    expect(markers.length).toBe(3 + 3 + 2);
    expect(svg).not.toContain('NaN');
  });
});
