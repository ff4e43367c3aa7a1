import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

/**
 * The ground-truth views of `shared/reference/escape-reference.json` (MPFR escape counts), read once for the
 * unit tests, the browser tests and the accuracy benchmark. CI lays shared/ beside the clone.
 */
export interface ReferenceSample {
  i: number;
  j: number;
  count: number;
  stable: boolean;
}

export interface ReferenceCase {
  id: string;
  fractal: 'mandelbrot' | 'julia';
  c?: [string, string];
  center: [string, string];
  scale: string;
  rotation?: number;
  width: number;
  height: number;
  maxiter: number;
  bailout: number;
  samples: ReferenceSample[];
}

const PATH = resolve(import.meta.dirname, '../../shared/reference/escape-reference.json');
let cached: ReferenceCase[] | undefined;

export function referenceCases(): ReferenceCase[] {
  cached ??= JSON.parse(readFileSync(PATH, 'utf8')) as ReferenceCase[];
  return cached;
}

export function referenceCase(id: string): ReferenceCase {
  const found = referenceCases().find((c) => c.id === id);
  if (!found) throw new Error(`reference case ${id} not in ${PATH}`);
  return found;
}
