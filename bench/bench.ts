/**
 * `npm run bench`: the foundation benchmark (issue 2). In one browser run: the app's render time against a
 * minimal hand-written single-shader Mandelbrot, the compile time of every scene program, the time to the
 * first frame of the default scene, and XaoS (a native real-time zoomer) on the same machine. `--formula`:
 * only a user formula's generated program against the hand-written Mandelbrot (its own section).
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { withDevPage } from './devPage.ts';
import { firstFrameLines, measureFirstFrame } from './firstFrame.ts';
import type { ViewCase } from './gpuBench.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';

const REPEATS = 5;
const FULL: Omit<ViewCase, 'iterations' | 'name'> = {
  center: ['-0.5', '0'],
  scale: '2.5',
  width: 1920,
  height: 1080,
};
// Deep in seahorse valley: 99.9 % of pixels escape (mean count ~180), so the interior shortcuts cannot
// help and the comparison measures the app's own overhead per iteration.
const ESCAPE_HEAVY: Omit<ViewCase, 'iterations' | 'name'> = {
  center: ['-0.74529', '0.11307'],
  scale: '0.0002',
  width: 1920,
  height: 1080,
};

const views: ViewCase[] = [
  { name: 'full view', ...FULL, iterations: 256 },
  { name: 'full view', ...FULL, iterations: 1024 },
  { name: 'escape-heavy', ...ESCAPE_HEAVY, iterations: 256 },
  { name: 'escape-heavy', ...ESCAPE_HEAVY, iterations: 1024 },
  { name: 'full view 1280×720', ...FULL, width: 1280, height: 720, iterations: 1000 },
];

interface BenchRow extends ViewCase {
  appMs: number;
  minimalMs: number;
  boundedFraction: number;
}

async function gpuBench() {
  return withDevPage({ page: 'bench/gpu.html', ready: 'runBench', port: 5199 }, async (page) => {
    return (await page.evaluate(([v, r]) => window.runBench(v, r), [views, REPEATS] as const)) as {
      comparison: BenchRow[];
      compile: { fractal: string; coloring: string; compileMs: number; sourceBytes: number }[];
      renderer: string;
      ablation: { view: string; iterations: number; variant: string; ms: number }[];
    };
  });
}

/** XaoS 4.2.1 renders the same full view to PNG; the process time with maxiter 1 is its start-up. */
function xaos(): { ms: number; startupMs: number } | undefined {
  if (spawnSync('which', ['xaos']).status !== 0) return undefined;
  const dir = mkdtempSync(join(tmpdir(), 'xaos-'));
  const run = (maxiter: number): number => {
    const script = join(dir, `view${maxiter}.xaf`);
    writeFileSync(
      script,
      `(initstate)\n(formula 'mandel)\n(maxiter ${maxiter})\n(view -0.5 0 4.444444 2.5)\n(usleep 1000000)\n`,
    );
    const times: number[] = [];
    for (let k = 0; k < REPEATS; k++) {
      const start = performance.now();
      execFileSync(
        'xaos',
        [
          '-render',
          script,
          '-size',
          '1280x720',
          '-renderframerate',
          '1',
          '-basename',
          join(dir, `f${maxiter}`),
          '-alwaysrecalc',
        ],
        {
          env: { ...process.env, QT_QPA_PLATFORM: 'offscreen' },
          stdio: 'ignore',
        },
      );
      times.push(performance.now() - start);
    }
    return median(times);
  };
  const ms = run(1000);
  const startupMs = run(1);
  rmSync(dir, { recursive: true, force: true });
  return { ms, startupMs };
}

const fmt = (ms: number) => `${ms.toFixed(ms < 10 ? 1 : 0)} ms`;

interface FormulaRow extends ViewCase {
  builtInMs: number;
  noInteriorMs: number;
  generatedMs: number;
}

/** `--formula`: only the generated program against the hand-written one, into its own section. */
async function formulaBench(): Promise<void> {
  const result = await withDevPage(
    { page: 'bench/gpu.html', ready: 'runFormulaBench', port: 5199 },
    async (page) =>
      (await page.evaluate(([v, r]) => window.runFormulaBench(v, r), [
        [views[1]!, views[3]!],
        REPEATS,
      ] as const)) as { formula: string; rows: FormulaRow[] },
  );
  const lines = [
    '## A user formula against the built-in (`npm run bench -- --formula`)',
    '',
    `Run ${new Date().toISOString()}. The Mandelbrot map typed as \`${result.formula}\` (its generated ` +
      'program: `z^2 + c` itself is handed to the built-in program) against the hand-written Mandelbrot, and ' +
      'against the built-in without its cardioid and bulb test (a shortcut only the built-in knows; both keep ' +
      `periodicity checks). WebGL2, precision f32, median of ${REPEATS}, the three interleaved. Target: ` +
      'generated / built-in ≤ 1.05.',
    '',
    '| view | size | iterations | built-in | built-in, no interior test | generated | generated / built-in | generated / no interior test |',
    '|---|---|---|---|---|---|---|---|',
    ...result.rows.map(
      (r) =>
        `| ${r.name} | ${r.width}×${r.height} | ${r.iterations} | ${fmt(r.builtInMs)} | ${fmt(r.noInteriorMs)} | ` +
        `${fmt(r.generatedMs)} | ${(r.generatedMs / r.builtInMs).toFixed(2)} | ${(r.generatedMs / r.noInteriorMs).toFixed(2)} |`,
    ),
  ];
  writeSection('bench/results.md', 'formula-cost', lines.join('\n'));
  console.log(lines.join('\n'));
}

if (process.argv.includes('--formula')) {
  await formulaBench();
  process.exit(0);
}

const gpu = await gpuBench();
const first = process.argv.includes('--gpu-only') ? undefined : await measureFirstFrame();
const native = process.argv.includes('--gpu-only') ? undefined : xaos();

const lines: string[] = [];
lines.push('## Foundation: escape-time renderer (issue 2)', '');
lines.push(
  `Run ${new Date().toISOString()}, renderer: ${gpu.renderer}. Median of ${REPEATS} renders after a warm-up, app and baseline interleaved; the app is held to float32 (precision f32) like the baseline.`,
  '',
);
lines.push(
  '| view | size | iterations | bounded pixels | app | minimal shader | app / minimal |',
  '|---|---|---|---|---|---|---|',
);
for (const row of gpu.comparison) {
  lines.push(
    `| ${row.name} | ${row.width}×${row.height} | ${row.iterations} | ${(row.boundedFraction * 100).toFixed(1)} % | ${fmt(row.appMs)} | ${fmt(row.minimalMs)} | ${(row.appMs / row.minimalMs).toFixed(2)} |`,
  );
}
lines.push('');
lines.push(
  'Targets: overhead on the escape-heavy view ≤ 5 % (ratio ≤ 1.05); full view at 1024 iterations app ≥ 2× faster (ratio ≤ 0.5).',
  '',
);
if (native) {
  const full720 = gpu.comparison.find((r) => r.width === 1280);
  lines.push(
    `XaoS 4.2.1, same full view, 1280×720, 1000 iterations, rendered to PNG: ${fmt(native.ms)} for the whole process (${fmt(native.startupMs)} of it start-up with maxiter 1). ` +
      `The app: ${full720 ? fmt(full720.appMs) : 'n/a'} for the render.`,
    '',
  );
} else {
  lines.push('XaoS is not installed here (`apt-get install xaos`), so it was not measured in this run.', '');
}
if (first) lines.push(...firstFrameLines(first), '');
lines.push('Ablation (1920×1080, 1024 iterations): what each speed feature buys.', '');
lines.push('| view | variant | render |', '|---|---|---|');
for (const a of gpu.ablation) lines.push(`| ${a.view} | ${a.variant} | ${fmt(a.ms)} |`);
lines.push('');
const worst = Math.max(...gpu.compile.map((c) => c.compileMs));
lines.push(
  `Program compile + link per scene (64×64 first render), worst ${fmt(worst)} (target ≤ 300 ms):`,
  '',
);
lines.push('| fractal | coloring | compile | program size |', '|---|---|---|---|');
for (const c of gpu.compile)
  lines.push(
    `| ${c.fractal} | ${c.coloring} | ${fmt(c.compileMs)} | ${(c.sourceBytes / 1024).toFixed(1)} KB |`,
  );

writeSection('bench/results.md', 'foundation', lines.join('\n'));
console.log(lines.join('\n'));
