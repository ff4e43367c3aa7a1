import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { buildBla } from '../../src/precision/bla/linearBla.ts';
import { plainBla, rowsOrbits, type PlainBla } from '../../src/precision/bla/plain.ts';
import { perturbRange } from '../../src/precision/kernels/doubleRows.ts';
import { perturbPixel } from '../../src/precision/kernels/pixelMirror.ts';
import { directConstant, type RowsJob } from '../../src/precision/kernels/rowsJob.ts';
import { maxOffsetLog2, pixelOffset } from '../../src/precision/pipeline/view.ts';
import { caseOrbit, type CaseView, type ReferenceSample } from './referenceCases.ts';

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

/**
 * A case's orbit and BLA table at its own image size (so the table serves its |δc|max, the build timed), and the
 * double-delta rows job of its sample pixels (`RowsJob.only`) with a given plain table, or a sublist of them.
 */
export function multibrotSetup(c: MultibrotCase) {
  const start = performance.now();
  const { view, geometry: g, orbit, params } = caseOrbit(c, 0, c.power);
  const orbitMs = performance.now() - start;
  const table = buildBla(orbit.main, true, maxOffsetLog2(c.width, c.height, g), c.power);
  const tableMs = performance.now() - start - orbitMs;
  const plain = rowsOrbits(orbit);
  const only = Int32Array.from(c.samples.map((s) => s.j * c.width + s.i));
  const job = (bla: PlainBla | null, list = only): RowsJob => ({
    parameterPlane: true,
    power: c.power,
    maxiter: c.maxiter,
    bailout: c.bailout,
    width: c.width,
    height: c.height,
    pixel: g.mant * 2 ** g.exp,
    cos: g.cos,
    sin: g.sin,
    main: plain.main,
    rebase: plain.rebase,
    blaMain: bla,
    blaRebase: bla,
    keepTrap: false,
    constant: directConstant('parameter', c.center),
    only: list,
  });
  return { view, g, orbit, params, table, orbitMs, tableMs, job, only };
}

/**
 * The counts of the sample pixels through the double-delta rows as `perturbation-f64` computes them: the loose
 * radii (or no table: `bla` false), then each flagged pixel again with the strict radii and no direct phase.
 * With the pass's loop steps (a skip or a single iteration each).
 */
export function multibrotRows(s: ReturnType<typeof multibrotSetup>, bla = true) {
  const n = s.only.length;
  const out = new Float32Array(4 * n);
  const pass = perturbRange(s.job(bla ? plainBla(s.table, 'loose') : null), 0, n, out);
  const strict = bla ? plainBla(s.table, 'strict') : null;
  const one = new Float32Array(4);
  const counts = Array.from({ length: n }, (_, k) => {
    if (out[4 * k + 1]! < 2) return out[4 * k]!;
    perturbRange({ ...s.job(strict, s.only.subarray(k, k + 1)), direct: false }, 0, 1, one);
    return one[0]!;
  });
  return { counts, steps: pass.steps, flagged: pass.flagged };
}

/**
 * The counts of the sample pixels through the float32 algorithm of the GPU pass (`perturbPixel` 'f32', with the
 * case's table or none), each flagged pixel corrected with double deltas; its loop steps and flagged pixels.
 */
export function multibrotFloat32(s: ReturnType<typeof multibrotSetup>, c: MultibrotCase, bla = true) {
  const options = {
    ...(bla ? { bla: { main: s.table, rebase: s.table } } : {}),
    pixel: { mant: s.g.mant, exp: s.g.exp },
  };
  let steps = 0;
  let flagged = 0;
  const counts = c.samples.map((p) => {
    const dc = pixelOffset(s.view, s.g, p.i, p.j);
    const r = perturbPixel(s.orbit, s.params, dc, 'f32', options);
    steps += r.steps;
    if (!r.unreliable) return r.count;
    flagged++;
    return perturbPixel(s.orbit, s.params, dc, 'f64', options).count;
  });
  return { counts, steps, flagged };
}

/** The iterations a list of counts stands for (a bounded pixel ran to the limit). */
export function iterationsOf(counts: readonly number[], maxiter: number): number {
  return counts.reduce((sum, n) => sum + (n < 0 ? maxiter : n), 0);
}
