import { expect, test, type Page } from '@playwright/test';
import { canvasPixels, differingFraction, shareUrl, waitRendered } from './appHelpers.ts';
import { renderedApart } from './deepHelpers.ts';
import { SEAHORSE } from './renderPageClient.ts';
import {
  readMainThread,
  recordMainThread,
  renderSpan,
  type MainThread,
} from '../tests/support/mainThread.ts';

/**
 * A deep view opened from a share link keeps the page's main thread free while it renders: the orbit,
 * the tables, the passes and the coloring leave no task longer than LONGEST_TASK_MS, and its first coarse
 * image is on the canvas before the frame is done, drawn without waiting for the probe of its limit.
 */

/**
 * The longest task allowed between the renderer's start and the finished frame. On a software GPU with two
 * loaded cores a short slice of work is often stretched by the workers' iterations beside it: the bound is
 * what holds there (`npm run bench:deepfirst` lists the tasks at screen size against the 50 ms a free core
 * gives).
 */
const LONGEST_TASK_MS = 200;

function link(scale: string, iterations?: number, center: readonly string[] = SEAHORSE) {
  return {
    keyframes: [
      {
        fractal: { type: 'mandelbrot', ...(iterations ? { iterations } : {}) },
        render: { method: 'complexPlot', center, scale },
        shader: { type: 'smooth' },
      },
    ],
  };
}

/** Opens `doc` from a share link at a viewport of `width`×`height` and waits for its frame. */
async function opened(page: Page, doc: object, width: number, height: number): Promise<MainThread> {
  await page.setViewportSize({ width, height });
  await recordMainThread(page);
  await page.goto(shareUrl(doc));
  await waitRendered(page);
  return readMainThread(page);
}

/** The long tasks of the render (`renderSpan`), longest first; checked against LONGEST_TASK_MS. */
function expectShortTasks(thread: MainThread): void {
  const span = renderSpan(thread)!;
  const durations = thread.tasks
    .filter((t) => t.start >= span.from && t.start < span.to)
    .map((t) => Math.round(t.duration))
    .sort((a, b) => b - a);
  const gaps = thread.gaps.filter((g) => g.start >= span.from && g.start < span.to).map((g) => g.duration);
  test.info().annotations.push({ type: 'long tasks (ms)', description: durations.join(', ') || 'none' });
  console.log(
    `long tasks during the render (ms): ${durations.join(', ') || 'none'}; ` +
      `longest frame gap ${Math.round(Math.max(0, ...gaps))} ms`,
  );
  expect(Math.max(0, ...durations), `long tasks: ${durations.join(', ')}`).toBeLessThanOrEqual(
    LONGEST_TASK_MS,
  );
}

test('a deep view from a link shows a coarse image first and holds the main thread for no long task', async ({
  page,
}) => {
  const doc = link('1e-14');
  const thread = await opened(page, doc, 480, 320);
  const named = (name: string) => thread.timings.filter((t) => t.name === name);
  const [coarse] = named('chaos:deep-coarse');
  const [full] = named('chaos:full');
  const [renderer] = named('chaos:renderer-ready');
  // a coarse image was colored on the canvas, by the renderer the frame waited for
  expect(renderer?.start).toBeLessThan(coarse?.start ?? -Infinity);
  expect(full?.duration).toBeGreaterThan(0);
  const frameEnd = full!.start + full!.duration;
  // the order: the first coarse image is up while the finest pass still runs, and before the frame is done
  const passes = named('chaos:deep-pass');
  const passNumbers = passes.map((t) => (t.detail as { pass: number }).pass);
  expect(passNumbers).toContain(5);
  const finest = passes[passNumbers.indexOf(5)];
  expect(coarse!.start).toBeLessThan(finest!.start + finest!.duration);
  expect(coarse!.start).toBeLessThan(frameEnd);
  // the auto limit's probe ran beside the frame, which started at the depth's limit: none waited for
  expect(named('chaos:limit-probe')).toEqual([]);
  expect(named('chaos:limit-probe-beside')).toHaveLength(1);
  expectShortTasks(thread);

  // the frame ended at the probe's choice (raised from there): a one-pass render at that limit, exactly
  const shown = await page.locator('.status-bar [data-field="limit"]').textContent();
  const limit = /^iterations: (\d+) \(auto\), /.exec(shown ?? '');
  expect(limit, shown ?? '').not.toBeNull();
  const final = await canvasPixels(page);
  const once = await renderedApart(page, link('1e-14', Number(limit![1])), final);
  expect(differingFraction(final, once, 0)).toBe(0);
});

/**
 * Inside the period-2 bulb, whose attracting cycle holds the reference: its orbit runs the whole limit, and
 * so do the tables and the job built from it.
 */
const BULB = ['-1.0000000000000000000000000000012345', '0.05'];

test('a view of a million iterations renders with no long task on the main thread', async ({ page }) => {
  test.slow();
  const thread = await opened(page, link('1e-30', 1_000_000, BULB), 640, 360);
  // a fixed limit waits for no probe; its census is the frame's own
  const named = (name: string) => thread.timings.filter((t) => t.name === name);
  expect(named('chaos:limit-probe')).toEqual([]);
  expect(named('chaos:limit-probe-beside')).toEqual([]);
  expect(named('chaos:deep-coarse').length).toBeGreaterThan(0);
  // the reference does not escape: its orbit, and the tables and job built from it, run the whole limit
  expect(named('chaos:deep-orbit').map((t) => (t.detail as { length: number }).length)).toEqual([1_000_001]);
  await expect(page.locator('.status-bar [data-field="limit"]')).toHaveText(
    /^iterations: 1000000, (0|< 0\.1|\d+\.\d) % at the limit$/,
  );
  expectShortTasks(thread);
});
