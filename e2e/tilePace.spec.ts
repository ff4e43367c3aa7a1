import { expect, test, type Page } from '@playwright/test';
import { MAIN, waitRendered } from './appHelpers.ts';
import { bulbDocument } from '../tests/support/faultKit.ts';
import { readMainThread, recordMainThread, type TimingEntry } from '../tests/support/mainThread.ts';

/*
 * The renderer's own account of how it cut a frame on screen, read from its User Timing entries: a
 * ray-marched view's samples, once timed, are drawn in tiles near the target time each, not one per cost
 * cell (a per-draw fixed cost counted as the pixels' own cut every sample into its smallest cells, each
 * paying that cost).
 */

/** Cells of the cost map a sample's tiles were once cut to, at their coarsest (a 16-pixel square). */
const CELL = 16;

/** The size the view renders at (the canvas on screen). */
function viewSize(page: Page): Promise<{ width: number; height: number }> {
  return page.evaluate((main) => {
    const canvas = document.querySelector<HTMLCanvasElement>(main)!;
    return { width: canvas.width, height: canvas.height };
  }, MAIN);
}

async function entriesAfter(page: Page, from: number, name: string) {
  const thread = await readMainThread(page);
  return thread.timings.filter((t: TimingEntry) => t.name === name && t.start >= from);
}

test('a ray-marched view draws its later samples in tiles near the target, not one per cost cell', async ({
  page,
}) => {
  test.setTimeout(60_000);
  await page.setViewportSize({ width: 320, height: 200 });
  await recordMainThread(page);
  await page.goto('/');
  await waitRendered(page);
  const from = await page.evaluate(() => performance.now());
  await page.evaluate((d) => window.chaos!.setDocument(d), bulbDocument());
  const { width, height } = await viewSize(page);
  const SAMPLES = 4;
  await page.waitForFunction(
    ([t, n]) => performance.getEntriesByName('chaos:sample').filter((e) => e.startTime >= t).length >= n,
    [from, SAMPLES] as const,
    { timeout: 50_000, polling: 250 },
  );
  const samples = (await entriesAfter(page, from, 'chaos:sample')).map(
    (t) => t.detail as { sample: number; tiles: number; largest: number },
  );
  test.info().annotations.push({ type: 'tiles per sample', description: JSON.stringify(samples) });
  // every sample is shown as it lands, in order
  expect(samples.slice(0, SAMPLES).map((s) => s.sample)).toEqual([0, 1, 2, 3]);
  // one tile per cell, each paying the fixed part, was every sample's lot: the sky's tiles have grown
  const largest = Math.max(...samples.slice(1, SAMPLES).map((s) => s.largest));
  expect(largest).toBeGreaterThanOrEqual(4 * CELL ** 2);
  expect(largest).toBeLessThanOrEqual(width * height);
});
