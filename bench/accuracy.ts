/**
 * `npm run bench:accuracy`: error against run time for every precision mode on every view.
 *
 * Views: `../shared/reference/escape-reference.json` (MPFR samples) plus the issue's two target views (samples of
 * our own, cached in `bench/accuracy-reference.json`). Each GPU mode the app offers (`PRECISIONS`, then
 * `auto`) renders the whole image in headless Chromium through the built `render.html`; the counts at the
 * sample pixels are compared with the reference. CPU-only accurate modes (direct f64, perturbation with double
 * deltas) run in Node on the samples. Writes `bench/accuracy.md`, `bench/accuracy.svg` and a summary in
 * `bench/results.md`.
 *
 *   npm run bench:accuracy                      all views
 *   npm run bench:accuracy -- pub-full ...      only these views; prints, writes nothing unless --write
 *   CHAOS_ACCURACY_CAP_S=600                    per-render cap (default 90 s): a render past it is abandoned
 *   CHAOS_ACCURACY_MODES=auto,perturbation-f64  only these modes; prints, writes nothing
 *   CHAOS_OUT_DIR=dist-x                        the build to serve (built when stale)
 */
import { writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { PRECISIONS } from '../src/renderMethods/complexPlot.ts';
import { runGpu, type GpuRow } from './accuracyBrowser.ts';
import { crossCheck, OWN_SAMPLES, ownCases, sharedCases, type BenchCase } from './accuracyCases.ts';
import type { ErrorStats } from '../tests/support/compareCounts.ts';
import { accurateCriterion, autoCriteria, pct } from './accuracyCompare.ts';
import { CPU_MODES, runCpu, type CpuRow } from './accuracyCpu.ts';
import { exactChecks } from './accuracyExact.ts';
import { accuracySvg, ERROR_FLOOR, type PlotPoint } from './accuracyPlot.ts';
import { writeSection } from './results.ts';

/** the modes a document can force, then `auto` */
const FORCED_MODES: readonly string[] = PRECISIONS.filter((p) => p !== 'auto');
const ALL_MODES: readonly string[] = [...FORCED_MODES, 'auto'];

/** The modes to render: all, or those `CHAOS_ACCURACY_MODES` lists (a partial run, for a quick look). */
function gpuModes(): { modes: readonly string[]; partial: boolean } {
  const listed = process.env.CHAOS_ACCURACY_MODES?.split(',').filter(Boolean) ?? [];
  if (listed.length === 0) return { modes: ALL_MODES, partial: false };
  const unknown = listed.filter((m) => !ALL_MODES.includes(m));
  if (unknown.length)
    throw new Error(
      `CHAOS_ACCURACY_MODES: unknown mode ${unknown.join(', ')}; modes: ${ALL_MODES.join(', ')}`,
    );
  return { modes: listed, partial: ALL_MODES.some((m) => !listed.includes(m)) };
}

function log(line: string): void {
  console.log(line);
}

function ms(x: number | undefined): string {
  return x === undefined ? '–' : x.toFixed(0);
}

function verdict(pass: boolean): string {
  return pass ? '**pass**' : '**FAIL**';
}

function errorCells(e: ErrorStats): string {
  const mean = e.escapedBoth ? e.meanAbs.toFixed(2) : '–';
  return `${e.stable} | ${pct(e.mismatch)} | ${pct(e.within1)} | ${e.flips} | ${mean}`;
}

function gpuTable(cases: readonly BenchCase[], rows: readonly GpuRow[]): string[] {
  const notes: string[] = [];
  const note = (text: string): string => {
    let k = notes.indexOf(text);
    if (k < 0) k = notes.push(text) - 1;
    return `[${k + 1}]`;
  };
  const lines = [
    '| case | mode | used | stable | mismatch | within ±1 | in/out flips | mean \\|Δcount\\| | corrected | max backward px | orbit ms | render ms | wall ms | compile ms | notices |',
    '| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |',
  ];
  for (const c of cases) {
    for (const row of rows.filter((r) => r.case === c.id)) {
      const r = row.result;
      if (!r) {
        lines.push(
          `| ${c.id} | ${row.mode} | – | – | – | – | – | – | – | – | – | – | – | – | ${note(row.skipped!)} |`,
        );
        continue;
      }
      const notices = [...r.notices, ...(r.nanPixels ? [`${r.nanPixels} NaN pixels`] : [])]
        .map(note)
        .join(' ');
      lines.push(
        `| ${c.id} | ${row.mode} | ${r.used} | ${errorCells(r.error)} | ` +
          `${r.correctedRate === undefined ? '–' : pct(r.correctedRate)} | ` +
          `${r.backwardMax === undefined ? '–' : r.backwardMax.toExponential(1)} | ${ms(r.referenceMs)} | ${ms(r.renderMs)} | ` +
          `${ms(r.wallMs)} | ${ms(r.compileMs)} | ${notices} |`,
      );
    }
  }
  lines.push('');
  notes.forEach((text, k) => lines.push(`${k + 1}. ${text}`));
  return lines;
}

function cpuTable(cases: readonly BenchCase[], rows: readonly CpuRow[]): string[] {
  return [
    '| case | mode | stable | mismatch | within ±1 | in/out flips | mean \\|Δcount\\| | orbit ms | ms (samples) |',
    '| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |',
    ...cases.flatMap((c) =>
      rows
        .filter((r) => r.case === c.id)
        .map((r) => `| ${c.id} | ${r.mode} | ${errorCells(r.error)} | ${ms(r.referenceMs)} | ${ms(r.ms)} |`),
    ),
  ];
}

function targetLines(cases: readonly BenchCase[], rows: readonly GpuRow[]): string[] {
  const lines: string[] = [];
  for (const c of cases) {
    const t = c.target;
    if (!t) continue;
    const view = `${c.id} (${c.width}×${c.height}, view height ${c.scale}, ${c.maxiter} iterations)`;
    const auto = rows.find((r) => r.case === c.id && r.mode === 'auto');
    const r = auto?.result;
    const want = `≤ ${t.maxMs / 1000} s${t.maxOffByMoreThanOne === undefined ? '' : `, ≤ ${pct(t.maxOffByMoreThanOne)} of stable samples off by more than one`}`;
    // the forced modes too, so a view whose auto render was capped still shows what each mode costs
    const forced = rows
      .filter((x) => x.case === c.id && x.mode !== 'auto')
      .map((x) =>
        x.result
          ? `${x.mode} ${(x.result.renderMs / 1000).toFixed(2)} s, ${pct(1 - x.result.error.within1)} off by more than one`
          : `${x.mode} ${x.skipped!.startsWith('capped') ? 'capped' : 'failed'}`,
      );
    const others = forced.length ? ` Forced: ${forced.join('; ')}.` : '';
    if (!r) {
      lines.push(
        `- ${view}: target ${want}: not measured (auto ${auto?.skipped ?? 'not run'}).${others} ${t.note}.`,
      );
      continue;
    }
    const off = 1 - r.error.within1;
    const pass =
      r.renderMs <= t.maxMs && (t.maxOffByMoreThanOne === undefined || off <= t.maxOffByMoreThanOne);
    lines.push(
      `- ${view}: auto → ${r.used}: ${(r.renderMs / 1000).toFixed(2)} s (orbit ${ms(r.referenceMs)} ms), ` +
        `${pct(off)} off by more than one, ${pct(r.error.mismatch)} mismatch; target ${want}: ${verdict(pass)}.` +
        `${others} ${t.note}.`,
    );
  }
  return lines;
}

/** The forced accurate modes the criteria judge: mode, its name when not measured, its name with a result. */
const ACCURATE_MODES = [
  ['perturbation', 'GPU perturbation', 'GPU perturbation'],
  ['perturbation-f64', 'perturbation-f64', 'perturbation-f64 (double deltas, CPU workers)'],
] as const;

function criteriaLines(
  cases: readonly BenchCase[],
  gpu: readonly GpuRow[],
): { auto: string[]; accurate: string[] } {
  const auto: string[] = [];
  const accurate: string[] = [];
  for (const c of cases.filter((x) => x.source === 'mpfr')) {
    const a = gpu.find((r) => r.case === c.id && r.mode === 'auto');
    if (a?.result) {
      const k = autoCriteria(a.result.error);
      auto.push(`- ${c.id}: auto → ${a.result.used}: ${k.text}: ${verdict(k.pass)}`);
    } else {
      auto.push(`- ${c.id}: auto not measured (${a?.skipped ?? 'not run'})`);
    }
    const parts: string[] = [];
    for (const [mode, name, label] of ACCURATE_MODES) {
      for (const r of gpu.filter((x) => x.case === c.id && x.mode === mode)) {
        if (!r.result) parts.push(`${name} not measured (${r.skipped})`);
        else {
          const k = accurateCriterion(r.result.error);
          parts.push(`${label} ${k.text}: ${verdict(k.pass)}`);
        }
      }
    }
    accurate.push(`- ${c.id}: ${parts.join('; ')}`);
  }
  return { auto, accurate };
}

function plotPoints(gpu: readonly GpuRow[], cpu: readonly CpuRow[]): PlotPoint[] {
  return [
    ...gpu.flatMap((r) =>
      r.result
        ? [
            {
              case: r.case,
              mode: r.mode,
              ms: r.result.renderMs,
              mismatch: r.result.error.mismatch,
              cpu: false,
            },
          ]
        : [],
    ),
    ...cpu.map((r) => ({ case: r.case, mode: r.mode, ms: r.ms, mismatch: r.error.mismatch, cpu: true })),
  ];
}

async function main(): Promise<void> {
  const args = process.argv.slice(2);
  const write = args.includes('--write');
  const only = args.filter((a) => !a.startsWith('--'));
  const capS = Number(process.env.CHAOS_ACCURACY_CAP_S ?? 90);
  if (!(capS > 0))
    throw new Error(`CHAOS_ACCURACY_CAP_S: expected a positive number of seconds, got ${capS}`);
  const started = performance.now();

  const all = [...sharedCases(), ...ownCases(log)];
  const unknown = only.filter((id) => !all.some((c) => c.id === id));
  if (unknown.length)
    throw new Error(`unknown case ${unknown.join(', ')}; cases: ${all.map((c) => c.id).join(', ')}`);
  const cases = only.length ? all.filter((c) => only.includes(c.id)) : all;

  const { modes, partial } = gpuModes();
  log(`GPU modes: ${modes.join(', ')}; cap ${capS} s per render`);
  const { rows: gpu, device } = await runGpu(cases, modes, { capMs: capS * 1000, log });

  const cpu: CpuRow[] = [];
  for (const c of cases) {
    for (const mode of CPU_MODES) {
      // the target views' reference is the mirror itself
      if (mode === 'mirror-f64' && c.source === 'perturbation-f64') continue;
      const row = runCpu(c, mode);
      cpu.push(row);
      log(
        `${c.id.padEnd(22)} ${`cpu ${mode}`.padEnd(21)}   mismatch ${(100 * row.error.mismatch).toFixed(1).padStart(5)} %  ${row.ms.toFixed(0)} ms (samples)`,
      );
    }
  }

  if (partial) {
    log('partial run (CHAOS_ACCURACY_MODES): bench/accuracy.md not written');
    return;
  }
  if (only.length && !write) {
    log('partial run: bench/accuracy.md not written (add --write)');
    return;
  }

  log('exact counts of our own (CPU) …');
  const exact = exactChecks();
  log('checking the own-reference method against MPFR …');
  const cross = cases.filter((c) => c.source === 'mpfr').map((c) => ({ id: c.id, ...crossCheck(c) }));
  const { auto, accurate } = criteriaLines(cases, gpu);
  const targets = targetLines(cases, gpu);

  const md: string[] = [
    '# Accuracy against run time',
    '',
    'Generated by `npm run bench:accuracy` (bench/accuracy.ts). Escape counts are compared with a reference on its',
    'stable samples (a sample is stable when its count does not change 1/1000 pixel away):',
    '',
    '- `pub-*`: the MPFR counts of `../shared/reference/escape-reference.json`, 200 samples a view.',
    `- \`target-*\`: the issue's two target views; ${OWN_SAMPLES} samples a view counted by perturbation with`,
    "  double deltas (CPU) from an orbit 32 bits finer than the renderer's, cached in `bench/accuracy-reference.json`.",
    ...(cross.length
      ? [
          '  The method checked on the MPFR views: of the samples it calls stable, how many have the MPFR count: ' +
            cross.map((x) => `${x.id} ${x.agree}/${x.stable}`).join(', ') +
            '.',
        ]
      : []),
    '',
    'Browser rows: the whole image rendered in headless Chromium (WebGL2) through the built',
    `\`render.html\` (\`chaosRender.raw\`) with \`render.precision\` forced to each mode the app offers (${FORCED_MODES.map((m) => `\`${m}\``).join(', ')}),`,
    `then \`auto\`, on ${device}.`,
    '"used" is the mode the renderer reports. "render ms" is the renderer\'s own time (reference orbit,',
    'shader compile, draws, CPU correction), "wall ms" the whole call seen from the page. "corrected" is the share of',
    'pixels whose backward error flagged them, recomputed by the per-pixel mirror; "max backward px" the frame\'s largest backward error',
    `(the estimated distance, in pixels, from a pixel to the point whose exact count it shows). Renders still running after ${capS} s are abandoned and`,
    'marked capped (`CHAOS_ACCURACY_CAP_S` raises the cap). `perturbation-f64` iterates double deltas in one',
    'worker per core (the GPU only colors); `perturbation` iterates float32 deltas on the GPU. CPU rows, timed in',
    'Node over the stable samples only (not a whole image): `f64` direct double iteration (no app mode: WebGL2 has',
    'no doubles), `mirror-f64` the per-pixel double-delta mirror (`perturbPixel`).',
    '',
    '## Targets',
    '',
    ...targets,
    '',
    '## Criteria',
    '',
    '`auto` on every reference view: no in/out flips, ≥ 95 % of stable samples exact, ≥ 99 % within one count.',
    '',
    ...auto,
    '',
    'A forced accurate mode: ≥ 99.5 % of stable samples exact.',
    '',
    ...accurate,
    '',
    '## App renders (whole image, headless Chromium)',
    '',
    ...gpuTable(cases, gpu),
    '',
    '## CPU comparisons (Node, samples only)',
    '',
    ...cpuTable(cases, cpu),
    '',
    '## Exact counts of our own',
    '',
    '"(flagged)": the backward error marks the count unreliable, so a render would recompute it with double deltas.',
    '',
    ...exact,
    '',
    `![error against run time](accuracy.svg) (mismatch rates of 0 are drawn at ${100 * ERROR_FLOOR} %)`,
    '',
    `Whole run: ${((performance.now() - started) / 1000).toFixed(0)} s.`,
    '',
  ];
  writeFileSync(resolve(import.meta.dirname, 'accuracy.md'), md.join('\n'));
  writeSection(
    resolve(import.meta.dirname, 'results.md'),
    'accuracy',
    [
      '## Accuracy against run time (`npm run bench:accuracy`)',
      '',
      `Whole-image renders (headless ${device}); full tables in [accuracy.md](accuracy.md).`,
      '',
      ...targets,
      '',
      '`auto` (no flips, ≥ 95 % exact, ≥ 99 % within one):',
      '',
      ...auto,
    ].join('\n'),
  );
  writeFileSync(resolve(import.meta.dirname, 'accuracy.svg'), accuracySvg(plotPoints(gpu, cpu)));
  log('wrote bench/accuracy.md, bench/accuracy.svg and the accuracy section of bench/results.md');
}

main().catch((error: unknown) => {
  console.error(error instanceof Error ? error.message : String(error));
  process.exitCode = 1;
});
