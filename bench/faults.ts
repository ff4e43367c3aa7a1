/**
 * Fault benchmarks (the whole runs the fault suite samples): PNG exports of 8000², 16000² and 32000² pixels
 * streamed from render.html to a file, each checked as a valid PNG afterwards, with wall time and the peak
 * memory of the browser's processes and of this one; and the responsiveness of the app page during whole
 * renders (longest animation-frame gap, long animation frame and task, pointer-move latency). Writes
 * bench/results.md's `faults` section (a part run, `--exports-only` or `--renders-only`, writes its own
 * section). `npm run bench:faults [-- --sizes 8000,16000]`; `--small-3d` watches the 3D render in a 640×400
 * viewport (a quarter of the pixels), labelled so.
 */
import { mkdtempSync, readdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { open } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type Browser, type Page } from '@playwright/test';
import { ensureBuilt, outDir, renderApiReady, serveApp } from '../cli/app.ts';
import { chromiumLaunchOptions } from '../cli/browser.ts';
import {
  bulbDocument,
  deepDocument,
  median,
  planeDocument,
  moveInput,
  startProbe,
  stopProbe,
} from '../tests/support/faultKit.ts';
import { readPngFile } from '../tests/support/pngFile.ts';
import { writeSection } from './results.ts';

const args = process.argv.slice(2);
const sizesArg = args[args.indexOf('--sizes') + 1];
const SIZES = args.includes('--sizes') && sizesArg ? sizesArg.split(',').map(Number) : [8000, 16000, 32000];
const SKIP_RESPONSIVENESS = args.includes('--exports-only');
const SKIP_EXPORTS = args.includes('--renders-only');
/** The viewport of the 2D and deep rows, and of the 3D row unless `--small-3d` asks for a quarter of it. */
const VIEWPORT = { width: 1280, height: 800 };
const BULB_VIEWPORT = args.includes('--small-3d') ? { width: 640, height: 400 } : VIEWPORT;

/** Proportional set size of one process, bytes (0 once it is gone). */
function pss(pid: number): number {
  try {
    const match = /^Pss:\s+(\d+) kB/m.exec(readFileSync(`/proc/${pid}/smaps_rollup`, 'utf8'));
    return Number(match?.[1] ?? 0) * 1024;
  } catch {
    return 0;
  }
}

/**
 * Memory of a process and all its descendants, bytes (Linux /proc): the sum of their proportional set sizes,
 * so pages the browser's processes share are counted once, not once per process.
 */
function treeMemory(root: number): number {
  const children = new Map<number, number[]>();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      const stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
      const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      children.set(ppid, [...(children.get(ppid) ?? []), Number(entry)]);
    } catch {
      // the process ended while being read
    }
  }
  let total = 0;
  const stack = [root];
  while (stack.length) {
    const pid = stack.pop()!;
    total += pss(pid);
    stack.push(...(children.get(pid) ?? []));
  }
  return total;
}

interface ExportRow {
  size: number;
  ok: boolean;
  ms: number;
  renderMs: number;
  browserPeak: number;
  nodePeak: number;
  fileBytes: number;
  note: string;
  maxFrameGap: number;
  task: number;
  inputMedian: number;
}

async function exportRow(browser: Browser, url: string, size: number, dir: string): Promise<ExportRow> {
  const page = await browser.newPage();
  await page.goto(`${url}/render.html`);
  await renderApiReady(page);
  const path = join(dir, `export-${size}.png`);
  const file = await open(path, 'w');
  await page.exposeFunction('benchSink', async (base64: string) => {
    await file.write(Buffer.from(base64, 'base64'));
  });
  let browserPeak = 0;
  let nodePeak = 0;
  const sample = () => {
    // the browser's processes are this one's descendants
    const all = treeMemory(process.pid);
    const own = pss(process.pid);
    browserPeak = Math.max(browserPeak, all - own);
    nodePeak = Math.max(nodePeak, own);
  };
  const timer = setInterval(sample, 200);
  const doc = JSON.stringify({ settings: { width: size, height: size }, keyframes: [{}] });
  await startProbe(page);
  const start = performance.now();
  const rendering = page.evaluate((d) => window.chaosRender!.pngTo(d, 'benchSink'), doc);
  let finished = false;
  void rendering.finally(() => (finished = true));
  while (!finished) await moveInput(page, 1000);
  const result = await rendering;
  const ms = performance.now() - start;
  const probe = await stopProbe(page);
  clearInterval(timer);
  sample();
  await file.close();
  await page.close();
  let note = '';
  let ok = result.ok;
  if (result.ok) {
    try {
      const info = await readPngFile(path);
      note = `valid PNG ${info.width}×${info.height}, ${info.idatChunks} IDAT chunks`;
      ok = info.width === size && info.height === size;
    } catch (error) {
      ok = false;
      note = (error as Error).message;
    }
  } else note = result.error;
  const fileBytes = statSync(path).size;
  rmSync(path, { force: true });
  return {
    size,
    ok,
    ms,
    renderMs: result.ok ? result.renderMs : 0,
    browserPeak,
    nodePeak,
    fileBytes,
    note,
    maxFrameGap: probe.maxFrameGap,
    task: probe.longestTask,
    inputMedian: median(probe.inputMs),
  };
}

interface ResponsivenessRow {
  scene: string;
  ms: number;
  maxFrameGap: number;
  loaf: number;
  task: number;
  inputMedian: number;
  presses: number;
}

async function responsivenessRow(
  page: Page,
  url: string,
  scene: string,
  doc: unknown,
): Promise<ResponsivenessRow> {
  await page.goto(`${url}/`);
  await page.waitForFunction(() => window.chaos !== undefined);
  await page.evaluate(() => window.chaos!.whenRendered());
  await startProbe(page);
  const start = performance.now();
  await page.evaluate((d) => window.chaos!.setDocument(d), doc);
  const done = page.evaluate(() => window.chaos!.whenRendered());
  let finished = false;
  void done.then(() => (finished = true));
  while (!finished) await moveInput(page, 1000);
  const ms = performance.now() - start;
  const r = await stopProbe(page);
  return {
    scene,
    ms,
    maxFrameGap: r.maxFrameGap,
    loaf: r.longestLoaf,
    task: r.longestTask,
    inputMedian: median(r.inputMs),
    presses: r.inputMs.length,
  };
}

const mb = (bytes: number) => `${(bytes / 2 ** 20).toFixed(0)} MB`;

async function main(): Promise<void> {
  const dir = outDir();
  await ensureBuilt(dir);
  const app = await serveApp(dir);
  const work = mkdtempSync(join(tmpdir(), 'chaos-faults-'));
  const browser = await chromium.launch({ ...chromiumLaunchOptions(), headless: true });
  const exports: ExportRow[] = [];
  const responsiveness: ResponsivenessRow[] = [];
  try {
    for (const size of SKIP_EXPORTS ? [] : SIZES) {
      const row = await exportRow(browser, app.url, size, work);
      console.log(JSON.stringify(row));
      exports.push(row);
    }
    if (!SKIP_RESPONSIVENESS) {
      const bulbSize = `${BULB_VIEWPORT.width}×${BULB_VIEWPORT.height}`;
      for (const [scene, doc, viewport] of [
        ['2D, 20000 iterations', planeDocument(20_000), VIEWPORT],
        ['deep (perturbation)', deepDocument(), VIEWPORT],
        [
          `3D, default Mandelbulb, 16 samples${BULB_VIEWPORT === VIEWPORT ? '' : `, ${bulbSize} viewport`}`,
          bulbDocument(BULB_VIEWPORT.width, BULB_VIEWPORT.height),
          BULB_VIEWPORT,
        ],
      ] as const) {
        const context = await browser.newContext({ viewport });
        const page = await context.newPage();
        page.setDefaultTimeout(0);
        const row = await responsivenessRow(page, app.url, scene, doc);
        console.log(JSON.stringify(row));
        responsiveness.push(row);
        await context.close();
      }
    }
  } finally {
    await browser.close();
    await app.close();
    rmSync(work, { recursive: true, force: true });
  }
  const lines = [
    SKIP_EXPORTS
      ? '## Faults: long renders (`npm run bench:faults -- --renders-only`)'
      : '## Faults: huge exports and long renders (`npm run bench:faults`)',
    '',
    `Run ${new Date().toISOString()}, headless Chromium with SwiftShader, on a machine shared with other jobs (timings noisy).`,
  ];
  if (exports.length) {
    lines.push(
      '',
      'Exports: the default scene as a PNG streamed band by band from render.html into a file (`pngTo`), then read ' +
        'back and checked (every CRC, every row) by an independent decoder; peak memory is the proportional set ' +
        'size (PSS: shared pages divided among the processes sharing them) of all the browser\u2019s processes and, ' +
        'apart, of the Node process writing the file. The render page is watched as the app page is below (a ' +
        'pointer move every 250 ms): the longest gap between animation frames, the longest task, the input median.',
      '',
      '| export | result | wall time | render time | peak memory, browser | peak memory, Node | file | longest frame gap | longest task | input median |',
      '|---|---|---|---|---|---|---|---|---|---|',
      ...exports.map(
        (r) =>
          `| ${r.size}×${r.size} | ${r.ok ? 'ok' : 'FAILED'}: ${r.note} | ${(r.ms / 1000).toFixed(1)} s | ` +
          `${(r.renderMs / 1000).toFixed(1)} s | ${mb(r.browserPeak)} | ${mb(r.nodePeak)} | ${mb(r.fileBytes)} | ` +
          `${r.maxFrameGap.toFixed(0)} ms | ${r.task.toFixed(0)} ms | ${r.inputMedian.toFixed(0)} ms |`,
      ),
    );
  }
  if (responsiveness.length) {
    lines.push(
      '',
      `Whole renders in the app page at a 1280×800 viewport (unless the row names another), a pointer move every 250 ms: the longest gap between ` +
        'animation frames, the longest long-animation-frame and longtask entries, and the median time from a ' +
        'pointer move to the next frame.',
      '',
      '| render | time | longest frame gap | longest animation frame | longest task | input median (pointer moves) |',
      '|---|---|---|---|---|---|',
      ...responsiveness.map(
        (r) =>
          `| ${r.scene} | ${(r.ms / 1000).toFixed(1)} s | ${r.maxFrameGap.toFixed(0)} ms | ${r.loaf.toFixed(0)} ms | ` +
          `${r.task.toFixed(0)} ms | ${r.inputMedian.toFixed(0)} ms (${r.presses}) |`,
      ),
    );
  }
  const section = SKIP_EXPORTS ? 'faults-renders' : 'faults';
  writeSection(join(import.meta.dirname, 'results.md'), section, lines.join('\n'));
}

await main();
