import type { ReferenceSample } from './referenceCases.ts';

/** How a render's counts compare with a reference on its stable samples (unstable ones are not asked for). */
export interface ErrorStats {
  readonly stable: number;
  /** share of stable samples whose count differs at all */
  readonly mismatch: number;
  /** 1 − mismatch: the share exact */
  readonly exact: number;
  /** share within ±1 count, in/out agreeing */
  readonly within1: number;
  /** samples one side calls bounded (−1) and the other escaped */
  readonly flips: number;
  /** samples both sides call escaped */
  readonly escapedBoth: number;
  /** mean |Δcount| over those (0 when there are none) */
  readonly meanAbs: number;
}

export function compareCounts(
  samples: readonly ReferenceSample[],
  countOf: (sample: ReferenceSample, index: number) => number,
): ErrorStats {
  let stable = 0;
  let mismatch = 0;
  let within1 = 0;
  let flips = 0;
  let absSum = 0;
  let escapedBoth = 0;
  samples.forEach((s, k) => {
    if (!s.stable) return;
    const count = countOf(s, k);
    stable++;
    if (count !== s.count) mismatch++;
    if (count < 0 !== s.count < 0) {
      flips++;
      return;
    }
    if (Math.abs(count - s.count) <= 1) within1++;
    if (count >= 0) {
      absSum += Math.abs(count - s.count);
      escapedBoth++;
    }
  });
  const rate = stable ? mismatch / stable : 0;
  return {
    stable,
    mismatch: rate,
    exact: 1 - rate,
    within1: stable ? within1 / stable : 0,
    flips,
    escapedBoth,
    meanAbs: escapedBoth ? absSum / escapedBoth : 0,
  };
}
