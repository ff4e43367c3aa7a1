import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pixelOffset } from '../src/precision/pipeline/view.ts';
import { perturbPixel } from '../src/precision/kernels/pixelMirror.ts';
import {
  caseOrbit,
  referenceCases,
  SEAHORSE,
  type ReferenceCase,
  type ReferenceSample,
} from '../tests/support/referenceCases.ts';

/**
 * The views of the accuracy benchmark: every case of `shared/reference/escape-reference.json` with its MPFR
 * samples, plus the two target views, whose samples we compute ourselves with the accurate CPU mode
 * (perturbation with double deltas) and cache in `bench/accuracy-reference.json`.
 */
export interface Target {
  /** render time budget, reference orbit included */
  readonly maxMs: number;
  /** largest share of stable samples off by more than one count (flips included) */
  readonly maxOffByMoreThanOne?: number;
  /** the comparison the issue makes */
  readonly note: string;
}

export interface BenchCase extends ReferenceCase {
  /** where the samples' counts come from */
  readonly source: 'mpfr' | 'perturbation-f64';
  readonly target?: Target;
}

const CACHE = resolve(import.meta.dirname, 'accuracy-reference.json');

type View = Omit<ReferenceCase, 'samples'>;

const OWN: readonly (View & { target: Target })[] = [
  {
    id: 'target-seahorse-1e-12',
    fractal: 'mandelbrot',
    center: [...SEAHORSE],
    scale: '1e-12',
    width: 640,
    height: 360,
    maxiter: 5000,
    bailout: 2,
    target: { maxMs: 1000, note: 'fractalshades 1.2.1 (2 threads): 1.0–1.4 s warm' },
  },
  {
    id: 'target-seahorse-1e-30',
    fractal: 'mandelbrot',
    center: [...SEAHORSE],
    scale: '1e-30',
    width: 640,
    height: 360,
    maxiter: 200_000,
    bailout: 2,
    target: {
      maxMs: 3000,
      maxOffByMoreThanOne: 0.01,
      note: 'fractalshades: 2.7 s with BLA (12–17 % of counts wrong), 22 s without',
    },
  },
];

/** Samples a target view gets (the shared cases have 200). */
export const OWN_SAMPLES = 100;

/** Bump when the way own references are computed changes, so stale caches are rebuilt. */
const REFERENCE_VERSION = 2;

/** Deterministic sample pixels: one per cell of a 10 × 10 grid, jittered by a seeded generator. */
export function samplePixels(width: number, height: number, n: number, seed = 1): [number, number][] {
  let state = seed >>> 0;
  const next = (): number => {
    // mulberry32
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const side = Math.ceil(Math.sqrt(n));
  const out: [number, number][] = [];
  for (let k = 0; k < n; k++) {
    const gx = k % side;
    const gy = Math.floor(k / side);
    const i = Math.min(width - 1, Math.floor(((gx + next()) / side) * width));
    const j = Math.min(height - 1, Math.floor(((gy + next()) / side) * height));
    out.push([i, j]);
  }
  return out;
}

/**
 * Counts at `pixels` by perturbation with double deltas from a reference orbit 32 bits finer than the
 * renderer's. A sample is stable when the count is unchanged 1/1000 pixel away along both axes, as in the
 * shared reference; the renderer's own reliability flags play no part, since they are what is being measured.
 */
export function perturbationReference(c: View, pixels: readonly [number, number][]): ReferenceSample[] {
  const { view, geometry: g, orbit, params } = caseOrbit(c, 32);
  return pixels.map(([i, j]) => {
    const here = perturbPixel(orbit, params, pixelOffset(view, g, i, j), 'f64');
    // +1/1000 pixel in u (i grows) and in v (j shrinks)
    const moved = perturbPixel(orbit, params, pixelOffset(view, g, i + 1e-3, j - 1e-3), 'f64');
    const stable = here.count === moved.count;
    return { i, j, count: here.count, stable };
  });
}

interface CacheEntry {
  readonly key: string;
  readonly samples: ReferenceSample[];
}

function cacheKey(c: View): string {
  return JSON.stringify({ v: REFERENCE_VERSION, n: OWN_SAMPLES, ...c });
}

function readCache(): CacheEntry[] {
  if (!existsSync(CACHE)) return [];
  try {
    const parsed: unknown = JSON.parse(readFileSync(CACHE, 'utf8'));
    return Array.isArray(parsed) ? (parsed as CacheEntry[]) : [];
  } catch {
    // a damaged cache is rebuilt, not fatal
    return [];
  }
}

/** The target views with their samples: from the cache when its key matches, else computed and cached. */
export function ownCases(log: (line: string) => void = () => undefined): BenchCase[] {
  const cache = readCache();
  let changed = false;
  const out = OWN.map((c): BenchCase => {
    const { target, ...view } = c;
    const key = cacheKey(view);
    let samples = cache.find((e) => e.key === key)?.samples;
    if (!samples) {
      const start = performance.now();
      samples = perturbationReference(view, samplePixels(c.width, c.height, OWN_SAMPLES));
      log(`reference ${c.id}: ${OWN_SAMPLES} samples in ${(performance.now() - start).toFixed(0)} ms`);
      cache.push({ key, samples });
      changed = true;
    }
    return { ...view, samples, source: 'perturbation-f64', target };
  });
  if (changed) {
    const keys = new Set(OWN.map(({ target: _t, ...view }) => cacheKey(view)));
    // indented as prettier prints JSON, so `npm run lint` passes on the committed cache
    writeFileSync(
      CACHE,
      JSON.stringify(
        cache.filter((e) => keys.has(e.key)),
        null,
        2,
      ) + '\n',
    );
  }
  return out;
}

/** The shared views in file order, with their MPFR samples. */
export function sharedCases(): BenchCase[] {
  return referenceCases().map((c) => ({ ...c, source: 'mpfr' as const }));
}

/**
 * How far our reference builder agrees with MPFR on a shared case: of the samples it calls stable, how many
 * have the MPFR count. Printed with the results so the own targets' ground truth is itself checked.
 */
export function crossCheck(c: BenchCase): { stable: number; agree: number } {
  const mine = perturbationReference(
    c,
    c.samples.map((s) => [s.i, s.j]),
  );
  let stable = 0;
  let agree = 0;
  mine.forEach((m, k) => {
    if (!m.stable) return;
    stable++;
    if (m.count === c.samples[k]!.count) agree++;
  });
  return { stable, agree };
}
