/**
 * `npm run bench:orbit`: reference-orbit time of native BigInt fixed point (`referenceOrbit`, what the app
 * uses) against gmp-wasm (GMP integers in the same fixed point, and MPFR floats), at the precisions of
 * views from 1e-14 to 1e-3000, with 10k and 100k iterations, in Node and in headless Chromium inside a
 * module Worker (where the app computes orbits). Also measures gmp-wasm's load and instantiate time and
 * checks that the engines give the same orbit. Writes `bench/orbit.md`.
 */
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { gzipSync } from 'node:zlib';
import { resolve } from 'node:path';
import type { GMPFunctions } from 'gmp-wasm';
import type { InlineConfig } from 'vite';
import { pixelGeometry } from '../src/precision/pipeline/view.ts';
import type { OrbitRequest } from '../src/precision/orbit/referenceOrbit.ts';
import { referenceCase } from '../tests/support/referenceCases.ts';
import { withDevPage } from './devPage.ts';
import { loadGmpTimed } from '../tests/support/gmp.ts';
import {
  agreement,
  computeOrbit,
  runTask,
  type Agreement,
  type Engine,
  type LoadResult,
  type OrbitTask,
  type TaskResult,
} from './orbitTask.ts';

const ENGINES: readonly Engine[] = ['bigint', 'mpz', 'mpfr'];
const VIEWS = ['1e-14', '1e-50', '1e-300', '1e-1000', '1e-3000'] as const;
const ITERATIONS = [10_000, 100_000] as const;
const CENTERS = [
  { name: 'seahorse', caseId: 'pub-seahorse-1e-14' },
  { name: 'm41', caseId: 'pub-m41-1e-50' },
] as const;
/** the range that decides: deep views and long orbits */
const DECIDING_VIEWS: readonly string[] = ['1e-300', '1e-1000', '1e-3000'];
const SWITCH_SPEEDUP = 1.5;

interface Point {
  readonly center: string;
  readonly view: string;
  readonly bits: number;
  readonly maxiter: number;
  readonly request: OrbitRequest;
}

function points(): Point[] {
  const out: Point[] = [];
  for (const { name, caseId } of CENTERS) {
    const c = referenceCase(caseId);
    for (const view of VIEWS) {
      // the bits the app would ask for at this view: 640×360 pixels
      const { bits } = pixelGeometry({ center: c.center, scale: view, rotation: 0, width: 640, height: 360 });
      for (const maxiter of ITERATIONS) {
        const request: OrbitRequest = {
          plane: 'parameter',
          power: 2,
          center: c.center,
          maxiter,
          bailout: 2,
          bits,
        };
        out.push({ center: name, view, bits, maxiter, request });
      }
    }
  }
  return out;
}

/**
 * Every task runs ROUNDS times, the rounds interleaved (all tasks, then all again), and the fastest run
 * counts: the machine is shared, and interleaving spreads a busy spell over all engines instead of one.
 */
const ROUNDS = 3;

function tasks(ps: readonly Point[]): OrbitTask[] {
  return ps.flatMap((p) => ENGINES.map((engine) => ({ engine, request: p.request })));
}

function rounds(all: readonly OrbitTask[]): OrbitTask[] {
  return Array.from({ length: ROUNDS }, () => all).flat();
}

/** The fastest of the interleaved runs of each task, in CPU time and in wall time separately. */
function fastest(results: readonly Timing[], count: number): Timing[] {
  return Array.from({ length: count }, (_, k) => {
    const runs = Array.from({ length: ROUNDS }, (_, r) => results[r * count + k]!);
    return {
      length: runs[0]!.length,
      ms: Math.min(...runs.map((t) => t.ms)),
      cpuMs: Math.min(...runs.map((t) => t.cpuMs)),
    };
  });
}

/** A few short orbits per engine first, so no timing includes the JIT compiling the loops. */
function warmupTasks(): OrbitTask[] {
  const request: OrbitRequest = {
    plane: 'parameter',
    power: 2,
    center: referenceCase(CENTERS[0].caseId).center,
    maxiter: 3000,
    bailout: 2,
    bits: 500,
  };
  return ENGINES.map((engine) => ({ engine, request }));
}

/** One orbit's time: CPU milliseconds of the process that ran it (the decision's measure), and wall time. */
interface Timing extends TaskResult {
  readonly cpuMs: number;
}

const CLOCK_TICK_MS = 10; // Linux USER_HZ = 100: /proc times count 10 ms ticks

/** CPU milliseconds (user + system) so far of the given processes, from /proc. */
function processCpuMs(pids: readonly number[]): number {
  let ticks = 0;
  for (const pid of pids) {
    try {
      // fields after the parenthesised command name: state is field 3, utime 14, stime 15
      const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      ticks += Number(fields[11]) + Number(fields[12]);
    } catch {
      // a helper process that ended meanwhile no longer counts
    }
  }
  return ticks * CLOCK_TICK_MS;
}

/** A process and all its descendants. */
function processTree(root: number): number[] {
  const parent = new Map<number, number>();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      const stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
      parent.set(Number(entry), Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]));
    } catch {
      // gone
    }
  }
  const tree = [root];
  for (let k = 0; k < tree.length; k++)
    for (const [pid, ppid] of parent) if (ppid === tree[k]) tree.push(pid);
  return tree;
}

/**
 * Wall time measures the machine's other load as much as the engine (this machine is shared, often at a
 * load of 4 per core), so every orbit is also timed in CPU time: Node's own process.cpuUsage, and for
 * Chromium the CPU ticks of its whole process tree around the Worker's run (10 ms resolution).
 */
function nodeTiming(gmp: GMPFunctions, task: OrbitTask): Timing {
  const before = process.cpuUsage();
  const result = runTask(gmp, task);
  const used = process.cpuUsage(before);
  return { ...result, cpuMs: (used.user + used.system) / 1000 };
}

async function browserRun(
  warmup: readonly OrbitTask[],
  all: readonly OrbitTask[],
): Promise<{ version: string; load: LoadResult; results: Timing[] }> {
  const vite: InlineConfig = {
    configFile: false,
    root: resolve(import.meta.dirname, '..'),
    optimizeDeps: { include: ['gmp-wasm'] },
    worker: { format: 'es' },
  };
  return withDevPage(
    { page: 'bench/orbit.html', ready: 'runOrbitTask', port: 4183, vite },
    async (page, browser) => {
      const load = await page.evaluate(() => window.loadOrbitGmp());
      for (const task of warmup) await page.evaluate((t) => window.runOrbitTask(t), task);
      // Playwright starts Chromium from this process: every descendant of it is Chromium's (or an idle helper)
      const pids = processTree(process.pid).filter((pid) => pid !== process.pid);
      if (pids.length === 0) throw new Error('no Chromium process to read CPU time from');
      const results: Timing[] = [];
      for (const task of all) {
        const before = processCpuMs(pids);
        const result = await page.evaluate((t) => window.runOrbitTask(t), task);
        results.push({ ...result, cpuMs: processCpuMs(pids) - before });
      }
      return { version: browser.version(), load, results };
    },
  );
}

/** What a deep view would download: gmp-wasm's minified ES bundle (the wasm is inlined in it as base64). */
function gmpBundleKb(): { raw: number; gzip: number } {
  const bytes = readFileSync(resolve(import.meta.dirname, '../node_modules/gmp-wasm/dist/index.esm.min.js'));
  return { raw: Math.round(bytes.length / 1024), gzip: Math.round(gzipSync(bytes).length / 1024) };
}

/** The installed gmp-wasm's version. */
function gmpVersion(): string {
  const path = resolve(import.meta.dirname, '../node_modules/gmp-wasm/package.json');
  return (JSON.parse(readFileSync(path, 'utf8')) as { version: string }).version;
}

/** The timing of point `i` on engine `e` (results are point-major, engines in ENGINES order). */
function at(res: readonly Timing[], i: number, e: Engine): Timing {
  return res[i * ENGINES.length + ENGINES.indexOf(e)]!;
}

/**
 * What the measured m41 orbits show: the center lies just outside the set, so the orbit escapes after the same
 * number of iterations at every maxiter (a shallow view's bits round the center to a different point).
 */
function m41Note(ps: readonly Point[], res: readonly Timing[]): string {
  const rows = ps
    .map((p, i) => ({ p, length: at(res, i, 'bigint').length }))
    .filter(({ p }) => p.center === 'm41');
  if (rows.some(({ p, length }) => length > p.maxiter)) {
    return 'The m41 center did not escape at every precision in this run: its rows time the whole orbit.';
  }
  // escape length → the bits it was seen at, deepest precision first
  const byLength = new Map<number, number[]>();
  for (const { p, length } of [...rows].sort((a, b) => b.p.bits - a.p.bits)) {
    const bits = byLength.get(length) ?? [];
    if (!bits.includes(p.bits)) bits.push(p.bits);
    byLength.set(length, bits);
  }
  const [[length, bits], ...others] = [...byLength] as [[number, number[]], ...[number, number[]][]];
  const range = (b: number[]) => (b.length === 1 ? `${b[0]}` : `${Math.min(...b)}–${Math.max(...b)}`);
  const elsewhere = others.length
    ? ` (after ${others.map(([l, b]) => `${l - 1} at ${range(b)} bits`).join(', ')}, a different point)`
    : '';
  return (
    'The m41 center lies just outside the set: its orbit escapes after ' +
    `${length - 1} iterations at ${range(bits)} bits${elsewhere}, so its rows time ${length} points whatever` +
    ' maxiter is; the app reaches deeper iterations there by rebasing, not by a longer orbit.'
  );
}

const fmt = (ms: number) => (ms < 1 ? ms.toFixed(2) : ms < 10 ? ms.toFixed(1) : ms.toFixed(0));
const ratio = (a: number, b: number) => `${(a / b).toFixed(2)}×`;

async function main() {
  const ps = points();
  const all = tasks(ps);

  const loadBefore = loadavg()[0]!;

  // Node: gmp-wasm load (module import, wasm instantiate) once, cold
  const { binding: gmp, ...nodeLoad } = await loadGmpTimed();

  for (const t of warmupTasks()) runTask(gmp, t);
  console.log(`Node: ${ROUNDS} rounds of ${all.length} orbits…`);
  const node = fastest(
    rounds(all).map((t) => nodeTiming(gmp, t)),
    all.length,
  );

  // agreement at 10k iterations: mpz (same fixed point) and MPFR (rounded floats) against BigInt
  const agree = ps
    .filter((p) => p.maxiter === 10_000)
    .map((p) => {
      const big = computeOrbit(gmp, 'bigint', p.request).main;
      return {
        p,
        mpz: agreement(big, computeOrbit(gmp, 'mpz', p.request).main),
        mpfr: agreement(big, computeOrbit(gmp, 'mpfr', p.request).main),
      };
    });

  console.log('Chromium: module Worker…');
  const browser = await browserRun(warmupTasks(), rounds(all));
  const chrome = fastest(browser.results, all.length);
  const loadAfter = loadavg()[0]!;

  const size = gmpBundleKb();
  const gmpBest = (res: Timing[], i: number, key: 'ms' | 'cpuMs') =>
    Math.min(at(res, i, 'mpz')[key], at(res, i, 'mpfr')[key]);
  const lines: string[] = [];
  lines.push('# Reference orbit: native BigInt fixed point against gmp-wasm');
  lines.push('');
  lines.push(
    'Generated by `npm run bench:orbit` (`bench/orbit.ts`). Mandelbrot reference orbits (power 2, bailout 2) at',
    'the centers of `pub-seahorse-1e-14` and `pub-m41-1e-50`, with the fixed-point bits the app asks for at a',
    '640×360 view of each height (`pixelGeometry`). Engines: `bigint` = `referenceOrbit` (native BigInt fixed',
    `point, what the app runs); \`mpz\` = gmp-wasm ${gmpVersion()} GMP integers in the same fixed point (the`,
    'identical orbit); `mpfr` = gmp-wasm MPFR floats with bits + 2 significant bits. Each time covers the whole',
    `orbit, conversion to the extended-exponent arrays included, and is the fastest of ${ROUNDS} interleaved rounds.`,
    '',
    `This machine is shared (${cpus().length} cores, 1-minute load average ${loadBefore.toFixed(1)} at the start of`,
    `this run, ${loadAfter.toFixed(1)} at the end), so wall-clock times swing by 2× between runs. The`,
    'tables therefore give CPU time: process.cpuUsage in Node; in Chromium, the CPU ticks of its process tree',
    'around each orbit run in the Worker (10 ms resolution). "cpu speedup" = BigInt CPU time / fastest gmp-wasm',
    'CPU time, "wall speedup" the same in wall time; both shown where BigInt takes ≥ 5 ms (Node) or ≥ 100 ms',
    `(Chromium). ${m41Note(ps, node)}`,
  );
  lines.push('');
  lines.push('## gmp-wasm load and instantiate (wall time)');
  lines.push('');
  lines.push('| where | import ms | init (wasm compile + instantiate) ms |');
  lines.push('| --- | --- | --- |');
  lines.push(`| Node ${process.versions.node} | ${fmt(nodeLoad.importMs)} | ${fmt(nodeLoad.initMs)} |`);
  lines.push(
    `| Chromium ${browser.version} Worker (dev server, localhost) | ${fmt(browser.load.importMs)} | ${fmt(browser.load.initMs)} |`,
  );
  lines.push('');
  lines.push(
    `The package is ${size.raw} KB minified, ${size.gzip} KB gzipped (\`dist/index.esm.min.js\`, the wasm inlined`,
    'as base64): a deep view that used it would download that on top of the orbit worker.',
  );
  const tables = [
    { where: `Node ${process.versions.node}`, res: node, minMs: 5, tick: 0 },
    { where: `Chromium ${browser.version}, module Worker`, res: chrome, minMs: 100, tick: CLOCK_TICK_MS },
  ];
  for (const { where, res, minMs, tick } of tables) {
    const cpu = (ms: number) => (ms < tick ? `<${tick}` : fmt(ms));
    lines.push('');
    lines.push(`## Orbit CPU times, ${where}`);
    lines.push('');
    lines.push(
      '| center | view | bits | maxiter | orbit length | bigint ms | mpz ms | mpfr ms | cpu speedup | wall speedup |',
    );
    lines.push('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
    ps.forEach((p, i) => {
      const b = at(res, i, 'bigint');
      const shown = b.cpuMs >= minMs;
      const cpuSpeedup = shown ? ratio(b.cpuMs, gmpBest(res, i, 'cpuMs')) : '—';
      const wall = shown ? ratio(b.ms, gmpBest(res, i, 'ms')) : '—';
      lines.push(
        `| ${p.center} | ${p.view} | ${p.bits} | ${p.maxiter} | ${b.length} | ${cpu(b.cpuMs)} | ${cpu(at(res, i, 'mpz').cpuMs)} | ${cpu(at(res, i, 'mpfr').cpuMs)} | ${cpuSpeedup} | ${wall} |`,
      );
    });
  }
  lines.push('');
  lines.push('## Same orbit?');
  lines.push('');
  lines.push(
    'Each gmp-wasm orbit against the BigInt one at 10k iterations: the largest |ΔZ|/|Z| before the two part',
    '(|ΔZ|/|Z| > 2^-50), and where they part. mpz runs the same integer operations, so its points differ only in',
    'the last bit of the conversion to doubles (truncation against round-to-nearest). MPFR rounds differently',
    'from a fixed point truncation, so a chaotic orbit parts after enough iterations amplify ~2^-bits by the',
    'Lyapunov growth: the point where it parts rises with the bits, as it should.',
  );
  lines.push('');
  lines.push(
    '| center | view | bits | lengths (bigint, mpz, mpfr) | mpz max rel | mpz parts at | mpfr max rel | mpfr parts at |',
  );
  lines.push('| --- | --- | --- | --- | --- | --- | --- | --- |');
  const rel = (x: number) => (x === 0 ? '0' : `2^${Math.log2(x).toFixed(1)}`);
  const parts = (a: Agreement) => (a.partsAt < 0 ? 'never' : String(a.partsAt));
  for (const { p, mpz, mpfr } of agree) {
    lines.push(
      `| ${p.center} | ${p.view} | ${p.bits} | ${mpz.lengths[0]}, ${mpz.lengths[1]}, ${mpfr.lengths[1]} | ${rel(mpz.maxRel)} | ${parts(mpz)} | ${rel(mpfr.maxRel)} | ${parts(mpfr)} |`,
    );
  }

  // decision: CPU time in the Chromium Worker (where the app computes orbits) in the deciding range
  const deciding = ps
    .map((p, i) => ({ p, i }))
    .filter(
      ({ p, i }) =>
        DECIDING_VIEWS.includes(p.view) && p.maxiter === 100_000 && at(chrome, i, 'bigint').length > 50_000,
    );
  const speedups = (res: Timing[]) =>
    deciding.map(({ i }) => at(res, i, 'bigint').cpuMs / gmpBest(res, i, 'cpuMs'));
  const range = (xs: number[]) => `${Math.min(...xs).toFixed(2)}–${Math.max(...xs).toFixed(2)}×`;
  const inChrome = speedups(chrome);
  const meets = Math.min(...inChrome) >= SWITCH_SPEEDUP;
  lines.push('');
  lines.push('## Decision');
  lines.push('');
  lines.push(
    `In the range that matters (views ${DECIDING_VIEWS.join(', ')}, 100k-iteration orbits) the fastest gmp-wasm`,
    `engine runs at ${range(inChrome)} BigInt's speed (CPU time) in the Chromium Worker, where the app computes`,
    `orbits, and at ${range(speedups(node))} in Node ${process.versions.node}. The bar to switch was`,
    `${SWITCH_SPEEDUP}× in the browser: ${meets ? 'this run meets it, so the choice below should be revisited' : 'missed'}.`,
    `gmp-wasm would also cost a ${size.gzip} KB (gzipped) download and ${fmt(browser.load.initMs)} ms of wasm`,
    'instantiation per worker start. The app therefore keeps native BigInt fixed point',
    '(`precision/orbit/referenceOrbit.ts`): no wasm, no extra chunk, about the same speed. The gmp-wasm engines',
    'stay in the benchmark (`bench/orbitGmp.ts`, tested to give the same orbit in',
    '`bench/orbitGmp.test.ts`) so the comparison can be rerun as engines change.',
  );
  lines.push('');
  writeFileSync(resolve(import.meta.dirname, 'orbit.md'), lines.join('\n'));
  console.log('wrote bench/orbit.md');
}

main().catch((error: unknown) => {
  console.error(error);
  process.exitCode = 1;
});
