import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

/** One view of `shared/reference/escape-reference.json` with its exact (MPFR) escape counts. */
export interface ReferenceCase {
  readonly id: string;
  readonly fractal: 'mandelbrot' | 'julia';
  readonly c?: readonly [string, string];
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation?: number;
  readonly width: number;
  readonly height: number;
  readonly maxiter: number;
  readonly bailout: number;
  readonly samples: readonly { i: number; j: number; count: number; stable: boolean }[];
}

// CI checks shared/ out beside the clone, so the path is relative to the repository.
const here = dirname(fileURLToPath(import.meta.url));
const path = resolve(here, '../../../shared/reference/escape-reference.json');

export function referenceCase(id: string): ReferenceCase {
  const cases = JSON.parse(readFileSync(path, 'utf8')) as ReferenceCase[];
  const found = cases.find((c) => c.id === id);
  if (!found) throw new Error(`reference case ${id} not in ${path}`);
  return found;
}
