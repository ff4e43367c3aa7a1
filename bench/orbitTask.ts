import type { GMPFunctions } from 'gmp-wasm';
import {
  referenceOrbit,
  type OrbitArrays,
  type OrbitRequest,
  type ReferenceOrbit,
} from '../src/precision/orbit/referenceOrbit.ts';
import { gmpReferenceOrbit } from './orbitGmp.ts';
import type { LoadedGmp } from '../tests/support/gmp.ts';

/** One timed reference orbit of `bench/orbit.ts`, run the same way in Node and in a browser Worker. */
export type Engine = 'bigint' | 'mpz' | 'mpfr';

export interface OrbitTask {
  readonly engine: Engine;
  readonly request: OrbitRequest;
}

export interface TaskResult {
  /** wall-clock milliseconds */
  readonly ms: number;
  readonly length: number;
}

/** What the browser page asks its Worker (`orbitPage.ts` → `orbitBrowserWorker.ts`). */
export type BenchMessage = { kind: 'load' } | { kind: 'task'; task: OrbitTask };

/** The Worker's answer to `load`: gmp-wasm's load timings, without the binding (which cannot be posted). */
export type LoadResult = Omit<LoadedGmp, 'binding'>;

export function computeOrbit(
  gmp: GMPFunctions | undefined,
  engine: Engine,
  request: OrbitRequest,
): ReferenceOrbit {
  if (engine === 'bigint') return referenceOrbit(request);
  if (!gmp) throw new Error(`engine ${engine} needs gmp-wasm loaded`);
  return gmpReferenceOrbit(gmp, request, engine);
}

export function runTask(gmp: GMPFunctions | undefined, task: OrbitTask): TaskResult {
  const start = performance.now();
  const orbit = computeOrbit(gmp, task.engine, task.request);
  return { ms: performance.now() - start, length: orbit.main.length };
}

/** How closely orbit b follows orbit a, point by point. */
export interface Agreement {
  /** largest |ΔZ| / |Z| over the orbit */
  readonly maxRel: number;
  /** first point where |ΔZ| / |Z| > 2^-50, or -1 */
  readonly partsAt: number;
  readonly lengths: readonly [number, number];
}

export function agreement(a: OrbitArrays, b: OrbitArrays): Agreement {
  let maxRel = 0;
  let partsAt = -1;
  const n = Math.min(a.length, b.length);
  for (let k = 0; k < n; k++) {
    const ea = a.e[k]!;
    const s = 2 ** (b.e[k]! - ea);
    const mag = Math.max(Math.abs(a.mx[k]!), Math.abs(a.my[k]!));
    const diff = Math.max(Math.abs(a.mx[k]! - b.mx[k]! * s), Math.abs(a.my[k]! - b.my[k]! * s));
    const rel = mag === 0 ? (diff === 0 ? 0 : Infinity) : diff / mag;
    if (rel > 2 ** -50 && partsAt < 0) partsAt = k;
    if (partsAt < 0) maxRel = Math.max(maxRel, rel);
  }
  return { maxRel, partsAt, lengths: [a.length, b.length] };
}
