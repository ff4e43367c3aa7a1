/**
 * `npm run bench:deepfirst`: a deep view opened from a share link, as a new user opens it. From navigation
 * start: the first coarse image on the canvas (`chaos:deep-coarse`), split into its phases (app start, limit
 * probe, reference orbit, tables, first pass, paint), and the full frame; and the main thread meanwhile: its
 * long tasks, long animation frames and animation-frame gaps during the render. Cold is a fresh browser
 * context (nothing cached), warm the same link opened again in a new tab of that context.
 *
 *   npm run bench:deepfirst -- [--runs 2] [--size 1280x720] [--views 0,1] [--profile]
 *
 * `--profile` also prints, per long task, the functions the sampling profiler (CDP `Profiler`) saw running
 * in it (the profiler slows the page: its timings are not written).
 */
import { chromium, type BrowserContext, type CDPSession, type Page } from '@playwright/test';
import { ensureBuilt, outDir, serveApp } from '../cli/app.ts';
import { chromiumLaunchOptions } from '../cli/browser.ts';
import { encodeShareHash } from '../src/document/shareUrl.ts';
import { documentSchema, type ChaosDocument } from '../src/document/schema.ts';
import {
  readMainThread,
  recordMainThread,
  renderSpan,
  within,
  type LongEntry,
  type MainThread,
  type TimingEntry,
} from '../tests/support/mainThread.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';

interface View {
  readonly name: string;
  readonly scale: string;
  /** undefined: the default (auto) limit, chosen by the probe */
  readonly iterations: number | undefined;
  /** undefined: the seahorse valley point */
  readonly center?: readonly [string, string];
}

const VIEWS: readonly View[] = [
  { name: 'seahorse 1e-12, 5000 iterations', scale: '1e-12', iterations: 5000 },
  { name: 'seahorse 1e-14, auto limit', scale: '1e-14', iterations: undefined },
  { name: 'seahorse 1e-30, 50,000 iterations', scale: '1e-30', iterations: 50_000 },
  // the reference held by the attracting cycle of the period-2 bulb: orbit, tables and job run the whole limit
  {
    name: 'period-2 bulb 1e-30, 1,000,000 iterations',
    scale: '1e-30',
    iterations: 1_000_000,
    center: ['-1.0000000000000000000000000000012345', '0.05'],
  },
];

function flag(name: string): string | undefined {
  const k = process.argv.indexOf(`--${name}`);
  return k >= 0 ? process.argv[k + 1] : undefined;
}

const runs = Number(flag('runs') ?? 2);
/**
 * The rows by default; the million-iteration view (`--views 3`) is the browser test's
 * (`e2e/deepMainThread.spec.ts`), listed here for its tasks at other sizes.
 */
const only = flag('views')?.split(',').map(Number) ?? [0, 1, 2];
const [width, height] = (flag('size') ?? '1280x720').split('x').map(Number) as [number, number];
const profile = process.argv.includes('--profile');

function documentOf(view: View): ChaosDocument {
  return documentSchema.parse({
    keyframes: [
      {
        fractal: { type: 'mandelbrot', ...(view.iterations ? { iterations: view.iterations } : {}) },
        render: { method: 'complexPlot', center: view.center ?? SEAHORSE, scale: view.scale },
        shader: { type: 'smooth' },
      },
    ],
  });
}

interface Sample {
  readonly coarse: number;
  readonly full: number;
  readonly phases: Record<Phase, number>;
  /** the task that created the WebGL context (and three.js's renderer) */
  readonly contextTask: number;
  /** during the render: tasks from the renderer's start to the frame's end */
  readonly longestTask: number;
  readonly longestFrame: number;
  readonly longestGap: number;
  readonly tasksOver50: number;
  readonly limit: string;
  readonly thread: MainThread;
  readonly renderFrom: number;
  readonly renderTo: number;
}

const PHASES = [
  'modules',
  'app start',
  'limit probe',
  'renderer',
  'reference orbit',
  'tables',
  'first pass',
  'paint',
] as const;
type Phase = (typeof PHASES)[number];

const end = (e: TimingEntry): number => e.start + e.duration;

function phasesOf(timings: readonly TimingEntry[], coarse: TimingEntry): Record<Phase, number> {
  const first = (name: string) => timings.find((t) => t.name === name);
  const frame = first('chaos:full')!;
  const probe = first('chaos:limit-probe');
  const renderer = first('chaos:renderer-ready');
  const orbit = first('chaos:deep-orbit');
  const pass = timings.find(
    (t) => t.name === 'chaos:deep-pass' && (t.detail as { pass?: number } | null)?.pass === 1,
  );
  // each phase from the end of the one before: the gaps between them (module loads, scene) count in the later
  const appEnd = probe?.start ?? frame.start;
  const appStart = Math.min(appEnd, first('chaos:app-start')?.start ?? 0);
  const probeEnd = probe ? end(probe) : appEnd;
  const rendererEnd = Math.max(probeEnd, renderer?.start ?? probeEnd);
  const orbitEnd = orbit ? end(orbit) : rendererEnd;
  const passStart = pass?.start ?? orbitEnd;
  const passEnd = pass ? end(pass) : passStart;
  return {
    modules: appStart,
    'app start': appEnd - appStart,
    'limit probe': probeEnd - appEnd,
    renderer: rendererEnd - probeEnd,
    'reference orbit': orbitEnd - rendererEnd,
    tables: passStart - orbitEnd,
    'first pass': passEnd - passStart,
    paint: coarse.start - passEnd,
  };
}

/** Entries that start in [from, to). */
const starting = <T extends LongEntry>(entries: readonly T[], from: number, to: number): T[] =>
  entries.filter((e) => e.start >= from && e.start < to);

const longest = (entries: readonly LongEntry[]): number => Math.max(0, ...entries.map((e) => e.duration));

async function openLink(context: BrowserContext, url: string): Promise<Page> {
  const page = await context.newPage();
  await page.setViewportSize({ width, height });
  await recordMainThread(page);
  await page.goto(url);
  await page.waitForFunction(() => window.chaos !== undefined, undefined, { timeout: 120_000 });
  await page.evaluate(() => window.chaos!.whenRendered());
  return page;
}

async function sample(page: Page): Promise<Sample> {
  const thread = await readMainThread(page);
  const { timings } = thread;
  const coarse = timings.find((t) => t.name === 'chaos:deep-coarse');
  const full = timings.find((t) => t.name === 'chaos:full');
  if (!coarse || !full) throw new Error(`no coarse image or no full frame: ${timings.map((t) => t.name)}`);
  const ready = timings.find((t) => t.name === 'chaos:renderer-ready')?.start ?? full.start;
  const { from, to } = renderSpan(thread)!;
  const tasks = starting(thread.tasks, from, to);
  const contextTask = longest(within(thread.tasks, ready, ready));
  const limit = (await page.locator('.status-bar [data-field="limit"]').textContent()) ?? '?';
  return {
    coarse: coarse.start,
    full: to,
    phases: phasesOf(timings, coarse),
    contextTask,
    longestTask: longest(tasks),
    longestFrame: longest(starting(thread.frames, from, to)),
    longestGap: longest(starting(thread.gaps, from, to)),
    tasksOver50: tasks.length,
    limit,
    thread,
    renderFrom: from,
    renderTo: to,
  };
}

/** The app's last User Timing entry ending before `at`. */
function lastTiming(s: Sample, at: number): string {
  const before = s.thread.timings.filter((t) => t.start + t.duration <= at + 1).at(-1);
  return before ? `${before.name} ${JSON.stringify(before.detail)}` : 'none';
}

/** Frames of a render longer than this are listed with their scripts and their rendering update. */
const LISTED_FRAME_MS = 150;

/**
 * The long tasks of a sample's render, each with the app's last User Timing entry before it; and its
 * longest animation frames and gaps, with what ran in them: a gap with no long frame in it is the
 * compositor waiting (on the GPU process, on a starved core), not the page's own scripts.
 */
function describeLong(s: Sample): string[] {
  const tasks = starting(s.thread.tasks, s.renderFrom, s.renderTo).map(
    (task) =>
      `  task at ${task.start.toFixed(0)} ms, ${task.duration.toFixed(0)} ms, after ${lastTiming(s, task.start)}`,
  );
  const frames = starting(s.thread.frames, s.renderFrom, s.renderTo)
    .filter((f) => f.duration > LISTED_FRAME_MS)
    .map((f) => {
      const scripts = [...f.scripts]
        .sort((a, b) => b.duration - a.duration)
        .slice(0, 3)
        .map((x) => `${x.invoker} ${x.source} ${x.duration.toFixed(0)}`)
        .join('; ');
      return (
        `  frame at ${f.start.toFixed(0)} ms, ${f.duration.toFixed(0)} ms (rendering ${f.rendering.toFixed(0)}, ` +
        `style and layout ${f.styleAndLayout.toFixed(0)}), after ${lastTiming(s, f.start)}: ${scripts || 'no script'}`
      );
    });
  const gaps = starting(s.thread.gaps, s.renderFrom, s.renderTo)
    .filter((g) => g.duration > LISTED_FRAME_MS)
    .map(
      (g) =>
        `  gap at ${g.start.toFixed(0)} ms, ${g.duration.toFixed(0)} ms, after ${lastTiming(s, g.start)}`,
    );
  return [...tasks, ...frames, ...gaps];
}

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string; lineNumber: number; columnNumber: number };
}
interface Profile {
  nodes: ProfileNode[];
  startTime: number;
  samples: number[];
  timeDeltas: number[];
}

/** Per long task, the functions the profiler sampled most in it (self time). */
async function profiled(context: BrowserContext, url: string): Promise<string[]> {
  const page = await context.newPage();
  await page.setViewportSize({ width, height });
  await recordMainThread(page);
  // a document of the app's origin first: the profiler then follows the navigation in the same process
  await page.goto(new URL('/manifest.webmanifest', url).href).catch(() => undefined);
  const cdp: CDPSession = await context.newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 500 });
  await cdp.send('Profiler.start');
  const startedAt = await page.evaluate(() => performance.timeOrigin + performance.now());
  await page.goto(url);
  await page.waitForFunction(() => window.chaos !== undefined, undefined, { timeout: 120_000 });
  await page.evaluate(() => window.chaos!.whenRendered());
  const { profile } = (await cdp.send('Profiler.stop')) as { profile: Profile };
  const thread = await readMainThread(page);
  await page.close();
  const nodes = new Map(profile.nodes.map((n) => [n.id, n]));
  // sample times as epoch ms
  const times: number[] = [];
  let t = profile.startTime;
  for (const d of profile.timeDeltas) {
    t += d;
    times.push(startedAt + (t - profile.startTime) / 1000);
  }
  const lines: string[] = [];
  for (const task of thread.tasks) {
    const from = thread.origin + task.start;
    const to = from + task.duration;
    const self = new Map<string, number>();
    for (let k = 0; k < times.length; k++) {
      if (times[k]! < from || times[k]! > to) continue;
      const frame = nodes.get(profile.samples[k]!)!.callFrame;
      const file = frame.url.split('/').pop() ?? '';
      const key = `${frame.functionName || '(anonymous)'} ${file}:${frame.lineNumber + 1}:${frame.columnNumber + 1}`;
      const dt = (profile.timeDeltas[k + 1] ?? 0) / 1000;
      self.set(key, (self.get(key) ?? 0) + dt);
    }
    const top = [...self.entries()]
      .sort((a, b) => b[1] - a[1])
      .slice(0, 6)
      .map(([key, ms]) => `${key} ${ms.toFixed(0)}`)
      .join('; ');
    lines.push(`  task at ${task.start.toFixed(0)} ms, ${task.duration.toFixed(0)} ms: ${top}`);
  }
  return lines;
}

const fmt = (ms: number): string => (ms / 1000).toFixed(2);

async function main(): Promise<void> {
  const dir = outDir();
  await ensureBuilt(dir);
  const app = await serveApp(dir);
  const browser = await chromium.launch(chromiumLaunchOptions());
  const rows: string[] = [];
  try {
    for (const view of VIEWS.filter((_, k) => only.includes(k))) {
      const url = `${app.url}/${encodeShareHash(documentOf(view))}`;
      if (profile) {
        const context = await browser.newContext();
        console.log(`${view.name}: long tasks, profiled`);
        for (const line of await profiled(context, url)) console.log(line);
        await context.close();
        continue;
      }
      const cold: Sample[] = [];
      const warm: Sample[] = [];
      for (let r = 0; r < runs; r++) {
        const context = await browser.newContext();
        for (const into of [cold, warm]) {
          const page = await openLink(context, url);
          const s = await sample(page);
          into.push(s);
          await page.close();
          const kind = into === cold ? 'cold' : 'warm';
          console.log(
            `${view.name} ${kind}: coarse ${fmt(s.coarse)} s, full ${fmt(s.full)} s, limit ${s.limit}, ` +
              `context task ${s.contextTask.toFixed(0)} ms, longest task ${s.longestTask.toFixed(0)} ms (${s.tasksOver50} over 50), ` +
              `frame ${s.longestFrame.toFixed(0)} ms, gap ${s.longestGap.toFixed(0)} ms; ` +
              PHASES.map((p) => `${p} ${s.phases[p].toFixed(0)}`).join(', '),
          );
          for (const line of describeLong(s)) console.log(line);
        }
        await context.close();
      }
      for (const [kind, samples] of [
        ['cold', cold],
        ['warm', warm],
      ] as const) {
        const m = (f: (s: Sample) => number) => median(samples.map(f));
        const tasks = samples.flatMap((s) =>
          starting(s.thread.tasks, s.renderFrom, s.renderTo).map((t) => t.duration.toFixed(0)),
        );
        rows.push(
          `| ${view.name} | ${kind} | ${samples[0]!.limit} | **${fmt(m((s) => s.coarse))}** | ` +
            PHASES.map((p) => fmt(m((s) => s.phases[p]))).join(' | ') +
            ` | ${fmt(m((s) => s.full))} | ${m((s) => s.contextTask).toFixed(0)} | ` +
            `${m((s) => s.longestTask).toFixed(0)} | ${m((s) => s.tasksOver50).toFixed(0)} | ` +
            `${m((s) => s.longestFrame).toFixed(0)} | ${m((s) => s.longestGap).toFixed(0)} | ` +
            `${tasks.join(', ') || '–'} |`,
        );
      }
    }
  } finally {
    await browser.close();
    await app.close();
  }
  if (profile) return;
  const markdown = [
    '## Deep view from a share link: first coarse image and main-thread tasks (`npm run bench:deepfirst`)',
    '',
    `The app opened at a ${width}×${height} viewport from a share link (smooth coloring), median of ${runs} runs; ` +
      'times in seconds from navigation start. Cold: a fresh browser context; warm: the same link in a new tab ' +
      'of it. The first coarse image is `chaos:deep-coarse` (the first pass colored on the canvas); its phases ' +
      "run each from the end of the one before (modules: navigation to the app's first line, the page and its " +
      'modules loaded and run; app start: from there to the first frame asked for, the document read and the ' +
      'view made; limit probe: the wait for a probe of the limit, where the frame waited for one (a deep view ' +
      'starts at a provisional limit, its auto probe beside the frame); renderer: the WebGL context and three.js, ' +
      "which the first pass waits for; reference orbit: the orbit's time past the renderer, beside which it " +
      'starts; tables: orbit to the first pass, the BLA tables and the job sent to the ' +
      'workers; paint: the first pass to the colored image). Context task: ms of the one task that creates the ' +
      'WebGL context. Longest task, long animation frame and gap between animation frames: ms, of those ' +
      "starting from the render's start (the renderer made, past any probe waited for) to the end of the first " +
      'full frame, against the 50 ms the main thread may hold (over 50 ms: how many tasks were longer); the ' +
      'last column lists every long task there, all runs.',
    '',
    `| view | | limit | first coarse | ${PHASES.join(' | ')} | full frame | context task | longest task | over 50 ms | longest frame | longest gap | long tasks |`,
    `|---|---|---|---|${PHASES.map(() => '---|').join('')}---|---|---|---|---|---|---|`,
    ...rows,
  ].join('\n');
  writeSection('bench/results.md', 'deepfirst', markdown);
  console.log(markdown);
}

await main();
