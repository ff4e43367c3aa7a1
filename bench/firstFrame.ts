/**
 * Time to the first frame of the default scene (issue 2): the built app, loaded in a new browser context
 * (a new tab's renderer process) each time, in a 1280×720 window. Reports every User Timing mark the app
 * sets on the way, so a change shows where the time went. Part of `npm run bench`; alone:
 * `npx tsx bench/firstFrame.ts [--loads N]`.
 */
import { rmSync } from 'node:fs';
import { loadavg } from 'node:os';
import { pathToFileURL } from 'node:url';
import { chromium } from '@playwright/test';
import { build } from 'vite';
import { serveApp } from '../cli/app.ts';
import { chromiumLaunchOptions } from '../e2e/browser.ts';
import { median } from './stats.ts';

/** The app's marks in the order they normally fall (`chaos:` prefix left off). */
const FIRST_FRAME_MARKS = [
  'app-start',
  'document-open',
  'context-ready',
  'first-program-linked',
  'first-frame',
  'renderer-loaded',
  'renderer-ready',
  'panels-mounted',
] as const;

type FirstFrameMark = (typeof FIRST_FRAME_MARKS)[number];

export interface FirstFrameLoad {
  /** ms from navigation start to each mark the load set */
  readonly marks: Partial<Record<FirstFrameMark, number>>;
  /** ms from navigation start to the main canvas first reading data-render-state="done" */
  readonly done: number;
  /** ms from navigation start to the end of the load event */
  readonly loadEvent: number;
}

export interface FirstFrameResult {
  readonly loads: readonly FirstFrameLoad[];
  /** the machine's 1-minute load average before and after (2 cores shared with other work) */
  readonly loadAverage: readonly [number, number];
}

/** Builds the app into its own folder, serves it and loads it `loads` times. */
export async function measureFirstFrame(loads = 7): Promise<FirstFrameResult> {
  const before = loadavg()[0]!;
  const outDir = 'dist-bench';
  await build({ logLevel: 'error', build: { outDir } });
  const server = await serveApp(outDir);
  const url = server.url;
  const browser = await chromium.launch(chromiumLaunchOptions());
  const out: FirstFrameLoad[] = [];
  try {
    for (let k = 0; k < loads; k++) {
      const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
      const page = await context.newPage();
      await page.addInitScript(() => {
        const observer = new MutationObserver(() => {
          const done = document.querySelector('canvas[data-render-state="done"]');
          if (done && !('chaosDone' in window)) {
            (window as unknown as { chaosDone: number }).chaosDone = performance.now();
            observer.disconnect();
          }
        });
        observer.observe(document, {
          subtree: true,
          attributes: true,
          childList: true,
          attributeFilter: ['data-render-state'],
        });
      });
      await page.goto(url);
      await page.waitForFunction(
        () => 'chaosDone' in window && document.getElementById('app')?.dataset.ready === 'true',
        undefined,
        { timeout: 60_000 },
      );
      out.push(
        await page.evaluate((names) => {
          const marks: Record<string, number> = {};
          for (const name of names) {
            const entry = performance.getEntriesByName(`chaos:${name}`)[0];
            if (entry) marks[name] = entry.startTime;
          }
          const nav = performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming;
          return {
            marks,
            done: (window as unknown as { chaosDone: number }).chaosDone,
            loadEvent: nav.loadEventEnd,
          };
        }, FIRST_FRAME_MARKS),
      );
      await context.close();
    }
  } finally {
    await browser.close();
    await server.close();
    rmSync(outDir, { recursive: true, force: true });
  }
  return { loads: out, loadAverage: [before, loadavg()[0]!] };
}

/** Markdown lines: the median of every mark, with all loads beside it. */
export function firstFrameLines(result: FirstFrameResult): string[] {
  const fmt = (ms: number) => `${ms.toFixed(0)} ms`;
  const row = (name: string, values: number[]) =>
    `| ${name} | ${fmt(median(values))} | ${values.map((v) => v.toFixed(0)).join(', ')} |`;
  const lines = [
    `First frame of the default scene (1280×720 window, built app, ${result.loads.length} loads, each in a new browser context; load average ${result.loadAverage.map((l) => l.toFixed(1)).join(' → ')}). Target: ≤ 500 ms.`,
    '',
    '| from navigation start to | median | loads |',
    '|---|---|---|',
  ];
  for (const name of FIRST_FRAME_MARKS) {
    const values = result.loads.flatMap((l) => (l.marks[name] === undefined ? [] : [l.marks[name]!]));
    if (values.length) lines.push(row(`chaos:${name}`, values));
  }
  lines.push(
    row(
      'canvas data-render-state="done"',
      result.loads.map((l) => l.done),
    ),
  );
  lines.push(
    row(
      'load event end',
      result.loads.map((l) => l.loadEvent),
    ),
  );
  // "after the page loads" read the other way: from the end of the load event to the picture
  const after = result.loads.flatMap((l) =>
    l.marks['first-frame'] === undefined ? [] : [l.marks['first-frame'] - l.loadEvent],
  );
  if (after.length) lines.push(row('chaos:first-frame, counted from the load event end', after));
  return lines;
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  const at = process.argv.indexOf('--loads');
  const result = await measureFirstFrame(at > 0 ? Number(process.argv[at + 1]) : 7);
  console.log(firstFrameLines(result).join('\n'));
}
