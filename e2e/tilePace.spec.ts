import { expect, test, type Page } from '@playwright/test';
import { MAIN, waitRendered } from './appHelpers.ts';
import { bulbDocument, planeDocument } from '../tests/support/faultKit.ts';
import { readMainThread, recordMainThread, type TimingEntry } from '../tests/support/mainThread.ts';

/*
 * The renderer's own account of how it cut a frame on screen, read from its User Timing entries: a fixed
 * iteration limit far past what one draw may cost is drawn in slices of iterations, no draw planned over
 * the budget (an untiled limit made each tile one long submission); a ray-marched view's samples, once
 * timed, are drawn in tiles near the target time each, not one per cost cell (a per-draw fixed cost counted
 * as the pixels' own cut every sample into its smallest cells, each paying that cost).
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

test('a fixed limit of 10000 iterations on screen is drawn in slices, no draw planned over the budget', async ({
  page,
}) => {
  test.setTimeout(60_000);
  await page.setViewportSize({ width: 320, height: 200 });
  await recordMainThread(page);
  await page.goto('/');
  await waitRendered(page);
  const from = await page.evaluate(() => performance.now());
  await page.evaluate((d) => window.chaos!.setDocument(d), planeDocument(10_000));
  await page.evaluate(() => window.chaos!.whenRendered());
  const { width, height } = await viewSize(page);
  const frames = await entriesAfter(page, from, 'chaos:frame-draws');
  expect(frames.length).toBeGreaterThan(0);
  const last = frames[frames.length - 1]!.detail as { draws: number; longest: number; budget: number };
  test.info().annotations.push({ type: 'draws', description: JSON.stringify(last) });
  expect(last.longest).toBeGreaterThan(0);
  expect(last.longest).toBeLessThanOrEqual(last.budget);
  // sliced: more draws than the frame has tiles of a sliced frame's smallest size
  expect(last.draws).toBeGreaterThan((width * height) / (128 * 128));
});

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
