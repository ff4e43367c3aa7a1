import { expect, test, type Page } from '@playwright/test';
import { MAIN, waitRendered } from '../appHelpers.ts';
import {
  bulbDocument,
  deepDocument,
  median,
  planeDocument,
  pressKeys,
  startProbe,
  stopProbe,
  type Responsiveness,
} from './faultKit.ts';

/*
 * A long render must leave the page painting and answering: while it runs, the longest gap between
 * animation frames stays within 250 ms and a key press is answered (its next frame) within 100 ms at the
 * median. A window of each render is measured here; `npm run bench:faults` measures whole renders.
 */

test.use({ viewport: { width: 1280, height: 800 } });

/** How long each render is watched: enough for the old untiled ray marcher to freeze several times. */
const WATCH_MS = 8000;
const MAX_FRAME_GAP_MS = 250;
const MAX_MEDIAN_INPUT_MS = 100;

async function watchRender(page: Page, doc: unknown): Promise<Responsiveness> {
  await page.goto('/');
  await waitRendered(page);
  await startProbe(page);
  await page.evaluate((d) => window.chaos!.setDocument(d), doc);
  await pressKeys(page, WATCH_MS);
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

function expectResponsive(result: Responsiveness): void {
  expect(result.inputMs.length).toBeGreaterThan(10);
  expect(result.maxFrameGap).toBeLessThanOrEqual(MAX_FRAME_GAP_MS);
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
  expect(ms).toBeLessThan(15_000);
}

const SCENES: Record<string, unknown> = {
  '2D at 20000 iterations': planeDocument(20_000),
  'deep (perturbation)': deepDocument(),
  '3D (default Mandelbulb, 16 samples)': bulbDocument(),
  '2D at 10⁷ iterations': planeDocument(10_000_000),
};

for (const [name, doc] of Object.entries(SCENES)) {
  test(`${name}: the page paints and answers throughout, and a change cancels the render`, async ({
    page,
  }) => {
    test.setTimeout(90_000);
    const result = await watchRender(page, doc);
    expectResponsive(result);
    await expectCancels(page);
  });
}
