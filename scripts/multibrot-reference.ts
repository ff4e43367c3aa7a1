/**
 * `npx tsx scripts/multibrot-reference.ts`: ground truth for deep multibrot views (z ← z^p + c, p = 3 and 4),
 * written to `tests/fixtures/multibrot-reference.json` in the format of `shared/reference/escape-reference.json`
 * with the view's `power` added.
 *
 * Each view is iterated directly in MPFR (`tests/support/gmp.ts`) at the pixel contract of the shared reference,
 * with 96 + 16 bits beyond the pixel size. The centers lie on the boundary, where an orbit takes a few thousand
 * iterations to escape at 1e-30: each was found by zooming tenfold at a time onto the pixel of a coarse grid with
 * the largest count below a cap that grows with the depth. A sample is stable when its count does not change after
 * moving the point by 1/1000 of a pixel along either axis.
 */
import { resolve } from 'node:path';
import { loadGmp, mpfrCounter, viewPrecision, type MpfrView } from '../tests/support/gmp.ts';
import { seededRandom } from '../tests/support/random.ts';
import { writeJsonFixture } from '../tests/support/jsonFixture.ts';

interface View extends MpfrView {
  readonly id: string;
  readonly power: number;
}

const CUBIC: readonly [string, string] = [
  '-0.0844017191376458093574982736098054139',
  '0.7668387163279259700494588282814942861',
];
const QUARTIC: readonly [string, string] = [
  '-0.0075642443168453217710708276278694583',
  '0.8336755004592775098427869500850378528',
];

const view = (power: number, center: readonly [string, string], scale: string, maxiter: number): View => ({
  id: `multibrot${power}-${scale}`,
  map: 'mandelbrot',
  power,
  center,
  scale,
  width: 640,
  height: 360,
  maxiter,
  bailout: 2,
});

const VIEWS: readonly View[] = [
  view(3, CUBIC, '1e-20', 5000),
  view(3, CUBIC, '1e-30', 8000),
  view(4, QUARTIC, '1e-20', 5000),
  view(4, QUARTIC, '1e-30', 8000),
];

const SAMPLES = 200;

async function main(): Promise<void> {
  const g = await loadGmp();
  const out = [];
  for (const [k, v] of VIEWS.entries()) {
    const start = performance.now();
    const prec = viewPrecision(v, 96 + 16);
    const { at, clear } = mpfrCounter(g, v, prec);
    const next = seededRandom(3000 + k);
    const samples = [];
    for (let s = 0; s < SAMPLES; s++) {
      const i = Math.floor(next() * v.width);
      const j = Math.floor(next() * v.height);
      const count = at(i, j, 0, 0);
      const stable = at(i, j, 1, 0) === count && at(i, j, 0, 1) === count;
      samples.push({ i, j, count, stable });
    }
    clear();
    out.push({
      id: v.id,
      fractal: 'mandelbrot',
      power: v.power,
      center: v.center,
      scale: v.scale,
      width: v.width,
      height: v.height,
      maxiter: v.maxiter,
      bailout: v.bailout,
      samples,
    });
    console.log(`${v.id}: ${prec} bits, ${((performance.now() - start) / 1000).toFixed(1)} s`);
  }
  const file = resolve(import.meta.dirname, '../tests/fixtures/multibrot-reference.json');
  await writeJsonFixture(file, out);
  console.log(`wrote ${file}`);
}

await main();
