import { describe, expect, it } from 'vitest';
import { compareCounts } from './compareCounts.ts';
import type { ReferenceSample } from './referenceCases.ts';

const samples: ReferenceSample[] = [
  { i: 0, j: 0, count: 10, stable: true },
  { i: 1, j: 0, count: 20, stable: true },
  { i: 2, j: 0, count: -1, stable: true },
  { i: 3, j: 0, count: 30, stable: true },
  { i: 4, j: 0, count: 99, stable: false },
];

describe('compareCounts', () => {
  it('scores stable samples only: mismatch, within one, flips, mean |Δ| over both-escaped', () => {
    // exact, off by one, flip (bounded called escaped), off by 5; the unstable one is never asked for
    const got = [10, 21, 40, 35, 0];
    const asked: number[] = [];
    const e = compareCounts(samples, (_s, k) => {
      asked.push(k);
      return got[k]!;
    });
    expect(asked).toEqual([0, 1, 2, 3]);
    expect(e.stable).toBe(4);
    expect(e.mismatch).toBe(3 / 4);
    expect(e.within1).toBe(2 / 4);
    expect(e.flips).toBe(1);
    expect(e.escapedBoth).toBe(3);
    expect(e.meanAbs).toBe((0 + 1 + 5) / 3);
  });
});
