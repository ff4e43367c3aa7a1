/**
 * Time to the first frame of the default scene (issue 2): the built app in a 1280×720 window, each load a
 * first visit (HTTP cache off, storage empty), opened two ways, next to a minimal one-shader WebGL2 page
 * loaded the same way. Reports every User Timing mark the app sets on the way, so a change shows where the
 * time went. Part of `npm run bench`; alone: `npx tsx bench/firstFrame.ts [--loads N]`.
 */
import { rmSync } from 'node:fs';
import { loadavg } from 'node:os';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium, type Browser, type BrowserContext, type Page } from '@playwright/test';
import { build } from 'vite';
import { ROOT, serveApp } from '../cli/app.ts';
import { chromiumLaunchOptions } from '../cli/browser.ts';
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

/**
 * How a load opens the page: a new tab in a browser window that is already open (a link opened in a running
 * browser), or a new browser context — a new window with storage of its own, like a new private window. On
 * a software GPU the browser's drawing of a new window shares the GPU process with the page; the minimal
 * page, loaded the same way, shows what that costs a page with no start-up of its own.
 */
export type Opening = 'tab' | 'context';

const OPENINGS: Readonly<Record<Opening, string>> = {
  tab: 'a new tab',
  context: 'a new browser context',
};
const OPENING_LIST = Object.keys(OPENINGS) as Opening[];

const VIEWPORT = { width: 1280, height: 720 };

export interface FirstFrameLoad {
  /** ms from navigation start to each mark the load set */
  readonly marks: Partial<Record<FirstFrameMark, number>>;
  /** ms from navigation start to the main canvas first reading data-render-state="done" */
  readonly done: number;
  /** ms from navigation start to the end of the load event */
  readonly loadEvent: number;
}

export interface FirstFrameResult {
  readonly app: Readonly<Record<Opening, readonly FirstFrameLoad[]>>;
  /** ms from navigation start to the minimal page's picture */
  readonly minimal: Readonly<Record<Opening, readonly number[]>>;
  /** the machine's 1-minute load average before and after (2 cores shared with other work) */
  readonly loadAverage: readonly [number, number];
}

/**
 * Runs `load` in a new page opened the way `opening` opens one, with the HTTP cache off (every load is a
 * first visit), and closes it.
 */
async function inNewPage<T>(
  browser: Browser,
  window: BrowserContext,
  opening: Opening,
  load: (page: Page) => Promise<T>,
): Promise<T> {
  const context = opening === 'tab' ? window : await browser.newContext({ viewport: VIEWPORT });
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await cdp.send('Network.enable');
  await cdp.send('Network.setCacheDisabled', { cacheDisabled: true });
  const result = await load(page);
  if (opening === 'context') {
    await context.close();
    return result;
  }
  // the tabs share the window's storage: leave nothing autosaved for the next load
  await page.evaluate(async () => {
    localStorage.clear();
    for (const db of await indexedDB.databases()) if (db.name) indexedDB.deleteDatabase(db.name);
  });
  await page.close();
  return result;
}

async function loadApp(page: Page, url: string): Promise<FirstFrameLoad> {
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
  return page.evaluate((names) => {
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
  }, FIRST_FRAME_MARKS);
}

async function loadMinimal(page: Page, url: string): Promise<number> {
  await page.goto(url);
  await page.waitForFunction(() => performance.getEntriesByName('chaos:first-frame').length > 0, undefined, {
    timeout: 60_000,
  });
  return page.evaluate(() => performance.getEntriesByName('chaos:first-frame')[0]!.startTime);
}

/**
 * Builds the app (with the minimal page) into its own folder, serves it and loads each page `loads` times
 * each way, interleaved, after one warm-up round that is not counted (the browser's first page pays for
 * starting its GPU process).
 */
export async function measureFirstFrame(loads = 7): Promise<FirstFrameResult> {
  const before = loadavg()[0]!;
  const outDir = resolve(ROOT, 'dist-bench');
  await build({
    root: ROOT,
    logLevel: 'error',
    build: {
      outDir,
      rollupOptions: { input: { minimal: resolve(ROOT, 'bench/firstFrameMinimal.html') } },
    },
  });
  const server = await serveApp(outDir);
  const minimalUrl = new URL('bench/firstFrameMinimal.html', server.url).href;
  const browser = await chromium.launch(chromiumLaunchOptions());
  const app: Record<Opening, FirstFrameLoad[]> = { tab: [], context: [] };
  const minimal: Record<Opening, number[]> = { tab: [], context: [] };
  try {
    // the window the tabs open in, open for the whole run
    const window = await browser.newContext({ viewport: VIEWPORT });
    await window.newPage();
    for (let k = 0; k <= loads; k++) {
      for (const opening of OPENING_LIST) {
        const load = await inNewPage(browser, window, opening, (page) => loadApp(page, server.url));
        const ms = await inNewPage(browser, window, opening, (page) => loadMinimal(page, minimalUrl));
        if (k === 0) continue;
        app[opening].push(load);
        minimal[opening].push(ms);
      }
    }
  } finally {
    await browser.close();
    await server.close();
    rmSync(outDir, { recursive: true, force: true });
  }
  return { app, minimal, loadAverage: [before, loadavg()[0]!] };
}

/** Markdown lines: the first frame both ways against the minimal page, then the median of every mark. */
export function firstFrameLines(result: FirstFrameResult): string[] {
  const fmt = (ms: number) => `${ms.toFixed(0)} ms`;
  const openings = OPENING_LIST;
  // the loads' values of one measure, leaving out the loads that did not set it
  const values = (opening: Opening, pick: (load: FirstFrameLoad) => number | undefined) =>
    result.app[opening].flatMap((load) => {
      const v = pick(load);
      return v === undefined ? [] : [v];
    });
  const firstFrames = Object.fromEntries(
    openings.map((o) => [o, values(o, (l) => l.marks['first-frame'])]),
  ) as Record<Opening, number[]>;
  const lines = [
    `First frame of the default scene: the built app in a 1280×720 window, ms from navigation start, every load a first visit (HTTP cache off, storage empty); ${result.app.tab.length} loads each way after a warm-up round, interleaved with the minimal page (\`bench/firstFrameMinimal.html\`: the minimal shader above drawing the same view once at 1000 iterations, with no interior check — a one-file WebGL2 page, without the app); load average ${result.loadAverage.map((l) => l.toFixed(1)).join(' → ')}. Target: ≤ 500 ms.`,
    '',
    '| opened in | app | minimal page | app − minimal |',
    '|---|---|---|---|',
  ];
  for (const opening of openings) {
    const app = median(firstFrames[opening]);
    const minimal = median(result.minimal[opening]);
    lines.push(`| ${OPENINGS[opening]} | ${fmt(app)} | ${fmt(minimal)} | ${fmt(app - minimal)} |`);
  }
  lines.push(
    '',
    `| app: from navigation start to | ${openings.map((o) => OPENINGS[o]).join(' | ')} |`,
    `|---|${openings.map(() => '---|').join('')}`,
  );
  const row = (name: string, pick: (load: FirstFrameLoad) => number | undefined) => {
    const cells = openings.map((opening) => {
      const all = values(opening, pick);
      if (!all.length) return '–';
      // a mark after the panels may fall after the load was read (three.js loads once the picture is up)
      const total = result.app[opening].length;
      return all.length === total
        ? fmt(median(all))
        : `${fmt(median(all))} (${all.length} of ${total} loads)`;
    });
    lines.push(`| ${name} | ${cells.join(' | ')} |`);
  };
  for (const name of FIRST_FRAME_MARKS) row(`chaos:${name}`, (l) => l.marks[name]);
  row('canvas data-render-state="done"', (l) => l.done);
  row('load event end', (l) => l.loadEvent);
  // "after the page loads" read the other way: from the end of the load event to the picture
  row('chaos:first-frame, counted from the load event end', (l) =>
    l.marks['first-frame'] === undefined ? undefined : l.marks['first-frame'] - l.loadEvent,
  );
  for (const opening of openings) {
    lines.push(
      '',
      `First frame in ${OPENINGS[opening]}, every load: app ${firstFrames[opening]
        .map((v) => v.toFixed(0))
        .join(', ')}; minimal page ${result.minimal[opening].map((v) => v.toFixed(0)).join(', ')}.`,
    );
  }
  return lines;
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  const at = process.argv.indexOf('--loads');
  const result = await measureFirstFrame(at > 0 ? Number(process.argv[at + 1]) : 7);
  console.log(firstFrameLines(result).join('\n'));
}
