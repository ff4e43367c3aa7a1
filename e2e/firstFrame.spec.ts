import { expect, test } from '@playwright/test';
import { canvasPixels, differingFraction, distinctColors, MAIN, waitRendered } from './appHelpers.ts';

test.use({ viewport: { width: 640, height: 360 } });

/** Start time of a User Timing entry, or -1 when there is none. */
function markAt(name: string): number {
  return performance.getEntriesByName(name)[0]?.startTime ?? -1;
}

test('the first frame is drawn before three.js loads and matches the three.js renderer pixel for pixel', async ({
  page,
}) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/');
  await page.waitForFunction(() => performance.getEntriesByName('chaos:first-frame').length > 0);
  const first = await canvasPixels(page);
  expect(first.width).toBe(640);
  expect(first.height).toBe(360);
  expect(distinctColors(first)).toBeGreaterThan(50);
  await waitRendered(page);
  // three.js arrived after the picture and adopted the canvas's context (it tags the canvas it drives)
  await page.waitForFunction(() => performance.getEntriesByName('chaos:renderer-ready').length > 0);
  const frameAt = await page.evaluate(markAt, 'chaos:first-frame');
  const loadedAt = await page.evaluate(markAt, 'chaos:renderer-loaded');
  expect(frameAt).toBeGreaterThan(0);
  expect(loadedAt).toBeGreaterThan(frameAt);
  await expect(page.locator(MAIN)).toHaveAttribute('data-engine', /three\.js/);

  // An edit re-renders through three.js; going back redraws the opening scene the regular way.
  const doc = await page.evaluate(() => window.chaos!.getDocument());
  await page.evaluate(() => {
    const edited = window.chaos!.getDocument();
    edited.keyframes[0]!.render = { ...edited.keyframes[0]!.render, center: ['-1.25', '0.2'] };
    window.chaos!.setDocument(edited);
  });
  await waitRendered(page);
  const edited = await canvasPixels(page);
  expect(differingFraction(first, edited, 8)).toBeGreaterThan(0.05);
  await page.evaluate((d) => window.chaos!.setDocument(d), doc);
  await waitRendered(page);
  const regular = await canvasPixels(page);
  expect(differingFraction(first, regular, 1)).toBe(0);
  expect(errors).toEqual([]);
});

test('a context lost while the first frame draws is restored and the scene drawn', async ({ page }) => {
  await page.addInitScript(() => {
    // Lose the context as soon as the app creates it, before three.js exists.
    const getContext = HTMLCanvasElement.prototype.getContext;
    let lost = false;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, ...args: unknown[]) {
      const ctx = (getContext as (...a: unknown[]) => RenderingContext | null).apply(this, args);
      if (!lost && ctx && args[0] === 'webgl2') {
        lost = true;
        const ext = (ctx as WebGL2RenderingContext).getExtension('WEBGL_lose_context')!;
        (window as unknown as { lose: WEBGL_lose_context }).lose = ext;
        ext.loseContext();
      }
      return ctx;
    } as typeof getContext;
  });
  await page.goto('/');
  await page.waitForFunction(() => 'lose' in window);
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'rendering');
  await page.evaluate(() => (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext());
  await waitRendered(page);
  expect(distinctColors(await canvasPixels(page))).toBeGreaterThan(50);
  expect(await page.evaluate(markAt, 'chaos:first-frame')).toBeGreaterThan(0);
});
