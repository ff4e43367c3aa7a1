/**
 * `npx tsx bench/formula.ts`: the formula fractal's deep-zoom error against run time, written to
 * `bench/formula.md`. Burning Ship and Mandelbrot at 1e-30, 640×360, 20,000 iterations, on the 200 MPFR
 * samples of `tests/fixtures/formula-reference.json` (`scripts/formula-reference.ts`), per CPU mode:
 * - double direct: the formula's CPU reference, iterating each point in double precision;
 * - map deltas: perturbation of the map as opcodes with double deltas (`precision/maps`), step by step;
 * - map deltas + BLA: the same with the bilinear approximation of the map (`mapBla.ts`), what `auto` runs for
 *   a formula that is not z^p + c;
 * - built-in deltas (Mandelbrot only): the built-in per-pixel double-delta kernel (`perturbPixel`, f64),
 *   without and with its BLA tables (`viewBla`).
 * Times are CPU time of this process (user + system: the machine's other load counts less than in wall
 * time), the best of three runs after a first one that also gives the error; the frame estimate is the
 * per-sample time times the frame's pixels. For the BLA modes, the share of iterations a skip took, counted in
 * a run of their own (steps wrapped to count them, which the timed runs are not).
 *
 * Then whole frames through the app's deep pipeline (`deepChannels`, what a render runs; Node has no Worker,
 * so one thread): the built-in Mandelbrot (`doubleRows.ts`, its BLA), Mandelbrot and Burning Ship as
 * formulas (`mapFrame.ts`). `--frame WxH` sets their size (default the 640×360), `--no-frame` skips.
 *
 *   npx tsx bench/formula.ts [--frame 160x90] [--no-frame]
 */
import { writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { resolve } from 'node:path';
import { pixelOffsetUnits, pixelToPoint } from '../src/core/pixelContract.ts';
import { formulaForm } from '../src/fractals/escape/formula/formula.ts';
import { offsetOf, perturbPixel } from '../src/precision/kernels/pixelMirror.ts';
import { viewBla } from '../src/precision/bla/linearBla.ts';
import { mapReferences, referenceFor } from '../src/precision/maps/mapBla.ts';
import { lastingMapOrbit } from '../src/precision/maps/mapOrbit.ts';
import { compileDeltaStep, perturbMapPoint, type DeltaStep } from '../src/precision/maps/mapPerturbation.ts';
import { deepChannels, type DeltaPasses } from '../src/precision/pipeline/deepFrame.ts';
import type { DeepPlan } from '../src/precision/pipeline/plan.ts';
import { referenceOrbit } from '../src/precision/orbit/referenceOrbit.ts';
import { pixelGeometry } from '../src/precision/pipeline/view.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { fractalReference } from '../tests/support/fractalReference.ts';
import { formulaCase, type FormulaCase } from '../tests/support/formulaCases.ts';
import { writeSection } from './results.ts';

interface Row {
  readonly view: string;
  readonly mode: string;
  readonly count: (i: number, j: number) => number;
  readonly setupMs: number;
  /** the same count with these steps (to count their calls), for the BLA modes */
  readonly countWith?: (steps: readonly DeltaStep[], i: number, j: number) => number;
}

function rows(c: FormulaCase): Row[] {
  const pixel = Number(c.scale) / c.height;
  const direct: { type: string; [field: string]: unknown } = {
    type: 'formula',
    formula: c.formula,
    iterations: c.maxiter,
    bailout: c.bailout,
  };
  const at = fractalReference(direct);
  const center = [Number(c.center[0]), Number(c.center[1])] as const;
  const out: Row[] = [
    {
      view: c.id,
      mode: 'double direct',
      count: (i, j) => at(...pixelToPoint(i, j, c.width, c.height, center, Number(c.scale), 0)).count,
      setupMs: 0,
    },
  ];
  const steps = formulaForm(c.formula).formula.steps;
  const start = performance.now();
  const bits = pixelGeometry({ ...c, rotation: 0 }).bits;
  const orbit = lastingMapOrbit(
    { steps, center: c.center, maxiter: c.maxiter, bailout: c.bailout, bits },
    (c.width / 2) * pixel,
    (c.height / 2) * pixel,
  );
  const setupMs = performance.now() - start;
  const deltas = steps.map(compileDeltaStep);
  out.push({
    view: c.id,
    mode: 'map deltas (double, CPU)',
    count: (i, j) => {
      const [u, v] = pixelOffsetUnits(i, j, c.width, c.height, 1, 0);
      return perturbMapPoint(deltas, orbit, u * pixel, v * pixel, c.maxiter, c.bailout);
    },
    setupMs,
  });
  const begin = performance.now();
  const refs = mapReferences(
    { steps, center: c.center, maxiter: c.maxiter, bailout: c.bailout, bits },
    (c.width / 2) * pixel,
    (c.height / 2) * pixel,
  );
  const blaMs = performance.now() - begin;
  const withBla = (s: readonly DeltaStep[], i: number, j: number) => {
    const [u, v] = pixelOffsetUnits(i, j, c.width, c.height, 1, 0);
    const ref = referenceFor(refs, center, u * pixel, v * pixel);
    return perturbMapPoint(s, ref.orbit, u * pixel, v * pixel, c.maxiter, c.bailout, undefined, ref.bla);
  };
  out.push({
    view: c.id,
    mode: 'map deltas + BLA (double, CPU)',
    count: (i, j) => withBla(deltas, i, j),
    setupMs: blaMs,
    countWith: withBla,
  });
  if (c.formula === 'z^2 + c') {
    const begin = performance.now();
    const builtIn = referenceOrbit({
      plane: 'parameter',
      power: 2,
      center: c.center,
      maxiter: c.maxiter,
      bailout: 2,
      bits,
    });
    const ms = performance.now() - begin;
    const params = { plane: 'parameter' as const, power: 2, maxiter: c.maxiter, bailout: c.bailout };
    out.push({
      view: c.id,
      mode: 'built-in deltas (double, perturbPixel)',
      count: (i, j) => {
        const [u, v] = pixelOffsetUnits(i, j, c.width, c.height, 1, 0);
        return perturbPixel(builtIn, params, offsetOf(u * pixel, v * pixel, 0), 'f64').count;
      },
      setupMs: ms,
    });
    const blaBegin = performance.now();
    const tables = viewBla(builtIn, true, 2, Math.log2(Math.hypot(c.width / 2, c.height / 2) * pixel)).tables;
    const withBlaMs = ms + performance.now() - blaBegin;
    out.push({
      view: c.id,
      mode: 'built-in deltas + BLA (double, perturbPixel)',
      count: (i, j) => {
        const [u, v] = pixelOffsetUnits(i, j, c.width, c.height, 1, 0);
        return perturbPixel(builtIn, params, offsetOf(u * pixel, v * pixel, 0), 'f64', { bla: tables }).count;
      },
      setupMs: withBlaMs,
    });
  }
  return out;
}

/** CPU milliseconds of `run` (user + system of this process). */
function cpuMs(run: () => void): number {
  const start = process.cpuUsage();
  run();
  const used = process.cpuUsage(start);
  return (used.user + used.system) / 1000;
}

function flag(name: string): string | undefined {
  const k = process.argv.indexOf(`--${name}`);
  return k >= 0 ? process.argv[k + 1] : undefined;
}

const loadBefore = loadavg()[0]!;
const lines = [
  '# Formula deep zoom: error against run time',
  '',
  'Generated by `npx tsx bench/formula.ts` (CPU, Node, one thread). Views: 640×360 at scale 1e-30, 20,000',
  'iterations, beside the real Misiurewicz point −1.78223325096963615458… just off the axis. Error on the',
  "view's 200 MPFR samples (stable ones); per sample: CPU time, best of three runs after a first; frame",
  '(est.) = setup (reference orbit, tables) + per sample × 640·360; skipped: the share of iterations BLA',
  'skips took.',
  '',
  '| view | mode | exact | within one | flips | skipped | per sample | frame (est.) |',
  '| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |',
];
const perSample = new Map<string, number>();
/** per view, the share of iterations BLA skips took: over all samples, over the escaping ones */
const skipShares = new Map<string, { all: number; escaping: number }>();
for (const id of ['bench-ship-1e-30', 'bench-mandelbrot-1e-30']) {
  const c = formulaCase(id);
  for (const row of rows(c)) {
    const stats = compareCounts(c.samples, (s) => row.count(s.i, s.j));
    const best = Math.min(...[0, 1, 2].map(() => cpuMs(() => c.samples.forEach((s) => row.count(s.i, s.j)))));
    const sample = best / c.samples.length;
    perSample.set(`${row.view} ${row.mode}`, sample);
    let skipped = '';
    if (row.countWith) {
      let calls = 0;
      const counted = formulaForm(c.formula)
        .formula.steps.map(compileDeltaStep)
        .map((step): DeltaStep => (...args) => {
          calls++;
          step(...args);
        });
      let iterations = 0;
      let escaping = 0;
      let escapingCalls = 0;
      for (const s of c.samples) {
        const before = calls;
        const n = row.countWith(counted, s.i, s.j);
        iterations += n < 0 ? c.maxiter : n;
        if (n >= 0) {
          escaping += n;
          escapingCalls += calls - before;
        }
      }
      skipped = `${(100 * (1 - calls / iterations)).toFixed(1)} %`;
      skipShares.set(row.view, { all: 1 - calls / iterations, escaping: 1 - escapingCalls / escaping });
    }
    const frame = row.setupMs + sample * c.width * c.height;
    lines.push(
      `| ${row.view} | ${row.mode} | ${(100 * stats.exact).toFixed(1)} % | ${(100 * stats.within1).toFixed(1)} % | ${stats.flips} | ${skipped} | ${sample.toFixed(3)} ms | ${(frame / 1000).toFixed(1)} s |`,
    );
  }
}
const shipSample = perSample.get('bench-ship-1e-30 map deltas + BLA (double, CPU)')!;
const builtInSample = perSample.get('bench-mandelbrot-1e-30 built-in deltas + BLA (double, perturbPixel)')!;
const formulaSample = perSample.get('bench-mandelbrot-1e-30 map deltas + BLA (double, CPU)')!;
const summary = [
  `Per sample, BLA on: Burning Ship / built-in Mandelbrot (perturbPixel) ${(shipSample / builtInSample).toFixed(2)}×, ` +
    `Burning Ship / Mandelbrot as a formula ${(shipSample / formulaSample).toFixed(2)}×.`,
];

/** A double-delta plan never asks the GPU. */
const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

const frameLines: string[] = [];
if (!process.argv.includes('--no-frame')) {
  const [width, height] = (flag('frame') ?? '640x360').split('x').map(Number) as [number, number];
  frameLines.push(
    '',
    `Whole frames, ${width}×${height}, through the app's deep pipeline (\`deepChannels\`: reference, tables, every pixel; one thread). ` +
      'Per iteration: CPU time over the iterations of all pixels (a bounded pixel counts 20,000).',
    '',
    '| frame | CPU | wall | reference + tables | bounded pixels | iterations | per iteration |',
    '| --- | ---: | ---: | ---: | ---: | ---: | ---: |',
  );
  const frames: [string, string, boolean][] = [
    ['Mandelbrot, built-in', 'bench-mandelbrot-1e-30', true],
    ['Mandelbrot as a formula', 'bench-mandelbrot-1e-30', false],
    ['Burning Ship as a formula', 'bench-ship-1e-30', false],
  ];
  const measured = new Map<
    string,
    { cpu: number; perIteration: number; iterations: number; bounded: number }
  >();
  for (const [label, id, builtIn] of frames) {
    const c = formulaCase(id);
    const plan: DeepPlan = {
      plane: 'parameter',
      power: 2,
      center: c.center,
      scale: c.scale,
      rotation: 0,
      maxiter: c.maxiter,
      bailout: builtIn ? 2 : c.bailout,
      deltas: 'double',
      correction: 'pool',
      ...(builtIn ? {} : { steps: formulaForm(c.formula).formula.steps }),
    };
    const wall = performance.now();
    const start = process.cpuUsage();
    const channels = await deepChannels({ plan, width, height, keepTrap: false }, noGpu);
    const used = process.cpuUsage(start);
    const cpu = (used.user + used.system) / 1000;
    const wallMs = performance.now() - wall;
    let bounded = 0;
    let iterations = 0;
    for (let k = 0; k < channels.pixels.length; k += 4) {
      const n = channels.pixels[k]!;
      if (n < 0) bounded++;
      iterations += n < 0 ? c.maxiter : n;
    }
    const perIteration = (cpu * 1e6) / iterations;
    measured.set(label, { cpu, perIteration, iterations, bounded: bounded / (width * height) });
    frameLines.push(
      `| ${label} | ${(cpu / 1000).toFixed(2)} s | ${(wallMs / 1000).toFixed(2)} s | ${(channels.stats.referenceMs / 1000).toFixed(2)} s | ${((100 * bounded) / (width * height)).toFixed(1)} % | ${(iterations / 1e6).toFixed(1)} M | ${perIteration.toFixed(1)} ns |`,
    );
  }
  const ship = measured.get('Burning Ship as a formula')!;
  const builtIn = measured.get('Mandelbrot, built-in')!;
  summary.push(
    `Whole frame: Burning Ship / built-in Mandelbrot ${(ship.cpu / builtIn.cpu).toFixed(1)}× in CPU time, ` +
      `${(ship.perIteration / builtIn.perIteration).toFixed(1)}× per iteration.`,
  );
  const shares = skipShares.get('bench-ship-1e-30')!;
  summary.push(
    `Target: the Burning Ship frame within 3× of the built-in Mandelbrot's: ${ship.cpu <= 3 * builtIn.cpu ? '**pass**' : '**not met**'}. ` +
      `It iterates ${(ship.iterations / builtIn.iterations).toFixed(1)}× as often: ${(100 * ship.bounded).toFixed(1)} % of its pixels stay bounded, ` +
      'each on a chaotic real orbit beside the axis whose δ soon grows as large as Z, where no linear skip holds; ' +
      `BLA takes ${(100 * shares.all).toFixed(1)} % of the samples' iterations, ${(100 * shares.escaping).toFixed(1)} % of the escaping samples'.`,
  );
}
lines.push(
  ...frameLines,
  '',
  ...summary,
  '',
  `Load average ${loadBefore.toFixed(1)} → ${loadavg()[0]!.toFixed(1)}.`,
  '',
);
const file = resolve(import.meta.dirname, 'formula.md');
writeFileSync(file, lines.join('\n'));
writeSection(
  resolve(import.meta.dirname, 'results.md'),
  'formula',
  [
    '## Formula deep zoom: Burning Ship at 1e-30 (`npx tsx bench/formula.ts`)',
    '',
    'Full tables in [formula.md](formula.md).',
    ...frameLines,
    '',
    ...summary,
  ].join('\n'),
);
console.log(lines.join('\n'));
