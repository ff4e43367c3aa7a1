import { mkdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

/**
 * Counts of the fault suite, by door: each property writes `test-results/faults/<name>.json` and prints one
 * line, and `scripts/test-summary.mjs` adds them up after `npm test`.
 */
export interface FaultCounts {
  /** which door or fault: "share link", "file", "command line", … */
  readonly door: string;
  /** what was tried there, e.g. "damaged bytes" */
  readonly cases: string;
  readonly tried: number;
  readonly passed: number;
  readonly seed: number;
}

const DIR = resolve(import.meta.dirname, '../../test-results/faults');

export function recordFaultCounts(name: string, counts: FaultCounts): void {
  mkdirSync(DIR, { recursive: true });
  writeFileSync(join(DIR, `${name}.json`), `${JSON.stringify(counts)}\n`);
  console.log(
    `faults: ${counts.door} (${counts.cases}): ${counts.passed}/${counts.tried} passed, seed ${counts.seed}`,
  );
}

/** A counter around a property's predicate: `tried` counts every run, `passed` those that did not throw. */
export function counted<A extends unknown[]>(
  check: (...args: A) => void,
): { run: (...args: A) => void; tried: () => number; passed: () => number } {
  let tried = 0;
  let passed = 0;
  return {
    run: (...args) => {
      tried++;
      check(...args);
      passed++;
    },
    tried: () => tried,
    passed: () => passed,
  };
}
