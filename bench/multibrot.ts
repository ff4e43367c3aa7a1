/**
 * `npx tsx bench/multibrot.ts [--runs 5]`: BLA for the multibrots (z^p + c, p ≥ 3) against none, written to the
 * `multibrot` section of `bench/results.md`. The deep views of `tests/fixtures/multibrot-reference.json`
 * (`scripts/multibrot-reference.ts`), powers 3 and 4 at 1e-20 and 1e-30, on their 200 MPFR samples:
 * - double deltas: the `perturbation-f64` rows kernel (`precision/kernels/doubleRows.ts`) over the sample
 *   pixels, loose radii then the flagged pixels with the strict ones, as a frame runs them;
 * - float32 algorithm: the GPU pass's algorithm on the CPU (`perturbPixel` 'f32'), flagged pixels corrected
 *   with double deltas. Its time is the CPU mirror's, not a GPU's: its loop steps per iteration are what carry
 *   over to the GPU pass (a skip costs about one step there).
 * Per-sample times are medians over the runs, one thread; a frame's pixels cost about as much as the samples
 * (uniform over the view), so the speed-up is the frame's too.
 */
import { resolve } from 'node:path';
import { compareCounts } from '../tests/support/compareCounts.ts';
import {
  iterationsOf,
  multibrotCases,
  multibrotFloat32,
  multibrotRows,
  multibrotSetup,
} from '../tests/support/multibrotCases.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';

function flag(name: string): string | undefined {
  const k = process.argv.indexOf(`--${name}`);
  return k >= 0 ? process.argv[k + 1] : undefined;
}

const runs = Number(flag('runs') ?? 5);

interface Measured {
  readonly ms: number;
  readonly counts: readonly number[];
  readonly steps: number;
}

function timed(run: () => { counts: readonly number[]; steps: number }): Measured {
  const times: number[] = [];
  let last: { counts: readonly number[]; steps: number } | undefined;
  for (let r = 0; r < runs; r++) {
    const start = performance.now();
    last = run();
    times.push(performance.now() - start);
  }
  return { ms: median(times), counts: last!.counts, steps: last!.steps };
}

const lines = [
  '## Multibrot BLA (powers 3 and 4, `npx tsx bench/multibrot.ts`)',
  '',
  `Run ${new Date().toISOString()}, Node, one thread, ${runs} runs per row (medians). 640×360 views on the`,
  'boundary of z³ + c and z⁴ + c; error on their 200 MPFR samples (stable ones). Steps: loop steps (a BLA skip',
  'or one iteration) per iteration. Speed-up: per-sample time without BLA over with it, same view and mode.',
  "The float32 algorithm's times are its CPU mirror's: on a GPU its steps per iteration carry over, not its times.",
  '',
  '| view | mode | BLA | exact | within one | flips | steps / iteration | per sample | speed-up |',
  '| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |',
];
// a first pass over every kernel, untimed: the first case's rows would otherwise carry the JIT's warm-up
for (const c of multibrotCases()) {
  const s = multibrotSetup(c);
  for (const bla of [false, true]) {
    multibrotRows(s, bla);
    multibrotFloat32(s, c, bla);
  }
}
for (const c of multibrotCases()) {
  const s = multibrotSetup(c);
  const modes = [
    { mode: 'double deltas', run: (bla: boolean) => timed(() => multibrotRows(s, bla)) },
    { mode: 'float32 algorithm', run: (bla: boolean) => timed(() => multibrotFloat32(s, c, bla)) },
  ];
  for (const { mode, run } of modes) {
    const none = run(false);
    const bla = run(true);
    for (const [label, m] of [
      ['none', none],
      [`${s.table.levels} levels`, bla],
    ] as const) {
      const stats = compareCounts(c.samples, (_, k) => m.counts[k]!);
      const perSample = m.ms / c.samples.length;
      const speedUp = m === bla ? `${(none.ms / bla.ms).toFixed(2)}×` : '';
      lines.push(
        `| ${c.id} (${c.maxiter} iterations) | ${mode} | ${label} | ${(100 * stats.exact).toFixed(1)} % | ` +
          `${(100 * stats.within1).toFixed(1)} % | ${stats.flips} | ` +
          `${(m.steps / iterationsOf(m.counts, c.maxiter)).toFixed(3)} | ${perSample.toFixed(3)} ms | ${speedUp} |`,
      );
    }
  }
  lines.push(
    `| ${c.id} | BLA table build | | | | | | ${s.tableMs.toFixed(0)} ms (orbit ${s.orbitMs.toFixed(0)} ms) | |`,
  );
}
const markdown = lines.join('\n');
writeSection(resolve(import.meta.dirname, 'results.md'), 'multibrot', markdown);
console.log(markdown);
