import type { ErrorStats } from '../tests/support/compareCounts.ts';

/** The criteria for `auto` on a reference case. */
export function autoCriteria(e: ErrorStats): { pass: boolean; text: string } {
  const pass = e.flips === 0 && e.exact >= 0.95 && e.within1 >= 0.99;
  return {
    pass,
    text: `${e.flips} flips (0), ${pct(e.exact)} exact (≥ 95 %), ${pct(e.within1)} within one (≥ 99 %)`,
  };
}

/** A forced accurate mode: ≥ 99.5 % of stable samples exact. */
export function accurateCriterion(e: ErrorStats): { pass: boolean; text: string } {
  return { pass: e.exact >= 0.995, text: `${pct(e.exact)} exact (≥ 99.5 %)` };
}

export function pct(x: number): string {
  return `${(100 * x).toFixed(1)} %`;
}
