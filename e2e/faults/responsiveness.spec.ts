import { expect, test, type Page } from '@playwright/test';
import { MAIN, waitRendered } from '../appHelpers.ts';
import {
  bulbDocument,
  deepDocument,
  median,
  planeDocument,
  moveInput,
  startProbe,
  stopProbe,
  type Responsiveness,
} from '../../tests/support/faultKit.ts';

/*
 * A long render must leave the page painting and answering. The targets (the longest gap between
 * animation frames ≤ 250 ms, a pointer move answered by its next frame within 100 ms at the median) are
 * measured over whole renders by `npm run bench:faults`; here a window of each render is watched against
 * bounds loose enough for a machine shared with other jobs, yet far below what an untiled draw does (a
 * default Mandelbulb sample froze the page for 8.7 s). The numbers go into the report's annotations.
 */

test.use({ viewport: { width: 1280, height: 800 } });

/** How long each render is watched: several of the old untiled ray marcher's freezes. */
const WATCH_MS = 8000;
const MAX_FRAME_GAP_MS = 1500;
const MAX_MEDIAN_INPUT_MS = 400;
/** The switch of document (panels rebuilt, programs compiled) comes first and is not the render's. */
const SETTLE_MS = 3000;

async function watchRender(page: Page, doc: unknown): Promise<Responsiveness> {
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate((d) => window.chaos!.setDocument(d), doc);
  await page.waitForTimeout(SETTLE_MS);
  await startProbe(page);
  await moveInput(page, WATCH_MS);
  const result = await stopProbe(page);
  test.info().annotations.push({
    type: 'responsiveness',
    description:
      `longest frame gap ${result.maxFrameGap.toFixed(0)} ms, long animation frame ${result.longestLoaf.toFixed(0)} ms, ` +
      `long task ${result.longestTask.toFixed(0)} ms, input median ${median(result.inputMs).toFixed(0)} ms ` +
      `(${result.inputMs.length} presses, ${result.frames} frames)`,
  });
  return result;
}

function expectResponsive(result: Responsiveness, frameGaps: boolean): void {
  expect(result.inputMs.length).toBeGreaterThanOrEqual(5);
  if (frameGaps) expect(result.maxFrameGap).toBeLessThanOrEqual(MAX_FRAME_GAP_MS);
  expect(median(result.inputMs)).toBeLessThanOrEqual(MAX_MEDIAN_INPUT_MS);
}

/** A change of document cancels the long render: the next small scene is drawn promptly. */
async function expectCancels(page: Page): Promise<void> {
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'rendering');
  const started = Date.now();
  await page.evaluate((d) => window.chaos!.setDocument(d), planeDocument(100, 64, 64));
  await page.evaluate(() => window.chaos!.whenRendered());
  const ms = Date.now() - started;
  test.info().annotations.push({ type: 'cancel', description: `next scene drawn ${ms} ms after the change` });
  expect(ms).toBeLessThan(30_000);
}

/**
 * `frameGaps`: whether frames must keep coming. At 10⁷ iterations one interior pixel alone runs for about a
 * second on a software GPU, whatever the tile; the perturbation passes are sized by their own loop-step
 * budget (`deepRenderer.ts`), not by the measured tile pace. There only the input and the cancel are held
 * to account, and the frame gaps are reported.
 */
const SCENES: Record<string, { doc: unknown; frameGaps: boolean }> = {
  '2D at 20000 iterations': { doc: planeDocument(20_000), frameGaps: true },
  'deep (perturbation)': { doc: deepDocument(), frameGaps: false },
  '3D (default Mandelbulb, 16 samples)': { doc: bulbDocument(), frameGaps: true },
  '2D at 10⁷ iterations': { doc: planeDocument(10_000_000), frameGaps: false },
};

for (const [name, { doc, frameGaps }] of Object.entries(SCENES)) {
  const paints = frameGaps ? 'paints and ' : '';
  test(`${name}: the page ${paints}answers throughout, and a change cancels the render`, async ({ page }) => {
    test.setTimeout(90_000);
    const result = await watchRender(page, doc);
    expectResponsive(result, frameGaps);
    await expectCancels(page);
  });
}
