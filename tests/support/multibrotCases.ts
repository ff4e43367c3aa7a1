import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import type { CaseView, ReferenceSample } from './referenceCases.ts';

/**
 * Ground truth of deep multibrot views (`tests/fixtures/multibrot-reference.json`, made by
 * `scripts/multibrot-reference.ts` in MPFR): z ← z^power + c at 1e-20 and 1e-30 for powers 3 and 4, in the
 * shared reference's format with the power added.
 */
export interface MultibrotCase extends CaseView {
  readonly id: string;
  readonly fractal: 'mandelbrot';
  readonly power: number;
  readonly samples: readonly ReferenceSample[];
}

const PATH = resolve(import.meta.dirname, '../fixtures/multibrot-reference.json');
let cached: MultibrotCase[] | undefined;

export function multibrotCases(): MultibrotCase[] {
  cached ??= JSON.parse(readFileSync(PATH, 'utf8')) as MultibrotCase[];
  return cached;
}

export function multibrotCase(id: string): MultibrotCase {
  const found = multibrotCases().find((c) => c.id === id);
  if (!found) throw new Error(`multibrot case ${id} not in ${PATH}`);
  return found;
}
