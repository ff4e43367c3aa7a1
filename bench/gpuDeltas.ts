/**
 * `npx tsx bench/gpuDeltas.ts`: where the time of the GPU delta path (forced `perturbation`, float32 deltas)
 * goes on the GPU it runs on (a software rasterizer's shader cores are the CPU's), against the float32 plot
 * of the same view and iteration count.
 *
 * The view: the seahorse target at view height 1e-12, 5000 iterations (the accuracy benchmark's
 * target-seahorse-1e-12). Three parts, all in one run:
 * - the modes side by side at 640×360 in one page (the best of `--reps` renders each): render time, the GPU
 *   process's CPU time (SwiftShader runs there; it moves less with the machine's load than wall time does),
 *   the mean count a pixel iterates, and the ratios;
 * - variants at 160×90, each built into its own folder with one part of the pass changed (the loop body a
 *   bare float32 iteration, passes a tile long, no backward error, no derivative, no BLA, coarser BLA
 *   lookups) or one orbit fetch added: what that part costs, as the change of the GPU process's CPU time
 *   against the unchanged program built the same way; a variant's counts may differ (no BLA iterates more
 *   steps), only its time is read;
 * - the loop's steps from the float32 mirror of the pass (`precision/kernels/pixelMirror.ts`) on a grid of
 *   the view: iterations, BLA skips, rebases, and the iterations after δ came within a few bits of z.
 *
 *   npx tsx bench/gpuDeltas.ts             prints; --write also writes the `gpudeltas` section of results.md
 *   npx tsx bench/gpuDeltas.ts --reps 3    renders per mode and variant (default 2)
 *   npx tsx bench/gpuDeltas.ts --no-variants
 */
import { readdirSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import type { Page } from '@playwright/test';
import { build, type Plugin } from 'vite';
import { ROOT, withRenderPage } from '../cli/app.ts';
import { caseDocument, caseOrbit, seahorseTarget, type CaseView } from '../tests/support/referenceCases.ts';
import { perturbPixel } from '../src/precision/kernels/pixelMirror.ts';
import { pixelOffset } from '../src/precision/pipeline/view.ts';
import { viewBla } from '../src/precision/bla/linearBla.ts';
import { EVICT_ORBIT } from './accuracyBrowser.ts';
import { writeSection } from './results.ts';
import { ownCases } from './accuracyCases.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';

const args = process.argv.slice(2);
const REPS = Number(args[args.indexOf('--reps') + 1] ?? 2) || 2;
const WRITE = args.includes('--write');
const VARIANTS = !args.includes('--no-variants');

interface Outcome {
  readonly renderMs: number;
  readonly cpuS: number | undefined;
  readonly precision: string;
  readonly meanCount: number;
  readonly iterateMs?: number;
  readonly readbackMs?: number;
  readonly corrected?: number;
  /** counts at the accuracy benchmark's samples of the view (when it has them) */
  readonly samples: readonly number[];
}

/** CPU seconds of this process's Chromium GPU processes (Linux /proc), or undefined elsewhere. */
function gpuProcessCpuS(): number | undefined {
  let entries: string[];
  try {
    entries = readdirSync('/proc').filter((d) => /^\d+$/.test(d));
  } catch {
    return undefined;
  }
  const parent = new Map<number, number>();
  const ticks = new Map<number, number>();
  const gpu: number[] = [];
  for (const d of entries) {
    try {
      const stat = readFileSync(`/proc/${d}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      parent.set(Number(d), Number(fields[1]));
      // utime + stime, fields 14 and 15 of stat
      ticks.set(Number(d), Number(fields[11]) + Number(fields[12]));
      if (readFileSync(`/proc/${d}/cmdline`, 'utf8').includes('--type=gpu-process')) gpu.push(Number(d));
    } catch {
      // the process ended meanwhile
    }
  }
  let total = 0;
  for (const g of gpu) {
    let p = g;
    for (let k = 0; k < 8 && p > 1 && p !== process.pid; k++) p = parent.get(p) ?? 0;
    // the clock ticks of /proc are 1/100 s on Linux
    if (p === process.pid) total += ticks.get(g)! / 100;
  }
  return total;
}

async function renderOnce(
  page: Page,
  view: CaseView,
  precision: string,
  pixels: readonly number[] = [],
): Promise<Outcome> {
  await page.evaluate(async (text) => {
    await window.chaosRender!.raw(text, { precision: 'perturbation' });
  }, JSON.stringify(EVICT_ORBIT));
  const cpu0 = gpuProcessCpuS();
  const r = await page.evaluate(
    async ({ text, p, maxiter, idx }) => {
      const out = await window.chaosRender!.raw(text, { precision: p });
      if (!out.ok) return { error: out.error };
      const binary = atob(out.base64);
      const bytes = new Uint8Array(binary.length);
      for (let k = 0; k < binary.length; k++) bytes[k] = binary.charCodeAt(k);
      const data = new DataView(bytes.buffer);
      let sum = 0;
      const n = bytes.length / 8;
      for (let q = 0; q < n; q++) {
        const count = data.getFloat32(8 * q, true);
        sum += count < 0 ? maxiter : count;
      }
      return {
        renderMs: out.renderMs,
        precision: out.precision,
        meanCount: sum / n,
        samples: idx.map((q) => data.getFloat32(8 * q, true)),
        ...(out.deep ? { iterateMs: out.deep.iterateMs, readbackMs: out.deep.readbackMs } : {}),
        ...(out.corrected === undefined ? {} : { corrected: out.corrected }),
      };
    },
    { text: JSON.stringify(caseDocument(view)), p: precision, maxiter: view.maxiter, idx: [...pixels] },
  );
  const cpu1 = gpuProcessCpuS();
  if ('error' in r) throw new Error(`${precision}: ${r.error}`);
  return { ...r, cpuS: cpu0 === undefined || cpu1 === undefined ? undefined : cpu1 - cpu0 };
}

/** The best of `reps` renders (least render time; least CPU time apart). */
async function best(
  page: Page,
  view: CaseView,
  precision: string,
  reps: number,
  pixels: readonly number[] = [],
): Promise<Outcome> {
  const runs: Outcome[] = [];
  for (let k = 0; k < reps; k++) runs.push(await renderOnce(page, view, precision, pixels));
  // a repeated render the page answers from the frame it kept (no iteration) does not count
  const iterated = runs.filter((r) => r.renderMs >= 1);
  const counted = iterated.length ? iterated : runs;
  const least = counted.reduce((a, b) => (b.renderMs < a.renderMs ? b : a));
  const cpus = counted.map((r) => r.cpuS).filter((c): c is number => c !== undefined);
  return { ...least, cpuS: cpus.length ? Math.min(...cpus) : undefined };
}

interface Variant {
  readonly name: string;
  readonly what: string;
  /** file under src/ → [text, replacement] pairs */
  readonly edits: Readonly<Record<string, readonly (readonly [string, string])[]>>;
}

const PERTURBATION = 'shaders/deep/perturbation.glsl';
const BETA: readonly [string, string] = [
  '  float b = k * D_U * dl_pixels2(x, y, D);\n  return min(beta2 + b * b, 1e30);',
  '  return beta2;',
];
const VARIANT_LIST: readonly Variant[] = [
  { name: 'unchanged', what: 'the program as it is', edits: {} },
  {
    name: 'loop-body-float32',
    what: "each step a bare float32 z² + c (the passes, the state and the loop's frame kept)",
    edits: {
      [PERTURBATION]: [
        [
          '    if (escaped || it >= f_iterations) break;\n    int entry;',
          '    if (escaped || it >= f_iterations) break;\n    {\n      vec2 zz = dl_vec(w);\n' +
            '      zz = vec2(zz.x * zz.x - zz.y * zz.y, 2.0 * zz.x * zz.y) + vec2(-0.7436439, 0.1318259);\n' +
            '      w = zz;\n      it++;\n      r2 = dot(zz, zz);\n' +
            '      if (r2 > f_bailout2) {\n        escaped = true;\n        break;\n      }\n      continue;\n    }\n    int entry;',
        ],
      ],
    },
  },
  {
    name: 'one-pass-a-tile',
    what: 'passes as long as a tile needs (no watchdog budget)',
    edits: {
      'renderers/webgl2/deepRenderer.ts': [
        [
          '  const budget = (): number => tileBudget ?? pace.budget();',
          '  const budget = (): number => 1e12;',
        ],
      ],
    },
  },
  { name: 'no-beta', what: 'backward error β not accumulated', edits: { [PERTURBATION]: [BETA] } },
  {
    name: 'no-beta-no-derivative',
    what: 'neither β nor the derivative D = dz/dc iterated',
    edits: {
      [PERTURBATION]: [
        BETA,
        [
          'Deriv derivativeStep(vec2 z, Deriv D) {\n',
          'Deriv derivativeStep(vec2 z, Deriv D) {\n  return D;\n',
        ],
      ],
    },
  },
  {
    name: 'orbit-fetch-twice',
    what: 'one more orbit texel fetched per step (its .w, always 0, added)',
    edits: {
      [PERTURBATION]: [
        [
          '  vec4 t = texelFetch(d_orbit, d_texel(k), 0);',
          '  vec4 t = texelFetch(d_orbit, d_texel(k), 0);\n  t.x += texelFetch(d_orbit, d_texel(k + 1), 0).w;',
        ],
      ],
    },
  },
  {
    name: 'no-bla',
    what: 'no BLA code (every iteration a perturbation step: more steps)',
    edits: { [PERTURBATION]: [['  if (m < 1 || levels == 0 ||', '  if (true || m < 1 || levels == 0 ||']] },
  },
  {
    name: 'bla-lookups-from-16',
    what: 'BLA lookups only where 16 divides m − 1, skips of 16 iterations and more',
    edits: {
      [PERTURBATION]: [
        [
          '(s & ((1 << D_BLA_MIN_LEVEL) - 1)) != 0) return 0;',
          '(s & ((1 << (D_BLA_MIN_LEVEL + 2)) - 1)) != 0) return 0;',
        ],
        ['  for (int k = 0; k < D_BLA_MAX_LEVELS; k++) {', '  for (int k = 2; k < D_BLA_MAX_LEVELS; k++) {'],
      ],
    },
  },
];

/** Serves the files of `edits` (paths under src/) with their texts replaced; the sources stay as they are. */
function variantPlugin(edits: Variant['edits']): Plugin {
  const src = resolve(ROOT, 'src');
  return {
    name: 'gpu-deltas-variant',
    enforce: 'pre',
    load(id) {
      const [file, query] = id.split('?');
      if (!file!.startsWith(src)) return null;
      const path = file!.slice(src.length + 1);
      const pairs = edits[path];
      if (!pairs || (query !== undefined && query !== 'raw')) return null;
      let text = readFileSync(file!, 'utf8');
      for (const [from, to] of pairs) {
        if (!text.includes(from)) throw new Error(`variant: ${path} no longer holds ${JSON.stringify(from)}`);
        text = text.replace(from, to);
      }
      return query === 'raw' ? `export default ${JSON.stringify(text)};` : text;
    },
  };
}

async function buildVariant(v: Variant): Promise<string> {
  const dir = resolve(ROOT, `dist-gpudeltas-${v.name}`);
  await build({
    root: ROOT,
    logLevel: 'silent',
    plugins: [variantPlugin(v.edits)],
    build: { outDir: dir, emptyOutDir: true },
  });
  return dir;
}

/** The float32 mirror's loop steps on a grid of `view` (every `stride`th pixel each way). */
function mirrorTally(view: CaseView, stride: number) {
  const { view: deepView, geometry, orbit, params } = caseOrbit(view);
  // the tables serve the image's half diagonal, as a frame's do
  const logMaxDc = Math.log2(Math.hypot(view.width / 2, view.height / 2) * geometry.mant) + geometry.exp;
  const bla = viewBla(orbit, params.plane === 'parameter', params.power, logMaxDc);
  const t = { pixels: 0, iterations: 0, steps: 0, skips: 0, rebases: 0, departed: 0, flagged: 0 };
  for (let j = stride >> 1; j < view.height; j += stride)
    for (let i = stride >> 1; i < view.width; i += stride) {
      const dc = pixelOffset(deepView, geometry, i, j);
      const r = perturbPixel(orbit, params, dc, 'f32', {
        bla: bla.tables,
        pixel: { mant: geometry.mant, exp: geometry.exp },
      });
      t.pixels++;
      t.iterations += r.count < 0 ? view.maxiter : r.count;
      t.steps += r.steps;
      t.skips += r.skips;
      t.rebases += r.rebases;
      t.departed += r.departed;
      if (r.unreliable) t.flagged++;
    }
  return t;
}

function s(ms: number): string {
  return (ms / 1000).toFixed(2);
}

function pct(x: number, digits = 0): string {
  return `${(100 * x).toFixed(digits)} %`;
}

async function main(): Promise<void> {
  const full = seahorseTarget(640, 360);
  // the accuracy benchmark's samples of this view, with their double-delta counts
  const samples = ownCases().find((c) => c.id === 'target-seahorse-1e-12')!.samples;
  const pixels = samples.map((p) => p.j * full.width + p.i);
  const small = seahorseTarget(160, 90);
  const lines: string[] = [];
  const log = (line: string): void => {
    console.log(line);
  };

  const unchanged = await buildVariant(VARIANT_LIST[0]!);
  const { modes, device } = await withRenderPage(async (page) => {
    const device = await page.evaluate(() => {
      const gl = new OffscreenCanvas(1, 1).getContext('webgl2');
      const ext = gl?.getExtension('WEBGL_debug_renderer_info');
      return gl ? String(gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER)) : 'no WebGL2';
    });
    const modes: Record<string, Outcome> = {};
    // warm: each program compiled and drawn once before it is timed (the plot at the frame's size)
    await renderOnce(page, full, 'f32');
    await renderOnce(page, seahorseTarget(64, 36), 'perturbation');
    for (const p of ['f32', 'perturbation', 'perturbation-f64']) {
      modes[p] = await best(page, full, p, REPS, pixels);
      const m = modes[p];
      log(
        `${p}: ${s(m.renderMs)} s, GPU process ${m.cpuS?.toFixed(2) ?? '–'} s CPU, mean count ${m.meanCount.toFixed(0)}`,
      );
    }
    return { modes, device };
  }, unchanged);
  const f32 = modes.f32!;
  const gpu = modes.perturbation!;
  const cpu = modes['perturbation-f64']!;
  const perIteration = (o: Outcome): number => o.renderMs / o.meanCount;
  const offByMoreThanOne = (o: Outcome): string =>
    pct(1 - compareCounts(samples, (_s, k) => o.samples[k]!).within1, 1);

  lines.push(
    '## GPU deltas against the float32 plot (`npx tsx bench/gpuDeltas.ts`)',
    '',
    `${device}; seahorse −0.7436438870371587… + 0.1318259043052120… i, view height 1e-12, 5000 iterations, ` +
      `640×360, the best of ${REPS} renders each in one page (after a warm-up render of each program).`,
    '',
    '| mode | render s | GPU process CPU s | mean count a pixel | render / f32 | per pixel-iteration / f32 | samples off by more than one |',
    '| --- | ---: | ---: | ---: | ---: | ---: | ---: |',
    ...(
      [
        ['f32 (float32 plot: the whole view is one float32 point)', f32],
        ['perturbation (float32 deltas on the GPU)', gpu],
        ['perturbation-f64 (double deltas, CPU workers)', cpu],
      ] as const
    ).map(
      ([name, o]) =>
        `| ${name} | ${s(o.renderMs)} | ${o.cpuS?.toFixed(2) ?? '–'} | ${o.meanCount.toFixed(0)} | ` +
        `${(o.renderMs / f32.renderMs).toFixed(1)}× | ${(perIteration(o) / perIteration(f32)).toFixed(1)}× | ` +
        `${offByMoreThanOne(o)} |`,
    ),
    '',
    `Of the GPU delta render, the delta passes take ${s(gpu.iterateMs ?? 0)} s and reading their channels back ` +
      `${s(gpu.readbackMs ?? 0)} s; ${gpu.corrected ?? 0} pixels were recomputed on the CPU. The float32 plot ` +
      "iterates fewer counts a pixel: float32 holds one point of this view, and its count is not the pixels'. " +
      'Double deltas run in CPU workers, not in the GPU process.',
  );

  if (VARIANTS) {
    const rows: { v: Variant; o: Outcome }[] = [];
    for (const v of VARIANT_LIST) {
      const dir = await buildVariant(v);
      const o = await withRenderPage(async (page) => {
        await renderOnce(page, seahorseTarget(64, 36), 'perturbation');
        return best(page, small, 'perturbation', REPS);
      }, dir);
      log(`variant ${v.name}: ${s(o.renderMs)} s, GPU process ${o.cpuS?.toFixed(2) ?? '–'} s CPU`);
      rows.push({ v, o });
    }
    const base = rows[0]!.o;
    const share = (o: Outcome): string =>
      o.cpuS === undefined || base.cpuS === undefined ? '–' : pct((base.cpuS - o.cpuS) / base.cpuS);
    lines.push(
      '',
      `Variants, forced perturbation at 160×90 (the same view), the best of ${REPS} each; the share is ` +
        'the GPU process CPU time the change saves against the unchanged program (negative: costs):',
      '',
      '| variant | what changes | render s | GPU process CPU s | share saved |',
      '| --- | --- | ---: | ---: | ---: |',
      ...rows.map(
        ({ v, o }) =>
          `| ${v.name} | ${v.what} | ${s(o.renderMs)} | ${o.cpuS?.toFixed(2) ?? '–'} | ${v === rows[0]!.v ? '–' : share(o)} |`,
      ),
    );
  }

  const stride = 8;
  const t = mirrorTally(full, stride);
  lines.push(
    '',
    `Loop steps of the float32 pass (its CPU mirror, every ${stride}th pixel each way, ${t.pixels} pixels): ` +
      `${(t.iterations / t.pixels).toFixed(0)} iterations a pixel in ${(t.steps / t.pixels).toFixed(0)} steps, ` +
      `${(t.skips / t.pixels).toFixed(1)} of them BLA skips covering ` +
      `${pct((t.iterations - (t.steps - t.skips)) / t.iterations)} of the iterations; ` +
      `${(t.rebases / t.pixels).toFixed(1)} rebases a pixel; ${pct(t.departed / Math.max(1, t.steps - t.skips))} ` +
      `of the single steps after δ came within a few bits of z (|δ| > |Z|/16), where the double-delta kernel ` +
      `iterates z directly; ${t.flagged} pixels flagged.`,
  );

  const markdown = lines.join('\n');
  console.log(`\n${markdown}`);
  if (WRITE) writeSection(resolve(ROOT, 'bench/results.md'), 'gpudeltas', markdown);
}

await main();
