/**
 * `npx tsx scripts/formula-reference.ts`: ground truth for the formula fractal, written to
 * `tests/fixtures/formula-reference.json` in the format of `shared/reference/escape-reference.json`.
 *
 * Each map is written out by hand in MPFR (gmp-wasm, `tests/support/gmp.ts`), independent of the formula parser and code
 * generator it checks: Burning Ship z ← (|Re z| + i|Im z|)² + c, Tricorn z ← conj(z)² + c, a hybrid of
 * two Mandelbrot steps then one Burning Ship step, and Mandelbrot z ← z² + c for the benchmark's comparison.
 * Points follow the pixel contract of the shared reference (imaginary axis not flipped) and are computed in MPFR from the decimal center and scale, with 96 bits beyond
 * the pixel size. On the real axis all three maps are x ← x² + c, so the real Misiurewicz point
 * −1.78223325096963615458… is on each boundary: the deep views sit just off the axis beside it. A sample is stable when its count does not change after moving the point by 1/1000 of a
 * pixel along either axis.
 */
import { resolve } from 'node:path';
import { loadGmp, mpfrCounter, viewPrecision, type MpfrView } from '../tests/support/gmp.ts';
import { seededRandom } from '../tests/support/random.ts';
import { writeJsonFixture } from '../tests/support/jsonFixture.ts';

interface View extends MpfrView {
  readonly id: string;
  /** the formula a document writes for the map */
  readonly formula: string;
}

const SHIP = '(abs(re(z)) + i*abs(im(z)))^2 + c';
const TRICORN = 'conj(z)^2 + c';
const HYBRID = `z^2 + c; z^2 + c; ${SHIP}`;

const VIEWS: readonly View[] = [
  {
    id: 'ship-full',
    map: 'burningShip',
    formula: SHIP,
    center: ['-0.45', '-0.5'],
    scale: '2.8',
    width: 640,
    height: 360,
    maxiter: 500,
    bailout: 2,
  },
  {
    id: 'ship-1e-12',
    map: 'burningShip',
    formula: SHIP,
    center: ['-1.7822332509696361545836107587284640843514587241', '0.0000000000003'],
    scale: '1e-12',
    width: 640,
    height: 360,
    maxiter: 5000,
    bailout: 2,
  },
  {
    id: 'tricorn-full',
    map: 'tricorn',
    formula: TRICORN,
    center: ['-0.3', '0'],
    scale: '3',
    width: 640,
    height: 360,
    maxiter: 500,
    bailout: 2,
  },
  {
    id: 'tricorn-1e-4',
    map: 'tricorn',
    formula: TRICORN,
    center: ['-1.1172241932923392', '-0.0867720392355198'],
    scale: '1e-4',
    width: 640,
    height: 360,
    maxiter: 2000,
    bailout: 2,
  },
  {
    id: 'ship-1e-40',
    map: 'burningShip',
    formula: SHIP,
    center: [
      '-1.7822332509696361545836107587284640843514587241',
      '0.0000000000000000000000000000000000000000003',
    ],
    scale: '1e-40',
    width: 640,
    height: 360,
    maxiter: 5000,
    bailout: 2,
  },
  {
    id: 'tricorn-1e-12',
    map: 'tricorn',
    formula: TRICORN,
    center: ['-1.7822332509696361545836107587284640843514587241', '0.0000000000003'],
    scale: '1e-12',
    width: 640,
    height: 360,
    maxiter: 5000,
    bailout: 2,
  },
  {
    id: 'hybrid-1e-20',
    map: 'mandelbrotBurningShip',
    formula: HYBRID,
    center: ['-1.7822332509696361545836107587284640843514587241', '0.000000000000000000003'],
    scale: '1e-20',
    width: 640,
    height: 360,
    maxiter: 5000,
    bailout: 2,
  },
  // the benchmark's pair (`bench/formula.ts`): Burning Ship and Mandelbrot at one depth and iteration cap
  {
    id: 'bench-ship-1e-30',
    map: 'burningShip',
    formula: SHIP,
    center: ['-1.7822332509696361545836107587284640843514587241', '0.0000000000000000000000000000003'],
    scale: '1e-30',
    width: 640,
    height: 360,
    maxiter: 20000,
    bailout: 2,
  },
  {
    id: 'bench-mandelbrot-1e-30',
    map: 'mandelbrot',
    formula: 'z^2 + c',
    center: ['-1.7822332509696361545836107587284640843514587241', '0.0000000000000000000000000000003'],
    scale: '1e-30',
    width: 640,
    height: 360,
    maxiter: 20000,
    bailout: 2,
  },
  {
    id: 'hybrid-full',
    map: 'mandelbrotBurningShip',
    formula: HYBRID,
    center: ['-0.5', '-0.2'],
    scale: '3',
    width: 640,
    height: 360,
    maxiter: 500,
    bailout: 2,
  },
  // the Misiurewicz point to 340 digits (Newton on f⁶(0) + f⁹(0) = 0: its orbit lands on a 3-cycle)
  {
    id: 'ship-1e-300',
    map: 'burningShip',
    formula: SHIP,
    center: [
      '-1.782233250969636154583610758728464084351458724109125479005876212917761358844270284020413112344940114107970831722129746661963956673325644398165593224775185543069928314622024909161455153782081934503080305759750339096432424910575346419907785231276924385389160653505478284332091979287851132528576188095913433682847750364589626047149026926981677',
      '0.0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000003',
    ],
    scale: '1e-300',
    width: 640,
    height: 360,
    maxiter: 5000,
    bailout: 2,
  },
];

const SAMPLES = 200;

async function main(): Promise<void> {
  const g = await loadGmp();
  const out = [];
  for (const [k, view] of VIEWS.entries()) {
    const start = performance.now();
    const prec = viewPrecision(view, 96 + 16);
    const { at, clear } = mpfrCounter(g, view, prec);
    const next = seededRandom(1000 + k);
    const samples = [];
    for (let s = 0; s < SAMPLES; s++) {
      const i = Math.floor(next() * view.width);
      const j = Math.floor(next() * view.height);
      const count = at(i, j, 0, 0);
      const stable = at(i, j, 1, 0) === count && at(i, j, 0, 1) === count;
      samples.push({ i, j, count, stable });
    }
    clear();
    out.push({
      id: view.id,
      fractal: 'formula',
      formula: view.formula,
      center: view.center,
      scale: view.scale,
      width: view.width,
      height: view.height,
      maxiter: view.maxiter,
      bailout: view.bailout,
      samples,
    });
    console.log(`${view.id}: ${prec} bits, ${((performance.now() - start) / 1000).toFixed(1)} s`);
  }
  const file = resolve(import.meta.dirname, '../tests/fixtures/formula-reference.json');
  await writeJsonFixture(file, out);
  console.log(`wrote ${file}`);
}

await main();
